//! Whole images, parallel over bands of tiles.

use std::ops::Range;

use accel::FlatScene;
use accel::layout::Frame;
use glam::Vec3;
use image::RgbaImage;
use rayon::prelude::*;

use crate::camera::{PixelRays, primary_ray};
use crate::coherent::{first_segment_colour, trace_quad};
use crate::light::{LightPaths, SampleId};
use crate::path::{Ahead, trace_sample, trace_sample_from};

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
/// a sample are traced as one packet, and what follows them coherently
/// ([`crate::packet`]); every pixel's colour depends on that pixel alone.
pub fn render(scene: &FlatScene, frame: &Frame) -> (RgbaImage, RenderStats) {
    render_with_progress(scene, frame, &|_, _| {})
}

/// [`render`], calling `progress(bands done, bands)` as each band of
/// [`TILE`] rows finishes (from whichever thread traced it).
pub fn render_with_progress(
    scene: &FlatScene,
    frame: &Frame,
    progress: &(dyn Fn(u32, u32) + Sync),
) -> (RgbaImage, RenderStats) {
    let w = frame.width;
    let total = frame.height.div_ceil(TILE);
    let done = std::sync::atomic::AtomicU32::new(0);
    let lights = LightPaths::new(scene, frame);
    let fast = PixelRays::new(frame);
    let n = frame.samples_per_pixel.max(1);
    let bands: Vec<(Vec<u8>, RenderStats)> = (0..total)
        .into_par_iter()
        .map(|band| {
            let rows = TILE.min(frame.height - band * TILE);
            let mut sums = vec![Vec3::ZERO; (w * rows) as usize];
            let tracer = Band {
                scene,
                frame,
                lights: &lights,
                fast: fast.as_ref(),
            };
            let stats = tracer.add(band * TILE, 0..n, &mut sums);
            let finished = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(finished, total);
            (mean_bytes(&sums, n), stats)
        })
        .collect();
    let mut stats = RenderStats::default();
    let mut bytes = Vec::with_capacity((w * frame.height * 4) as usize);
    for (band, s) in bands {
        bytes.extend_from_slice(&band);
        stats.rays += s.rays;
        stats.portal_pixels += s.portal_pixels;
    }
    let image = RgbaImage::from_raw(w, frame.height, bytes).expect("bands cover the image");
    (image, stats)
}

/// Each pixel's sum divided by `count`, in 8 bits.
fn mean_bytes(sums: &[Vec3], count: u32) -> Vec<u8> {
    let mut bytes = vec![0u8; sums.len() * 4];
    write_mean(sums, count, &mut bytes);
    bytes
}

/// [`mean_bytes`] into `out`, four bytes a sum.
fn write_mean(sums: &[Vec3], count: u32, out: &mut [u8]) {
    let pixels = out.chunks_exact_mut(4).zip(sums);
    if count == 1 {
        // x / 1 is x exactly (NaN too, which stores as 0 either way).
        for (out, &sum) in pixels {
            out.copy_from_slice(&to_rgba8(sum));
        }
    } else {
        for (out, &sum) in pixels {
            out.copy_from_slice(&to_rgba8(sum / count as f32));
        }
    }
}

/// What one band of rows is traced with.
struct Band<'a> {
    scene: &'a FlatScene,
    frame: &'a Frame,
    lights: &'a LightPaths,
    fast: Option<&'a PixelRays>,
}

impl Band<'_> {
    /// Adds samples `ks` of every pixel of the rows from `y0` to `sums`
    /// (those rows, row-major), each pixel's in order, tile by tile and
    /// quad by quad; the rays traced and the pixels whose sample `ks.start`
    /// entered a portal.
    fn add(&self, y0: u32, ks: Range<u32>, sums: &mut [Vec3]) -> RenderStats {
        let w = self.frame.width;
        let y_end = y0 + sums.len() as u32 / w;
        let mut stats = RenderStats::default();
        for x0 in (0..w).step_by(TILE as usize) {
            for y in (y0..y_end).step_by(2) {
                for x in (x0..(x0 + TILE).min(w)).step_by(2) {
                    self.quad(x, y, y_end, ks.clone(), |(px, py), c, rays, portal| {
                        sums[((py - y0) * w + px) as usize] += c;
                        stats.rays += rays;
                        stats.portal_pixels += portal as u64;
                    });
                }
            }
        }
        stats
    }

    /// The quad at (x, y) inside the image and the band (rows below
    /// `y_end`): for each sample of `ks`, its four camera rays in one
    /// packet and what follows them coherently ([`trace_quad`]), then
    /// `add(pixel, colour, rays, entered a portal)` for each pixel inside,
    /// samples in order.
    #[inline(always)]
    fn quad(
        &self,
        x: u32,
        y: u32,
        y_end: u32,
        ks: Range<u32>,
        mut add: impl FnMut((u32, u32), Vec3, u64, bool),
    ) {
        let (frame, w) = (self.frame, self.frame.width);
        let n = frame.samples_per_pixel.max(1);
        let first = ks.start;
        let pixels = [(x, y), (x + 1, y), (x, y + 1), (x + 1, y + 1)];
        let inside = pixels.map(|(px, py)| px < w && py < y_end);
        // Lanes outside the image trace a copy of an inside pixel's ray.
        let lane_pixels = pixels.map(|(px, py)| (px.min(w - 1), py.min(y_end - 1)));
        // Built field by field: copying a constant array of them costs a
        // call to memcpy per lane and quad.
        let mut ahead: [Ahead; 4] = std::array::from_fn(|_| Ahead::none());
        for k in ks {
            let rays = match self.fast {
                Some(table) => table.rays(lane_pixels),
                None => lane_pixels.map(|(px, py)| primary_ray(frame, px, py, k)),
            };
            let samples = pixels.map(|(px, py)| SampleId {
                pixel: [px, py],
                index: k,
                count: n,
            });
            let (scene, lights) = (self.scene, self.lights);
            trace_quad(scene, frame, lights, &rays, inside, &samples, &mut ahead);
            for lane in (0..4).filter(|&lane| inside[lane]) {
                let (ray, sample) = (&rays[lane], samples[lane]);
                let quick = first_segment_colour(scene, frame, lights, ray, &ahead[lane], sample);
                let (c, rays, hopped) = match quick {
                    Some(c) => (c, 1, false),
                    None => {
                        let ahead = &mut ahead[lane];
                        let (c, stats) =
                            trace_sample_from(scene, frame, lights, *ray, ahead, sample, |_| {});
                        (c, stats.rays, stats.hops > 0)
                    }
                };
                add(pixels[lane], c, u64::from(rays), k == first && hopped);
            }
        }
    }
}

/// A frame's samples added one at a time, as the window refines a still
/// view: after samples `0..n` of a frame of `n`, [`Sums::image`] is
/// [`render`]'s image of it bit for bit (each pixel's samples summed in
/// the same order in f32, divided by the same count).
#[derive(Clone, Debug, Default)]
pub struct Sums {
    width: u32,
    height: u32,
    sums: Vec<Vec3>,
    /// Samples summed so far.
    count: u32,
}

impl Sums {
    /// Adds sample `k` of `frame`'s set to every pixel; sample 0 (or a
    /// frame of another size) starts the sums anew. The rays it traced and
    /// the pixels whose sample `k` entered a portal.
    ///
    /// # Panics
    /// If `k` is neither 0 nor the next sample of the sums held.
    pub fn add_sample(&mut self, scene: &FlatScene, frame: &Frame, k: u32) -> RenderStats {
        let (w, h) = (frame.width, frame.height);
        if k == 0 || (w, h) != (self.width, self.height) {
            self.sums.clear();
            self.sums.resize((w * h) as usize, Vec3::ZERO);
            (self.width, self.height, self.count) = (w, h, 0);
        }
        assert_eq!(k, self.count, "sample {k} after {} summed", self.count);
        let lights = LightPaths::new(scene, frame);
        let fast = PixelRays::new(frame);
        let tracer = Band {
            scene,
            frame,
            lights: &lights,
            fast: fast.as_ref(),
        };
        let stats = self
            .sums
            .par_chunks_mut((w * TILE) as usize)
            .enumerate()
            .map(|(band, sums)| tracer.add(band as u32 * TILE, k..k + 1, sums))
            .reduce(RenderStats::default, |a, b| RenderStats {
                rays: a.rays + b.rays,
                portal_pixels: a.portal_pixels + b.portal_pixels,
            });
        self.count += 1;
        stats
    }

    /// Each pixel's sum of the samples so far in f32, row-major: what
    /// [`Sums::image`] divides and rounds.
    pub fn sums(&self) -> &[Vec3] {
        &self.sums
    }

    /// Samples summed so far.
    pub fn count(&self) -> u32 {
        self.count
    }

    /// The mean of the samples so far, in 8 bits as [`render`] stores it.
    pub fn image(&self) -> RgbaImage {
        let mut bytes = Vec::new();
        self.write_image(&mut bytes);
        RgbaImage::from_raw(self.width, self.height, bytes).expect("one sum per pixel")
    }

    /// [`Sums::image`]'s RGBA bytes into `bytes`, reusing its allocation: a
    /// window uploads one such image a frame.
    pub fn write_image(&self, bytes: &mut Vec<u8>) {
        bytes.resize(self.sums.len() * 4, 0);
        let band = (self.width * TILE).max(1) as usize;
        let count = self.count.max(1);
        self.sums
            .par_chunks(band)
            .zip(bytes.par_chunks_mut(band * 4))
            .for_each(|(sums, out)| write_mean(sums, count, out));
    }
}
