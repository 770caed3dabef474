// The naive kernel's common part: one level of world-space triangles, one
// invocation per pixel, one primary ray through the pixel centre, flat
// shading. A storage module (buffers.wgsl or texels.wgsl) provides
// `node_quad` and `triangle_at`; a tree module (bvh2.wgsl, bvh4.wgsl or
// cwbvh.wgsl) decodes its nodes from those quads and walks them in `main`.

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

struct Triangle {
    v0: vec4<f32>,
    v1: vec4<f32>,
    v2: vec4<f32>,
}

@group(0) @binding(0) var<storage, read> view: View;
@group(0) @binding(3) var output: texture_storage_2d<rgba8unorm, write>;

const F32_MAX: f32 = 3.40282347e38;

fn safe_inverse(d: vec3<f32>) -> vec3<f32> {
    let tiny = abs(d) < vec3<f32>(1e-30);
    let signed_huge = select(vec3<f32>(1e30), vec3<f32>(-1e30), d < vec3<f32>(0.0));
    return select(1.0 / d, signed_huge, tiny);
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
        let tri = triangle_at(best);
        let n = normalize(cross(tri.v1.xyz - tri.v0.xyz, tri.v2.xyz - tri.v0.xyz));
        colour = vec3<f32>(0.1 + 0.9 * abs(dot(n, dir)));
    }
    return vec4<f32>(colour, 1.0);
}
