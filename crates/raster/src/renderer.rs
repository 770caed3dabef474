//! The raster renderer's GPU resources and one frame's submission: the
//! scene's buffers (the kernel's own arrays, bound as layout.wgsl binds
//! them), the views' buffer, the render targets, the resolve to 8 bits and
//! the readback.

use std::time::Duration;

use web_time::Instant;

use accel::FlatScene;
use accel::layout::Frame;
use image::RgbaImage;

use crate::device::RasterDevice;
use crate::layouts::Layouts;
use crate::meshes::{DrawInstance, draw_list};
use crate::pass::{FrameDraw, PassInputs};
use crate::pipelines::{Builder, Pipelines};
use crate::plan::{PlanOptions, View, plan};
use crate::scene::{scene_bind_group, storage};
use crate::targets::{Target, Targets, check_target_bytes, colour_target};
use crate::view_buffer::ViewBuffer;
use crate::{Method, RasterError, RasterOptions};

/// How long a frame may take before it counts as hung.
const TIMEOUT: Duration = Duration::from_secs(60);

/// The sample counts the raster renderers draw with (MSAA); every WebGPU
/// device has these.
pub const SAMPLE_COUNTS: [u32; 2] = [1, 4];

/// The deepest the stencil method goes: its 8-bit stencil holds the level.
pub const MAX_STENCIL_HOPS: u32 = 254;

/// What a frame cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RasterStats {
    /// Views drawn (1 + portal views).
    pub views: usize,
    /// Bytes of the render targets this frame needed: the colour, depth and
    /// output targets, plus one texture per render-texture slot.
    pub target_bytes: u64,
}

/// One frame's image and what it cost.
#[derive(Debug)]
pub struct RasterOutput {
    pub image: RgbaImage,
    pub views: usize,
    pub target_bytes: u64,
    pub wall_ms: f64,
    /// The frame's passes by GPU timestamps, where the device has them:
    /// timed as the kernel's dispatches are, without the readback.
    pub gpu_ms: Option<f64>,
}

pub struct RasterRenderer {
    pub(crate) device: wgpu::Device,
    pub(crate) queue: wgpu::Queue,
    /// The device's loss watch: a lost device is an error, not an image.
    pub(crate) loss: gpu::readback::DeviceLoss,
    timer: Option<crate::timing::FrameTimer>,
    adapter: String,
    pub(crate) layouts: Layouts,
    scene_group: wgpu::BindGroup,
    pub(crate) frame_buffer: wgpu::Buffer,
    views: ViewBuffer,
    dummy: Target,
    pub(crate) module: wgpu::ShaderModule,
    /// Pipelines per sample count, built on first use.
    pipelines: Vec<Pipelines>,
    resolve: wgpu::RenderPipeline,
    pub(crate) draws: Vec<DrawInstance>,
    targets: Option<Targets>,
    /// Counts the output textures made, so a window binds a new one only
    /// when it changes.
    output_generation: u64,
}

impl RasterRenderer {
    /// Uploads `scene` (the arrays the tracers read) and builds the
    /// pipelines; `adapter` names the device in errors.
    pub fn new(
        on: RasterDevice,
        adapter: String,
        scene: &FlatScene,
    ) -> Result<RasterRenderer, RasterError> {
        let RasterDevice {
            device,
            queue,
            loss,
        } = on;
        let scopes = gpu::scope::ErrorScopes::push(&device);
        let renderer = Self::build(device.clone(), queue, adapter, scene).map(|mut r| {
            r.loss = loss;
            r
        });
        match scopes.pop() {
            Some(e) => Err(RasterError::Wgpu {
                during: "uploading the scene and building the pipelines",
                message: e.to_string(),
            }),
            None => renderer,
        }
    }

    fn build(
        device: wgpu::Device,
        queue: wgpu::Queue,
        adapter: String,
        scene: &FlatScene,
    ) -> Result<RasterRenderer, RasterError> {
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
        let scene_group = scene_bind_group(&device, &queue, &layouts, &frame_buffer, scene)?;
        let views = ViewBuffer::new(&device, &layouts);
        Ok(RasterRenderer {
            // The caller's watch replaces this one (`new`).
            loss: gpu::readback::DeviceLoss::default(),
            timer: crate::timing::FrameTimer::new(&device, &queue),
            pipelines: vec![Pipelines::new(&Builder {
                device: &device,
                module: &module,
                layout: &layouts.pipeline,
                samples: 1,
            })],
            resolve: crate::pipelines::resolve(&device, &module, &layouts.pipeline),
            module,
            dummy: colour_target(&device, &layouts.texture, 1, 1),
            draws: draw_list(scene),
            scene_group,
            frame_buffer,
            views,
            layouts,
            device,
            queue,
            adapter,
            targets: None,
            output_generation: 0,
        })
    }

    /// What the passes of a frame bind and draw.
    pub(crate) fn pass_inputs(&self) -> PassInputs<'_> {
        PassInputs {
            scene: &self.scene_group,
            placeholder: &self.dummy.group,
            views: self.views.group(),
            view_stride: self.views.stride(),
            draws: &self.draws,
        }
    }

    pub(crate) fn write_views(&mut self, views: &[View]) {
        self.views
            .write(&self.device, &self.queue, &self.layouts, views);
    }

    /// Renders `frame` of `scene` (the scene this renderer was made with,
    /// or last given to [`RasterRenderer::update`]) and reads it back.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn render(
        &mut self,
        scene: &FlatScene,
        frame: &Frame,
        options: RasterOptions,
    ) -> Result<RasterOutput, RasterError> {
        let start = Instant::now();
        let (submission, stats) = self.submit(scene, frame, options, true)?;
        let t = self.targets.as_ref().expect("targets exist");
        let on = (&self.device, &self.loss);
        let image = crate::readback::read(on, t, submission.clone(), TIMEOUT)?;
        let gpu_ms = match &self.timer {
            Some(timer) => timer.read_ms(on, submission, TIMEOUT)?,
            None => None,
        };
        Ok(RasterOutput {
            image,
            views: stats.views,
            target_bytes: stats.target_bytes,
            wall_ms: start.elapsed().as_secs_f64() * 1e3,
            gpu_ms,
        })
    }

    /// Draws `frame` into [`RasterRenderer::output_view`] without reading
    /// it back: what a window presents (its blit, submitted after this on
    /// the same queue, sees the finished image).
    pub fn draw(
        &mut self,
        scene: &FlatScene,
        frame: &Frame,
        options: RasterOptions,
    ) -> Result<RasterStats, RasterError> {
        self.submit(scene, frame, options, false)
            .map(|(_, stats)| stats)
    }

    /// The last frame's 8-bit image (`rgba8unorm`, sampleable), once a frame
    /// has been drawn.
    pub fn output_view(&self) -> Option<&wgpu::TextureView> {
        self.targets.as_ref().map(|t| &t.output_view)
    }

    /// Changes whenever [`Self::output_view`] names a new texture.
    pub fn output_generation(&self) -> u64 {
        self.output_generation
    }

    /// Takes the scene's new instances and links (a moved instance, a
    /// relink): the scene buffers are uploaded again and the draw list
    /// rebuilt.
    pub fn update(&mut self, scene: &FlatScene) -> Result<(), RasterError> {
        self.scene_group = scene_bind_group(
            &self.device,
            &self.queue,
            &self.layouts,
            &self.frame_buffer,
            scene,
        )?;
        self.draws = draw_list(scene);
        Ok(())
    }

    fn check(&self, frame: &Frame, options: RasterOptions) -> Result<(), RasterError> {
        if !SAMPLE_COUNTS.contains(&options.samples) {
            return Err(RasterError::Samples {
                asked: options.samples,
            });
        }
        if options.method == Method::Stencil {
            if !self
                .device
                .features()
                .contains(wgpu::Features::DEPTH32FLOAT_STENCIL8)
            {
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
        Ok(())
    }

    fn submit(
        &mut self,
        scene: &FlatScene,
        frame: &Frame,
        options: RasterOptions,
        copy: bool,
    ) -> Result<(wgpu::SubmissionIndex, RasterStats), RasterError> {
        self.check(frame, options)?;
        let plan_options = PlanOptions {
            max_hops: frame.max_hops,
            oblique: options.oblique,
        };
        let views = plan(scene, frame, &self.draws, plan_options)?;
        let target_bytes = check_target_bytes((frame.width, frame.height), &views, options)?;
        let scopes = gpu::scope::ErrorScopes::push(&self.device);
        self.queue
            .write_buffer(&self.frame_buffer, 0, bytemuck::bytes_of(frame));
        self.write_views(&views);
        self.prepare_targets(frame, options, &views);
        self.prepare_pipelines(options.samples);
        let targets = self.targets.as_ref().expect("just prepared");
        let pipelines = self
            .pipelines
            .iter()
            .find(|p| p.samples == options.samples)
            .expect("just prepared");
        let mut encoder = self.device.create_command_encoder(&Default::default());
        let timer = self.timer.as_ref().filter(|_| copy);
        if let Some(timer) = timer {
            timer.mark(&mut encoder, &targets.output_view, 0);
        }
        let draw = FrameDraw {
            inputs: self.pass_inputs(),
            targets,
            views: &views,
            frame,
        };
        match (options.method, &pipelines.stencil) {
            (Method::Texture, _) => crate::texture::encode(&draw, &pipelines.texture, &mut encoder),
            (Method::Stencil, Some(p)) => crate::stencil::encode(&draw, p, &mut encoder),
            (Method::Stencil, None) => unreachable!("checked: the device has the stencil format"),
        }
        self.encode_resolve(targets, &mut encoder);
        if let Some(timer) = timer {
            timer.mark(&mut encoder, &targets.output_view, 1);
            timer.resolve(&mut encoder);
        }
        if copy {
            crate::readback::encode_copy(targets, &mut encoder);
        }
        let submission = self.queue.submit([encoder.finish()]);
        if let Some(e) = scopes.pop() {
            return Err(RasterError::Wgpu {
                during: "drawing the frame",
                message: e.to_string(),
            });
        }
        let stats = RasterStats {
            views: views.len(),
            target_bytes,
        };
        Ok((submission, stats))
    }

    /// Render targets of the frame's size (new ones only when it changed),
    /// with what `views` and `options` need of them.
    fn prepare_targets(&mut self, frame: &Frame, options: RasterOptions, views: &[View]) {
        let (w, h) = (frame.width, frame.height);
        if self
            .targets
            .as_ref()
            .is_none_or(|t| (t.width, t.height) != (w, h))
        {
            self.targets = Some(Targets::new(&self.device, &self.layouts.texture, w, h));
            self.output_generation += 1;
        }
        let targets = self.targets.as_mut().expect("just made");
        targets.prepare(&self.device, &self.layouts.texture, options, views);
    }

    /// Builds the pipelines for `samples` on its first use.
    fn prepare_pipelines(&mut self, samples: u32) {
        if !self.pipelines.iter().any(|p| p.samples == samples) {
            let p = Pipelines::new(&Builder {
                device: &self.device,
                module: &self.module,
                layout: &self.layouts.pipeline,
                samples,
            });
            self.pipelines.push(p);
        }
    }

    fn encode_resolve(&self, t: &Targets, encoder: &mut wgpu::CommandEncoder) {
        let clear = wgpu::LoadOp::Clear(wgpu::Color::BLACK);
        let mut pass =
            gpu::plain::colour_pass(encoder, "raster resolve", &t.output_view, clear, None);
        pass.set_pipeline(&self.resolve);
        pass.set_bind_group(0, &self.scene_group, &[]);
        pass.set_bind_group(1, self.views.group(), &[0]);
        pass.set_bind_group(2, &t.colour.group, &[]);
        pass.draw(0..3, 0..1);
    }
}
