//! Offscreen frames: the passes [`PassPlanner`] hands out, each submitted
//! and waited on before the next, then one readback. Nothing is returned
//! from a frame during which anything failed.
//!
//! One body serves both targets. Natively every wait blocks (with a
//! timeout), so [`Renderer::render`] runs the frame's future to its end
//! at once. In a browser nothing may block: [`Renderer::render_async`]
//! awaits each readback's map instead, and since the per-call error
//! scopes are unscoped there (`crate::scope`), the whole frame runs inside
//! scopes whose results it awaits at its end.

use web_time::Instant;

use accel::layout::Frame;
#[cfg(not(target_arch = "wasm32"))]
use image::RgbaImage;

use super::fault::Fault;
use super::plan::{PassPlanner, PassRange};
use super::readback::{
    PASS_SAMPLES_OFFSET, POISON_QUERIES, POISON_TIMESTAMP_OFFSET, STATS_BYTES, TIMESTAMP_OFFSET,
    check_written, scoped, snapshot, unpad,
};
use super::{PassTiming, RenderOutput, Renderer};
use crate::error::GpuError;

impl Renderer {
    /// Renders `frame` offscreen in passes short enough for any driver (see
    /// [`super::plan`]) and reads the image and counters back. The output
    /// is resized to the frame's size if needed. Any failure (device loss,
    /// a timeout, a validation error, a failed map, a pixel left unwritten)
    /// is an error, and no image comes back.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn render(&mut self, frame: &Frame) -> Result<RenderOutput, GpuError> {
        self.render_with_progress(frame, &mut |_, _| {})
    }

    /// [`Renderer::render`], calling `progress(work done, work)` (in
    /// pixel-samples) after each pass.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn render_with_progress(
        &mut self,
        frame: &Frame,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<RenderOutput, GpuError> {
        // Every await in the frame is ready at once natively (the waits
        // block), so this never parks.
        pollster::block_on(self.render_async_with_progress(frame, progress))
    }

    /// [`Renderer::render`] for the browser, where the page's event loop
    /// must run while the GPU works: the same passes in the same order,
    /// hence the same image bit for bit, each readback awaited. A device
    /// lost or an error raised during the frame is an error, never an
    /// image. Natively it is `render` itself (its awaits never wait).
    pub async fn render_async(&mut self, frame: &Frame) -> Result<RenderOutput, GpuError> {
        self.render_async_with_progress(frame, &mut |_, _| {}).await
    }

    /// [`Renderer::render_async`] with `render_with_progress`'s callback.
    pub async fn render_async_with_progress(
        &mut self,
        frame: &Frame,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<RenderOutput, GpuError> {
        if let Some(reason) = &self.failed {
            return Err(GpuError::Unusable(reason.clone()));
        }
        let result = self.render_scoped(frame, progress).await;
        if let Err(e @ (GpuError::Timeout { .. } | GpuError::Incomplete { .. })) = &result {
            // A timed-out pass may still be running and writing.
            self.failed = Some(e.to_string());
        }
        result
    }

    /// The frame inside awaited error scopes where the per-call ones are
    /// unscoped (the browser); natively the frame itself.
    async fn render_scoped(
        &mut self,
        frame: &Frame,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<RenderOutput, GpuError> {
        #[cfg(target_arch = "wasm32")]
        {
            let device = self.ctx.device.clone();
            let (result, error) =
                crate::scope::scoped_async(&device, self.render_passes(frame, progress)).await;
            if let Some(e) = error {
                self.ctx.check_alive()?;
                // Building the renderer is unscoped here: what failed then
                // (a shader the browser refused) is what the frame's
                // scopes caught the consequence of, so it comes first.
                let mut messages = self.ctx.take_uncaptured_errors();
                messages.push(e.to_string());
                return Err(GpuError::Wgpu {
                    during: "rendering",
                    message: messages.join("; "),
                });
            }
            result
        }
        #[cfg(not(target_arch = "wasm32"))]
        self.render_passes(frame, progress).await
    }

    async fn render_passes(
        &mut self,
        frame: &Frame,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<RenderOutput, GpuError> {
        let start = Instant::now();
        self.prepare(frame)?;
        let samples = frame.samples_per_pixel;
        if samples > 1 {
            self.ensure_accumulator(frame.width, frame.height)?;
        }
        let mut planner = PassPlanner::new(
            frame.width,
            frame.height,
            samples,
            self.kernel.workgroup().1,
            self.pass_rate,
        );
        let mut passes = Vec::new();
        let total = u64::from(frame.width) * u64::from(frame.height) * u64::from(samples.max(1));
        let mut done = 0;
        let mut poison_gpu_ms = None;
        while let Some(range) = planner.next() {
            let (timing, poison) = self.run_pass(&range, passes.is_empty()).await?;
            poison_gpu_ms = poison_gpu_ms.or(poison);
            done += range.work(frame.width);
            progress(done, total);
            planner.record(&range, timing.gpu_ms.unwrap_or(timing.wall_ms));
            passes.push(timing);
            if self.fault == Fault::LoseDeviceAfterPass(passes.len() as u32) {
                self.ctx.device.destroy();
            }
        }
        self.pass_rate = planner.rate();

        let readback = &self.readback;
        self.submit_and_wait("reading the frame back", |encoder| {
            encoder.copy_buffer_to_buffer(&self.frame.stats, 0, &readback.stats, 0, STATS_BYTES);
            self.encode_image_copy(encoder);
        })?;
        let stats = readback
            .map_read(&self.ctx, &readback.stats, |b| {
                snapshot(b, None, (frame.width, frame.height))
            })
            .await?;
        let image = readback
            .map_read(&self.ctx, &self.output.readback, |b| unpad(&self.output, b))
            .await?;
        let check_ms = if self.poison {
            let check = Instant::now();
            check_written(&image)?;
            check.elapsed().as_secs_f64() * 1e3
        } else {
            0.0
        };
        self.ctx.check_alive()?;
        // Errors outside any scope (the queue's buffer writes) count too.
        let uncaptured = self.ctx.take_uncaptured_errors();
        if !uncaptured.is_empty() {
            return Err(GpuError::Wgpu {
                during: "rendering",
                message: uncaptured.join("; "),
            });
        }
        let gpu_ms = passes.iter().map(|p: &PassTiming| p.gpu_ms).sum();
        Ok(RenderOutput {
            image,
            rays: stats.rays,
            portal_pixels: stats.portal_pixels,
            gpu_ms,
            poison_gpu_ms,
            check_ms,
            wall_ms: start.elapsed().as_secs_f64() * 1e3,
            passes,
        })
    }

    /// Records `encode` into a new encoder inside the error scopes, submits
    /// it and waits for it (at most the submission timeout): every
    /// submission of an offscreen frame goes through here.
    fn submit_and_wait(
        &self,
        during: &'static str,
        encode: impl FnOnce(&mut wgpu::CommandEncoder),
    ) -> Result<(), GpuError> {
        let submitted = scoped(&self.ctx, during, || {
            let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
            encode(&mut encoder);
            self.ctx.queue.submit([encoder.finish()])
        })?;
        self.readback.wait(&self.ctx, submitted, during)
    }

    /// Submits one pass, waits for it, and checks that it traced every
    /// sample it was given; with its timing, the poison clear's GPU time
    /// where this pass cleared.
    async fn run_pass(
        &self,
        range: &PassRange,
        first: bool,
    ) -> Result<(PassTiming, Option<f64>), GpuError> {
        let start = Instant::now();
        self.write_pass(range);
        let readback = &self.readback.pass;
        let timestamps = self.readback.timestamps.as_ref();
        let stats = &self.frame.stats;
        let poisoned = first && self.poison;
        self.submit_and_wait("rendering", |encoder| {
            encoder.clear_buffer(stats, PASS_SAMPLES_OFFSET, Some(4));
            self.encode_pass(encoder, range, first);
            encoder.copy_buffer_to_buffer(stats, PASS_SAMPLES_OFFSET, readback, 0, 4);
            if let Some(t) = timestamps {
                // The poison's queries are written only when it cleared.
                let queries = if poisoned { POISON_QUERIES.end } else { 2 };
                encoder.resolve_query_set(&t.set, 0..queries, &t.resolve, 0);
                let bytes = 8 * u64::from(queries);
                encoder.copy_buffer_to_buffer(&t.resolve, 0, readback, TIMESTAMP_OFFSET, bytes);
            }
        })?;
        let wall_ms = start.elapsed().as_secs_f64() * 1e3;
        let (traced, gpu_ms, poison_ms) = self
            .readback
            .map_read(&self.ctx, readback, |b| {
                let traced = u64::from(bytemuck::cast_slice::<u8, u32>(&b[..4])[0]);
                let at = |offset: u64| timestamps.and_then(|t| t.ms(&b[offset as usize..]));
                let poison_ms = if poisoned {
                    at(POISON_TIMESTAMP_OFFSET)
                } else {
                    None
                };
                (traced, at(TIMESTAMP_OFFSET), poison_ms)
            })
            .await?;
        let rows = range.row_end.min(self.output.height) - range.row_begin;
        let expected = PassRange {
            row_end: range.row_begin + rows,
            ..*range
        }
        .work(self.output.width);
        if traced != expected {
            return Err(GpuError::SamplesDropped { traced, expected });
        }
        let timing = PassTiming {
            range: *range,
            gpu_ms,
            wall_ms,
        };
        Ok((timing, poison_ms))
    }

    /// Reads back whatever the output texture holds now (the window's
    /// screenshot of the frame it last blitted).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn read_output(&self) -> Result<RgbaImage, GpuError> {
        self.ctx.check_alive()?;
        self.submit_and_wait("reading the output", |encoder| {
            self.encode_image_copy(encoder)
        })?;
        pollster::block_on(
            self.readback
                .map_read(&self.ctx, &self.output.readback, |b| unpad(&self.output, b)),
        )
    }
}
