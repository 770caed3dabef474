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

use std::collections::HashMap;

use accel::FlatScene;
use accel::layout::{Frame, MAX_SAMPLES_PER_PIXEL};

mod buffers;
mod encode;
mod fault;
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
pub use plan::PassRange;
pub use readback::SUBMISSION_TIMEOUT;
pub use results::{PassTiming, RenderOutput, StatsSnapshot};

use output::{Accumulator, Output};
use pipeline::{Bindings, bind_group_layout, make_bind_group, shader_error};
use readback::{READBACK_BYTES, STATS_BYTES, Timestamps, scoped};
use visibility::Visibility;
use window::AsyncStats;

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::shader;
use crate::texels::TexelArray;

/// What the output texture holds before each frame: magenta with zero
/// alpha. The kernel always writes alpha 1, so a pixel still equal to this
/// after a frame was never written.
pub const POISON: wgpu::Color = wgpu::Color {
    r: 1.0,
    g: 0.0,
    b: 1.0,
    a: 0.0,
};
/// [`POISON`] as the bytes a readback returns.
pub const POISON_RGBA: [u8; 4] = [255, 0, 255, 0];

/// The kernel, its pipeline(s), the scene and the output texture.
pub struct Renderer {
    ctx: GpuContext,
    scene: GpuScene,
    bind_layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    /// Pipelines by the feature set they were built with; `options` is the
    /// current one. Switching back needs no recompilation.
    pipelines: HashMap<KernelOptions, wgpu::ComputePipeline>,
    options: KernelOptions,
    /// The frame record (`accel::layout::Frame`) as texels.
    frame_texels: TexelArray,
    pass_buffer: wgpu::Buffer,
    stats: wgpu::Buffer,
    stats_readback: wgpu::Buffer,
    /// Each pass's sample count and timestamps.
    pass_readback: wgpu::Buffer,
    async_stats: AsyncStats,
    timestamps: Option<Timestamps>,
    output: Output,
    accumulator: Accumulator,
    /// The hybrid renderer's first hits, when it has bound them.
    visibility: Visibility,
    /// Bumped whenever the output texture is recreated, so holders of its
    /// view (the window's blit bind group) know to rebuild.
    output_generation: u64,
    bind_group: wgpu::BindGroup,
    /// Clear the output to [`POISON`] before each frame (and fail an
    /// offscreen frame that leaves any of it).
    pub poison: bool,
    /// Invocations per workgroup along x and y (`WORKGROUP_X`/`_Y`).
    workgroup: (u32, u32),
    /// Pixel-samples per ms the last frame's passes ran at.
    pass_rate: Option<f64>,
    /// Set by a failure after which no frame can be trusted.
    failed: Option<String>,
    /// How long one submission may take before the frame fails.
    submission_timeout: std::time::Duration,
    fault: Fault,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer")
            .field("adapter", &self.ctx.adapter_description())
            .field("options", &self.options)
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

        let module = scoped(ctx, "compiling the WGSL kernel", || {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("raygate kernel"),
                source: wgpu::ShaderSource::Wgsl(kernel.into()),
            })
        })
        .map_err(shader_error)?;

        let fault = Fault::from_env()?;
        let mut renderer = scoped(ctx, "uploading the scene", || {
            let scene_gpu = GpuScene::upload(ctx, scene)?;
            let bind_layout = bind_group_layout(device);
            let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("raygate kernel layout"),
                bind_group_layouts: &[Some(&bind_layout)],
                immediate_size: 0,
            });
            let FrameBuffers {
                frame_texels,
                pass_buffer,
                stats,
                stats_readback,
                pass_readback,
            } = FrameBuffers::new(device, &ctx.queue)?;
            let output = Output::new(device, width, height);
            let accumulator = Accumulator::new(device, 0);
            let visibility = Visibility::new(device);
            let bind_group = make_bind_group(
                device,
                &bind_layout,
                &Bindings {
                    scene: &scene_gpu,
                    frame: &frame_texels,
                    stats: &stats,
                    output: &output,
                    pass: &pass_buffer,
                    accumulator: &accumulator,
                    visibility: visibility.bound(),
                },
            );
            Ok::<_, GpuError>(Renderer {
                ctx: ctx.clone(),
                scene: scene_gpu,
                bind_layout,
                pipeline_layout,
                module,
                pipelines: HashMap::new(),
                options,
                frame_texels,
                pass_buffer,
                stats,
                stats_readback,
                pass_readback,
                async_stats: AsyncStats::new(device),
                timestamps: Timestamps::new(ctx),
                output,
                accumulator,
                visibility,
                output_generation: 0,
                bind_group,
                poison: true,
                workgroup: shader::WORKGROUP_SIZE,
                pass_rate: None,
                failed: None,
                submission_timeout: SUBMISSION_TIMEOUT,
                fault,
            })
        })??;
        renderer.ensure_pipeline(options)?;
        Ok(renderer)
    }

    /// The context this renderer runs on.
    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    /// The feature set of the pipeline in use.
    pub fn options(&self) -> KernelOptions {
        self.options
    }

    /// How many distinct pipelines have been compiled so far.
    pub fn pipelines_built(&self) -> usize {
        self.pipelines.len()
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
        self.ensure_pipeline(needed)?;
        // The frame record's size never changes: its texture was sized for it.
        self.frame_texels
            .write_at(&self.ctx.queue, 0, bytemuck::bytes_of(frame));
        self.scene.write_light_paths(&self.ctx, frame);
        Ok(())
    }

    /// How long one pass (or readback) may take before the frame fails
    /// with [`GpuError::Timeout`] (default [`SUBMISSION_TIMEOUT`]). A
    /// renderer whose submission timed out refuses further frames.
    pub fn set_submission_timeout(&mut self, timeout: std::time::Duration) {
        self.submission_timeout = timeout;
    }

    /// Injects a test fault (see [`FAULT_ENV`]); replaces the one the
    /// environment named.
    #[doc(hidden)]
    pub fn set_fault(&mut self, fault: Fault) {
        self.fault = fault;
    }
}

/// The small per-frame buffers: frame, pass range, counters and their
/// readbacks.
struct FrameBuffers {
    frame_texels: TexelArray,
    pass_buffer: wgpu::Buffer,
    stats: wgpu::Buffer,
    stats_readback: wgpu::Buffer,
    pass_readback: wgpu::Buffer,
}

impl FrameBuffers {
    fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Result<FrameBuffers, GpuError> {
        let buffer = |label, size, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage,
                mapped_at_creation: false,
            })
        };
        use wgpu::BufferUsages as U;
        let frame = Frame::default();
        let frame_texels = TexelArray::upload(device, queue, "frame", bytemuck::bytes_of(&frame))?;
        let pass_buffer = buffer(
            "pass range",
            std::mem::size_of::<PassRange>() as u64,
            U::STORAGE | U::COPY_DST,
        );
        let stats = buffer("stats", STATS_BYTES, U::STORAGE | U::COPY_DST | U::COPY_SRC);
        let stats_readback = buffer("stats readback", READBACK_BYTES, U::MAP_READ | U::COPY_DST);
        let pass_readback = buffer("pass readback", READBACK_BYTES, U::MAP_READ | U::COPY_DST);
        Ok(FrameBuffers {
            frame_texels,
            pass_buffer,
            stats,
            stats_readback,
            pass_readback,
        })
    }
}
