//! Progressive refinement of the ray-traced window.
//!
//! While nothing the traced image depends on changes, each frame of the
//! `rt` renderer traces the next sample of every pixel, sample `k` of the
//! one stratified set of `cap` that `render --samples cap` uses, adds it
//! to the kernel's running sum (`Renderer::encode_frame`) and shows the
//! mean. After `cap` still frames the window shows what `render --samples
//! cap` gives at that pose; from then on the kernel is not dispatched at
//! all, and the blit and the HUD present the last image. A window too
//! large for the device to hold its sums (`Renderer::can_accumulate`)
//! traces a set of one: it shows `render`'s image and does not refine.
//!
//! What restarts it is found by comparison, not by a list of inputs that
//! could miss one: the frame (camera, traced size, so window resizes and
//! dynamic-resolution steps, the hop limit of the HUD's slider and portal
//! toggle, the lights), any edit the world reports (portal gun, balls in
//! flight, script edits, the HUD's mapping swap, a reload), a new output
//! texture, and a frame drawn by a raster renderer. HUD visibility and help
//! are drawn over the surface only and change nothing traced. The raster
//! renderers are deterministic and never accumulate.
//!
//! Dynamic resolution does not fight it: a refining frame traces one
//! sample a pixel, as a moving one does, so the controller measures it and
//! may still step the scale (which restarts the refinement at the new
//! size) until the frame time is inside its dead band; a converged frame
//! traces nothing and is not measured ([`Progressive::traced`]), so the
//! free frames of a finished image never pull the scale up.

use accel::Dirty;
use accel::layout::{Frame, MAX_SAMPLES_PER_PIXEL};
use raster::RendererKind;

/// `--max-samples` when not given, for an interactive window.
pub const DEFAULT_MAX_SAMPLES: u32 = 256;

/// The cap from `--max-samples`: the flag's value, else
/// [`DEFAULT_MAX_SAMPLES`], except that a run whose images are compared
/// with `render`'s (`compared`: `--script` or `--screenshot`) takes one
/// sample a frame, the image `render` gives by default, unless the flag
/// asks for more.
pub fn max_samples(flag: Option<u32>, compared: bool) -> u32 {
    match flag {
        Some(n) => n,
        None if compared => 1,
        None => DEFAULT_MAX_SAMPLES,
    }
}

/// What an accumulated image shows: the frame it traces and the output
/// texture holding its sums (a new texture holds none of them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub frame: Frame,
    pub output: u64,
}

/// The accumulation state: how many samples of which view the output
/// holds.
#[derive(Clone, Debug)]
pub struct Progressive {
    cap: u32,
    view: Option<View>,
    /// Samples summed into the image shown.
    summed: u32,
    /// The last frame did the work of a frame: traced a sample, or a
    /// raster renderer drew it.
    traced: bool,
    /// The window was reported too large to refine.
    told_too_large: bool,
}

impl Progressive {
    /// Refines up to `cap` samples a pixel (bounded to 1 to
    /// [`MAX_SAMPLES_PER_PIXEL`]).
    pub fn new(cap: u32) -> Progressive {
        Progressive {
            cap: cap.clamp(1, MAX_SAMPLES_PER_PIXEL),
            view: None,
            summed: 0,
            traced: false,
            told_too_large: false,
        }
    }

    /// `--max-samples`: the sample count of a frame that refines.
    pub fn cap(&self) -> u32 {
        self.cap
    }

    /// The sample the kernel traces for this frame of `view`, or `None`
    /// when the image holds all of the frame's samples (`cap`, or 1 where
    /// the device cannot hold the sums) and nothing is to be dispatched.
    /// `edited`: the world changed since the last frame.
    pub fn next(&mut self, view: View, edited: bool) -> Option<u32> {
        debug_assert!(view.frame.samples_per_pixel <= self.cap);
        if edited || self.view != Some(view) {
            self.view = Some(view);
            self.summed = 0;
        }
        self.traced = self.summed < view.frame.samples_per_pixel;
        if !self.traced {
            return None;
        }
        self.summed += 1;
        Some(self.summed - 1)
    }

    /// A raster renderer drew this frame: the next traced one starts anew.
    pub fn drawn_elsewhere(&mut self) {
        self.view = None;
        self.summed = 0;
        self.traced = true;
    }

    /// The HUD's `(samples, of)`: samples a pixel in the image shown (0
    /// before any traced frame) and the count it refines to.
    pub fn spp(&self) -> (u32, u32) {
        let of = self.view.map_or(self.cap, |v| v.frame.samples_per_pixel);
        (self.summed, of)
    }

    /// The last frame did a frame's work (traced a sample, or a raster
    /// renderer drew): its time is one dynamic resolution holds. False
    /// after a converged frame, which traced nothing.
    pub fn traced(&self) -> bool {
        self.traced
    }
}

/// This frame of the window: what draws it, the frame, its output
/// texture's generation, the world's edits since the last frame and whether
/// the world was reloaded.
pub struct WindowFrame<'a> {
    pub renderer: RendererKind,
    pub frame: &'a Frame,
    pub output: u64,
    pub dirty: Dirty,
    pub fresh: bool,
}

impl Progressive {
    /// The sample the kernel traces for this window frame, or `None` when
    /// it is not dispatched: its image is converged, or a raster renderer
    /// draws.
    pub fn window_frame(&mut self, f: WindowFrame) -> Option<u32> {
        if f.renderer != RendererKind::RayTraced {
            self.drawn_elsewhere();
            return None;
        }
        let view = View {
            frame: *f.frame,
            output: f.output,
        };
        let sample = self.next(view, f.dirty != Dirty::NONE || f.fresh);
        let of = f.frame.samples_per_pixel;
        if of > 1 && sample == Some(of - 1) {
            // Scripts and their tests read when the image converged.
            eprintln!("raygate play: refined to {of} samples per pixel");
        } else if of < self.cap && !self.told_too_large {
            self.told_too_large = true;
            eprintln!(
                "raygate play: {}x{} is too large for this device to refine; one sample a pixel",
                f.frame.width, f.frame.height
            );
        }
        sample
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view(cap: u32) -> View {
        View {
            frame: Frame {
                width: 64,
                height: 32,
                samples_per_pixel: cap,
                max_hops: 16,
                forward: [0.0, 0.0, -1.0],
                ..Frame::default()
            },
            output: 1,
        }
    }

    /// Frames of `view` until the state says converged; the samples traced.
    fn refine(p: &mut Progressive, view: View) -> Vec<u32> {
        std::iter::from_fn(|| p.next(view, false))
            .take(1 << 20)
            .collect()
    }

    #[test]
    fn a_still_view_takes_each_sample_once_in_order_then_stops() {
        for cap in [1, 2, 5, 256] {
            let mut p = Progressive::new(cap);
            let v = view(cap);
            assert_eq!(refine(&mut p, v), (0..cap).collect::<Vec<_>>());
            assert_eq!(p.spp().0, cap);
            // Converged: nothing more to dispatch, however long it stays.
            for _ in 0..10 {
                assert_eq!(p.next(v, false), None);
                assert!(!p.traced());
            }
            assert_eq!(p.spp().0, cap);
        }
    }

    #[test]
    fn anything_in_the_frame_that_changes_restarts() {
        let base = view(8);
        // What changes, and how.
        type Change = (&'static str, fn(&mut View));
        let changed: [Change; 7] = [
            ("eye", |v| v.frame.eye[0] += 1e-6),
            ("turn", |v| v.frame.forward[1] = 1e-7),
            ("resize", |v| v.frame.width = 65),
            ("scale step", |v| v.frame.height = 31),
            ("max hops", |v| v.frame.max_hops = 0),
            ("lights", |v| v.frame.light_count = 1),
            ("output texture", |v| v.output = 2),
        ];
        for (what, change) in changed {
            let mut p = Progressive::new(8);
            for _ in 0..3 {
                p.next(base, false);
            }
            let mut moved = base;
            change(&mut moved);
            assert_eq!(p.next(moved, false), Some(0), "{what}");
            assert_eq!(p.spp().0, 1, "{what}");
            assert_eq!(p.next(moved, false), Some(1), "{what}");
            // Back where it was is a new image too: the sums are gone.
            assert_eq!(p.next(base, false), Some(0), "{what}");
        }
    }

    #[test]
    fn an_edit_restarts_even_a_converged_image() {
        let v = view(4);
        let mut p = Progressive::new(4);
        refine(&mut p, v);
        assert!(!p.traced());
        assert_eq!(p.next(v, true), Some(0));
        assert!(p.traced());
        assert_eq!(p.next(v, false), Some(1));
    }

    #[test]
    fn a_frame_of_fewer_samples_converges_at_its_own_count() {
        let mut p = Progressive::new(8);
        assert_eq!(refine(&mut p, view(1)), vec![0]);
        assert_eq!(p.spp(), (1, 1));
        assert_eq!(refine(&mut p, view(8)), (0..8).collect::<Vec<_>>());
        assert_eq!(p.spp(), (8, 8));
    }

    #[test]
    fn a_raster_frame_restarts() {
        let v = view(4);
        let mut p = Progressive::new(4);
        p.next(v, false);
        p.next(v, false);
        p.drawn_elsewhere();
        assert!(p.traced());
        assert_eq!(p.next(v, false), Some(0));
    }

    #[test]
    fn the_cap_is_bounded_and_defaults_by_run() {
        assert_eq!(Progressive::new(0).cap(), 1);
        assert_eq!(Progressive::new(u32::MAX).cap(), MAX_SAMPLES_PER_PIXEL);
        assert_eq!(max_samples(None, false), DEFAULT_MAX_SAMPLES);
        assert_eq!(max_samples(None, true), 1);
        assert_eq!(max_samples(Some(7), true), 7);
        assert_eq!(max_samples(Some(7), false), 7);
    }
}
