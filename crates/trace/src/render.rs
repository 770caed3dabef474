//! Whole images, parallel over bands of tiles.

use accel::FlatScene;
use accel::layout::Frame;
use glam::Vec3;
use image::RgbaImage;
use rayon::prelude::*;

use crate::camera::{PixelRays, primary_ray};
use crate::light::{LightPaths, SampleId};
use crate::packet;
use crate::portal::{trace_sample, trace_sample_from};

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RenderStats {
    pub rays: u64,
    /// Pixels whose first sample's primary ray entered a portal.
    pub portal_pixels: u64,
}

/// Linear colour to 8 bits, as the GPU's rgba8unorm store does.
pub fn to_rgba8(c: Vec3) -> [u8; 4] {
    let q = |x: f32| (x.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
    [q(c.x), q(c.y), q(c.z), 255]
}

/// The colour of pixel (x, y): its samples summed in order in f32 (as the
/// kernel sums them across passes), divided by their count; the rays they
/// traced; whether the first sample's primary ray entered a portal.
pub fn pixel(scene: &FlatScene, frame: &Frame, x: u32, y: u32) -> (Vec3, u64, bool) {
    pixel_lit(scene, frame, &LightPaths::new(scene, frame), x, y)
}

/// [`pixel`] with the frame's light paths built once.
pub fn pixel_lit(
    scene: &FlatScene,
    frame: &Frame,
    lights: &LightPaths,
    x: u32,
    y: u32,
) -> (Vec3, u64, bool) {
    let n = frame.samples_per_pixel.max(1);
    if n == 1 {
        // One sample: the sum divided by one is the sample itself.
        let sample = SampleId {
            pixel: [x, y],
            index: 0,
            count: 1,
        };
        let ray = primary_ray(frame, x, y, 0);
        let (c, stats) = trace_sample(scene, frame, lights, ray, sample, |_| {});
        return (c, u64::from(stats.rays), stats.hops > 0);
    }
    let mut sum = Vec3::ZERO;
    let mut rays = 0u64;
    let mut portal = false;
    for k in 0..n {
        let sample = SampleId {
            pixel: [x, y],
            index: k,
            count: n,
        };
        let ray = primary_ray(frame, x, y, k);
        let (c, stats) = trace_sample(scene, frame, lights, ray, sample, |_| {});
        sum += c;
        rays += u64::from(stats.rays);
        portal |= k == 0 && stats.hops > 0;
    }
    (sum / n as f32, rays, portal)
}

/// Pixels are traced in square tiles of this many pixels a side: rays of
/// one tile run through nearly the same nodes, so they stay in cache.
const TILE: u32 = 8;

/// The image and what it cost. Bands of [`TILE`] rows run in parallel,
/// each tile by tile and each tile in 2×2 quads, whose four camera rays of
/// a sample are traced as one packet ([`crate::packet`]); every pixel's
/// colour depends on that pixel alone.
pub fn render(scene: &FlatScene, frame: &Frame) -> (RgbaImage, RenderStats) {
    let (w, h) = (frame.width, frame.height);
    let lights = LightPaths::new(scene, frame);
    let fast = PixelRays::new(frame);
    let n = frame.samples_per_pixel.max(1);
    // The pixels of the quad at (x, y) inside the image and the band, then
    // their colours, rays traced and whether the first sample hopped: each
    // sample's four camera rays in one packet, each pixel's samples summed
    // in order as in `pixel_lit`.
    let quad = |x: u32, y: u32, y_end: u32| {
        let pixels = [(x, y), (x + 1, y), (x, y + 1), (x + 1, y + 1)];
        let inside = pixels.map(|(px, py)| px < w && py < y_end);
        // Lanes outside the image trace a copy of an inside pixel's ray.
        let lane_pixels = pixels.map(|(px, py)| (px.min(w - 1), py.min(y_end - 1)));
        let mut colours = [(Vec3::ZERO, 0, false); 4];
        for k in 0..n {
            let rays = match &fast {
                Some(table) => table.rays(lane_pixels),
                None => lane_pixels.map(|(px, py)| primary_ray(frame, px, py, k)),
            };
            let hits = packet::closest_hits(scene, &rays, frame.edge_tolerance);
            for lane in 0..4 {
                if !inside[lane] {
                    continue;
                }
                let (px, py) = pixels[lane];
                let sample = SampleId {
                    pixel: [px, py],
                    index: k,
                    count: n,
                };
                let first = Some(hits[lane]);
                let (c, stats) =
                    trace_sample_from(scene, frame, &lights, rays[lane], first, sample, |_| {});
                let (sum, traced, portal) = &mut colours[lane];
                *sum += c;
                *traced += u64::from(stats.rays);
                *portal |= k == 0 && stats.hops > 0;
            }
        }
        for (sum, _, _) in &mut colours {
            *sum /= n as f32;
        }
        (pixels, inside, colours)
    };
    let bands: Vec<(Vec<u8>, RenderStats)> = (0..h.div_ceil(TILE))
        .into_par_iter()
        .map(|band| {
            let y0 = band * TILE;
            let y_end = (y0 + TILE).min(h);
            let mut bytes = vec![0u8; (w * (y_end - y0) * 4) as usize];
            let mut stats = RenderStats::default();
            for x0 in (0..w).step_by(TILE as usize) {
                for y in (y0..y_end).step_by(2) {
                    for x in (x0..(x0 + TILE).min(w)).step_by(2) {
                        let (pixels, inside, colours) = quad(x, y, y_end);
                        for k in 0..4 {
                            if !inside[k] {
                                continue;
                            }
                            let ((px, py), (c, rays, portal)) = (pixels[k], colours[k]);
                            let at = (((py - y0) * w + px) * 4) as usize;
                            bytes[at..at + 4].copy_from_slice(&to_rgba8(c));
                            stats.rays += rays;
                            stats.portal_pixels += portal as u64;
                        }
                    }
                }
            }
            (bytes, stats)
        })
        .collect();
    let mut stats = RenderStats::default();
    let mut bytes = Vec::with_capacity((w * h * 4) as usize);
    for (band, s) in bands {
        bytes.extend_from_slice(&band);
        stats.rays += s.rays;
        stats.portal_pixels += s.portal_pixels;
    }
    let image = RgbaImage::from_raw(w, h, bytes).expect("bands cover the image");
    (image, stats)
}
