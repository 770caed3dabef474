//! What traces the window's ray-traced frames: the compute kernel on the
//! window's device, or the CPU tracer with its images uploaded to a
//! texture on that device. Picked once per window as `render` picks
//! (`crate::tracer`); the present step, the blit, the statistics and the
//! screenshots ask this seam and never which tracer it is.

use accel::layout::Frame;
use accel::{Dirty, FlatScene};
use gpu::adapter::Tracer;
use gpu::wgpu;
use gpu::{GpuContext, KernelOptions, Renderer, StatsSnapshot};

use super::blit::{Generation, Source};
use super::cpu_frames::CpuFrames;

#[expect(
    clippy::large_enum_variant,
    reason = "one per window, made once and never moved about"
)]
pub enum FrameSource {
    Kernel(Renderer),
    Cpu(CpuFrames),
}

impl FrameSource {
    /// `tracer` ready for `scene` at `width`×`height` traced pixels.
    pub fn new(
        tracer: Tracer,
        ctx: &GpuContext,
        scene: &FlatScene,
        (width, height): (u32, u32),
    ) -> anyhow::Result<FrameSource> {
        Ok(match tracer {
            Tracer::Kernel => {
                let options = KernelOptions::ALL;
                let renderer = Renderer::new(ctx, scene, options, width, height)?;
                FrameSource::Kernel(renderer)
            }
            Tracer::Cpu => FrameSource::Cpu(CpuFrames::new(ctx, width, height)?),
        })
    }

    /// Made anew for a reloaded world (the kernel uploads it; the CPU
    /// tracer reads the world each frame and keeps its texture).
    pub fn reload(&mut self, ctx: &GpuContext, scene: &FlatScene) -> anyhow::Result<()> {
        if let FrameSource::Kernel(r) = self {
            let size = r.size();
            *self = FrameSource::new(Tracer::Kernel, ctx, scene, size)?;
        }
        Ok(())
    }

    /// Resized to `(width, height)` traced pixels (no-op if unchanged).
    pub fn resize(&mut self, ctx: &GpuContext, (width, height): (u32, u32)) -> anyhow::Result<()> {
        match self {
            FrameSource::Kernel(r) => r.resize(width, height)?,
            FrameSource::Cpu(c) => c.resize(ctx, width, height)?,
        }
        Ok(())
    }

    /// Given the world's edits `dirty` reports (the CPU tracer reads the
    /// world itself).
    pub fn update(&mut self, scene: &FlatScene, dirty: Dirty) -> anyhow::Result<()> {
        if let FrameSource::Kernel(r) = self {
            r.update(scene, dirty)?;
        }
        Ok(())
    }

    /// Whether a `width`×`height` frame can refine over several samples.
    pub fn can_accumulate(&self, width: u32, height: u32) -> bool {
        match self {
            FrameSource::Kernel(r) => r.can_accumulate(width, height),
            // The sums live in memory, sized as the image is.
            FrameSource::Cpu(_) => true,
        }
    }

    /// The output texture's generation: a new texture holds no sums.
    pub fn output_generation(&self) -> u64 {
        match self {
            FrameSource::Kernel(r) => r.output_generation(),
            FrameSource::Cpu(c) => c.generation(),
        }
    }

    /// Traces sample `sample` of `frame` into the output: the kernel's
    /// dispatch is recorded into `encoder`, the CPU tracer's image is
    /// written through the queue (both land before the encoder's blit).
    pub fn trace(
        &mut self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        (scene, frame): (&FlatScene, &Frame),
        sample: u32,
    ) -> anyhow::Result<()> {
        match self {
            FrameSource::Kernel(r) => r.encode_frame(encoder, frame, sample)?,
            FrameSource::Cpu(c) => c.trace(ctx, scene, frame, sample),
        }
        Ok(())
    }

    /// What the blit shows.
    pub fn source(&self) -> Source<'_> {
        match self {
            FrameSource::Kernel(r) => Source::kernel(r),
            FrameSource::Cpu(c) => Source {
                view: c.view(),
                generation: Generation::Cpu(c.generation()),
                size: c.size(),
            },
        }
    }

    /// After the frame's encoder is submitted.
    pub fn after_submit(&mut self) {
        if let FrameSource::Kernel(r) = self {
            r.after_submit();
        }
    }

    /// The latest traced frame's counters that have arrived (never blocks).
    pub fn poll_stats(&mut self) -> Option<StatsSnapshot> {
        match self {
            FrameSource::Kernel(r) => r.poll_stats(),
            FrameSource::Cpu(c) => c.latest(),
        }
    }

    /// The output's size, pixels.
    pub fn size(&self) -> (u32, u32) {
        match self {
            FrameSource::Kernel(r) => r.size(),
            FrameSource::Cpu(c) => c.size(),
        }
    }

    /// The image last traced, without the HUD.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn read_output(&self) -> anyhow::Result<image::RgbaImage> {
        match self {
            FrameSource::Kernel(r) => Ok(r.read_output()?),
            FrameSource::Cpu(c) => c.image(),
        }
    }

    /// The kernel, where this window traces with it (the hybrid binds its
    /// visibility buffer there).
    pub fn kernel_mut(&mut self) -> Option<&mut Renderer> {
        match self {
            FrameSource::Kernel(r) => Some(r),
            FrameSource::Cpu(_) => None,
        }
    }

    pub fn is_kernel(&self) -> bool {
        matches!(self, FrameSource::Kernel(_))
    }

    /// The HUD's renderer line for the ray-traced renderer.
    pub fn line(&self, adapter: &str) -> String {
        match self {
            FrameSource::Kernel(_) => format!("rt (compute kernel, {adapter})"),
            FrameSource::Cpu(_) => format!("rt (cpu tracer, window on {adapter})"),
        }
    }
}
