// obvhs' compressed wide BVH8 (Ylitie, Karras and Laine 2017): eight
// children a node, their boxes quantised to 8 bits a plane against the
// node's origin and power-of-two scale, 80 bytes (five quads). A walk keeps
// groups, not nodes: a group is a base index and a bit mask, child nodes
// in its top byte (ordered for the ray's octant, so the highest bit is the
// nearest-first guess) or triangles in its low 24 bits, and only groups go
// on the stack.

struct CwNode {
    origin: vec3<f32>,
    // The three scale exponents in bytes 0-2, the inner-child mask in byte 3.
    exponents_imask: u32,
    child_base: u32,
    triangle_base: u32,
    // Per child: 0 for an empty slot; an inner child 0b001 then its slot
    // plus 24; a leaf its triangle count in unary (top 3 bits), then the
    // first triangle's offset from triangle_base.
    child_info: vec2<u32>,
    // Quantised planes, bytes per child: x as (lo 0-3, lo 4-7, hi 0-3,
    // hi 4-7), and y and z alike.
    planes_x: vec4<u32>,
    planes_y: vec4<u32>,
    planes_z: vec4<u32>,
}

const STACK_SIZE: u32 = 32u;
const NODE_GROUP: u32 = 0xff000000u;

fn node_at(i: u32) -> CwNode {
    let q0 = node_quad(5u * i);
    let q1 = node_quad(5u * i + 1u);
    return CwNode(
        bitcast<vec3<f32>>(q0.xyz), q0.w, q1.x, q1.y, q1.zw,
        node_quad(5u * i + 2u), node_quad(5u * i + 3u), node_quad(5u * i + 4u),
    );
}

fn byte_of(words: vec2<u32>, k: u32) -> u32 {
    return (words[k >> 2u] >> (8u * (k & 3u))) & 0xffu;
}

// Which of the node's children the ray enters before t_max, as the group
// bits a walk takes: bit 24 + (slot ^ octant) for an inner child, the
// triangles' bits from their offset for a leaf.
fn hit_bits(n: CwNode, origin: vec3<f32>, inv_dir: vec3<f32>, octant: u32, t_max: f32) -> u32 {
    let e = (vec3<u32>(n.exponents_imask) >> vec3<u32>(0u, 8u, 16u)) & vec3<u32>(0xffu);
    let scale = bitcast<vec3<f32>>(e << vec3<u32>(23u)) * inv_dir;
    let start = (n.origin - origin) * inv_dir;
    var bits = 0u;
    for (var k = 0u; k < 8u; k += 1u) {
        let info = byte_of(n.child_info, k);
        if info == 0u {
            continue;
        }
        let lo = vec3<f32>(vec3<u32>(byte_of(n.planes_x.xy, k), byte_of(n.planes_y.xy, k), byte_of(n.planes_z.xy, k)));
        let hi = vec3<f32>(vec3<u32>(byte_of(n.planes_x.zw, k), byte_of(n.planes_y.zw, k), byte_of(n.planes_z.zw, k)));
        let t0 = lo * scale + start;
        let t1 = hi * scale + start;
        let a = min(t0, t1);
        let b = max(t0, t1);
        let near = max(max(a.x, max(a.y, a.z)), 0.0);
        let far = min(min(b.x, min(b.y, b.z)) * 1.0000004, t_max);
        if near <= far {
            let inner = (info & 0x18u) == 0x18u;
            let shift = select(info & 0x1fu, (info ^ octant) & 0x1fu, inner);
            bits |= (info >> 5u) << shift;
        }
    }
    return bits;
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= view.width || id.y >= view.height {
        return;
    }
    let origin = view.eye;
    let dir = primary_dir(id.xy);
    let inv_dir = safe_inverse(dir);
    // The inverted octant: child slots were ordered for it at build.
    let octant = select(0u, 4u, dir.x >= 0.0) | select(0u, 2u, dir.y >= 0.0) | select(0u, 1u, dir.z >= 0.0);

    var best_t = F32_MAX;
    var best = 0xffffffffu;
    var stack: array<vec2<u32>, STACK_SIZE>;
    var depth = 0u;
    var nodes = vec2<u32>(0u, 0x80000000u); // The root alone, as a group.
    var triangles = vec2<u32>(0u, 0u);
    loop {
        while triangles.y != 0u {
            let k = firstLeadingBit(triangles.y);
            triangles.y &= ~(1u << k);
            let i = triangles.x + k;
            let t = intersect(triangle_at(i), origin, dir, best_t);
            if t < best_t {
                best_t = t;
                best = i;
            }
        }
        if (nodes.y & NODE_GROUP) != 0u {
            let bit = firstLeadingBit(nodes.y);
            let group = nodes;
            nodes.y &= ~(1u << bit);
            if (nodes.y & NODE_GROUP) != 0u {
                stack[depth] = nodes;
                depth += 1u;
            }
            // Inner children are stored in slot order: the index is the
            // count of inner slots below this one (the group's low byte).
            let slot = (bit - 24u) ^ octant;
            let index = group.x + countOneBits(group.y & ~(0xffffffffu << slot));
            let n = node_at(index);
            let bits = hit_bits(n, origin, inv_dir, octant, best_t);
            nodes = vec2<u32>(n.child_base, (bits & NODE_GROUP) | (n.exponents_imask >> 24u));
            triangles = vec2<u32>(n.triangle_base, bits & 0x00ffffffu);
        } else {
            nodes = vec2<u32>(0u, 0u);
        }
        if triangles.y == 0u && (nodes.y & NODE_GROUP) == 0u {
            if depth == 0u {
                break;
            }
            depth -= 1u;
            nodes = stack[depth];
        }
    }

    textureStore(output, vec2<i32>(id.xy), shade(best, dir));
}
