//! Waiting on submissions and reading GPU results back, with every way
//! that can fail turned into a [`GpuError`]: validation and out-of-memory
//! errors (error scopes), device loss, timeouts and map failures.

use std::time::Duration;

use image::RgbaImage;

use super::output::{Output, POISON_RGBA};
use super::results::StatsSnapshot;
use crate::context::GpuContext;
use crate::error::GpuError;

/// How long one submission may take, by default, before it counts as hung
/// (`Renderer::set_submission_timeout` changes it). Passes are sized to a
/// small fraction of this, so only a device that stopped (or a driver that
/// is resetting it) reaches it. It is generous because the first dispatch
/// of a pipeline also pays for what drivers compile lazily: CPU drivers
/// compile the kernel there, which on a loaded machine takes seconds.
pub const SUBMISSION_TIMEOUT: Duration = Duration::from_secs(60);

/// Bytes of the stats buffer: `array<atomic<u32>, 4>`.
pub(super) const STATS_BYTES: u64 = 16;
/// Stats readbacks hold the stats, then the dispatch's two resolved
/// timestamps, then the poison clear's two (a frame's first pass only).
pub(super) const READBACK_BYTES: u64 = 48;
pub(super) const TIMESTAMP_OFFSET: u64 = 16;
pub(super) const POISON_TIMESTAMP_OFFSET: u64 = 32;
/// Queries 0 and 1 bracket a dispatch, 2 and 3 the poison clear, which is
/// timed apart so that a frame's GPU time is the tracing alone.
pub(super) const POISON_QUERIES: std::ops::Range<u32> = 2..4;
/// The stats word counting the samples the current pass traced.
pub(super) const PASS_SAMPLES_OFFSET: u64 = 12;

/// An offscreen frame's staging buffers and timestamp queries, and how
/// long any one wait on the GPU may take.
#[derive(Debug)]
pub(super) struct Readback {
    /// The frame's counters, copied after its last pass.
    pub(super) stats: wgpu::Buffer,
    /// Each pass's sample count and timestamps.
    pub(super) pass: wgpu::Buffer,
    pub(super) timestamps: Option<Timestamps>,
    /// How long one submission may take before the frame fails.
    pub(super) timeout: Duration,
}

impl Readback {
    pub(super) fn new(ctx: &GpuContext) -> Readback {
        let buffer = |label| {
            ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: READBACK_BYTES,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        Readback {
            stats: buffer("stats readback"),
            pass: buffer("pass readback"),
            timestamps: Timestamps::new(ctx),
            timeout: SUBMISSION_TIMEOUT,
        }
    }

    /// Blocks until `submission` has finished, at most the timeout (in a
    /// browser only checks the device: see [`wait`]).
    pub(super) fn wait(
        &self,
        ctx: &GpuContext,
        submission: wgpu::SubmissionIndex,
        during: &'static str,
    ) -> Result<(), GpuError> {
        wait(ctx, submission, self.timeout, during)
    }

    /// [`map_read`] with the timeout.
    pub(super) async fn map_read<T>(
        &self,
        ctx: &GpuContext,
        buffer: &wgpu::Buffer,
        read: impl FnOnce(&[u8]) -> T,
    ) -> Result<T, GpuError> {
        map_read(ctx, buffer, self.timeout, read).await
    }
}

/// Timestamp queries around a dispatch and around the poison clear.
#[derive(Debug)]
pub(super) struct Timestamps {
    pub(super) set: wgpu::QuerySet,
    pub(super) resolve: wgpu::Buffer,
    pub(super) period_ns: f64,
}

impl Timestamps {
    pub(super) fn new(ctx: &GpuContext) -> Option<Timestamps> {
        let device = &ctx.device;
        ctx.has_timestamps().then(|| Timestamps {
            set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("dispatch timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: POISON_QUERIES.end,
            }),
            resolve: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("timestamp resolve"),
                size: 8 * u64::from(POISON_QUERIES.end),
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            }),
            period_ns: ctx.queue.get_timestamp_period() as f64,
        })
    }

    /// Milliseconds between the two timestamps in `bytes`, if ordered.
    pub(super) fn ms(&self, bytes: &[u8]) -> Option<f64> {
        let ts: &[u64] = bytemuck::cast_slice(&bytes[..16]);
        (ts[1] > ts[0]).then(|| (ts[1] - ts[0]) as f64 * self.period_ns / 1e6)
    }
}

/// The counters in a stats readback (`bytes`) of a frame of `traced`
/// pixels, with the dispatch time where `timestamps` exist.
pub(super) fn snapshot(
    bytes: &[u8],
    timestamps: Option<&Timestamps>,
    traced: (u32, u32),
) -> StatsSnapshot {
    let words: &[u32] = bytemuck::cast_slice(&bytes[..STATS_BYTES as usize]);
    StatsSnapshot {
        rays: u64::from(words[0]) | u64::from(words[2]) << 32,
        portal_pixels: u64::from(words[1]),
        gpu_ms: timestamps.and_then(|t| t.ms(&bytes[TIMESTAMP_OFFSET as usize..])),
        traced,
    }
}

/// Runs `f` inside validation and out-of-memory error scopes; a caught
/// error becomes [`GpuError::Wgpu`] (or [`GpuError::DeviceLost`]) instead
/// of a panic.
pub(super) fn scoped<T>(
    ctx: &GpuContext,
    during: &'static str,
    f: impl FnOnce() -> T,
) -> Result<T, GpuError> {
    let (result, error) = crate::scope::scoped(&ctx.device, f);
    match error {
        Some(e) => {
            ctx.check_alive()?;
            Err(GpuError::Wgpu {
                during,
                message: e.to_string(),
            })
        }
        None => Ok(result),
    }
}

#[cfg(not(target_arch = "wasm32"))]
/// Blocks until `submission` has finished, at most `timeout`.
fn wait(
    ctx: &GpuContext,
    submission: wgpu::SubmissionIndex,
    timeout: Duration,
    during: &'static str,
) -> Result<(), GpuError> {
    let polled = ctx.device.poll(wgpu::PollType::Wait {
        submission_index: Some(submission),
        timeout: Some(timeout),
    });
    // A lost device may also report a finished wait, or a submission it
    // dropped (a wrong submission index): loss wins.
    if matches!(polled, Err(wgpu::PollError::WrongSubmissionIndex(..))) {
        let _ = ctx.device.poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: Some(timeout),
        });
    }
    ctx.check_alive()?;
    match polled {
        Ok(_) => Ok(()),
        Err(wgpu::PollError::Timeout) => Err(GpuError::Timeout {
            during,
            seconds: timeout.as_secs_f64(),
        }),
        Err(e) => Err(GpuError::Wgpu {
            during,
            message: e.to_string(),
        }),
    }
}

/// In a browser nothing may block, and nothing needs to: the map that
/// follows a submission resolves only once the submission has finished.
/// Only the device's loss is checked here.
#[cfg(target_arch = "wasm32")]
fn wait(
    ctx: &GpuContext,
    _submission: wgpu::SubmissionIndex,
    _timeout: Duration,
    _during: &'static str,
) -> Result<(), GpuError> {
    ctx.check_alive()
}

/// Maps `buffer` (whose copy is in a submitted command buffer), waits for
/// the GPU, hands its bytes to `read`, unmaps (`crate::readback`):
/// natively it blocks, at most `timeout`, and is ready when first polled;
/// in a browser it awaits the map, the browser's watchdog standing in for
/// the timeout.
async fn map_read<T>(
    ctx: &GpuContext,
    buffer: &wgpu::Buffer,
    timeout: Duration,
    read: impl FnOnce(&[u8]) -> T,
) -> Result<T, GpuError> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        crate::readback::map_read(&ctx.device, ctx.loss(), (buffer, None), timeout, read)
    }
    #[cfg(target_arch = "wasm32")]
    {
        let _ = timeout;
        crate::readback::map_read_async(&ctx.device, ctx.loss(), buffer, read).await
    }
}

/// The image in `output`'s padded readback bytes.
pub(super) fn unpad(output: &Output, bytes: &[u8]) -> RgbaImage {
    crate::readback::unpad(output.width, output.height, output.padded_row, bytes)
}

/// `Err(Incomplete)` when some pixel still holds the poison (the kernel
/// always writes alpha 1, the poison has alpha 0).
pub(super) fn check_written(image: &RgbaImage) -> Result<(), GpuError> {
    let unwritten = image.pixels().filter(|p| p.0[3] == POISON_RGBA[3]).count() as u64;
    if unwritten > 0 {
        return Err(GpuError::Incomplete {
            unwritten,
            pixels: u64::from(image.width()) * u64::from(image.height()),
        });
    }
    Ok(())
}
