//! The scene on the GPU and the kernel that traces it.
//!
//! [`Renderer::new`] checks the scene against the device's limits, uploads
//! its arrays once and builds the compute pipeline with the override
//! constants the scene needs. Each frame then writes only the uniform
//! ([`accel::layout::Frame`]); moving or relinking instances rewrites only
//! the buffers that changed.
//!
//! Output goes to an `rgba8unorm` storage texture. [`Renderer::render`]
//! reads it back as an image (offscreen); the window instead records
//! [`Renderer::encode_frame`] into its own encoder and samples
//! [`Renderer::output_view`].

use std::collections::HashMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};
use std::time::Instant;

use accel::FlatScene;
use accel::layout::{Frame, Link};
use bytemuck::Zeroable;
use image::RgbaImage;

mod buffers;
mod options;
mod output;

pub use buffers::{GpuScene, check_scene, check_size};
pub use options::KernelOptions;

use buffers::*;
use output::Output;

use crate::context::GpuContext;
use crate::error::GpuError;
use crate::shader;

/// The storage texture's format; the kernel stores linear colour clamped to
/// 0..1, exactly the bytes the CPU tracer's `to_rgba8` produces.
pub const OUTPUT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// What the output texture holds before each dispatch: magenta with zero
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

/// Bytes of the stats buffer: `array<atomic<u32>, 4>`.
const STATS_BYTES: u64 = 16;
/// Stats readbacks hold the stats, then two resolved timestamps.
const READBACK_BYTES: u64 = 32;
const TIMESTAMP_OFFSET: u64 = 16;

/// One offscreen frame.
#[derive(Clone, Debug)]
pub struct RenderOutput {
    pub image: RgbaImage,
    /// Rays traced (one per path segment), from the kernel's counter.
    pub rays: u64,
    /// Pixels whose first sample's primary ray entered a portal.
    pub portal_pixels: u64,
    /// Dispatch time from GPU timestamps, where the device has them.
    pub gpu_ms: Option<f64>,
    /// Wall-clock time of the whole frame: uniform upload, dispatch and
    /// readback.
    pub wall_ms: f64,
}

/// The kernel's counters for one frame (read back asynchronously for the
/// window).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StatsSnapshot {
    pub rays: u64,
    pub portal_pixels: u64,
    pub gpu_ms: Option<f64>,
}

const IDLE: u8 = 0;
const ENCODED: u8 = 1;
const MAPPING: u8 = 2;
const MAPPED: u8 = 3;
const FAILED: u8 = 4;

/// Non-blocking stats readback for the window: a copy is recorded only
/// while the buffer is idle, mapped after submit, read when ready.
#[derive(Debug)]
struct AsyncStats {
    buffer: wgpu::Buffer,
    state: Arc<AtomicU8>,
    latest: Option<StatsSnapshot>,
}

/// Timestamp queries around the dispatch.
#[derive(Debug)]
struct Timestamps {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    period_ns: f64,
}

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
    uniform: wgpu::Buffer,
    stats: wgpu::Buffer,
    stats_readback: wgpu::Buffer,
    async_stats: AsyncStats,
    timestamps: Option<Timestamps>,
    output: Output,
    /// Bumped whenever the output texture is recreated, so holders of its
    /// view (the window's blit bind group) know to rebuild.
    output_generation: u64,
    bind_group: wgpu::BindGroup,
    /// Clear the output to [`POISON`] before each dispatch.
    pub poison: bool,
    /// Invocations per workgroup along x and y (`WORKGROUP_X`/`_Y`).
    workgroup: (u32, u32),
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

fn storage_entry(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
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

        let mut renderer = scoped(ctx, "uploading the scene", || {
            let scene_gpu = GpuScene::upload(ctx, scene)?;
            let mut entries = vec![wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(std::mem::size_of::<Frame>() as u64),
                },
                count: None,
            }];
            entries.extend((1..=6).map(|b| storage_entry(b, true)));
            entries.push(wgpu::BindGroupLayoutEntry {
                binding: 7,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::StorageTexture {
                    access: wgpu::StorageTextureAccess::WriteOnly,
                    format: OUTPUT_FORMAT,
                    view_dimension: wgpu::TextureViewDimension::D2,
                },
                count: None,
            });
            entries.push(storage_entry(8, false));
            let bind_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("raygate kernel bindings"),
                entries: &entries,
            });
            let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("raygate kernel layout"),
                bind_group_layouts: &[Some(&bind_layout)],
                immediate_size: 0,
            });
            let uniform = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("frame"),
                size: std::mem::size_of::<Frame>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let stats = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("stats"),
                size: STATS_BYTES,
                usage: wgpu::BufferUsages::STORAGE
                    | wgpu::BufferUsages::COPY_DST
                    | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            });
            let readback = |label| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size: READBACK_BYTES,
                    usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                })
            };
            let stats_readback = readback("stats readback");
            let async_buffer = readback("stats readback (window)");
            let timestamps = ctx.has_timestamps().then(|| Timestamps {
                set: device.create_query_set(&wgpu::QuerySetDescriptor {
                    label: Some("dispatch timestamps"),
                    ty: wgpu::QueryType::Timestamp,
                    count: 2,
                }),
                resolve: device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("timestamp resolve"),
                    size: 16,
                    usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                }),
                period_ns: ctx.queue.get_timestamp_period() as f64,
            });
            let output = Output::new(device, width, height);
            let bind_group =
                make_bind_group(device, &bind_layout, &scene_gpu, &uniform, &stats, &output);
            Ok::<_, GpuError>(Renderer {
                ctx: ctx.clone(),
                scene: scene_gpu,
                bind_layout,
                pipeline_layout,
                module,
                pipelines: HashMap::new(),
                options,
                uniform,
                stats,
                stats_readback,
                async_stats: AsyncStats {
                    buffer: async_buffer,
                    state: Arc::new(AtomicU8::new(IDLE)),
                    latest: None,
                },
                timestamps,
                output,
                output_generation: 0,
                bind_group,
                poison: true,
                workgroup: shader::WORKGROUP_SIZE,
            })
        })??;
        renderer.ensure_pipeline(options)?;
        Ok(renderer)
    }

    /// Changes the workgroup shape (the default is
    /// [`shader::WORKGROUP_SIZE`]); the pipelines are rebuilt for it.
    pub fn set_workgroup(&mut self, x: u32, y: u32) -> Result<(), GpuError> {
        let limits = self.ctx.device.limits();
        let fits = x >= 1
            && y >= 1
            && x <= limits.max_compute_workgroup_size_x
            && y <= limits.max_compute_workgroup_size_y
            && x * y <= limits.max_compute_invocations_per_workgroup;
        if !fits {
            return Err(GpuError::Wgpu {
                during: "choosing the workgroup shape",
                message: format!("{x}x{y} exceeds the device's compute workgroup limits"),
            });
        }
        self.workgroup = (x, y);
        self.pipelines.clear();
        let options = self.options;
        self.ensure_pipeline(options)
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

    /// Makes the current pipeline cover `needed` (compiling one if no
    /// cached pipeline does).
    fn ensure_pipeline(&mut self, needed: KernelOptions) -> Result<(), GpuError> {
        let options = self.options.union(needed);
        if !self.pipelines.contains_key(&options) {
            if !self.pipelines.is_empty() {
                log::info!(
                    "building the kernel for {options:?} (was {:?})",
                    self.options
                );
            }
            let (wx, wy) = self.workgroup;
            let mut constants = options.constants().to_vec();
            constants.extend([("WORKGROUP_X", wx as f64), ("WORKGROUP_Y", wy as f64)]);
            let device = &self.ctx.device;
            let pipeline = scoped(&self.ctx, "building the compute pipeline", || {
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some("raygate kernel"),
                    layout: Some(&self.pipeline_layout),
                    module: &self.module,
                    entry_point: Some(shader::ENTRY_POINT),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &constants,
                        zero_initialize_workgroup_memory: true,
                    },
                    cache: None,
                })
            })
            .map_err(shader_error)?;
            self.pipelines.insert(options, pipeline);
        }
        self.options = options;
        Ok(())
    }

    fn rebind(&mut self) {
        self.bind_group = make_bind_group(
            &self.ctx.device,
            &self.bind_layout,
            &self.scene,
            &self.uniform,
            &self.stats,
            &self.output,
        );
    }

    /// Rewrites the instance array (after `SceneAccel::move_instance`,
    /// together with [`Renderer::update_tlas`]).
    pub fn update_instances(&mut self, scene: &FlatScene) -> Result<(), GpuError> {
        let grew = scoped(&self.ctx, "updating instances", || {
            rewrite(&self.ctx, &mut self.scene.instances, &instance_bytes(scene))
        })??;
        if grew {
            self.rebind();
        }
        Ok(())
    }

    /// Rewrites the link array and the instances (whose link indices
    /// changed) after `SceneAccel::relink`. The pipeline is kept unless the
    /// new links need a feature it was built without.
    pub fn update_links(&mut self, scene: &FlatScene) -> Result<(), GpuError> {
        let links = padded_bytes(&scene.links, Link::zeroed());
        let grew = scoped(&self.ctx, "updating links", || {
            let a = rewrite(&self.ctx, &mut self.scene.links, &links)?;
            let b = rewrite(&self.ctx, &mut self.scene.instances, &instance_bytes(scene))?;
            Ok::<_, GpuError>(a || b)
        })??;
        if grew {
            self.rebind();
        }
        self.scene.needs = KernelOptions::for_scene(scene, 0.0);
        Ok(())
    }

    /// Rewrites the top-level nodes.
    pub fn update_tlas(&mut self, scene: &FlatScene) -> Result<(), GpuError> {
        check_depth(scene)?;
        let grew = scoped(&self.ctx, "updating the top level", || {
            rewrite(
                &self.ctx,
                &mut self.scene.tlas_nodes,
                &tlas_bytes(&scene.tlas_nodes),
            )
        })??;
        if grew {
            self.rebind();
        }
        Ok(())
    }

    /// Everything `SceneAccel::move_instance`, `relink` or `set_origin` can
    /// change: instances, links and the top level. Bottom levels stay.
    pub fn update_dynamic(&mut self, scene: &FlatScene) -> Result<(), GpuError> {
        self.update_links(scene)?;
        self.update_tlas(scene)
    }

    /// Output size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.output.width, self.output.height)
    }

    /// Recreates the output texture at a new size (no-op if unchanged).
    pub fn resize(&mut self, width: u32, height: u32) -> Result<(), GpuError> {
        if (width, height) == self.size() {
            return Ok(());
        }
        check_size(&self.ctx.device.limits(), width, height)?;
        let device = &self.ctx.device;
        self.output = scoped(&self.ctx, "resizing the output", || {
            Output::new(device, width, height)
        })?;
        self.output_generation += 1;
        self.rebind();
        Ok(())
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

    /// Prepares `frame`: resizes the output to its size, makes the pipeline
    /// cover what it needs, writes the uniform.
    fn prepare(&mut self, frame: &Frame) -> Result<(), GpuError> {
        self.ctx.check_alive()?;
        self.resize(frame.width, frame.height)?;
        let needed = self.scene.needs.union(KernelOptions {
            portals: false,
            fog: frame.fog_per_hop != 0.0,
            tint: false,
            smooth_normals: false,
        });
        self.ensure_pipeline(needed)?;
        self.ctx
            .queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(frame));
        Ok(())
    }

    /// Poison, stats clear and the dispatch, recorded into `encoder`.
    fn encode_dispatch(&self, encoder: &mut wgpu::CommandEncoder) {
        if self.poison {
            let _ = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("poison output"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &self.output.view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(POISON),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
        }
        encoder.clear_buffer(&self.stats, 0, None);
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("raygate kernel"),
            timestamp_writes: self
                .timestamps
                .as_ref()
                .map(|t| wgpu::ComputePassTimestampWrites {
                    query_set: &t.set,
                    beginning_of_pass_write_index: Some(0),
                    end_of_pass_write_index: Some(1),
                }),
        });
        pass.set_pipeline(&self.pipelines[&self.options]);
        pass.set_bind_group(0, &self.bind_group, &[]);
        let (wx, wy) = self.workgroup;
        pass.dispatch_workgroups(
            self.output.width.div_ceil(wx),
            self.output.height.div_ceil(wy),
            1,
        );
    }

    /// Copies the stats (and resolved timestamps) into `dst`.
    fn encode_stats_copy(&self, encoder: &mut wgpu::CommandEncoder, dst: &wgpu::Buffer) {
        encoder.copy_buffer_to_buffer(&self.stats, 0, dst, 0, STATS_BYTES);
        if let Some(t) = &self.timestamps {
            encoder.resolve_query_set(&t.set, 0..2, &t.resolve, 0);
            encoder.copy_buffer_to_buffer(&t.resolve, 0, dst, TIMESTAMP_OFFSET, 16);
        }
    }

    fn encode_image_copy(&self, encoder: &mut wgpu::CommandEncoder) {
        let o = &self.output;
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &o.texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &o.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(o.padded_row),
                    rows_per_image: Some(o.height),
                },
            },
            wgpu::Extent3d {
                width: o.width,
                height: o.height,
                depth_or_array_layers: 1,
            },
        );
    }

    fn snapshot(&self, bytes: &[u8]) -> StatsSnapshot {
        let words: &[u32] = bytemuck::cast_slice(&bytes[..STATS_BYTES as usize]);
        let gpu_ms = self.timestamps.as_ref().and_then(|t| {
            let ts: &[u64] = bytemuck::cast_slice(&bytes[TIMESTAMP_OFFSET as usize..][..16]);
            (ts[1] > ts[0]).then(|| (ts[1] - ts[0]) as f64 * t.period_ns / 1e6)
        });
        StatsSnapshot {
            rays: words[0] as u64,
            portal_pixels: words[1] as u64,
            gpu_ms,
        }
    }

    /// Renders `frame` offscreen and reads the image and counters back.
    /// The output is resized to the frame's size if needed.
    pub fn render(&mut self, frame: &Frame) -> Result<RenderOutput, GpuError> {
        let start = Instant::now();
        self.prepare(frame)?;
        scoped(&self.ctx, "rendering", || {
            let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
            self.encode_dispatch(&mut encoder);
            self.encode_stats_copy(&mut encoder, &self.stats_readback);
            self.encode_image_copy(&mut encoder);
            self.ctx.queue.submit([encoder.finish()]);
        })?;
        let stats = map_read(&self.ctx, &self.stats_readback, |b| self.snapshot(b))?;
        let image = map_read(&self.ctx, &self.output.readback, |b| self.unpad(b))?;
        Ok(RenderOutput {
            image,
            rays: stats.rays,
            portal_pixels: stats.portal_pixels,
            gpu_ms: stats.gpu_ms,
            wall_ms: start.elapsed().as_secs_f64() * 1e3,
        })
    }

    fn unpad(&self, bytes: &[u8]) -> RgbaImage {
        let o = &self.output;
        let row = o.width as usize * 4;
        let mut pixels = Vec::with_capacity(row * o.height as usize);
        for y in 0..o.height as usize {
            let start = y * o.padded_row as usize;
            pixels.extend_from_slice(&bytes[start..start + row]);
        }
        RgbaImage::from_raw(o.width, o.height, pixels).expect("rows cover the image")
    }

    /// Reads back whatever the output texture holds now (the window's
    /// screenshot of the frame it last blitted).
    pub fn read_output(&self) -> Result<RgbaImage, GpuError> {
        self.ctx.check_alive()?;
        scoped(&self.ctx, "reading the output", || {
            let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
            self.encode_image_copy(&mut encoder);
            self.ctx.queue.submit([encoder.finish()]);
        })?;
        map_read(&self.ctx, &self.output.readback, |b| self.unpad(b))
    }

    /// Records `frame` into `encoder`, writing the output texture (the
    /// uniform is written through the queue, so it lands before the
    /// encoder's submission). Counters are copied for
    /// [`Renderer::poll_stats`] when the previous copy has been read. Call
    /// [`Renderer::after_submit`] once the encoder is submitted.
    pub fn encode_frame(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        frame: &Frame,
    ) -> Result<(), GpuError> {
        self.prepare(frame)?;
        self.encode_dispatch(encoder);
        let state = &self.async_stats.state;
        if state.load(Ordering::Acquire) == IDLE {
            self.encode_stats_copy(encoder, &self.async_stats.buffer);
            state.store(ENCODED, Ordering::Release);
        }
        Ok(())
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
                .map(|view| self.snapshot(&view));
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

fn make_bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    scene: &GpuScene,
    uniform: &wgpu::Buffer,
    stats: &wgpu::Buffer,
    output: &Output,
) -> wgpu::BindGroup {
    let arrays = [
        &scene.tlas_nodes,
        &scene.blas_nodes,
        &scene.triangles,
        &scene.normals,
        &scene.instances,
        &scene.links,
    ];
    let mut entries = vec![wgpu::BindGroupEntry {
        binding: 0,
        resource: uniform.as_entire_binding(),
    }];
    for (i, a) in arrays.iter().enumerate() {
        entries.push(wgpu::BindGroupEntry {
            binding: i as u32 + 1,
            resource: a.buffer.as_entire_binding(),
        });
    }
    entries.push(wgpu::BindGroupEntry {
        binding: 7,
        resource: wgpu::BindingResource::TextureView(&output.view),
    });
    entries.push(wgpu::BindGroupEntry {
        binding: 8,
        resource: stats.as_entire_binding(),
    });
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("raygate kernel bindings"),
        layout,
        entries: &entries,
    })
}

/// A caught error while compiling the kernel, as [`GpuError::Shader`].
fn shader_error(e: GpuError) -> GpuError {
    match e {
        GpuError::Wgpu { message, .. } => GpuError::Shader(message),
        other => other,
    }
}

/// Runs `f` inside validation and out-of-memory error scopes; a caught
/// error becomes [`GpuError::Wgpu`] instead of a panic.
fn scoped<T>(ctx: &GpuContext, during: &'static str, f: impl FnOnce() -> T) -> Result<T, GpuError> {
    let oom = ctx.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let validation = ctx.device.push_error_scope(wgpu::ErrorFilter::Validation);
    let result = f();
    let v = pollster::block_on(validation.pop());
    let o = pollster::block_on(oom.pop());
    match v.or(o) {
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

/// Maps `buffer`, waits for the GPU, hands its bytes to `read`, unmaps.
fn map_read<T>(
    ctx: &GpuContext,
    buffer: &wgpu::Buffer,
    read: impl FnOnce(&[u8]) -> T,
) -> Result<T, GpuError> {
    let (tx, rx) = std::sync::mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = tx.send(r);
    });
    ctx.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| match ctx.lost() {
            Some(reason) => GpuError::DeviceLost(reason),
            None => GpuError::Map(e.to_string()),
        })?;
    match rx.recv() {
        Ok(Ok(())) => {}
        Ok(Err(e)) => return Err(GpuError::Map(e.to_string())),
        Err(_) => return Err(GpuError::Map("the map callback never ran".to_string())),
    }
    let out = {
        let view = buffer
            .get_mapped_range(..)
            .map_err(|e| GpuError::Map(e.to_string()))?;
        read(&view)
    };
    buffer.unmap();
    Ok(out)
}
