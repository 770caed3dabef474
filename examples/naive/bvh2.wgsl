// The yardstick the shipped kernel is measured against: obvhs' BVH2 nodes
// as they are (32 bytes, two quads), both children tested per step and the
// nearer taken first.

// obvhs' Bvh2Node with its small-node layout: inner nodes (prim_count 0)
// have children at first_index and first_index + 1.
struct Node {
    min: vec3<f32>,
    prim_count: u32,
    max: vec3<f32>,
    first_index: u32,
}

const STACK_SIZE: u32 = 64u;

fn node_at(i: u32) -> Node {
    let a = node_quad(2u * i);
    let b = node_quad(2u * i + 1u);
    return Node(bitcast<vec3<f32>>(a.xyz), a.w, bitcast<vec3<f32>>(b.xyz), b.w);
}

// Entry distance, or -1 for a miss.
fn ray_box(n: Node, origin: vec3<f32>, inv_dir: vec3<f32>, t_max: f32) -> f32 {
    let t0 = (n.min - origin) * inv_dir;
    let t1 = (n.max - origin) * inv_dir;
    let lo = min(t0, t1);
    let hi = max(t0, t1);
    let near = max(max(lo.x, max(lo.y, lo.z)), 0.0);
    let far = min(min(hi.x, min(hi.y, hi.z)) * 1.0000004, t_max);
    return select(-1.0, near, near <= far);
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= view.width || id.y >= view.height {
        return;
    }
    let origin = view.eye;
    let dir = primary_dir(id.xy);
    let inv_dir = safe_inverse(dir);

    var best_t = F32_MAX;
    var best = 0xffffffffu;
    var stack: array<u32, STACK_SIZE>;
    var depth = 0u;
    var index = 0u;
    if ray_box(node_at(0u), origin, inv_dir, best_t) < 0.0 {
        depth = STACK_SIZE; // Missed the root: nothing to walk.
    }
    loop {
        if depth == STACK_SIZE {
            break;
        }
        let node = node_at(index);
        if node.prim_count > 0u {
            for (var k = node.first_index; k < node.first_index + node.prim_count; k += 1u) {
                let t = intersect(triangle_at(k), origin, dir, best_t);
                if t < best_t {
                    best_t = t;
                    best = k;
                }
            }
        } else {
            let a = node.first_index;
            let ta = ray_box(node_at(a), origin, inv_dir, best_t);
            let tb = ray_box(node_at(a + 1u), origin, inv_dir, best_t);
            if ta >= 0.0 && tb >= 0.0 {
                // Both: the nearer now, the other later.
                stack[depth] = select(a, a + 1u, ta <= tb);
                depth += 1u;
                index = select(a + 1u, a, ta <= tb);
                continue;
            }
            if ta >= 0.0 || tb >= 0.0 {
                index = select(a + 1u, a, ta >= 0.0);
                continue;
            }
        }
        if depth == 0u {
            break;
        }
        depth -= 1u;
        index = stack[depth];
    }

    textureStore(output, vec2<i32>(id.xy), shade(best, dir));
}
