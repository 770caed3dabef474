//! Ray-box and ray-triangle tests (`wgsl/intersect.wgsl`).

use accel::layout::{Node, Triangle};
use glam::{Vec3, Vec3A, Vec4};

use crate::vec::v3;

/// Ize's robust slab test bound (2·γ(3)): widening the far distance by this
/// keeps rays that graze a box face from skipping the box.
pub(crate) const SLAB_ROBUST: f32 = 1.000_000_4;

/// `1 / d` with zero components replaced by a tiny signed value, so slabs
/// never compute `0 · ∞ = NaN`.
pub fn safe_inverse(d: Vec3) -> Vec3 {
    let guard = |x: f32| {
        if x.abs() < 1e-30 {
            if x < 0.0 { -1e30 } else { 1e30 }
        } else {
            1.0 / x
        }
    };
    Vec3::new(guard(d.x), guard(d.y), guard(d.z))
}

/// Entry distance into `node`'s box within `[t_min, t_max]`, or `None`.
pub fn ray_box(node: &Node, origin: Vec3, inv_dir: Vec3, t_min: f32, t_max: f32) -> Option<f32> {
    let t0 = (Vec3::from(node.min) - origin) * inv_dir;
    let t1 = (Vec3::from(node.max) - origin) * inv_dir;
    let near = t0.min(t1).max_element().max(t_min);
    let far = (t0.max(t1).min_element() * SLAB_ROBUST).min(t_max);
    (near <= far).then_some(near)
}

/// [`ray_box`] with the box as SIMD lanes, for a finite `origin` and
/// `inv_dir`: then no lane is NaN, so the lane-wise min and max (which
/// differ from `f32::min` only on NaN) and the reductions give exactly
/// [`ray_box`]'s answer.
#[inline(always)]
pub(crate) fn ray_box_a(
    node: &Node,
    origin: Vec3A,
    inv_dir: Vec3A,
    t_min: f32,
    t_max: f32,
) -> Option<f32> {
    #[cfg(target_arch = "x86_64")]
    {
        // SAFETY: SSE is part of x86_64; `Node` is 32 plain bytes, read
        // unaligned as two rows `min, first` and `max, count`.
        unsafe { ray_box_sse(node, origin.into(), inv_dir.into(), t_min, t_max) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let t0 = (Vec3A::from(node.min) - origin) * inv_dir;
        let t1 = (Vec3A::from(node.max) - origin) * inv_dir;
        let near = max_finite(t0.min(t1).max_element(), t_min);
        let far = min_finite(t0.max(t1).min_element() * SLAB_ROBUST, t_max);
        (near <= far).then_some(near)
    }
}

/// [`ray_box_a`] written out: the reductions take lanes x, y, z and fold
/// `t_min` / `t_max` in with scalar min and max, never touching lane w.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn ray_box_sse(
    node: &Node,
    origin: std::arch::x86_64::__m128,
    inv_dir: std::arch::x86_64::__m128,
    t_min: f32,
    t_max: f32,
) -> Option<f32> {
    use std::arch::x86_64::*;
    unsafe {
        let p = node as *const Node as *const f32;
        // Lane w holds `first` / `count`, whose bits read as f32 are
        // subnormal: arithmetic on them is slow, so it is zeroed first (lane
        // w of the results is never read).
        let xyz = _mm_castsi128_ps(_mm_set_epi32(0, -1, -1, -1));
        let lo = _mm_and_ps(_mm_loadu_ps(p), xyz);
        let hi = _mm_and_ps(_mm_loadu_ps(p.add(4)), xyz);
        let t0 = _mm_mul_ps(_mm_sub_ps(lo, origin), inv_dir);
        let t1 = _mm_mul_ps(_mm_sub_ps(hi, origin), inv_dir);
        let lo = _mm_min_ps(t0, t1);
        let hi = _mm_max_ps(t0, t1);
        // near = max(max(x, y), max(z, t_min))
        let lo_xy = _mm_max_ss(lo, _mm_shuffle_ps::<0x55>(lo, lo));
        let lo_z = _mm_max_ss(_mm_movehl_ps(lo, lo), _mm_set_ss(t_min));
        let near = _mm_cvtss_f32(_mm_max_ss(lo_xy, lo_z));
        // far = min(min(min(x, y), z) · robust, t_max)
        let hi_xy = _mm_min_ss(hi, _mm_shuffle_ps::<0x55>(hi, hi));
        let hi_xyz = _mm_min_ss(hi_xy, _mm_movehl_ps(hi, hi));
        let far = _mm_cvtss_f32(hi_xyz) * SLAB_ROBUST;
        let far = min_finite(far, t_max);
        (near <= far).then_some(near)
    }
}

/// `a.max(b)` for operands that are not NaN, in one instruction.
#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
fn max_finite(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

#[inline(always)]
fn min_finite(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}

/// A triangle hit: distance and the barycentrics of `v1` and `v2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    pub t: f32,
    pub u: f32,
    pub v: f32,
}

/// Möller–Trumbore with an optional conservative edge tolerance; accepts
/// `t_min < t < t_max`.
pub fn moller_trumbore(
    tri: &Triangle,
    origin: Vec3,
    dir: Vec3,
    t_min: f32,
    t_max: f32,
    edge_tolerance: f32,
) -> Option<TriangleHit> {
    let v0 = v3(tri.v0);
    let e1 = v3(tri.v1) - v0;
    let e2 = v3(tri.v2) - v0;
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det == 0.0 {
        return None;
    }
    let inv_det = 1.0 / det;
    let s = origin - v0;
    // Written as "not inside" so that NaN (from overflowing input) misses.
    let u = s.dot(p) * inv_det;
    if !(u >= -edge_tolerance && u <= 1.0 + edge_tolerance) {
        return None;
    }
    let q = s.cross(e1);
    let v = dir.dot(q) * inv_det;
    if !(v >= -edge_tolerance && u + v <= 1.0 + edge_tolerance) {
        return None;
    }
    let t = e2.dot(q) * inv_det;
    (t > t_min && t < t_max).then_some(TriangleHit { t, u, v })
}

/// [`moller_trumbore`] in SIMD lanes, operation for operation: every
/// product, difference and sum is the same IEEE operation in the same
/// order (a dot product adds x, y, then z; a cross product is one product
/// minus another per lane, never fused), so the results are bit-identical.
#[inline(always)]
pub(crate) fn moller_trumbore_a(
    tri: &Triangle,
    origin: Vec3A,
    dir: Vec3A,
    t_min: f32,
    t_max: f32,
    edge_tolerance: f32,
) -> Option<TriangleHit> {
    let v0 = Vec3A::from_vec4(Vec4::from(tri.v0));
    let e1 = Vec3A::from_vec4(Vec4::from(tri.v1)) - v0;
    let e2 = Vec3A::from_vec4(Vec4::from(tri.v2)) - v0;
    let p = cross(dir, e2);
    let det = e1.dot(p);
    if det == 0.0 {
        return None;
    }
    let inv_det = 1.0 / det;
    let s = origin - v0;
    let u = s.dot(p) * inv_det;
    if !(u >= -edge_tolerance && u <= 1.0 + edge_tolerance) {
        return None;
    }
    let q = cross(s, e1);
    let v = dir.dot(q) * inv_det;
    if !(v >= -edge_tolerance && u + v <= 1.0 + edge_tolerance) {
        return None;
    }
    let t = e2.dot(q) * inv_det;
    (t > t_min && t < t_max).then_some(TriangleHit { t, u, v })
}

/// `a × b` as `Vec3::cross` computes it (each lane `p·q − r·s`, unfused),
/// whatever target features glam's own `Vec3A::cross` might fuse with.
#[inline(always)]
fn cross(a: Vec3A, b: Vec3A) -> Vec3A {
    use glam::Vec3Swizzles;
    (a.zxy() * b - a * b.zxy()).zxy()
}

/// Woop, Benthin & Wald 2013, "Watertight Ray/Triangle Intersection"
/// (JCGT 2(1)): the triangle is sheared into a frame where the ray runs
/// along +z through the origin, and the 2D edge functions are evaluated
/// there. A vertex's sheared coordinates depend only on the vertex and the
/// ray, and an edge's function only on its two vertices, so triangles that
/// share an edge compute exactly opposite values for it and a ray through
/// the edge cannot slip between them. Edge functions that round to zero are
/// recomputed in f64. Accepts `t_min < t < t_max`. CPU only, for measuring
/// what Möller–Trumbore's edge tolerance buys (`tests/stability.rs`); the
/// tracers do not use it.
pub fn watertight(
    tri: &Triangle,
    origin: Vec3,
    dir: Vec3,
    t_min: f32,
    t_max: f32,
) -> Option<TriangleHit> {
    // The dimension where the direction is largest becomes z; swapping x
    // and y for a negative z keeps the winding.
    let a = dir.abs();
    let kz = if a.x > a.y {
        if a.x > a.z { 0 } else { 2 }
    } else if a.y > a.z {
        1
    } else {
        2
    };
    let mut kx = (kz + 1) % 3;
    let mut ky = (kx + 1) % 3;
    if dir[kz] < 0.0 {
        std::mem::swap(&mut kx, &mut ky);
    }
    if dir[kz] == 0.0 || !dir[kz].is_finite() {
        return None;
    }
    let sx = dir[kx] / dir[kz];
    let sy = dir[ky] / dir[kz];
    let sz = 1.0 / dir[kz];

    let pa = v3(tri.v0) - origin;
    let pb = v3(tri.v1) - origin;
    let pc = v3(tri.v2) - origin;
    let (ax, ay) = (pa[kx] - sx * pa[kz], pa[ky] - sy * pa[kz]);
    let (bx, by) = (pb[kx] - sx * pb[kz], pb[ky] - sy * pb[kz]);
    let (cx, cy) = (pc[kx] - sx * pc[kz], pc[ky] - sy * pc[kz]);

    // Edge functions: U for edge v1→v2 (weight of v0), V for v2→v0
    // (weight of v1), W for v0→v1 (weight of v2).
    let mut u = cx * by - cy * bx;
    let mut v = ax * cy - ay * cx;
    let mut w = bx * ay - by * ax;
    if u == 0.0 || v == 0.0 || w == 0.0 {
        let d = |p: f32, q: f32, r: f32, s: f32| (p as f64 * q as f64 - r as f64 * s as f64) as f32;
        u = d(cx, by, cy, bx);
        v = d(ax, cy, ay, cx);
        w = d(bx, ay, by, ax);
    }
    // Written as "not inside" so that NaN misses.
    let all_non_negative = u >= 0.0 && v >= 0.0 && w >= 0.0;
    let all_non_positive = u <= 0.0 && v <= 0.0 && w <= 0.0;
    if !(all_non_negative || all_non_positive) {
        return None;
    }
    let det = u + v + w;
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let (az, bz, cz) = (sz * pa[kz], sz * pb[kz], sz * pc[kz]);
    let t_scaled = u * az + v * bz + w * cz;
    let inv_det = 1.0 / det;
    let t = t_scaled * inv_det;
    (t > t_min && t < t_max).then_some(TriangleHit {
        t,
        u: v * inv_det,
        v: w * inv_det,
    })
}
