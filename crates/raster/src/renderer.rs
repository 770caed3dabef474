//! The raster renderer's GPU resources and one frame's submission: the
//! scene's buffers (the kernel's own arrays, bound as layout.wgsl binds
//! them), the views' buffer, the render targets, the resolve to 8 bits and
//! the readback.

use std::time::{Duration, Instant};

use accel::FlatScene;
use accel::layout::Frame;
use bytemuck::{Pod, Zeroable};
use image::RgbaImage;
use wgpu::util::DeviceExt;

use crate::meshes::{DrawInstance, draw_list};
use crate::pipelines::{
    COLOUR_FORMAT, DEPTH_FORMAT, DEPTH_STENCIL_FORMAT, Layouts, OUTPUT_FORMAT, StencilPipelines,
    TexturePipelines,
};
use crate::plan::{PlanOptions, View, plan};
use crate::{Method, RasterError, RasterOptions};

/// How long a frame may take before it counts as hung.
const TIMEOUT: Duration = Duration::from_secs(60);

/// The deepest the stencil method goes: its 8-bit stencil holds the level.
pub const MAX_STENCIL_HOPS: u32 = 254;

/// A view as the shader reads it (raster.wgsl's `View`).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct ViewRecord {
    clip_from_world: [f32; 16],
    eye: [f32; 3],
    _pad: f32,
}

/// One frame's image and what it cost.
#[derive(Debug)]
pub struct RasterOutput {
    pub image: RgbaImage,
    /// Views drawn (1 + portal views).
    pub views: usize,
    /// Bytes of the render targets this frame needed: the colour, depth and
    /// output targets, plus one texture per render-texture slot.
    pub target_bytes: u64,
    pub wall_ms: f64,
}

/// A device that can run both raster methods on `ctx`'s adapter: the float
/// depth-stencil feature where the adapter has it.
pub fn open_device(ctx: &gpu::GpuContext) -> Result<(wgpu::Device, wgpu::Queue), RasterError> {
    let wanted = wgpu::Features::DEPTH32FLOAT_STENCIL8 | wgpu::Features::TIMESTAMP_QUERY;
    pollster::block_on(ctx.adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("raygate raster"),
        required_features: ctx.adapter.features() & wanted,
        required_limits: ctx.adapter.limits(),
        experimental_features: wgpu::ExperimentalFeatures::disabled(),
        memory_hints: wgpu::MemoryHints::Performance,
        trace: wgpu::Trace::Off,
    }))
    .map_err(|e| RasterError::Wgpu {
        during: "opening the device",
        message: e.to_string(),
    })
}

/// A colour target with its view and the bind group that samples it.
pub(crate) struct Target {
    _texture: wgpu::Texture,
    pub view: wgpu::TextureView,
    pub group: wgpu::BindGroup,
}

/// What depends on the image size.
pub(crate) struct Targets {
    pub width: u32,
    pub height: u32,
    pub colour: Target,
    pub depth: wgpu::TextureView,
    pub depth_stencil: Option<wgpu::TextureView>,
    output: wgpu::Texture,
    output_view: wgpu::TextureView,
    readback: wgpu::Buffer,
    padded_row: u32,
    /// Render-texture slots: `pool[level - 1][slot]`.
    pub pool: Vec<Vec<Target>>,
}

pub struct RasterRenderer {
    pub(crate) device: wgpu::Device,
    queue: wgpu::Queue,
    adapter: String,
    layouts: Layouts,
    scene_group: wgpu::BindGroup,
    frame_buffer: wgpu::Buffer,
    view_buffer: wgpu::Buffer,
    view_capacity: usize,
    view_stride: u64,
    pub(crate) view_group: wgpu::BindGroup,
    pub(crate) dummy: Target,
    pub(crate) texture: TexturePipelines,
    pub(crate) stencil: Option<StencilPipelines>,
    resolve: wgpu::RenderPipeline,
    pub(crate) draws: Vec<DrawInstance>,
    targets: Option<Targets>,
}

/// A storage buffer of `bytes`, at least `min` long (bindings may not be
/// empty).
fn storage(device: &wgpu::Device, label: &str, bytes: &[u8], min: usize) -> wgpu::Buffer {
    let mut contents = bytes.to_vec();
    contents.resize(contents.len().max(min), 0);
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: &contents,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
    })
}

fn colour_target(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, w: u32, h: u32) -> Target {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("raster colour"),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: COLOUR_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("raster colour"),
        layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::TextureView(&view),
        }],
    });
    Target {
        _texture: texture,
        view,
        group,
    }
}

fn depth_view(
    device: &wgpu::Device,
    format: wgpu::TextureFormat,
    w: u32,
    h: u32,
) -> wgpu::TextureView {
    device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("raster depth"),
            size: wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
        .create_view(&Default::default())
}

impl RasterRenderer {
    /// Uploads `scene` (the arrays the tracers read) and builds the
    /// pipelines; `adapter` names the device in errors.
    pub fn new(
        device: wgpu::Device,
        queue: wgpu::Queue,
        adapter: String,
        scene: &FlatScene,
    ) -> Result<RasterRenderer, RasterError> {
        let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let renderer = Self::build(device.clone(), queue, adapter, scene);
        let v = pollster::block_on(validation.pop());
        let o = pollster::block_on(oom.pop());
        match v.or(o) {
            Some(e) => Err(RasterError::Wgpu {
                during: "uploading the scene and building the pipelines",
                message: e.to_string(),
            }),
            None => Ok(renderer),
        }
    }

    fn build(
        device: wgpu::Device,
        queue: wgpu::Queue,
        adapter: String,
        scene: &FlatScene,
    ) -> RasterRenderer {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("raster"),
            source: wgpu::ShaderSource::Wgsl(crate::shader::source().into()),
        });
        let layouts = Layouts::new(&device);
        let frame_buffer = storage(
            &device,
            "raster frame",
            bytemuck::bytes_of(&Frame::default()),
            0,
        );
        let buffers = [
            storage(
                &device,
                "raster triangles",
                bytemuck::cast_slice(&scene.triangles),
                256,
            ),
            storage(
                &device,
                "raster normals",
                bytemuck::cast_slice(&scene.normals),
                256,
            ),
            storage(
                &device,
                "raster instances",
                bytemuck::cast_slice(&scene.instances),
                256,
            ),
            storage(
                &device,
                "raster links",
                bytemuck::cast_slice(&scene.links),
                256,
            ),
        ];
        let scene_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("raster scene"),
            layout: &layouts.scene,
            entries: &[
                (0, &frame_buffer),
                (3, &buffers[0]),
                (4, &buffers[1]),
                (5, &buffers[2]),
                (6, &buffers[3]),
            ]
            .map(|(binding, b)| wgpu::BindGroupEntry {
                binding,
                resource: b.as_entire_binding(),
            }),
        });
        let align = u64::from(device.limits().min_storage_buffer_offset_alignment);
        let view_stride = (size_of::<ViewRecord>() as u64).div_ceil(align) * align;
        let (view_buffer, view_group) = Self::view_buffer(&device, &layouts, view_stride, 1);
        let stencil = device
            .features()
            .contains(wgpu::Features::DEPTH32FLOAT_STENCIL8)
            .then(|| StencilPipelines::new(&device, &module, &layouts.pipeline));
        RasterRenderer {
            texture: TexturePipelines::new(&device, &module, &layouts.pipeline),
            stencil,
            resolve: crate::pipelines::resolve(&device, &module, &layouts.pipeline),
            dummy: colour_target(&device, &layouts.texture, 1, 1),
            draws: draw_list(scene),
            scene_group,
            frame_buffer,
            view_buffer,
            view_capacity: 1,
            view_stride,
            view_group,
            layouts,
            device,
            queue,
            adapter,
            targets: None,
        }
    }

    fn view_buffer(
        device: &wgpu::Device,
        layouts: &Layouts,
        stride: u64,
        count: usize,
    ) -> (wgpu::Buffer, wgpu::BindGroup) {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("raster views"),
            size: stride * count as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("raster views"),
            layout: &layouts.view,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(size_of::<ViewRecord>() as u64),
                }),
            }],
        });
        (buffer, group)
    }

    /// The dynamic offset of view `id` in the views' buffer.
    pub(crate) fn view_offset(&self, id: usize) -> u32 {
        (id as u64 * self.view_stride) as u32
    }

    fn write_views(&mut self, views: &[View]) {
        if views.len() > self.view_capacity {
            let capacity = views.len().next_power_of_two();
            (self.view_buffer, self.view_group) =
                Self::view_buffer(&self.device, &self.layouts, self.view_stride, capacity);
            self.view_capacity = capacity;
        }
        let mut bytes = vec![0u8; self.view_stride as usize * views.len()];
        for (i, v) in views.iter().enumerate() {
            let record = ViewRecord {
                clip_from_world: v.clip_from_world.as_mat4().to_cols_array(),
                eye: v.camera.eye.as_vec3().to_array(),
                _pad: 0.0,
            };
            let at = i * self.view_stride as usize;
            bytes[at..at + size_of::<ViewRecord>()].copy_from_slice(bytemuck::bytes_of(&record));
        }
        self.queue.write_buffer(&self.view_buffer, 0, &bytes);
    }

    fn targets(&mut self, width: u32, height: u32, method: Method) -> &mut Targets {
        if self
            .targets
            .as_ref()
            .is_none_or(|t| (t.width, t.height) != (width, height))
        {
            let output = self.device.create_texture(&wgpu::TextureDescriptor {
                label: Some("raster output"),
                size: wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: OUTPUT_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            });
            let padded_row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
                * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
            self.targets = Some(Targets {
                width,
                height,
                colour: colour_target(&self.device, &self.layouts.texture, width, height),
                depth: depth_view(&self.device, DEPTH_FORMAT, width, height),
                depth_stencil: None,
                output_view: output.create_view(&Default::default()),
                output,
                readback: self.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("raster readback"),
                    size: u64::from(padded_row) * u64::from(height),
                    usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                }),
                padded_row,
                pool: Vec::new(),
            });
        }
        let device = self.device.clone();
        let t = self.targets.as_mut().expect("just made");
        if method == Method::Stencil && t.depth_stencil.is_none() {
            t.depth_stencil = Some(depth_view(&device, DEPTH_STENCIL_FORMAT, width, height));
        }
        t
    }

    /// Makes the render-texture slots `views` use.
    fn fill_pool(&mut self, views: &[View]) {
        let layout = self.layouts.texture.clone();
        let device = self.device.clone();
        let t = self.targets.as_mut().expect("targets exist");
        for v in views.iter().skip(1) {
            let level = v.level as usize - 1;
            if t.pool.len() <= level {
                t.pool.resize_with(level + 1, Vec::new);
            }
            while t.pool[level].len() <= v.slot {
                t.pool[level].push(colour_target(&device, &layout, t.width, t.height));
            }
        }
    }

    /// The bytes of the render targets a frame with `views` uses.
    fn target_bytes(&self, views: &[View], method: Method) -> u64 {
        let Some(t) = &self.targets else { return 0 };
        let pixels = u64::from(t.width) * u64::from(t.height);
        let slots = match method {
            Method::Texture => {
                let mut slots = std::collections::HashSet::new();
                for v in views.iter().skip(1) {
                    slots.insert((v.level, v.slot));
                }
                slots.len() as u64
            }
            Method::Stencil => 0,
        };
        // Colour (half floats) + depth (4, or 4 + 1 stencil) + output (4).
        let depth = if method == Method::Stencil { 5 } else { 4 };
        pixels * (8 + depth + 4 + slots * 8)
    }

    /// Renders `frame` of `scene` (the scene this renderer was made with).
    pub fn render(
        &mut self,
        scene: &FlatScene,
        frame: &Frame,
        options: RasterOptions,
    ) -> Result<RasterOutput, RasterError> {
        let start = Instant::now();
        if options.method == Method::Stencil {
            if self.stencil.is_none() {
                return Err(RasterError::NoFloatStencil {
                    adapter: self.adapter.clone(),
                });
            }
            if frame.max_hops > MAX_STENCIL_HOPS {
                return Err(RasterError::TooDeep {
                    asked: frame.max_hops,
                    max: MAX_STENCIL_HOPS,
                });
            }
        }
        let plan_options = PlanOptions {
            max_hops: frame.max_hops,
            oblique: options.oblique,
        };
        let views = plan(scene, frame, &self.draws, plan_options)?;
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        self.queue
            .write_buffer(&self.frame_buffer, 0, bytemuck::bytes_of(frame));
        self.write_views(&views);
        self.targets(frame.width, frame.height, options.method);
        if options.method == Method::Texture {
            self.fill_pool(&views);
        }
        let mut encoder = self.device.create_command_encoder(&Default::default());
        let targets = self.targets.as_ref().expect("targets exist");
        match options.method {
            Method::Texture => crate::texture::encode(self, targets, &mut encoder, &views, frame),
            Method::Stencil => crate::stencil::encode(self, targets, &mut encoder, &views, frame),
        }
        self.encode_resolve(targets, &mut encoder);
        let submission = self.queue.submit([encoder.finish()]);
        let v = pollster::block_on(validation.pop());
        let o = pollster::block_on(oom.pop());
        if let Some(e) = v.or(o) {
            return Err(RasterError::Wgpu {
                during: "drawing the frame",
                message: e.to_string(),
            });
        }
        let image = self.read(submission)?;
        Ok(RasterOutput {
            image,
            views: views.len(),
            target_bytes: self.target_bytes(&views, options.method),
            wall_ms: start.elapsed().as_secs_f64() * 1e3,
        })
    }

    /// Group 0 (the scene) and group 2 (a placeholder texture) for a pass.
    pub(crate) fn bind_common(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_bind_group(0, &self.scene_group, &[]);
        pass.set_bind_group(2, &self.dummy.group, &[]);
    }

    fn encode_resolve(&self, t: &Targets, encoder: &mut wgpu::CommandEncoder) {
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("raster resolve"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &t.output_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.resolve);
            pass.set_bind_group(0, &self.scene_group, &[]);
            pass.set_bind_group(1, &self.view_group, &[0]);
            pass.set_bind_group(2, &t.colour.group, &[]);
            pass.draw(0..3, 0..1);
        }
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &t.output,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &t.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(t.padded_row),
                    rows_per_image: Some(t.height),
                },
            },
            wgpu::Extent3d {
                width: t.width,
                height: t.height,
                depth_or_array_layers: 1,
            },
        );
    }

    fn read(&self, submission: wgpu::SubmissionIndex) -> Result<RgbaImage, RasterError> {
        let t = self.targets.as_ref().expect("targets exist");
        let (tx, rx) = std::sync::mpsc::channel();
        t.readback.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        let polled = self.device.poll(wgpu::PollType::Wait {
            submission_index: Some(submission),
            timeout: Some(TIMEOUT),
        });
        let failed = |message: String| RasterError::Wgpu {
            during: "reading the image back",
            message,
        };
        match polled {
            Ok(_) => {}
            Err(wgpu::PollError::Timeout) => {
                return Err(RasterError::Timeout {
                    seconds: TIMEOUT.as_secs_f64(),
                });
            }
            Err(e) => return Err(failed(e.to_string())),
        }
        match rx.try_recv() {
            Ok(Ok(())) => {}
            Ok(Err(e)) => return Err(failed(e.to_string())),
            Err(_) => return Err(failed("the map callback never ran".into())),
        }
        let row = t.width as usize * 4;
        let mut pixels = Vec::with_capacity(row * t.height as usize);
        {
            let bytes = t
                .readback
                .get_mapped_range(..)
                .map_err(|e| failed(e.to_string()))?;
            for y in 0..t.height as usize {
                let at = y * t.padded_row as usize;
                pixels.extend_from_slice(&bytes[at..at + row]);
            }
        }
        t.readback.unmap();
        Ok(RgbaImage::from_raw(t.width, t.height, pixels).expect("rows cover the image"))
    }
}
