// Two-level closest-hit traversal (crates/trace/src/traverse.rs). The CPU
// walks the bottom level with a nested call; here one loop and one stack
// serve both levels, because a private array is zero-initialised at every
// declaration. The visiting order (front to back, far child pushed with its
// entry distance, popped only while it lies before the best hit) is the
// CPU's, so both tracers pick the same triangle.
//
// On CPU adapters (lavapipe) every storage load and private-array access at
// lane-divergent addresses runs lane by lane; the while-while structure
// (Aila & Laine 2009) walks inner nodes until each ray holds a leaf, so the
// triangle tests of a SIMD group run together instead of interleaving with
// node steps. Measured with callgrind on lavapipe: 215M instructions per
// 160x90 frame of bunny-closeup against 243M for the nested form.

// Entries of the traversal stack, shared by the top level and the bottom
// level in progress; the host rejects trees whose depths add up to more.
const STACK_SIZE: u32 = 64u;

struct Hit {
    t: f32,
    u: f32,
    v: f32,
    instance: u32,
    triangle: u32,
}

fn no_hit(t_max: f32) -> Hit {
    return Hit(t_max, 0.0, 0.0, NO_INSTANCE, 0u);
}

fn load_node(in_blas: bool, index: u32) -> Node {
    if in_blas {
        return node_from(blas_nodes[index]);
    }
    return node_from(tlas_nodes[index]);
}

// Traversal state of one ray: the shared stack and which level it is in.
struct Walk {
    depth: u32,
    index: u32,
    instance: u32,
    blas_base: u32,
}

// The closest hit over the scene, ignoring instance `skip`. Inside an
// instance the ray is in its object space; t is shared with world space
// because the direction is transformed, not normalised.
fn closest_hit(ray: Ray, skip: u32) -> Hit {
    var best = no_hit(ray.t_max);
    let world_inv = safe_inverse(ray.dir);
    if ray_box(node_from(tlas_nodes[0]), ray.origin, world_inv, ray.t_min, best.t) < 0.0 {
        return best;
    }
    // (node index, entry distance as bits); entries from `blas_base` up
    // belong to the instance being traversed.
    var stack: array<vec2<u32>, STACK_SIZE>;
    var w = Walk(0u, 0u, NO_INSTANCE, 0u);
    var origin = ray.origin;
    var dir = ray.dir;
    var inv_dir = world_inv;
    loop {
        // Walk inner nodes until this ray holds a leaf, so that leaves are
        // processed together (while-while, Aila & Laine 2009).
        var leaf: Node;
        var have_leaf = false;
        loop {
            let in_blas = w.instance != NO_INSTANCE;
            let node = load_node(in_blas, w.index);
            if node.count != 0u {
                leaf = node;
                have_leaf = true;
                break;
            }
            let a = node.first;
            let b = node.first + 1u;
            let ta = ray_box(load_node(in_blas, a), origin, inv_dir, ray.t_min, best.t);
            let tb = ray_box(load_node(in_blas, b), origin, inv_dir, ray.t_min, best.t);
            if ta >= 0.0 && tb >= 0.0 {
                let a_first = ta <= tb;
                stack[w.depth] = vec2<u32>(select(a, b, a_first), bitcast<u32>(select(ta, tb, a_first)));
                w.depth += 1u;
                w.index = select(b, a, a_first);
                continue;
            } else if ta >= 0.0 {
                w.index = a;
                continue;
            } else if tb >= 0.0 {
                w.index = b;
                continue;
            }
            // A dead end: pop below.
            break;
        }
        if have_leaf && w.instance == NO_INSTANCE {
            // A top-level leaf holds one instance: enter its bottom level.
            let entered = leaf.first;
            if entered != skip {
                let m = instances[entered].object_from_world;
                let root = instances[entered].blas_root;
                // Object space only once the ray enters: a miss must leave
                // the walk in world space for the remaining top level.
                let o = transform_point(m, ray.origin);
                let d = transform_vector(m, ray.dir);
                let inv = safe_inverse(d);
                if ray_box(node_from(blas_nodes[root]), o, inv, ray.t_min, best.t) >= 0.0 {
                    origin = o;
                    dir = d;
                    inv_dir = inv;
                    w.instance = entered;
                    w.blas_base = w.depth;
                    w.index = root;
                    continue;
                }
            }
        } else if have_leaf {
            for (var k = leaf.first; k < leaf.first + leaf.count; k += 1u) {
                let h = moller_trumbore(triangles[k], origin, dir, ray.t_min, best.t);
                if h.hit {
                    best = Hit(h.t, h.u, h.v, w.instance, k);
                }
            }
        }
        // Pop the nearest pending node that still lies before the best
        // hit, leaving the instance when its entries run out.
        var found = false;
        loop {
            if w.instance != NO_INSTANCE && w.depth == w.blas_base {
                w.instance = NO_INSTANCE;
                origin = ray.origin;
                dir = ray.dir;
                inv_dir = world_inv;
            }
            if w.depth == 0u {
                break;
            }
            w.depth -= 1u;
            let entry = stack[w.depth];
            if bitcast<f32>(entry.y) <= best.t {
                w.index = entry.x;
                found = true;
                break;
            }
        }
        if !found {
            return best;
        }
    }
    // Unreachable unless the driver broke the loop (llvmpipe's loop limiter).
    loops_cut = true;
    return best;
}
