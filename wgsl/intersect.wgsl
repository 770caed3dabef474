// Ray-box and ray-triangle tests (crates/trace/src/intersect.rs).

// Ize's robust slab bound (2 gamma(3)).
const SLAB_ROBUST: f32 = 1.0000004;

fn safe_inverse(d: vec3<f32>) -> vec3<f32> {
    let tiny = abs(d) < vec3<f32>(1e-30);
    let signed_huge = select(vec3<f32>(1e30), vec3<f32>(-1e30), d < vec3<f32>(0.0));
    return select(1.0 / d, signed_huge, tiny);
}

// Entry distance into the box within [t_min, t_max], or -1 for a miss
// (entry distances are never negative: t_min >= 0).
fn ray_box(node: Node, origin: vec3<f32>, inv_dir: vec3<f32>, t_min: f32, t_max: f32) -> f32 {
    let t0 = (node.min - origin) * inv_dir;
    let t1 = (node.max - origin) * inv_dir;
    let lo = min(t0, t1);
    let hi = max(t0, t1);
    let near = max(max(lo.x, max(lo.y, lo.z)), t_min);
    let far = min(min(hi.x, min(hi.y, hi.z)) * SLAB_ROBUST, t_max);
    return select(-1.0, near, near <= far);
}

struct TriangleHit {
    hit: bool,
    t: f32,
    u: f32,
    v: f32,
}

fn moller_trumbore(tri: Triangle, origin: vec3<f32>, dir: vec3<f32>, t_min: f32, t_max: f32, tol: f32) -> TriangleHit {
    var miss = TriangleHit(false, 0.0, 0.0, 0.0);
    let v0 = tri.v0.xyz;
    let e1 = tri.v1.xyz - v0;
    let e2 = tri.v2.xyz - v0;
    let p = cross(dir, e2);
    let det = dot(e1, p);
    if det == 0.0 {
        return miss;
    }
    let inv_det = 1.0 / det;
    let s = origin - v0;
    // Written as "not inside" so that NaN (from overflowing input) misses.
    let u = dot(s, p) * inv_det;
    if !(u >= -tol && u <= 1.0 + tol) {
        return miss;
    }
    let q = cross(s, e1);
    let v = dot(dir, q) * inv_det;
    if !(v >= -tol && u + v <= 1.0 + tol) {
        return miss;
    }
    let t = dot(e2, q) * inv_det;
    if t > t_min && t < t_max {
        return TriangleHit(true, t, u, v);
    }
    return miss;
}
