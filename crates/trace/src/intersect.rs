//! Ray-box and ray-triangle tests (`wgsl/intersect.wgsl`).

use accel::layout::{Node, Triangle};
use glam::Vec3;

use crate::vec::v3;

/// Ize's robust slab test bound (2·γ(3)): widening the far distance by this
/// keeps rays that graze a box face from skipping the box.
const SLAB_ROBUST: f32 = 1.000_000_4;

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
