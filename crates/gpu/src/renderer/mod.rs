//! The scene on the GPU and the kernel that traces it.
//!
//! [`Renderer::new`] checks the scene against the device's limits, uploads
//! its arrays once and builds the compute pipeline with the override
//! constants the scene needs. Each frame then writes only the frame and pass buffers
//! ([`accel::layout::Frame`] and the pass range); moving or relinking
//! instances rewrites only the buffers that changed.
//!
//! Output goes to an `rgba8unorm` storage texture. [`Renderer::render`]
//! renders it in short passes (`plan`, `passes`) and reads it back as an
//! image (offscreen); the window instead records [`Renderer::encode_frame`]
//! into its own encoder and samples [`Renderer::output_view`] (`window`).

use accel::FlatScene;
use accel::layout::{Frame, MAX_SAMPLES_PER_PIXEL};

mod async_stats;
mod buffers;
mod encode;
mod fault;
mod frame;
mod options;
mod output;
mod passes;
mod pipeline;
pub mod plan;
mod readback;
mod results;
mod update;
mod visibility;
mod window;

pub use crate::bindings::OUTPUT_FORMAT;
pub use buffers::{GpuScene, check_scene, check_size};
#[doc(hidden)]
pub use fault::{FAULT_ENV, Fault};
pub use options::KernelOptions;
pub use output::{POISON, POISON_RGBA};
pub use plan::PassRange;
pub use readback::SUBMISSION_TIMEOUT;
pub use results::{PassTiming, RenderOutput, StatsSnapshot};

use async_stats::AsyncStats;
use frame::FrameBuffers;
use output::{Accumulator, Output};
use pipeline::{Bindings, Kernel};
use readback::{Readback, scoped};
use visibility::Visibility;

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::shader;

/// The kernel, its pipeline(s), the scene and the output texture: each
/// part owns its state, and this composes them.
pub struct Renderer {
    ctx: GpuContext,
    scene: GpuScene,
    kernel: Kernel,
    frame: FrameBuffers,
    readback: Readback,
    /// The window's counters.
    async_stats: AsyncStats,
    output: Output,
    accumulator: Accumulator,
    /// The hybrid renderer's first hits, when it has bound them.
    visibility: Visibility,
    /// Bumped whenever the output texture is recreated, so holders of its
    /// view (the window's blit bind group) know to rebuild.
    output_generation: u64,
    /// Clear the output to [`POISON`] before each frame (and fail an
    /// offscreen frame that leaves any of it).
    pub poison: bool,
    /// Pixel-samples per ms the last frame's passes ran at.
    pass_rate: Option<f64>,
    /// Set by a failure after which no frame can be trusted.
    failed: Option<String>,
    fault: Fault,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer")
            .field("adapter", &self.ctx.adapter_description())
            .field("options", &self.kernel.options())
            .field("size", &(self.output.width, self.output.height))
            .field("scene_bytes", &self.scene.bytes())
            .finish()
    }
}

impl Renderer {
    /// Uploads `scene` and builds the pipeline for `options` (use
    /// [`KernelOptions::for_scene`], or [`KernelOptions::ALL`] when the scene
    /// will change), rendering `width`×`height`. The scene's sizes are
    /// checked against the device limits before anything is allocated.
    pub fn new(
        ctx: &GpuContext,
        scene: &FlatScene,
        options: KernelOptions,
        width: u32,
        height: u32,
    ) -> Result<Renderer, GpuError> {
        Self::with_kernel(ctx, scene, options, width, height, &shader::kernel_source())
    }

    /// [`Renderer::new`] with other WGSL than the composed kernel (same
    /// entry point, bindings and overrides): for experiments and tests.
    pub fn with_kernel(
        ctx: &GpuContext,
        scene: &FlatScene,
        options: KernelOptions,
        width: u32,
        height: u32,
        kernel: &str,
    ) -> Result<Renderer, GpuError> {
        ctx.check_alive()?;
        let limits = ctx.device.limits();
        check_scene(&limits, scene)?;
        check_size(&limits, width, height)?;
        let device = &ctx.device;

        let module = Kernel::compile(ctx, kernel)?;
        let fault = Fault::from_env()?;
        let mut renderer = scoped(ctx, "uploading the scene", || {
            let scene_gpu = GpuScene::upload(ctx, scene)?;
            let frame = FrameBuffers::new(device, &ctx.queue)?;
            let output = Output::new(device, width, height);
            let accumulator = Accumulator::new(device, 0);
            let visibility = Visibility::new(device);
            let bindings = Bindings {
                scene: &scene_gpu,
                frame: &frame,
                output: &output,
                accumulator: &accumulator,
                visibility: visibility.bound(),
            };
            let kernel = Kernel::new(device, module, options, &bindings);
            Ok::<_, GpuError>(Renderer {
                ctx: ctx.clone(),
                scene: scene_gpu,
                kernel,
                frame,
                readback: Readback::new(ctx),
                async_stats: AsyncStats::new(device),
                output,
                accumulator,
                visibility,
                output_generation: 0,
                poison: true,
                pass_rate: None,
                failed: None,
                fault,
            })
        })??;
        renderer.kernel.ensure(ctx, options)?;
        Ok(renderer)
    }

    /// The context this renderer runs on.
    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    /// The feature set of the pipeline in use.
    pub fn options(&self) -> KernelOptions {
        self.kernel.options()
    }

    /// How many distinct pipelines have been compiled so far.
    pub fn pipelines_built(&self) -> usize {
        self.kernel.pipelines_built()
    }

    /// Changes the workgroup shape (the default is
    /// [`shader::WORKGROUP_SIZE`]); the pipelines are rebuilt for it.
    pub fn set_workgroup(&mut self, x: u32, y: u32) -> Result<(), GpuError> {
        self.kernel.set_workgroup(&self.ctx, x, y)
    }

    /// Bytes of scene data on the GPU.
    pub fn scene_bytes(&self) -> u64 {
        self.scene.bytes()
    }

    /// Output size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.output.width, self.output.height)
    }

    /// The storage texture the kernel writes (for the window's blit).
    pub fn output_texture(&self) -> &wgpu::Texture {
        &self.output.texture
    }

    pub fn output_view(&self) -> &wgpu::TextureView {
        &self.output.view
    }

    /// Changes whenever [`Renderer::output_view`] is a new texture.
    pub fn output_generation(&self) -> u64 {
        self.output_generation
    }

    /// Prepares `frame`: checks its sample count, resizes the output to its
    /// size, makes the pipeline cover what it needs, writes the frame buffer
    /// and the frame's light paths.
    pub(super) fn prepare(&mut self, frame: &Frame) -> Result<(), GpuError> {
        self.ctx.check_alive()?;
        let samples = frame.samples_per_pixel;
        if !(1..=MAX_SAMPLES_PER_PIXEL).contains(&samples) {
            return Err(GpuError::BadSampleCount {
                samples,
                max: MAX_SAMPLES_PER_PIXEL,
            });
        }
        self.resize(frame.width, frame.height)?;
        self.visibility.check(frame)?;
        let needed = KernelOptions {
            hybrid: self.visibility.is_set(),
            ..KernelOptions::for_scene_and_frame(self.scene.needs, frame)
        };
        self.kernel.ensure(&self.ctx, needed)?;
        self.frame.write_frame(&self.ctx.queue, frame);
        self.scene.write_light_paths(&self.ctx, frame);
        Ok(())
    }

    /// Binds everything anew after one of the bound resources was
    /// recreated.
    pub(super) fn rebind(&mut self) {
        let bindings = Bindings {
            scene: &self.scene,
            frame: &self.frame,
            output: &self.output,
            accumulator: &self.accumulator,
            visibility: self.visibility.bound(),
        };
        self.kernel.rebind(&self.ctx.device, &bindings);
    }

    /// Binds a visibility buffer (a [`crate::bindings::VISIBILITY_FORMAT`]
    /// texture of `size`, drawn before each frame on this renderer's
    /// queue): every frame then starts each pixel's path from its
    /// rasterised hit, and takes one sample per pixel. `None` goes back to
    /// tracing them.
    pub fn set_visibility(&mut self, buffer: Option<(wgpu::TextureView, (u32, u32))>) {
        self.visibility.set(buffer);
        self.rebind();
    }

    /// The bound visibility buffer and its size, if any.
    pub fn visibility(&self) -> Option<(&wgpu::TextureView, (u32, u32))> {
        self.visibility.buffer()
    }

    /// How long one pass (or readback) may take before the frame fails
    /// with [`GpuError::Timeout`] (default [`SUBMISSION_TIMEOUT`]). A
    /// renderer whose submission timed out refuses further frames.
    pub fn set_submission_timeout(&mut self, timeout: std::time::Duration) {
        self.readback.timeout = timeout;
    }

    /// Injects a test fault (see [`FAULT_ENV`]); replaces the one the
    /// environment named.
    #[doc(hidden)]
    pub fn set_fault(&mut self, fault: Fault) {
        self.fault = fault;
    }
}
