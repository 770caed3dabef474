// Two-level closest-hit traversal (crates/trace/src/traverse.rs). The CPU
// walks the bottom level with a nested call; here one loop and one stack
// serve both levels, because a private array is zero-initialised at every
// declaration. Both tracers visit children front to back and accept only a
// strictly nearer hit, so they pick the same triangle.
//
// Shaped for CPU adapters as much as GPUs: lavapipe runs a SIMD group's
// control flow fully predicated, so every step pays for every branch of
// the loop body, and a load at lane-divergent addresses runs lane by lane.
// Hence one loop with one body (inner node, entering an instance, a leaf's
// triangles, then at most one pop), one node array for both levels (the
// host uploads the top level first and rebases the bottom level's indices
// after it, so no step selects between two buffers), and stack entries of
// one word. A popped node is not culled against the best hit: its boxes
// are tested against it anyway, which costs less on lavapipe than a second
// stack word and a pop loop.

// Entries of the traversal stack, shared by the top level and the bottom
// level in progress; the host rejects trees whose depths add up to more.
const STACK_SIZE: u32 = 64u;
// `next` when a step found nothing to descend into: pop.
const NO_NODE: u32 = 0xffffffffu;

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

// The closest hit over the scene, ignoring instance `skip`. Inside an
// instance the ray is in its object space; t is shared with world space
// because the direction is transformed, not normalised.
fn closest_hit(ray: Ray, skip: u32) -> Hit {
    var best = no_hit(ray.t_max);
    let world_inv = safe_inverse(ray.dir);
    if ray_box(node_from(nodes[0]), ray.origin, world_inv, ray.t_min, best.t) < 0.0 {
        return best;
    }
    // Node indices; entries from `blas_base` up belong to the instance
    // being traversed.
    var stack: array<u32, STACK_SIZE>;
    var depth = 0u;
    var blas_base = 0u;
    var instance = NO_INSTANCE;
    var index = 0u;
    var origin = ray.origin;
    var dir = ray.dir;
    var inv_dir = world_inv;
    loop {
        let node = node_from(nodes[index]);
        var next = NO_NODE;
        if node.count == 0u {
            let a = node.first;
            let ta = ray_box(node_from(nodes[a]), origin, inv_dir, ray.t_min, best.t);
            let tb = ray_box(node_from(nodes[a + 1u]), origin, inv_dir, ray.t_min, best.t);
            if ta >= 0.0 && tb >= 0.0 {
                let a_first = ta <= tb;
                stack[depth] = select(a, a + 1u, a_first);
                depth += 1u;
                next = select(a + 1u, a, a_first);
            } else if ta >= 0.0 {
                next = a;
            } else if tb >= 0.0 {
                next = a + 1u;
            }
        } else if instance == NO_INSTANCE {
            // A top-level leaf holds one instance: enter its bottom level.
            // Object space only once the ray enters: a miss must leave the
            // walk in world space for the remaining top level.
            let entered = node.first;
            if entered != skip {
                let m = instances[entered].object_from_world;
                let root = instances[entered].blas_root;
                let o = transform_point(m, ray.origin);
                let d = transform_vector(m, ray.dir);
                let inv = safe_inverse(d);
                if ray_box(node_from(nodes[root]), o, inv, ray.t_min, best.t) >= 0.0 {
                    origin = o;
                    dir = d;
                    inv_dir = inv;
                    instance = entered;
                    blas_base = depth;
                    next = root;
                }
            }
        } else {
            for (var k = node.first; k < node.first + node.count; k += 1u) {
                let h = moller_trumbore(triangles[k], origin, dir, ray.t_min, best.t);
                if h.hit {
                    best = Hit(h.t, h.u, h.v, instance, k);
                }
            }
        }
        if next == NO_NODE {
            // Leave the instance when its entries run out, then pop.
            if instance != NO_INSTANCE && depth == blas_base {
                instance = NO_INSTANCE;
                origin = ray.origin;
                dir = ray.dir;
                inv_dir = world_inv;
            }
            if depth == 0u {
                return best;
            }
            depth -= 1u;
            next = stack[depth];
        }
        index = next;
    }
    // Unreachable unless the driver broke the loop (llvmpipe's loop limiter).
    loops_cut = true;
    return best;
}
