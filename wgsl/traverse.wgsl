// Two-level closest-hit traversal (crates/trace/src/traverse.rs): the top
// level in the outer loop, an entered instance's bottom level in the inner
// one, as the CPU's nested walk. One stack serves both levels, because a
// private array is zero-initialised at every declaration. Both tracers
// visit children front to back and accept only a strictly nearer hit, so
// they pick the same triangle.
//
// Shaped for CPU adapters as much as GPUs: lavapipe runs a SIMD group's
// control flow fully predicated, so each step pays for every branch of its
// loop body, and a load at lane-divergent addresses runs lane by lane.
// Hence the bottom-level loop holds only inner-node and leaf steps (the
// instance entry with its transform sits outside it), both levels share
// one node array (the host uploads the top level first and rebases the
// bottom levels after it, so no load selects between two buffers), and a
// stack entry is one word. A popped node is not culled against the best
// hit: its boxes are tested against it anyway, which costs less on
// lavapipe than a second stack word and a pop loop.

// Set where a loop that only ends by returning ended anyway: the driver
// broke it (llvmpipe stops the loops of an invocation past a fixed count
// of iterations), so this invocation's samples are not to be trusted. The
// traversal and the hop loops set it; the entry point reads it.
var<private> loops_cut: bool = false;

// Entries of the traversal stack, shared by the top level and the bottom
// level in progress; the host rejects trees whose depths add up to more.
const STACK_SIZE: u32 = 64u;
// A step that found nothing to descend into: pop.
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
    // Read once: each storage load costs a lane-by-lane gather on lavapipe.
    let tol = frame.edge_tolerance;
    let world_inv = safe_inverse(ray.dir);
    if ray_box(node_at(0), ray.origin, world_inv, ray.t_min, best.t) < 0.0 {
        return best;
    }
    // Node indices; entries from an entered instance's `base` up are its.
    var stack: array<u32, STACK_SIZE>;
    var depth = 0u;
    var index = 0u;
    loop {
        let node = node_at(index);
        var next = NO_NODE;
        if node.count == 0u {
            let a = node.first;
            let ta = ray_box(node_at(a), ray.origin, world_inv, ray.t_min, best.t);
            let tb = ray_box(node_at(a + 1u), ray.origin, world_inv, ray.t_min, best.t);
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
        } else if node.first != skip {
            // A top-level leaf holds one instance: walk its bottom level
            // in object space until its stack entries run out.
            let entered = node.first;
            let m = instance_at(entered).object_from_world;
            let root = instance_at(entered).blas_root;
            let origin = transform_point(m, ray.origin);
            let dir = transform_vector(m, ray.dir);
            let inv_dir = safe_inverse(dir);
            if ray_box(node_at(root), origin, inv_dir, ray.t_min, best.t) >= 0.0 {
                let base = depth;
                var i = root;
                var walked = false;
                loop {
                    let n = node_at(i);
                    var down = NO_NODE;
                    if n.count == 0u {
                        let a = n.first;
                        let ta = ray_box(node_at(a), origin, inv_dir, ray.t_min, best.t);
                        let tb = ray_box(node_at(a + 1u), origin, inv_dir, ray.t_min, best.t);
                        if ta >= 0.0 && tb >= 0.0 {
                            let a_first = ta <= tb;
                            stack[depth] = select(a, a + 1u, a_first);
                            depth += 1u;
                            down = select(a + 1u, a, a_first);
                        } else if ta >= 0.0 {
                            down = a;
                        } else if tb >= 0.0 {
                            down = a + 1u;
                        }
                    } else {
                        for (var k = n.first; k < n.first + n.count; k += 1u) {
                            let h = moller_trumbore(triangle_at(k), origin, dir, ray.t_min, best.t, tol);
                            if h.hit {
                                best = Hit(h.t, h.u, h.v, entered, k);
                            }
                        }
                    }
                    if down == NO_NODE {
                        if depth == base {
                            walked = true;
                            break;
                        }
                        depth -= 1u;
                        down = stack[depth];
                    }
                    i = down;
                }
                // Left other than by its break: the driver cut the loop.
                if !walked {
                    loops_cut = true;
                    depth = base;
                }
            }
        }
        if next == NO_NODE {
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
