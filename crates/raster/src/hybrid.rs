//! The hybrid renderer, as a game engine ships portals: the camera view is
//! rasterised into a visibility buffer (the nearest surface's instance and
//! triangle per pixel, `fs_visibility`), then the kernel shades every pixel
//! from it (`HYBRID` in wgsl/hybrid.wgsl): it intersects the pixel's
//! primary ray with that one triangle, which gives the traced hit exactly,
//! and continues the very hop loop the tracer runs from there, so ordinary
//! surfaces are shaded as hits are (shadow rays included) and portals and
//! mirrors are traced onwards. Only the first visible surface is
//! rasterised; everything after it is traced, and the image is the
//! tracer's.

use web_time::Instant;

use accel::FlatScene;
use accel::layout::{Frame, NO_INSTANCE};
use gpu::bindings::VISIBILITY_FORMAT;

use crate::RasterError;
use crate::pipelines::{Blend, DEPTH_FORMAT, Depth, Spec, build};
use crate::plan::{View, near_distance, root_view};
use crate::proxy::{Proxies, near_reach, proxy_box};
use crate::renderer::RasterRenderer;
use crate::timing::FrameTimer;
use crate::view::{Rect, screen_rect};

/// The kernel on the tracer's device, and the raster pass that feeds it.
pub struct HybridRenderer {
    tracer: gpu::Renderer,
    raster: RasterRenderer,
    pass: VisibilityPass,
    /// The last frame's raster pass by GPU timestamps.
    visibility_gpu_ms: Option<f64>,
}

/// The raster pass of a hybrid frame: the camera view's nearest surfaces
/// into a visibility buffer that a kernel renderer binds. A window keeps
/// one beside its own kernel and raster renderers.
pub struct VisibilityPass {
    pipeline: wgpu::RenderPipeline,
    proxies: Proxies,
    /// Meshes the last frame drew as their boxes.
    proxied: usize,
    targets: Option<VisibilityTargets>,
    /// Timestamps around the pass, where the device has them, and the
    /// submission that last wrote them.
    timer: Option<FrameTimer>,
    submitted: Option<wgpu::SubmissionIndex>,
}

/// The visibility buffer and its depth, at the frame's size.
struct VisibilityTargets {
    size: (u32, u32),
    ids: wgpu::TextureView,
    depth: wgpu::TextureView,
}

/// One hybrid frame: the kernel's output and the whole frame's wall time,
/// raster pass included. Its ray counter counts traced rays only (not the
/// rasterised first hits), and its `gpu_ms` times the frame's passes, the
/// raster pass and the kernel's (the raster pass alone:
/// [`HybridRenderer::visibility_gpu_ms`]); the kernel's poison clear is
/// timed apart, as `rt`'s is.
pub type HybridOutput = gpu::RenderOutput;

impl HybridRenderer {
    /// Uploads `scene` for the kernel (built for `options`; the hybrid
    /// switch is added) and for the raster pass, on `ctx`'s device.
    pub fn new(
        ctx: &gpu::GpuContext,
        scene: &FlatScene,
        options: gpu::KernelOptions,
        width: u32,
        height: u32,
    ) -> Result<HybridRenderer, RasterError> {
        let tracer = gpu::Renderer::new(ctx, scene, options, width, height)?;
        let raster = RasterRenderer::new(
            crate::RasterDevice::shared(ctx),
            ctx.adapter_description(),
            scene,
        )?;
        let pass = VisibilityPass::new(&raster);
        Ok(HybridRenderer {
            tracer,
            raster,
            pass,
            visibility_gpu_ms: None,
        })
    }

    /// The kernel's renderer (its options and pass timings).
    pub fn tracer(&self) -> &gpu::Renderer {
        &self.tracer
    }

    /// How many meshes the last frame drew as their boxes, their pixels
    /// traced (`crate::proxy`).
    pub fn proxied(&self) -> usize {
        self.pass.proxied
    }

    /// The last frame's raster pass by GPU timestamps, where the device has
    /// them (included in its `gpu_ms`).
    pub fn visibility_gpu_ms(&self) -> Option<f64> {
        self.visibility_gpu_ms
    }

    /// Renders `frame` and reads it back. Any GPU failure is an error and
    /// no image comes back (the kernel's frame checks cover the raster
    /// pass too: it runs on the same queue, before the kernel's passes).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn render(&mut self, frame: &Frame) -> Result<HybridOutput, RasterError> {
        let start = Instant::now();
        self.pass.draw(&mut self.raster, &mut self.tracer, frame)?;
        let mut out = self.tracer.render(frame)?;
        // Read after the kernel's frame, which waited for the raster pass
        // on the same queue, so the timestamps cost no wait of their own.
        self.visibility_gpu_ms = self.pass.read_gpu_ms(&self.raster)?;
        out.gpu_ms = out
            .gpu_ms
            .zip(self.visibility_gpu_ms)
            .map(|(kernel, raster)| kernel + raster);
        out.wall_ms = start.elapsed().as_secs_f64() * 1e3;
        Ok(out)
    }

    /// Takes the scene's changes (`dirty`: what the kernel re-uploads),
    /// for both passes.
    pub fn update(&mut self, scene: &FlatScene, dirty: accel::Dirty) -> Result<(), RasterError> {
        self.tracer.update(scene, dirty)?;
        self.raster.update(scene)
    }
}

impl VisibilityPass {
    /// The pass for `raster`'s scene and shader (`vs_mesh`, `fs_visibility`).
    pub fn new(raster: &RasterRenderer) -> VisibilityPass {
        VisibilityPass {
            pipeline: visibility_pipeline(raster),
            proxies: Proxies::new(raster),
            proxied: 0,
            targets: None,
            timer: FrameTimer::new(&raster.device, &raster.queue),
            submitted: None,
        }
    }

    /// The last drawn pass's GPU time, where the device has timestamps,
    /// once its submission is done (waits for it otherwise).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn read_gpu_ms(&mut self, raster: &RasterRenderer) -> Result<Option<f64>, RasterError> {
        match (&self.timer, self.submitted.take()) {
            (Some(timer), Some(submission)) => timer.read_ms(
                (&raster.device, &raster.loss),
                submission,
                std::time::Duration::from_secs(60),
            ),
            _ => Ok(None),
        }
    }

    /// Rasterises `frame`'s camera view with `raster`'s scene into the
    /// visibility buffer and binds it to `kernel` (on the same queue), so
    /// that the kernel's next frame of `frame` starts from it.
    pub fn draw(
        &mut self,
        raster: &mut RasterRenderer,
        kernel: &mut gpu::Renderer,
        frame: &Frame,
    ) -> Result<(), RasterError> {
        if frame.samples_per_pixel != 1 {
            return Err(RasterError::HybridSamples {
                asked: frame.samples_per_pixel,
            });
        }
        let size = (frame.width, frame.height);
        let device = raster.device.clone();
        let scopes = gpu::scope::ErrorScopes::push(&device);
        if self.targets.as_ref().is_none_or(|t| t.size != size) {
            self.targets = Some(VisibilityTargets::new(&device, size));
        }
        let targets = self.targets.as_ref().expect("just made");
        if kernel.visibility() != Some((&targets.ids, size)) {
            kernel.set_visibility(Some((targets.ids.clone(), size)));
        }
        let view = root_view(frame, &raster.draws);
        raster
            .queue
            .write_buffer(&raster.frame_buffer, 0, bytemuck::bytes_of(frame));
        raster.write_views(std::slice::from_ref(&view));
        let reach = near_reach(frame, near_distance(&raster.draws));
        let boxes: Vec<Option<[glam::DVec3; 2]>> = raster
            .draws
            .iter()
            .map(|d| proxy_box(d, &view, size, reach))
            .collect();
        let drawn: Vec<[glam::DVec3; 2]> = boxes.iter().flatten().copied().collect();
        self.proxies.write(raster, &drawn);
        self.proxied = drawn.len();
        let mut encoder = device.create_command_encoder(&Default::default());
        let meshes = Meshes {
            view: &view,
            proxied: &boxes,
        };
        encode(raster, self, meshes, &mut encoder);
        if let Some(timer) = &self.timer {
            timer.resolve(&mut encoder);
        }
        self.submitted = Some(raster.queue.submit([encoder.finish()]));
        match scopes.pop() {
            Some(e) => Err(RasterError::Wgpu {
                during: "rasterising the hybrid's visibility buffer",
                message: e.to_string(),
            }),
            None => Ok(()),
        }
    }
}

impl VisibilityTargets {
    fn new(device: &wgpu::Device, size: (u32, u32)) -> VisibilityTargets {
        let texture = |label, format, usage| {
            gpu::plain::texture_2d(device, label, size, format, usage, 1)
                .create_view(&Default::default())
        };
        use wgpu::TextureUsages as U;
        VisibilityTargets {
            size,
            ids: texture(
                "hybrid visibility",
                VISIBILITY_FORMAT,
                U::RENDER_ATTACHMENT | U::TEXTURE_BINDING,
            ),
            depth: texture("hybrid depth", DEPTH_FORMAT, U::RENDER_ATTACHMENT),
        }
    }
}

/// `vs_mesh` and `fs_visibility` with reversed depth: the nearest surface.
fn visibility_pipeline(r: &RasterRenderer) -> wgpu::RenderPipeline {
    let depth = Depth {
        format: DEPTH_FORMAT,
        compare: wgpu::CompareFunction::Greater,
        write: true,
        stencil: None,
    };
    let spec = Spec {
        samples: 1,
        label: "hybrid visibility",
        vertex: "vs_mesh",
        fragment: "fs_visibility",
        depth: Some(depth),
        blend: Blend::Replace,
        format: VISIBILITY_FORMAT,
    };
    build(&r.device, &r.module, &r.layouts.pipeline, spec)
}

/// What a frame's pass draws: the view, and which draws stand in as boxes.
struct Meshes<'a> {
    view: &'a View,
    proxied: &'a [Option<[glam::DVec3; 2]>],
}

/// Every surface the tracers can hit that can show in the view, portals
/// and mirrors alike (which kind a pixel's nearest surface is, the kernel
/// decides), dense meshes as their boxes.
fn encode(r: &RasterRenderer, p: &VisibilityPass, m: Meshes, encoder: &mut wgpu::CommandEncoder) {
    let t = p.targets.as_ref().expect("made before encoding");
    let none = f64::from(NO_INSTANCE);
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("hybrid visibility"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: &t.ids,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(wgpu::Color {
                    r: none,
                    g: none,
                    b: 0.0,
                    a: 0.0,
                }),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: &t.depth,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(0.0),
                store: wgpu::StoreOp::Discard,
            }),
            stencil_ops: None,
        }),
        timestamp_writes: p.timer.as_ref().map(FrameTimer::pass_writes),
        occlusion_query_set: None,
        multiview_mask: None,
    });
    let inputs = r.pass_inputs();
    inputs.bind_common(&mut pass);
    inputs.bind_view(&mut pass, 0);
    pass.set_pipeline(&p.pipeline);
    for (d, proxied) in r.draws.iter().zip(m.proxied) {
        let clip = &m.view.clip_from_world;
        if proxied.is_none() && screen_rect(clip, None, d.min, d.max, &Rect::FULL).is_some() {
            pass.draw(3 * d.first..3 * d.end, d.instance..d.instance + 1);
        }
    }
    p.proxies.draw(&mut pass);
}
