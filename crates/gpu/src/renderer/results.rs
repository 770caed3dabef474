//! What an offscreen frame and the window's counters report.

use image::RgbaImage;

use super::PassRange;

/// One offscreen frame.
#[derive(Clone, Debug)]
pub struct RenderOutput {
    pub image: RgbaImage,
    /// Rays traced (one per path segment), from the kernel's counter.
    pub rays: u64,
    /// Pixels whose first sample's primary ray entered a portal.
    pub portal_pixels: u64,
    /// Dispatch time of all passes from GPU timestamps, where the device
    /// has them: the tracing alone, without the poison clear.
    pub gpu_ms: Option<f64>,
    /// The poison clear before the first pass, from GPU timestamps, where
    /// the device has them and the renderer poisons: safety work a
    /// shipped renderer could leave out, so timed apart from `gpu_ms`.
    pub poison_gpu_ms: Option<f64>,
    /// Wall-clock time of the host's scan for unwritten (still poisoned)
    /// pixels in the read-back image; zero without the poison.
    pub check_ms: f64,
    /// Wall-clock time of the whole frame: frame uploads, passes and
    /// readback.
    pub wall_ms: f64,
    /// Each dispatch of the frame, in order.
    pub passes: Vec<PassTiming>,
}

/// One dispatch of an offscreen frame and how long it took.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PassTiming {
    pub range: PassRange,
    /// From GPU timestamps, where the device has them.
    pub gpu_ms: Option<f64>,
    /// Submit to finished wait.
    pub wall_ms: f64,
}

impl RenderOutput {
    /// The longest dispatch (GPU timestamps where present, else wall time).
    pub fn longest_pass_ms(&self) -> f64 {
        self.passes
            .iter()
            .map(|p| p.gpu_ms.unwrap_or(p.wall_ms))
            .fold(0.0, f64::max)
    }
}

/// The kernel's counters for one frame (read back asynchronously for the
/// window).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StatsSnapshot {
    pub rays: u64,
    pub portal_pixels: u64,
    pub gpu_ms: Option<f64>,
    /// The traced size of the frame these counters are of: the window's
    /// counters arrive frames later, when the scale may have moved on, so
    /// per-pixel figures divide by this, not by the current size.
    pub traced: (u32, u32),
}
