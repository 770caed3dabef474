// The naive kernel: the yardstick the shipped kernel is
// measured against. One level (world-space triangles), obvhs' BVH2 nodes
// as they are (32 bytes), both children tested per step and the nearer
// taken first, triangles as three vec4 in leaf order, flat shading. One
// invocation per pixel, one primary ray through the pixel centre.

struct View {
    eye: vec3<f32>,
    width: u32,
    forward: vec3<f32>,
    height: u32,
    right: vec3<f32>,
    edge_tolerance: f32,
    up: vec3<f32>,
    _pad: u32,
}

// obvhs' Bvh2Node with its small-node layout: inner nodes (prim_count 0)
// have children at first_index and first_index + 1.
struct Node {
    min: vec3<f32>,
    prim_count: u32,
    max: vec3<f32>,
    first_index: u32,
}

struct Triangle {
    v0: vec4<f32>,
    v1: vec4<f32>,
    v2: vec4<f32>,
}

@group(0) @binding(0) var<storage, read> view: View;
@group(0) @binding(1) var<storage, read> nodes: array<Node>;
@group(0) @binding(2) var<storage, read> triangles: array<Triangle>;
@group(0) @binding(3) var output: texture_storage_2d<rgba8unorm, write>;

const STACK_SIZE: u32 = 64u;
const F32_MAX: f32 = 3.40282347e38;

fn safe_inverse(d: vec3<f32>) -> vec3<f32> {
    let tiny = abs(d) < vec3<f32>(1e-30);
    let signed_huge = select(vec3<f32>(1e30), vec3<f32>(-1e30), d < vec3<f32>(0.0));
    return select(1.0 / d, signed_huge, tiny);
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

// Möller-Trumbore; the distance, or t_max for a miss.
fn intersect(tri: Triangle, origin: vec3<f32>, dir: vec3<f32>, t_max: f32) -> f32 {
    let tol = view.edge_tolerance;
    let e1 = tri.v1.xyz - tri.v0.xyz;
    let e2 = tri.v2.xyz - tri.v0.xyz;
    let p = cross(dir, e2);
    let det = dot(e1, p);
    if det == 0.0 {
        return t_max;
    }
    let inv_det = 1.0 / det;
    let s = origin - tri.v0.xyz;
    let u = dot(s, p) * inv_det;
    if !(u >= -tol && u <= 1.0 + tol) {
        return t_max;
    }
    let q = cross(s, e1);
    let v = dot(dir, q) * inv_det;
    if !(v >= -tol && u + v <= 1.0 + tol) {
        return t_max;
    }
    let t = dot(e2, q) * inv_det;
    return select(t_max, t, t > 0.0 && t < t_max);
}

// The primary ray's direction through pixel `id`'s centre.
fn primary_dir(id: vec2<u32>) -> vec3<f32> {
    let u = 2.0 * (f32(id.x) + 0.5) / f32(view.width) - 1.0;
    let v = 1.0 - 2.0 * (f32(id.y) + 0.5) / f32(view.height);
    return normalize(view.forward + view.right * u + view.up * v);
}

// Flat grey by how squarely the ray meets triangle `best`; a miss
// (`best` 0xffffffff) is black: the host counts hits as pixels that are not.
fn shade(best: u32, dir: vec3<f32>) -> vec4<f32> {
    var colour = vec3<f32>(0.0);
    if best != 0xffffffffu {
        let tri = triangles[best];
        let n = normalize(cross(tri.v1.xyz - tri.v0.xyz, tri.v2.xyz - tri.v0.xyz));
        colour = vec3<f32>(0.1 + 0.9 * abs(dot(n, dir)));
    }
    return vec4<f32>(colour, 1.0);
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
    if ray_box(nodes[0], origin, inv_dir, best_t) < 0.0 {
        depth = STACK_SIZE; // Missed the root: nothing to walk.
    }
    loop {
        if depth == STACK_SIZE {
            break;
        }
        let node = nodes[index];
        if node.prim_count > 0u {
            for (var k = node.first_index; k < node.first_index + node.prim_count; k += 1u) {
                let t = intersect(triangles[k], origin, dir, best_t);
                if t < best_t {
                    best_t = t;
                    best = k;
                }
            }
        } else {
            let a = node.first_index;
            let ta = ray_box(nodes[a], origin, inv_dir, best_t);
            let tb = ray_box(nodes[a + 1u], origin, inv_dir, best_t);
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
