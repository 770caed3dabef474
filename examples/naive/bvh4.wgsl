// The BVH2 collapsed into a BVH4 (`support::wide`): four child boxes a
// node stored by axis, seven quads, the four boxes tested at once. A leaf's
// link packs its triangle count above LEAF_SHIFT (declared by the
// composer), so leaves and nodes share one loop as in the BVH2 walk.

struct Node4 {
    lo_x: vec4<f32>,
    hi_x: vec4<f32>,
    lo_y: vec4<f32>,
    hi_y: vec4<f32>,
    lo_z: vec4<f32>,
    hi_z: vec4<f32>,
    child: vec4<u32>,
}

// Up to three pushes a level where the BVH2 made one.
const STACK_SIZE: u32 = 96u;

fn node_at(i: u32) -> Node4 {
    let b = 7u * i;
    return Node4(
        bitcast<vec4<f32>>(node_quad(b)), bitcast<vec4<f32>>(node_quad(b + 1u)),
        bitcast<vec4<f32>>(node_quad(b + 2u)), bitcast<vec4<f32>>(node_quad(b + 3u)),
        bitcast<vec4<f32>>(node_quad(b + 4u)), bitcast<vec4<f32>>(node_quad(b + 5u)),
        node_quad(b + 6u),
    );
}

// The four children's entry distances; F32_MAX for a miss.
fn ray_boxes(n: Node4, o: vec3<f32>, inv: vec3<f32>, t_max: f32) -> vec4<f32> {
    let ax = (n.lo_x - o.x) * inv.x;
    let bx = (n.hi_x - o.x) * inv.x;
    let ay = (n.lo_y - o.y) * inv.y;
    let by = (n.hi_y - o.y) * inv.y;
    let az = (n.lo_z - o.z) * inv.z;
    let bz = (n.hi_z - o.z) * inv.z;
    let near = max(max(min(ax, bx), max(min(ay, by), min(az, bz))), vec4<f32>(0.0));
    let far = min(min(max(ax, bx), min(max(ay, by), max(az, bz))) * 1.0000004, vec4<f32>(t_max));
    let used = n.child != vec4<u32>(0xffffffffu);
    return select(vec4<f32>(F32_MAX), near, near <= far & used);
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
    var link = 0u; // The root node.
    loop {
        let count = link >> LEAF_SHIFT;
        if count > 0u {
            let first = link & ((1u << LEAF_SHIFT) - 1u);
            for (var k = first; k < first + count; k += 1u) {
                let d = intersect(triangle_at(k), origin, dir, best_t);
                if d < best_t {
                    best_t = d;
                    best = k;
                }
            }
        } else {
            let node = node_at(link);
            let t = ray_boxes(node, origin, inv_dir, best_t);
            // The nearest child next, the others pushed in slot order
            // (vector compares, no sort in a private array).
            let nearest_t = min(min(t.x, t.y), min(t.z, t.w));
            if nearest_t < F32_MAX {
                let nearest = select(select(select(3u, 2u, t.z == nearest_t), 1u, t.y == nearest_t), 0u, t.x == nearest_t);
                for (var c = 0u; c < 4u; c += 1u) {
                    if t[c] < F32_MAX && c != nearest {
                        stack[depth] = node.child[c];
                        depth += 1u;
                    }
                }
                link = node.child[nearest];
                continue;
            }
        }
        if depth == 0u {
            break;
        }
        depth -= 1u;
        link = stack[depth];
    }

    textureStore(output, vec2<i32>(id.xy), shade(best, dir));
}
