//! Primary rays from a frame (`accel::layout::Frame`) and the tracer's
//! settings. The camera pose and the frame builder live in `world`: the
//! tracer reads only the layout.

use accel::layout::Frame;
use glam::{Vec3, Vec4};

/// Image size and the accuracy knobs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    pub max_hops: u32,
    /// Samples per pixel (stratified, see [`sample_offset`]), 1 to
    /// [`accel::layout::MAX_SAMPLES_PER_PIXEL`].
    pub samples_per_pixel: u32,
    pub t_min_relative: f32,
    pub t_min_absolute: f32,
    pub edge_tolerance: f32,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            width: 1280,
            height: 720,
            max_hops: 16,
            samples_per_pixel: 1,
            // ~80 ulps of the exit point's largest coordinate.
            t_min_relative: 1e-5,
            t_min_absolute: 0.0,
            edge_tolerance: 1e-5,
        }
    }
}

/// Where sample `k` of `n` lies inside its pixel, each coordinate in
/// [0, 1): the Hammersley set shifted by half a cell documented on
/// [`accel::layout::Frame`] (`sample_offset` in wgsl/camera.wgsl is its
/// twin, operation for operation). Both stay exact for `k < 2^24`.
pub fn sample_offset(k: u32, n: u32) -> (f32, f32) {
    let n = n as f32;
    let sx = (k as f32 + 0.5) / n;
    let radical_inverse = (k.reverse_bits() >> 8) as f32 * (1.0 / 16_777_216.0);
    let mut sy = radical_inverse + 0.5 / n;
    if sy >= 1.0 {
        sy -= 1.0;
    }
    (sx, sy)
}

/// The primary ray through sample `k` of pixel (x, y); see
/// [`accel::layout::Frame`] for the convention.
pub fn primary_ray(frame: &Frame, x: u32, y: u32, k: u32) -> crate::Ray {
    let (sx, sy) = sample_offset(k, frame.samples_per_pixel);
    let u = 2.0 * (x as f32 + sx) / frame.width as f32 - 1.0;
    let v = 1.0 - 2.0 * (y as f32 + sy) / frame.height as f32;
    let dir = Vec3::from(frame.forward) + Vec3::from(frame.right) * u + Vec3::from(frame.up) * v;
    crate::Ray {
        origin: Vec3::from(frame.eye),
        dir: dir.normalize(),
        t_min: 0.0,
        t_max: f32::MAX,
    }
}

/// [`primary_ray`] for the one-sample frames that whole images trace, with
/// the terms that depend on the column alone or the row alone computed once
/// per frame: the same operations in the same order as [`primary_ray`], so
/// the same rays bit for bit, without two divisions per pixel.
pub(crate) struct PixelRays {
    eye: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    /// `u` of each column.
    u: Vec<f32>,
    /// `v` of each row.
    v: Vec<f32>,
}

impl PixelRays {
    /// `None` unless the frame takes one sample per pixel.
    pub(crate) fn new(frame: &Frame) -> Option<PixelRays> {
        if frame.samples_per_pixel > 1 {
            return None;
        }
        let (sx, sy) = sample_offset(0, frame.samples_per_pixel);
        let u = (0..frame.width)
            .map(|x| 2.0 * (x as f32 + sx) / frame.width as f32 - 1.0)
            .collect();
        let v = (0..frame.height)
            .map(|y| 1.0 - 2.0 * (y as f32 + sy) / frame.height as f32)
            .collect();
        Some(PixelRays {
            eye: Vec3::from(frame.eye),
            forward: Vec3::from(frame.forward),
            right: Vec3::from(frame.right),
            up: Vec3::from(frame.up),
            u,
            v,
        })
    }

    /// The rays of four pixels, `primary_ray(frame, x, y, 0)` of each, in
    /// SIMD lanes: the same operations in the same order (`Vec3`'s `dot`
    /// sums `(x + y) + z`, `normalize` multiplies by `1 / sqrt`), so the
    /// same rays bit for bit.
    #[inline(always)]
    pub(crate) fn rays(&self, pixels: [(u32, u32); 4]) -> [crate::Ray; 4] {
        let u = Vec4::from_array(pixels.map(|(x, _)| self.u[x as usize]));
        let v = Vec4::from_array(pixels.map(|(_, y)| self.v[y as usize]));
        let axis =
            |f: f32, r: f32, up: f32| Vec4::splat(f) + Vec4::splat(r) * u + Vec4::splat(up) * v;
        let x = axis(self.forward.x, self.right.x, self.up.x);
        let y = axis(self.forward.y, self.right.y, self.up.y);
        let z = axis(self.forward.z, self.right.z, self.up.z);
        let recip = Vec4::ONE / (x * x + y * y + z * z).sqrt();
        let (x, y, z) = (x * recip, y * recip, z * recip);
        std::array::from_fn(|k| crate::Ray {
            origin: self.eye,
            dir: Vec3::new(x[k], y[k], z[k]),
            t_min: 0.0,
            t_max: f32::MAX,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tables must give `primary_ray`'s rays bit for bit (`Ray`'s
    /// `PartialEq` compares the floats exactly), on odd sizes and a tilted
    /// basis where any reordering of the arithmetic would show.
    #[test]
    fn pixel_rays_are_primary_rays() {
        let mut frame = Frame {
            eye: [0.3, -1.7, 2.9],
            forward: [0.11, 0.93, -0.37],
            right: [0.71, -0.13, 0.05],
            up: [-0.07, 0.29, 0.83],
            width: 97,
            height: 61,
            samples_per_pixel: 1,
            ..Frame::default()
        };
        let rays = PixelRays::new(&frame).expect("one sample");
        for y in 0..frame.height {
            for x in 0..frame.width {
                let quad = [(x, y), (0, y), (x, 0), (frame.width - 1 - x, y)];
                for (ray, (qx, qy)) in rays.rays(quad).into_iter().zip(quad) {
                    assert_eq!(ray, primary_ray(&frame, qx, qy, 0), "pixel ({qx}, {qy})");
                }
            }
        }
        frame.samples_per_pixel = 4;
        assert!(PixelRays::new(&frame).is_none());
    }
}
