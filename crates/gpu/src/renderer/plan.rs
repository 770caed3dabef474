//! How a frame is split into dispatches.
//!
//! A dispatch that runs long is not safe: Windows resets a device whose
//! work runs past its watchdog, and software drivers have returned wrong
//! pixels from long dispatches without any error. So [`Renderer::render`]
//! never dispatches a whole high-sample frame at once. Each pass covers a
//! band of rows for one sample, or the whole frame for a run of samples;
//! passes go in sample-major order, so every pixel meets its samples in
//! order k = 0, 1, … as the CPU tracer sums them.
//!
//! The size policy: the first pass of a renderer's first frame covers
//! [`FIRST_PASS_WORK`] pixel-samples; after each pass the planner divides
//! that pass's work by its measured time (GPU timestamps where the device
//! has them, wall time of submit and wait otherwise) and sizes the next
//! one to take [`TARGET_PASS_MS`], growing by at most [`MAX_GROWTH`] per
//! pass so one noisy fast measurement cannot produce a giant pass. The
//! renderer keeps the last rate for its next frame.
//!
//! Time is not the only limit. Mesa's llvmpipe (lavapipe, and its GL
//! driver) stops all loops of an invocation once their iterations together
//! pass a fixed count (its loop limiter), silently: an invocation that
//! takes hundreds of samples ends its sample loop early and stores a dark
//! pixel. So one pass takes at most [`MAX_SAMPLES_PER_INVOCATION`] samples
//! of a pixel, and the kernel counts the samples each pass traced: the
//! host turns a short count into an error (`GpuError::SamplesDropped`).
//!
//! [`Renderer::render`]: super::Renderer::render

use bytemuck::{Pod, Zeroable};

/// The time each pass is sized to take.
pub const TARGET_PASS_MS: f64 = 50.0;
/// Pixel-samples of the first pass: small enough for a software adapter
/// to finish well inside [`TARGET_PASS_MS`], and a few growth steps from a
/// fast GPU's full frame.
pub const FIRST_PASS_WORK: u64 = 256 * 256;
/// The most the work of one pass may grow over the previous pass.
pub const MAX_GROWTH: u64 = 4;
/// Samples of one pixel in one pass: few enough that even deep portal
/// paths keep an invocation's loop iterations far below llvmpipe's limit.
pub const MAX_SAMPLES_PER_INVOCATION: u32 = 4;
/// Pixel-samples of one pass: the kernel counts a pass's samples in 32 bits.
pub const MAX_PASS_WORK: u64 = u32::MAX as u64;

/// The pass range (`PassRange` in wgsl/main.wgsl; the layout test checks
/// the twin): rows `row_begin..row_end`, samples
/// `sample_begin..sample_end` of each pixel in them.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct PassRange {
    pub row_begin: u32,
    pub row_end: u32,
    pub sample_begin: u32,
    pub sample_end: u32,
    /// 1: also store the mean of the samples so far when this is not the
    /// pixel's last pass (the window's progressive frames show it); 0:
    /// only the last pass stores, as offscreen frames do.
    pub store_mean: u32,
    /// The sample whose hops decide whether a pixel counts as a portal
    /// pixel: the frame's first (0 offscreen, the window frame's own sample
    /// when a frame is one sample of a refining view).
    pub portal_sample: u32,
}

impl PassRange {
    pub fn rows(&self) -> u32 {
        self.row_end - self.row_begin
    }

    /// Pixel-samples traced by this pass over an image `width` wide.
    pub fn work(&self, width: u32) -> u64 {
        u64::from(self.rows()) * u64::from(width) * u64::from(self.sample_end - self.sample_begin)
    }
}

/// Hands out the passes of one frame, each sized by the measured rate.
#[derive(Clone, Debug)]
pub struct PassPlanner {
    width: u32,
    height: u32,
    samples: u32,
    /// Bands are whole workgroup rows, so no workgroup straddles two.
    band: u32,
    next_row: u32,
    next_sample: u32,
    /// Pixel-samples the next pass should cover.
    work: u64,
    /// Pixel-samples per millisecond, once a pass has been measured.
    rate: Option<f64>,
}

impl PassPlanner {
    /// Plans a `width`×`height` frame of `samples` per pixel whose
    /// workgroups are `band` rows tall; `rate` is a previous frame's
    /// measurement (pixel-samples per ms), if any.
    pub fn new(width: u32, height: u32, samples: u32, band: u32, rate: Option<f64>) -> Self {
        let work = rate.map_or(FIRST_PASS_WORK, |r| (r * TARGET_PASS_MS) as u64);
        let work = work.min(MAX_PASS_WORK);
        PassPlanner {
            width: width.max(1),
            height: height.max(1),
            samples: samples.max(1),
            band: band.max(1),
            next_row: 0,
            next_sample: 0,
            work: work.max(1),
            rate,
        }
    }

    /// The measured rate (pixel-samples per ms), for the next frame.
    pub fn rate(&self) -> Option<f64> {
        self.rate
    }

    /// Records that `pass` took `ms` and sizes the next pass.
    pub fn record(&mut self, pass: &PassRange, ms: f64) {
        let done = pass.work(self.width);
        let rate = done as f64 / ms.max(1e-3);
        self.rate = Some(rate);
        let wanted = (rate * TARGET_PASS_MS) as u64;
        self.work = wanted
            .clamp(1, done.saturating_mul(MAX_GROWTH))
            .min(MAX_PASS_WORK);
    }
}

impl Iterator for PassPlanner {
    type Item = PassRange;

    fn next(&mut self) -> Option<PassRange> {
        if self.next_sample >= self.samples {
            return None;
        }
        let frame = u64::from(self.width) * u64::from(self.height);
        let sample_begin = self.next_sample;
        if self.next_row == 0 && self.work >= frame {
            let runs = (self.work / frame)
                .min(u64::from(self.samples - sample_begin))
                .min(u64::from(MAX_SAMPLES_PER_INVOCATION)) as u32;
            self.next_sample += runs;
            return Some(PassRange {
                row_begin: 0,
                row_end: self.height,
                sample_begin,
                sample_end: sample_begin + runs,
                store_mean: 0,
                portal_sample: 0,
            });
        }
        let rows = (self.work / u64::from(self.width)).min(u64::from(self.height)) as u32;
        let rows = (rows - rows % self.band)
            .max(self.band)
            .min(self.height - self.next_row);
        let row_begin = self.next_row;
        self.next_row += rows;
        if self.next_row == self.height {
            self.next_row = 0;
            self.next_sample += 1;
        }
        Some(PassRange {
            row_begin,
            row_end: row_begin + rows,
            sample_begin,
            sample_end: sample_begin + 1,
            store_mean: 0,
            portal_sample: 0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every pixel gets every sample exactly once, in order.
    fn check_cover(width: u32, height: u32, samples: u32, ms_per_work: f64) -> usize {
        let mut planner = PassPlanner::new(width, height, samples, 8, None);
        let mut next = vec![0u32; height as usize];
        let mut passes = 0;
        while let Some(p) = planner.next() {
            passes += 1;
            assert!(p.row_begin < p.row_end && p.row_end <= height, "{p:?}");
            assert!(
                p.sample_begin < p.sample_end && p.sample_end <= samples,
                "{p:?}"
            );
            for row in p.row_begin..p.row_end {
                assert_eq!(next[row as usize], p.sample_begin, "row {row} out of order");
                next[row as usize] = p.sample_end;
            }
            planner.record(&p, p.work(width) as f64 * ms_per_work);
        }
        assert!(next.iter().all(|&n| n == samples));
        passes
    }

    #[test]
    fn passes_cover_every_sample_of_every_pixel_in_order() {
        for (w, h, n) in [
            (160, 90, 576),
            (1280, 720, 1),
            (1280, 720, 16),
            (1, 1, 3),
            (7, 1000, 5),
        ] {
            for ms_per_work in [1e-6, 5e-4, 0.1, 10.0] {
                check_cover(w, h, n, ms_per_work);
            }
        }
    }

    #[test]
    fn passes_settle_at_the_target_time() {
        // A device that traces 2000 pixel-samples per ms.
        let (w, h) = (1280, 720);
        let mut planner = PassPlanner::new(w, h, 16, 8, None);
        let mut times = Vec::new();
        while let Some(p) = planner.next() {
            let ms = p.work(w) as f64 / 2000.0;
            times.push(ms);
            planner.record(&p, ms);
        }
        assert!(
            times.iter().all(|&t| t <= TARGET_PASS_MS * 1.01),
            "{times:?}"
        );
        // Whole workgroup bands of 8 rows: a typical pass is at most one
        // band's worth short (the last band of each sample may be shorter).
        let band_ms = (8 * w) as f64 / 2000.0;
        times.sort_by(f64::total_cmp);
        let median = times[times.len() / 2];
        assert!(median >= TARGET_PASS_MS - band_ms, "{times:?}");
    }

    #[test]
    fn a_pass_takes_few_samples_of_a_pixel() {
        let mut planner = PassPlanner::new(1, 1, 1 << 16, 8, Some(1e12));
        while let Some(p) = planner.next() {
            assert!(p.sample_end - p.sample_begin <= MAX_SAMPLES_PER_INVOCATION);
            assert!(p.work(1) <= MAX_PASS_WORK);
            planner.record(&p, 1e-6);
        }
    }

    #[test]
    fn growth_is_bounded() {
        let mut planner = PassPlanner::new(4096, 4096, 64, 8, None);
        let first = planner.next().unwrap();
        planner.record(&first, 1e-9);
        let second = planner.next().unwrap();
        assert!(second.work(4096) <= first.work(4096) * MAX_GROWTH);
    }
}
