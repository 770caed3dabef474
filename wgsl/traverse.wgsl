// Two-level closest-hit traversal (crates/trace/src/traverse.rs): the same
// front-to-back order, stack discipline and culling as the CPU walk, so both
// tracers pick the same triangle.

// Entries per traversal stack; the host rejects deeper trees before upload.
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

// Bottom level of one instance, in its object space (t is shared with world
// space: the direction is transformed, not normalised). Lowers best.t.
fn traverse_blas(instance: u32, world: Ray, best: ptr<function, Hit>) {
    let inst = instances[instance];
    let origin = transform_point(inst.object_from_world, world.origin);
    let dir = transform_vector(inst.object_from_world, world.dir);
    let inv_dir = safe_inverse(dir);
    if ray_box(blas_nodes[inst.blas_root], origin, inv_dir, world.t_min, (*best).t) < 0.0 {
        return;
    }
    var stack_node: array<u32, STACK_SIZE>;
    var stack_t: array<f32, STACK_SIZE>;
    var depth = 0u;
    var index = inst.blas_root;
    loop {
        let node = blas_nodes[index];
        var descended = false;
        if node.count == 0u {
            let a = node.first;
            let b = node.first + 1u;
            let ta = ray_box(blas_nodes[a], origin, inv_dir, world.t_min, (*best).t);
            let tb = ray_box(blas_nodes[b], origin, inv_dir, world.t_min, (*best).t);
            if ta >= 0.0 && tb >= 0.0 {
                let a_first = ta <= tb;
                stack_node[depth] = select(a, b, a_first);
                stack_t[depth] = select(ta, tb, a_first);
                depth += 1u;
                index = select(b, a, a_first);
                descended = true;
            } else if ta >= 0.0 {
                index = a;
                descended = true;
            } else if tb >= 0.0 {
                index = b;
                descended = true;
            }
        } else {
            for (var k = node.first; k < node.first + node.count; k += 1u) {
                let h = moller_trumbore(triangles[k], origin, dir, world.t_min, (*best).t);
                if h.hit {
                    *best = Hit(h.t, h.u, h.v, instance, k);
                }
            }
        }
        if descended {
            continue;
        }
        // Pop the nearest pending node that still lies before the best hit.
        var found = false;
        while depth > 0u {
            depth -= 1u;
            if stack_t[depth] <= (*best).t {
                index = stack_node[depth];
                found = true;
                break;
            }
        }
        if !found {
            return;
        }
    }
}

// The closest hit over the scene, ignoring instance `skip`.
fn closest_hit(ray: Ray, skip: u32) -> Hit {
    var best = no_hit(ray.t_max);
    let inv_dir = safe_inverse(ray.dir);
    if ray_box(tlas_nodes[0], ray.origin, inv_dir, ray.t_min, best.t) < 0.0 {
        return best;
    }
    var stack_node: array<u32, STACK_SIZE>;
    var stack_t: array<f32, STACK_SIZE>;
    var depth = 0u;
    var index = 0u;
    loop {
        let node = tlas_nodes[index];
        var descended = false;
        if node.count == 0u {
            let a = node.first;
            let b = node.first + 1u;
            let ta = ray_box(tlas_nodes[a], ray.origin, inv_dir, ray.t_min, best.t);
            let tb = ray_box(tlas_nodes[b], ray.origin, inv_dir, ray.t_min, best.t);
            if ta >= 0.0 && tb >= 0.0 {
                let a_first = ta <= tb;
                stack_node[depth] = select(a, b, a_first);
                stack_t[depth] = select(ta, tb, a_first);
                depth += 1u;
                index = select(b, a, a_first);
                descended = true;
            } else if ta >= 0.0 {
                index = a;
                descended = true;
            } else if tb >= 0.0 {
                index = b;
                descended = true;
            }
        } else if node.first != skip {
            traverse_blas(node.first, ray, &best);
        }
        if descended {
            continue;
        }
        var found = false;
        while depth > 0u {
            depth -= 1u;
            if stack_t[depth] <= best.t {
                index = stack_node[depth];
                found = true;
                break;
            }
        }
        if !found {
            return best;
        }
    }
    return best;
}
