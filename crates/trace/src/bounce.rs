//! Diffuse bounces (`% Bounces:`): cosine-weighted directions drawn from a
//! hash of the pixel, the sample and the bounce, so a render is a pure
//! function of its frame (the kernel can draw the same numbers) and more
//! samples per pixel converge (`render --samples N`).
//!
//! With a Lambertian surface of albedo `a` and directions drawn with
//! density `cos θ / π`, the path weight after a bounce is simply `a`: the
//! BRDF `a / π` times `cos θ` over the density. Next-event estimation is
//! the direct light every hit already adds (`crate::light::lit`, through
//! portals too); the ambient floor counts as a uniform irradiance at every
//! hit, so a closed room of albedo `a` with ambient `e` and no lights
//! converges to `e · (a + a² + … + a^(N+1))` after `N` bounces.

use glam::Vec3;

use crate::sample::{SampleId, concentric_disk};

/// PCG's output hash of one word (O'Neill's `pcg32` permutation).
pub fn pcg_hash(v: u32) -> u32 {
    let state = v.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277_803_737);
    (word >> 22) ^ word
}

/// Two numbers in [0, 1) for bounce `bounce` of `sample`.
pub fn bounce_square(sample: SampleId, bounce: u32) -> (f32, f32) {
    let [x, y] = sample.pixel;
    let h = pcg_hash(x ^ pcg_hash(y ^ pcg_hash(sample.index ^ pcg_hash(bounce))));
    let h2 = pcg_hash(h);
    let unit = |v: u32| (v >> 8) as f32 * (1.0 / 16_777_216.0);
    (unit(h), unit(h2))
}

/// A direction about `normal` with density `cos θ / π` (Malley's method:
/// the concentric disk lifted onto the hemisphere).
pub fn cosine_direction(normal: Vec3, square: (f32, f32)) -> Vec3 {
    let (dx, dy) = concentric_disk(square);
    let dz = (1.0 - dx * dx - dy * dy).max(0.0).sqrt();
    let (a, b) = normal.any_orthonormal_pair();
    (a * dx + b * dy + normal * dz).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cosine_directions_have_the_cosine_mean() {
        // E[cos θ] = 2/3 under the density cos θ / π.
        let n = Vec3::new(0.3, -0.5, 0.8).normalize();
        let count = 1 << 16;
        let mut sum = 0.0f64;
        for k in 0..count {
            let s = SampleId {
                pixel: [k, 7],
                index: 3,
                count: 1,
            };
            let d = cosine_direction(n, bounce_square(s, 1));
            assert!(d.dot(n) >= -1e-6, "{d} leaves the hemisphere");
            sum += f64::from(d.dot(n));
        }
        let mean = sum / f64::from(count);
        assert!((mean - 2.0 / 3.0).abs() < 0.01, "mean cos {mean}");
    }
}
