//! Arithmetic on the packet's SIMD lanes: a 3-vector per lane and the
//! scalar tracer's formulas written lane for lane (same operations, same
//! order, so every lane's result is the scalar one bit for bit).

use glam::{BVec4A, Vec3, Vec4};

use crate::traverse::Ray;

/// Rays per packet (SIMD lanes).
pub const LANES: usize = 4;

/// A 3-vector per lane.
#[derive(Clone, Copy)]
pub(super) struct Lanes3 {
    pub x: Vec4,
    pub y: Vec4,
    pub z: Vec4,
}

impl Lanes3 {
    /// Lane `k` from `f(k)`.
    #[inline(always)]
    pub fn of(f: impl Fn(usize) -> Vec3) -> Lanes3 {
        let v = per_lane(f);
        Lanes3 {
            x: Vec4::new(v[0].x, v[1].x, v[2].x, v[3].x),
            y: Vec4::new(v[0].y, v[1].y, v[2].y, v[3].y),
            z: Vec4::new(v[0].z, v[1].z, v[2].z, v[3].z),
        }
    }

    #[inline(always)]
    pub fn minus(&self, p: [f32; 3]) -> Lanes3 {
        Lanes3 {
            x: self.x - Vec4::splat(p[0]),
            y: self.y - Vec4::splat(p[1]),
            z: self.z - Vec4::splat(p[2]),
        }
    }

    /// Lanes whose three components are all finite (`Vec3::is_finite`).
    #[inline(always)]
    pub fn finite(&self) -> BVec4A {
        let f = |v: Vec4| v.abs().cmplt(Vec4::INFINITY);
        f(self.x) & f(self.y) & f(self.z)
    }

    /// `intersect::safe_inverse` in every lane: `1 / d`, with components
    /// below `1e-30` in magnitude replaced by `±1e30` (the sign of `d`,
    /// `+` for zeros of either sign).
    #[inline(always)]
    pub fn safe_inverse(&self) -> Lanes3 {
        let guard = |x: Vec4| {
            let tiny = x.abs().cmplt(Vec4::splat(1e-30));
            let big = Vec4::select(x.cmplt(Vec4::ZERO), Vec4::splat(-1e30), Vec4::splat(1e30));
            Vec4::select(tiny, big, Vec4::ONE / x)
        };
        Lanes3 {
            x: guard(self.x),
            y: guard(self.y),
            z: guard(self.z),
        }
    }

    /// `self × b` for one `b` in every lane, as `intersect`'s cross.
    #[inline(always)]
    pub fn cross(&self, b: [f32; 3]) -> Lanes3 {
        let (bx, by, bz) = (Vec4::splat(b[0]), Vec4::splat(b[1]), Vec4::splat(b[2]));
        Lanes3 {
            x: self.y * bz - self.z * by,
            y: self.z * bx - self.x * bz,
            z: self.x * by - self.y * bx,
        }
    }

    /// `self · b` summed as glam's `dot` sums: `(x + y) + z`.
    #[inline(always)]
    pub fn dot(&self, b: &Lanes3) -> Vec4 {
        self.x * b.x + self.y * b.y + self.z * b.z
    }

    /// `b · self` for one `b` in every lane, summed as [`Lanes3::dot`].
    #[inline(always)]
    pub fn dot_one(&self, b: [f32; 3]) -> Vec4 {
        Vec4::splat(b[0]) * self.x + Vec4::splat(b[1]) * self.y + Vec4::splat(b[2]) * self.z
    }
}

/// `traverse::simd_allowed`'s interval half in lanes: neither `t_min` nor
/// `t_max` is NaN.
#[inline(always)]
pub(super) fn intervals_not_nan(rays: &[Ray; LANES]) -> BVec4A {
    let (t_min, t_max) = (
        lane_values(|k| rays[k].t_min),
        lane_values(|k| rays[k].t_max),
    );
    t_min.cmpeq(t_min) & t_max.cmpeq(t_max)
}

/// `vec::transform_point`'s row `row` in lanes: glam's SSE `Vec4::dot` of
/// the row with `(p, 1)`, which sums `(x + z) + (y + w)`.
#[inline(always)]
pub(super) fn transform_point_lanes(row: [f32; 4], p: &Lanes3) -> Vec4 {
    let s = |i: usize| Vec4::splat(row[i]);
    (s(0) * p.x + s(2) * p.z) + (s(1) * p.y + s(3))
}

/// `[f(0), f(1), f(2), f(3)]`, written out: `array::map` and `from_fn`
/// are not always inlined, and the packet's setup runs once per packet.
#[inline(always)]
fn per_lane<T>(f: impl Fn(usize) -> T) -> [T; LANES] {
    [f(0), f(1), f(2), f(3)]
}

/// `f(k)` in lane `k`.
#[inline(always)]
pub(super) fn lane_values(f: impl Fn(usize) -> f32) -> Vec4 {
    Vec4::new(f(0), f(1), f(2), f(3))
}
