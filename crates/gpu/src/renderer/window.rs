//! The window's path: a frame recorded into the window's own encoder as a
//! single dispatch of one sample per pixel, and its counters read back
//! without blocking. Successive frames of one view add successive samples
//! of its stratified set to the running sum in the accumulator and show
//! the mean so far (progressive refinement, the window's `play::progressive`); the
//! sums run in the order an offscreen render sums them.

use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};

use super::output::check_accumulator;
use super::plan::PassRange;
use super::readback::{READBACK_BYTES, snapshot};
use super::{Renderer, StatsSnapshot};
use crate::error::GpuError;
use accel::layout::Frame;

const IDLE: u8 = 0;
const ENCODED: u8 = 1;
const MAPPING: u8 = 2;
const MAPPED: u8 = 3;
const FAILED: u8 = 4;

/// Non-blocking stats readback for the window: a copy is recorded only
/// while the buffer is idle, mapped after submit, read when ready.
#[derive(Debug)]
pub(super) struct AsyncStats {
    buffer: wgpu::Buffer,
    state: Arc<AtomicU8>,
    /// The traced size of the frame whose counters the buffer holds or
    /// will hold.
    copied_from: (u32, u32),
    latest: Option<StatsSnapshot>,
}

impl AsyncStats {
    pub(super) fn new(device: &wgpu::Device) -> AsyncStats {
        AsyncStats {
            buffer: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("stats readback (window)"),
                size: READBACK_BYTES,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            state: Arc::new(AtomicU8::new(IDLE)),
            copied_from: (0, 0),
            latest: None,
        }
    }
}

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
        let state = &self.async_stats.state;
        if state.load(Ordering::Acquire) == IDLE {
            self.encode_stats_copy(encoder, &self.async_stats.buffer);
            state.store(ENCODED, Ordering::Release);
            self.async_stats.copied_from = (frame.width, frame.height);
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
        let state = self.async_stats.state.clone();
        if state.load(Ordering::Acquire) != ENCODED {
            return;
        }
        state.store(MAPPING, Ordering::Release);
        self.async_stats
            .buffer
            .map_async(wgpu::MapMode::Read, .., move |r| {
                state.store(if r.is_ok() { MAPPED } else { FAILED }, Ordering::Release);
            });
    }

    /// The most recent counters that have arrived (never blocks).
    pub fn poll_stats(&mut self) -> Option<StatsSnapshot> {
        let _ = self.ctx.device.poll(wgpu::PollType::Poll);
        let state = self.async_stats.state.load(Ordering::Acquire);
        if state == MAPPED {
            let snapshot = self
                .async_stats
                .buffer
                .get_mapped_range(..)
                .ok()
                .map(|view| {
                    snapshot(
                        &view,
                        self.timestamps.as_ref(),
                        self.async_stats.copied_from,
                    )
                });
            self.async_stats.buffer.unmap();
            if snapshot.is_some() {
                self.async_stats.latest = snapshot;
            }
            self.async_stats.state.store(IDLE, Ordering::Release);
        } else if state == FAILED {
            self.async_stats.state.store(IDLE, Ordering::Release);
        }
        self.async_stats.latest
    }
}
