//! The window's path: a frame recorded into the window's own encoder as a
//! single dispatch of one sample per pixel, and its counters read back
//! without blocking. Successive frames of one view add successive samples
//! of its stratified set to the running sum in the accumulator and show
//! the mean so far (progressive refinement, the window's `play::progressive`); the
//! sums run in the order an offscreen render sums them.

use super::output::check_accumulator;
use super::plan::PassRange;
use super::{Renderer, StatsSnapshot};
use crate::error::GpuError;
use accel::layout::Frame;

impl Renderer {
    /// Records sample `sample` of `frame`'s set (of
    /// `frame.samples_per_pixel`) into `encoder` as one dispatch over the
    /// whole image, adding it to the sums of samples `0..sample` that the
    /// previous frames of this view left in the accumulator, and writing
    /// the mean so far to the output texture (the frame and pass buffers
    /// are written through the queue, so they land before the encoder's
    /// submission). After sample `n - 1` the output is bit for bit what
    /// [`Renderer::render`] gives for `frame`. Counters are copied for
    /// [`Renderer::poll_stats`] when the previous copy has been read. Call
    /// [`Renderer::after_submit`] once the encoder is submitted.
    ///
    /// # Panics
    /// If `sample` is not below `frame.samples_per_pixel`.
    pub fn encode_frame(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        frame: &Frame,
        sample: u32,
    ) -> Result<(), GpuError> {
        assert!(
            sample < frame.samples_per_pixel,
            "sample {sample} of a set of {}",
            frame.samples_per_pixel
        );
        self.prepare(frame)?;
        if frame.samples_per_pixel > 1 {
            self.ensure_accumulator(frame.width, frame.height)?;
        }
        let whole = PassRange {
            row_begin: 0,
            row_end: frame.height,
            sample_begin: sample,
            sample_end: sample + 1,
            store_mean: 1,
            portal_sample: sample,
        };
        self.write_pass(&whole);
        self.encode_pass(encoder, &whole, true);
        if self.async_stats.claim((frame.width, frame.height)) {
            self.encode_stats_copy(encoder, self.async_stats.buffer());
        }
        Ok(())
    }

    /// Whether a `width`×`height` frame's running sums fit this device's
    /// storage buffers: if not, only frames of one sample can be drawn.
    pub fn can_accumulate(&self, width: u32, height: u32) -> bool {
        check_accumulator(&self.ctx.device.limits(), width, height).is_ok()
    }

    /// Starts mapping the counters [`Renderer::encode_frame`] copied.
    pub fn after_submit(&mut self) {
        self.async_stats.after_submit();
    }

    /// The most recent counters that have arrived (never blocks).
    pub fn poll_stats(&mut self) -> Option<StatsSnapshot> {
        let _ = self.ctx.device.poll(wgpu::PollType::Poll);
        self.async_stats.poll(self.readback.timestamps.as_ref())
    }
}
