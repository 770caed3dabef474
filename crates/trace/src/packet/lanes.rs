//! Rays in SIMD lanes and the triangle test lane for lane.

use accel::layout::Triangle;
use glam::{BVec4A, Vec3, Vec4};

use super::LANES;

/// A 3-vector per lane.
#[derive(Clone, Copy)]
pub(super) struct Lanes3 {
    pub x: Vec4,
    pub y: Vec4,
    pub z: Vec4,
}

impl Lanes3 {
    pub fn new(v: [Vec3; LANES]) -> Lanes3 {
        Lanes3 {
            x: Vec4::from_array(v.map(|v| v.x)),
            y: Vec4::from_array(v.map(|v| v.y)),
            z: Vec4::from_array(v.map(|v| v.z)),
        }
    }

    #[inline(always)]
    fn minus(&self, p: [f32; 3]) -> Lanes3 {
        Lanes3 {
            x: self.x - Vec4::splat(p[0]),
            y: self.y - Vec4::splat(p[1]),
            z: self.z - Vec4::splat(p[2]),
        }
    }

    /// `self × b` for one `b` in every lane, as `intersect`'s cross.
    #[inline(always)]
    fn cross(&self, b: [f32; 3]) -> Lanes3 {
        let (bx, by, bz) = (Vec4::splat(b[0]), Vec4::splat(b[1]), Vec4::splat(b[2]));
        Lanes3 {
            x: self.y * bz - self.z * by,
            y: self.z * bx - self.x * bz,
            z: self.x * by - self.y * bx,
        }
    }

    /// `self · b` summed as glam's `dot` sums: `(x + y) + z`.
    #[inline(always)]
    fn dot(&self, b: &Lanes3) -> Vec4 {
        self.x * b.x + self.y * b.y + self.z * b.z
    }

    /// `b · self` for one `b` in every lane, summed as [`Lanes3::dot`].
    #[inline(always)]
    fn dot_one(&self, b: [f32; 3]) -> Vec4 {
        Vec4::splat(b[0]) * self.x + Vec4::splat(b[1]) * self.y + Vec4::splat(b[2]) * self.z
    }
}

/// `G` groups of four rays in one level's space.
pub(super) struct Packet<const G: usize> {
    pub origin: [Lanes3; G],
    pub dir: [Lanes3; G],
    pub inv_dir: [Lanes3; G],
    pub t_min: [Vec4; G],
}

/// Möller–Trumbore against one triangle in group `g`'s lanes,
/// `intersect`'s formulas lane for lane: the lanes with a hit past `t_min`
/// (whatever their best) and the hits' `t`, `u`, `v`.
#[inline(always)]
pub(super) fn triangle<const G: usize>(
    tri: &Triangle,
    ray: &Packet<G>,
    g: usize,
    edge: f32,
) -> (BVec4A, Vec4, Vec4, Vec4) {
    let (origin, dir) = (&ray.origin[g], &ray.dir[g]);
    let v0 = [tri.v0[0], tri.v0[1], tri.v0[2]];
    let e1 = [tri.v1[0] - v0[0], tri.v1[1] - v0[1], tri.v1[2] - v0[2]];
    let e2 = [tri.v2[0] - v0[0], tri.v2[1] - v0[1], tri.v2[2] - v0[2]];
    let p = dir.cross(e2);
    let det = p.dot_one(e1);
    let inv_det = Vec4::ONE / det;
    let s = origin.minus(v0);
    let u = s.dot(&p) * inv_det;
    let q = s.cross(e1);
    let v = dir.dot(&q) * inv_det;
    let t = q.dot_one(e2) * inv_det;
    let (lo, hi) = (Vec4::splat(-edge), Vec4::splat(1.0 + edge));
    let hit = det.cmpne(Vec4::ZERO)
        & u.cmpge(lo)
        & u.cmple(hi)
        & v.cmpge(lo)
        & (u + v).cmple(hi)
        & t.cmpgt(ray.t_min[g]);
    (hit, t, u, v)
}
