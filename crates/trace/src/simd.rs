//! The traversal's per-ray and per-step arithmetic in SSE lanes, each
//! function giving exactly the bits of the scalar formula it replaces
//! (`crate::intersect`, `crate::vec`): every product, difference and sum is
//! the same IEEE operation on the same operands in the same order, and min
//! and max see no NaN (the callers take this path only for finite rays and
//! boxes), so only the sign of a zero entry distance may differ, which no
//! comparison can tell apart.

use accel::layout::{Node, Rows3x4};
use glam::{Vec3, Vec3A, Vec4};

use crate::intersect::SLAB_ROBUST;

/// A finite ray's origin and inverse direction laid out for
/// [`ray_box_pair`]: x and y lanes doubled (one pair per child), z splat.
#[derive(Clone, Copy)]
pub(crate) struct PairRay {
    origin_xy: Vec4,
    origin_z: Vec4,
    inv_xy: Vec4,
    inv_z: Vec4,
}

impl PairRay {
    pub fn new(origin: Vec3A, inv_dir: Vec3A) -> PairRay {
        PairRay {
            origin_xy: Vec4::new(origin.x, origin.x, origin.y, origin.y),
            origin_z: Vec4::splat(origin.z),
            inv_xy: Vec4::new(inv_dir.x, inv_dir.x, inv_dir.y, inv_dir.y),
            inv_z: Vec4::splat(inv_dir.z),
        }
    }
}

/// Both children of an inner node against the ray at once: bit 0 of the
/// mask is set where the ray enters `pair[0]` within `[t_min, t_max]`, bit
/// 1 for `pair[1]`, with their entry distances; per child exactly
/// `intersect::ray_box`'s answer. The four box rows are transposed so that
/// no lane ever holds `first` or `count` (their bits read as subnormal
/// floats, which are slow).
#[inline(always)]
pub(crate) fn ray_box_pair(
    pair: &[Node; 2],
    ray: &PairRay,
    t_min: f32,
    t_max: f32,
) -> (u32, f32, f32) {
    #[cfg(target_arch = "x86_64")]
    {
        // SAFETY: SSE is part of x86_64; `[Node; 2]` is 64 plain bytes,
        // read unaligned as four rows `min, first`, `max, count`.
        unsafe { ray_box_pair_sse(pair, ray, t_min, t_max) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        // Without NaN, the scalar test's `f32::min` and `max` are the
        // lane-wise ones.
        let o = Vec3::new(ray.origin_xy.x, ray.origin_xy.z, ray.origin_z.x);
        let inv = Vec3::new(ray.inv_xy.x, ray.inv_xy.z, ray.inv_z.x);
        let a = crate::intersect::ray_box(&pair[0], o, inv, t_min, t_max);
        let b = crate::intersect::ray_box(&pair[1], o, inv, t_min, t_max);
        let mask = a.is_some() as u32 | ((b.is_some() as u32) << 1);
        (mask, a.unwrap_or(0.0), b.unwrap_or(0.0))
    }
}

#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn ray_box_pair_sse(
    pair: &[Node; 2],
    ray: &PairRay,
    t_min: f32,
    t_max: f32,
) -> (u32, f32, f32) {
    use std::arch::x86_64::*;
    unsafe {
        let p = pair.as_ptr() as *const f32;
        let (a_lo, a_hi) = (_mm_loadu_ps(p), _mm_loadu_ps(p.add(4)));
        let (b_lo, b_hi) = (_mm_loadu_ps(p.add(8)), _mm_loadu_ps(p.add(12)));
        // [a.x, b.x, a.y, b.y] of the min and of the max corners, and
        // [a.z, b.z, A.z, B.z] of both corners.
        let lo_xy = _mm_unpacklo_ps(a_lo, b_lo);
        let hi_xy = _mm_unpacklo_ps(a_hi, b_hi);
        let z = _mm_movelh_ps(_mm_unpackhi_ps(a_lo, b_lo), _mm_unpackhi_ps(a_hi, b_hi));
        let (o_xy, o_z): (__m128, __m128) = (ray.origin_xy.into(), ray.origin_z.into());
        let (i_xy, i_z): (__m128, __m128) = (ray.inv_xy.into(), ray.inv_z.into());
        let t0_xy = _mm_mul_ps(_mm_sub_ps(lo_xy, o_xy), i_xy);
        let t1_xy = _mm_mul_ps(_mm_sub_ps(hi_xy, o_xy), i_xy);
        let t_z = _mm_mul_ps(_mm_sub_ps(z, o_z), i_z);
        let t_z_swap = _mm_shuffle_ps::<0x4E>(t_z, t_z);
        // Lanes 0 and 1 (children a and b) of each.
        let near_xy = _mm_min_ps(t0_xy, t1_xy);
        let far_xy = _mm_max_ps(t0_xy, t1_xy);
        let near_z = _mm_min_ps(t_z, t_z_swap);
        let far_z = _mm_max_ps(t_z, t_z_swap);
        let near = _mm_max_ps(
            _mm_max_ps(near_xy, _mm_movehl_ps(near_xy, near_xy)),
            _mm_max_ps(near_z, _mm_set1_ps(t_min)),
        );
        let far = _mm_min_ps(_mm_min_ps(far_xy, _mm_movehl_ps(far_xy, far_xy)), far_z);
        let far = _mm_min_ps(
            _mm_mul_ps(far, _mm_set1_ps(SLAB_ROBUST)),
            _mm_set1_ps(t_max),
        );
        let mask = (_mm_movemask_ps(_mm_cmple_ps(near, far)) & 3) as u32;
        let near_b = _mm_shuffle_ps::<0x55>(near, near);
        (mask, _mm_cvtss_f32(near), _mm_cvtss_f32(near_b))
    }
}

/// [`ray_box_pair`] in AVX: each child's 32-byte node is one 256-bit
/// load, so one unpack transposes both corners' x and y, and one
/// subtraction and one product cover them.
///
/// # Safety
/// Only for a CPU with AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
pub(crate) unsafe fn ray_box_pair_avx(
    pair: &[Node; 2],
    ray: &PairRay,
    t_min: f32,
    t_max: f32,
) -> (u32, f32, f32) {
    use std::arch::x86_64::*;
    let p = pair.as_ptr() as *const f32;
    // SAFETY: `[Node; 2]` is 64 plain bytes, read unaligned as two nodes.
    let (a, b) = unsafe { (_mm256_loadu_ps(p), _mm256_loadu_ps(p.add(8))) };
    // [a.x, b.x, a.y, b.y] of the min corners, then of the max corners;
    // [a.z, b.z, first, first] of the min corners, then of the max.
    let xy = _mm256_unpacklo_ps(a, b);
    let zw = _mm256_unpackhi_ps(a, b);
    let (o_xy, i_xy): (__m128, __m128) = (ray.origin_xy.into(), ray.inv_xy.into());
    let o_xy = _mm256_set_m128(o_xy, o_xy);
    let i_xy = _mm256_set_m128(i_xy, i_xy);
    let t_xy = _mm256_mul_ps(_mm256_sub_ps(xy, o_xy), i_xy);
    let (t0_xy, t1_xy) = (
        _mm256_castps256_ps128(t_xy),
        _mm256_extractf128_ps::<1>(t_xy),
    );
    let z = _mm_movelh_ps(_mm256_castps256_ps128(zw), _mm256_extractf128_ps::<1>(zw));
    let (o_z, i_z): (__m128, __m128) = (ray.origin_z.into(), ray.inv_z.into());
    let t_z = _mm_mul_ps(_mm_sub_ps(z, o_z), i_z);
    let t_z_swap = _mm_shuffle_ps::<0x4E>(t_z, t_z);
    let near_xy = _mm_min_ps(t0_xy, t1_xy);
    let far_xy = _mm_max_ps(t0_xy, t1_xy);
    let near_z = _mm_min_ps(t_z, t_z_swap);
    let far_z = _mm_max_ps(t_z, t_z_swap);
    let near = _mm_max_ps(
        _mm_max_ps(near_xy, _mm_movehl_ps(near_xy, near_xy)),
        _mm_max_ps(near_z, _mm_set1_ps(t_min)),
    );
    let far = _mm_min_ps(_mm_min_ps(far_xy, _mm_movehl_ps(far_xy, far_xy)), far_z);
    let far = _mm_min_ps(
        _mm_mul_ps(far, _mm_set1_ps(SLAB_ROBUST)),
        _mm_set1_ps(t_max),
    );
    let mask = (_mm_movemask_ps(_mm_cmple_ps(near, far)) & 3) as u32;
    let near_b = _mm_shuffle_ps::<0x55>(near, near);
    (mask, _mm_cvtss_f32(near), _mm_cvtss_f32(near_b))
}

/// `intersect::safe_inverse` in lanes (a lane-wise division rounds as the
/// scalar one does).
#[inline(always)]
pub(crate) fn safe_inverse_a(d: Vec3A) -> Vec3A {
    let tiny = d.abs().cmplt(Vec3A::splat(1e-30));
    let guard = Vec3A::select(
        d.cmplt(Vec3A::ZERO),
        Vec3A::splat(-1e30),
        Vec3A::splat(1e30),
    );
    Vec3A::select(tiny, guard, Vec3A::ONE / d)
}

/// Whether every lane of both vectors is finite (not NaN, not infinite).
#[inline(always)]
pub(crate) fn all_finite(a: Vec3A, b: Vec3A) -> bool {
    let inf = Vec3A::splat(f32::INFINITY);
    (a.abs().cmplt(inf) & b.abs().cmplt(inf)).all()
}

/// `vec::transform_point` and `vec::transform_vector` at once: the rows'
/// products transposed so that each output lane adds its row's terms in
/// the scalar order (`(x + z) + (y + w)` for glam's `Vec4::dot`, `(x + y) +
/// z` for `Vec3::dot`).
#[inline(always)]
pub(crate) fn transform_ray(m: &Rows3x4, origin: Vec3, dir: Vec3) -> (Vec3A, Vec3A) {
    #[cfg(target_arch = "x86_64")]
    {
        // SAFETY: SSE is part of x86_64; the rows are plain `[f32; 4]`.
        unsafe { transform_ray_sse(m, origin, dir) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        (
            crate::vec::transform_point(m, origin).into(),
            crate::vec::transform_vector(m, dir).into(),
        )
    }
}

#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn transform_ray_sse(m: &Rows3x4, origin: Vec3, dir: Vec3) -> (Vec3A, Vec3A) {
    use std::arch::x86_64::*;
    unsafe {
        let rows = [
            _mm_loadu_ps(m[0].as_ptr()),
            _mm_loadu_ps(m[1].as_ptr()),
            _mm_loadu_ps(m[2].as_ptr()),
        ];
        let p = _mm_set_ps(1.0, origin.z, origin.y, origin.x);
        let d = _mm_set_ps(0.0, dir.z, dir.y, dir.x);
        // Columns of the three rows' products (lane 3 of each is zero).
        let columns = |v: __m128| {
            let (p0, p1, p2) = (
                _mm_mul_ps(rows[0], v),
                _mm_mul_ps(rows[1], v),
                _mm_mul_ps(rows[2], v),
            );
            let zero = _mm_setzero_ps();
            let (a, b) = (_mm_unpacklo_ps(p0, p1), _mm_unpacklo_ps(p2, zero));
            let (c, d) = (_mm_unpackhi_ps(p0, p1), _mm_unpackhi_ps(p2, zero));
            (
                _mm_movelh_ps(a, b),
                _mm_movehl_ps(b, a),
                _mm_movelh_ps(c, d),
                _mm_movehl_ps(d, c),
            )
        };
        let (x, y, z, w) = columns(p);
        let point = _mm_add_ps(_mm_add_ps(x, z), _mm_add_ps(y, w));
        let (x, y, z, _) = columns(d);
        let vector = _mm_add_ps(_mm_add_ps(x, y), z);
        (Vec3A::from(point), Vec3A::from(vector))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::intersect::{ray_box, safe_inverse};
    use crate::vec::{transform_point, transform_vector};

    /// Pseudo-random floats of mixed signs and magnitudes, zeros included.
    fn values(n: usize) -> Vec<f32> {
        let mut s = 0x2545_f491_u32;
        (0..n)
            .map(|i| {
                s ^= s << 13;
                s ^= s >> 17;
                s ^= s << 5;
                let unit = (s >> 8) as f32 / (1 << 24) as f32 * 2.0 - 1.0;
                match i % 7 {
                    0 => 0.0,
                    1 => unit * 1e-32,
                    2 => unit * 1e6,
                    _ => unit * 3.0,
                }
            })
            .collect()
    }

    fn node(v: &[f32]) -> Node {
        let (a, b) = (Vec3::new(v[0], v[1], v[2]), Vec3::new(v[3], v[4], v[5]));
        Node {
            min: a.min(b).into(),
            first: 0x0040_0001,
            max: a.max(b).into(),
            count: 3,
        }
    }

    #[test]
    fn pair_test_matches_the_scalar_box_test() {
        let v = values(20_000);
        let mut entered = 0;
        for (i, c) in v.chunks_exact(20).enumerate() {
            let pair = [node(&c[0..6]), node(&c[6..12])];
            let origin = Vec3::new(c[12], c[13], c[14]);
            // Aimed near one box's centre, so that most rays enter it.
            let aim = &pair[i % 2];
            let target = Vec3::from(aim.min).midpoint(aim.max.into());
            let dir = target - origin + Vec3::new(c[15], c[16], c[17]) * 0.01;
            let inv = safe_inverse(dir);
            let (t_min, t_max) = (c[18].abs().min(0.5), 1.5 + c[19].abs());
            let ray = PairRay::new(origin.into(), inv.into());
            let (mask, ta, tb) = ray_box_pair(&pair, &ray, t_min, t_max);
            let want = pair.map(|n| ray_box(&n, origin, inv, t_min, t_max));
            #[cfg(target_arch = "x86_64")]
            if std::is_x86_feature_detected!("avx") {
                // SAFETY: the CPU has AVX.
                let wide = unsafe { ray_box_pair_avx(&pair, &ray, t_min, t_max) };
                assert_eq!(wide, (mask, ta, tb), "AVX: pair {pair:?}");
            }
            let got = [(mask & 1 != 0).then_some(ta), (mask & 2 != 0).then_some(tb)];
            assert_eq!(got, want, "pair {pair:?}, origin {origin}, inv {inv}");
            entered += mask.count_ones();
        }
        assert!(entered > 400, "the test must exercise hits ({entered})");
    }

    #[test]
    fn lane_helpers_match_the_scalar_formulas() {
        let v = values(6_000);
        for c in v.chunks_exact(18) {
            let d = Vec3::new(c[0], c[1], c[2]);
            let bits = |v: Vec3| v.to_array().map(f32::to_bits);
            assert_eq!(bits(safe_inverse_a(d.into()).into()), bits(safe_inverse(d)));
            let m = [
                [c[3], c[4], c[5], c[6]],
                [c[7], c[8], c[9], c[10]],
                [c[11], c[12], c[13], c[14]],
            ];
            let o = Vec3::new(c[15], c[16], c[17]);
            let (po, pd) = transform_ray(&m, o, d);
            assert_eq!(bits(po.into()), bits(transform_point(&m, o)));
            assert_eq!(bits(pd.into()), bits(transform_vector(&m, d)));
        }
        let (one, inf, nan) = (Vec3A::ONE, Vec3A::X * f32::INFINITY, Vec3A::Y * f32::NAN);
        assert!(all_finite(one, one));
        assert!(!all_finite(one, inf) && !all_finite(nan, one));
    }
}
