//! Dynamic resolution: the window holds a target frame time by tracing a
//! fraction of its pixels (the blit upscales). The controller smooths the
//! measured frame time, waits for a change to show in it, and steps the
//! scale by at most [`MAX_FACTOR`] at a time towards the size whose cost
//! meets the target (cost taken as proportional to the traced pixels, so
//! the ideal factor is `sqrt(target / measured)`). Inside a dead band of
//! ±[`BAND`] around the target it holds, so measurement noise does not
//! make it hunt. Scales stay in [[`MIN_SCALE`], 1].

use super::Resolution;

/// The frame time held when `--target-ms` is not given.
pub const DEFAULT_TARGET_MS: f64 = 33.0;

/// `play`'s resolution from its flags: `--scale` fixes it; else dynamic
/// resolution holds `--target-ms` (default [`DEFAULT_TARGET_MS`]), except
/// that a run whose images are compared (`deterministic`: `--script` or
/// `--screenshot`) traces at full scale unless `--target-ms` asks for it.
pub fn resolution(scale: Option<f32>, target_ms: Option<f64>, deterministic: bool) -> Resolution {
    match (scale, target_ms) {
        (Some(s), _) => Resolution::Fixed(f64::from(s)),
        (None, Some(t)) => Resolution::Dynamic(t),
        (None, None) if deterministic => Resolution::Fixed(1.0),
        (None, None) => Resolution::Dynamic(DEFAULT_TARGET_MS),
    }
}

/// The smallest scale: a quarter of each side, a sixteenth of the pixels.
pub const MIN_SCALE: f64 = 0.25;
/// The largest change of the scale in one step (up or down).
pub const MAX_FACTOR: f64 = 1.25;
/// The dead band: smoothed frame times within this fraction of the target
/// leave the scale alone.
pub const BAND: f64 = 0.15;
/// Frames measured after a change before the next one: the first is
/// dropped (it carries the resize), the rest fill the average.
pub const SETTLE_FRAMES: u32 = 6;
/// Weight of the newest frame in the smoothed frame time.
const SMOOTHING: f64 = 0.3;

#[derive(Clone, Debug, PartialEq)]
pub struct DynamicScale {
    target_ms: f64,
    scale: f64,
    smoothed_ms: Option<f64>,
    frames_since_change: u32,
}

impl DynamicScale {
    /// Starts at full scale.
    pub fn new(target_ms: f64) -> DynamicScale {
        DynamicScale {
            target_ms,
            scale: 1.0,
            smoothed_ms: None,
            frames_since_change: 0,
        }
    }

    pub fn scale(&self) -> f64 {
        self.scale
    }

    pub fn target_ms(&self) -> f64 {
        self.target_ms
    }

    /// Records the time of a frame rendered at [`DynamicScale::scale`];
    /// returns the scale for the next frame. Times that are not positive
    /// and finite are ignored.
    pub fn record(&mut self, frame_ms: f64) -> f64 {
        if !(frame_ms.is_finite() && frame_ms > 0.0) {
            return self.scale;
        }
        self.frames_since_change += 1;
        if self.frames_since_change == 1 {
            return self.scale;
        }
        let smoothed = match self.smoothed_ms {
            Some(s) => s + SMOOTHING * (frame_ms - s),
            None => frame_ms,
        };
        self.smoothed_ms = Some(smoothed);
        if self.frames_since_change < SETTLE_FRAMES {
            return self.scale;
        }
        let ratio = smoothed / self.target_ms;
        if (1.0 - BAND..=1.0 + BAND).contains(&ratio) {
            return self.scale;
        }
        let factor = (1.0 / ratio).sqrt().clamp(1.0 / MAX_FACTOR, MAX_FACTOR);
        let next = (self.scale * factor).clamp(MIN_SCALE, 1.0);
        if next != self.scale {
            self.scale = next;
            self.smoothed_ms = None;
            self.frames_since_change = 0;
        }
        self.scale
    }
}

/// The traced size for a window of `size` at `scale` (`--scale`'s rule,
/// [`trace::limits::traced_size`]), at least one pixel a side.
pub fn traced_size(size: (u32, u32), scale: f64) -> (u32, u32) {
    let (w, h) = trace::limits::traced_size(size, scale as f32);
    (w.max(1), h.max(1))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic adapter: a fixed cost plus a cost per traced pixel of a
    /// 1280×720 window, with a deterministic ±`noise` fraction.
    struct Adapter {
        fixed_ms: f64,
        full_ms: f64,
        noise: f64,
        seed: u64,
    }

    impl Adapter {
        fn frame_ms(&mut self, scale: f64) -> f64 {
            let (w, h) = traced_size((1280, 720), scale);
            let pixels = (w * h) as f64 / (1280.0 * 720.0);
            self.seed = self
                .seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let unit = (self.seed >> 11) as f64 / (1u64 << 53) as f64;
            (self.fixed_ms + self.full_ms * pixels) * (1.0 + self.noise * (2.0 * unit - 1.0))
        }
    }

    /// Runs `frames` frames; returns the scales used.
    fn run(adapter: &mut Adapter, target: f64, frames: usize) -> Vec<f64> {
        let mut control = DynamicScale::new(target);
        let mut scales = Vec::new();
        for _ in 0..frames {
            let s = control.scale();
            scales.push(s);
            control.record(adapter.frame_ms(s));
        }
        scales
    }

    /// An adapter of `fixed_ms + full_ms` per full frame, off by up to a
    /// `noise` fraction drawn from `seed`.
    fn noisy(fixed_ms: f64, full_ms: f64, noise: f64, seed: u64) -> Adapter {
        Adapter {
            fixed_ms,
            full_ms,
            noise,
            seed,
        }
    }

    fn noiseless(fixed_ms: f64, full_ms: f64) -> Adapter {
        noisy(fixed_ms, full_ms, 0.0, 1)
    }

    #[test]
    fn a_slow_adapter_converges_into_the_band_and_stays() {
        for (fixed, full) in [(2.0, 120.0), (10.0, 60.0), (0.0, 500.0), (5.0, 40.0)] {
            let mut adapter = noiseless(fixed, full);
            let scales = run(&mut adapter, 33.0, 400);
            let last = *scales.last().unwrap();
            let ms = adapter.frame_ms(last);
            assert!(
                (ms / 33.0 - 1.0).abs() <= BAND || last == MIN_SCALE,
                "{fixed}+{full}: settled at scale {last}, {ms} ms"
            );
            // Settled: no change in the second half.
            let tail = &scales[200..];
            assert!(tail.iter().all(|&s| s == last), "{fixed}+{full}: {tail:?}");
        }
    }

    #[test]
    fn a_fast_adapter_stays_at_full_scale() {
        let scales = run(&mut noiseless(1.0, 20.0), 33.0, 200);
        assert!(scales.iter().all(|&s| s == 1.0));
    }

    #[test]
    fn an_unreachable_target_rests_at_the_minimum() {
        // The fixed cost alone is over the target.
        let scales = run(&mut noiseless(40.0, 100.0), 33.0, 300);
        assert_eq!(*scales.last().unwrap(), MIN_SCALE);
        assert!(scales.iter().all(|&s| (MIN_SCALE..=1.0).contains(&s)));
    }

    #[test]
    fn every_step_is_bounded_and_inside_the_range() {
        let mut adapter = noisy(3.0, 300.0, 0.5, 7);
        let scales = run(&mut adapter, 33.0, 2000);
        for pair in scales.windows(2) {
            let f = pair[1] / pair[0];
            assert!(
                (1.0 / MAX_FACTOR - 1e-12..=MAX_FACTOR + 1e-12).contains(&f),
                "{pair:?}"
            );
            assert!((MIN_SCALE..=1.0).contains(&pair[1]));
        }
    }

    #[test]
    fn noise_inside_the_band_does_not_make_it_hunt() {
        // ±10% per frame, smoothed: after settling the scale stays within one
        // step of where it settled and changes rarely.
        let mut adapter = noisy(4.0, 110.0, 0.1, 3);
        let scales = run(&mut adapter, 33.0, 1200);
        let tail = &scales[200..];
        let (lo, hi) = tail
            .iter()
            .fold((f64::MAX, 0.0f64), |(lo, hi), &s| (lo.min(s), hi.max(s)));
        assert!(hi / lo <= MAX_FACTOR + 1e-9, "wandered over {lo}..{hi}");
        let changes = tail.windows(2).filter(|p| p[0] != p[1]).count();
        assert!(changes <= 10, "{changes} changes in 1000 frames");
        // And the time it holds is near the target: the noiseless cost of
        // the scales it used, within the band widened by the noise.
        let mut clean = noiseless(4.0, 110.0);
        let mean = tail.iter().map(|&s| clean.frame_ms(s)).sum::<f64>() / tail.len() as f64;
        assert!((mean / 33.0 - 1.0).abs() <= BAND + 0.1, "{mean} ms");
    }

    #[test]
    fn bad_measurements_are_ignored() {
        let mut c = DynamicScale::new(33.0);
        for ms in [f64::NAN, f64::INFINITY, 0.0, -5.0] {
            assert_eq!(c.record(ms), 1.0);
        }
        assert_eq!(c.smoothed_ms, None);
    }

    #[test]
    fn traced_sizes_are_at_least_a_pixel() {
        assert_eq!(traced_size((1280, 720), 0.5), (640, 360));
        assert_eq!(traced_size((1, 1), MIN_SCALE), (1, 1));
        assert_eq!(traced_size((1280, 720), 1.0), (1280, 720));
    }
}
