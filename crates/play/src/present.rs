//! One window frame: the tracer (`frames`) traces the camera's frame at
//! the current scale, the blit puts it on the surface image, the HUD goes over that
//! image only, and the image is presented. [`Frames`] holds what one frame
//! leaves the next.

use accel::layout::Frame;
use gpu::wgpu;
use trace::RenderSettings;
use world::{Camera, World};

use super::dynres::{self, DynamicScale};
use super::gfx::Gfx;
use super::hud::{Controls, Figures, Target};
use super::options::Resolution;
use super::progressive::{Progressive, WindowFrame};
use super::stats::FrameStats;
use super::switch::{self, Switch};
use super::{gun, hops};

/// Frames between the HUD's hop probes (a probe follows its rays on the CPU).
const PROBE_EVERY: u32 = 4;

/// What the window's frames carry from one to the next: the traced
/// scale, how far the still image has refined, the HUD's hop probe, the
/// frame last drawn and whether the renderers must be made anew.
pub struct Frames {
    resolution: Resolution,
    dynamic: Option<DynamicScale>,
    progressive: Progressive,
    /// The HUD's hops histogram, probed every few frames.
    hops: hops::Histogram,
    /// The frame last drawn (a raster screenshot draws it again).
    shown: Option<Frame>,
    /// A reloaded world: the renderers must be built anew.
    stale: bool,
}

/// What one frame shows and may change, lent by the app for the frame.
pub struct Scene<'a> {
    pub world: &'a mut World,
    pub camera: &'a Camera,
    /// The controller's mode, for the HUD.
    pub mode: &'static str,
    pub controls: &'a mut Controls,
    pub switch: &'a mut Switch,
    pub stats: &'a FrameStats,
}

impl Frames {
    /// Frames at `resolution` (`--scale`, `--target-ms`), refining to
    /// `max_samples` samples a pixel.
    pub fn new(resolution: Resolution, max_samples: u32) -> Frames {
        let dynamic = match resolution {
            Resolution::Dynamic(target) => Some(DynamicScale::new(target)),
            Resolution::Fixed(_) => None,
        };
        Frames {
            resolution,
            dynamic,
            progressive: Progressive::new(max_samples),
            hops: hops::Histogram::default(),
            shown: None,
            stale: false,
        }
    }

    /// The fraction of each window side traced for the next frame.
    pub fn scale(&self) -> f64 {
        match (&self.dynamic, self.resolution) {
            (Some(control), _) => control.scale(),
            (None, Resolution::Fixed(s)) => s,
            (None, Resolution::Dynamic(_)) => 1.0,
        }
    }

    /// The last frame took `interval` seconds, redraw to redraw: dynamic
    /// resolution measures it, unless it traced nothing.
    pub fn measured(&mut self, interval: Option<f64>) {
        if let (Some(control), Some(seconds)) = (self.dynamic.as_mut(), interval)
            && self.progressive.traced()
        {
            // The whole interval: the frame time the scale must bring down.
            // A converged frame traces nothing and is not measured
            // (`progressive`).
            control.record(seconds * 1e3);
        }
    }

    /// A new world: the next frame builds the renderers anew.
    pub fn world_replaced(&mut self) {
        self.stale = true;
    }

    /// Samples a pixel in the image shown and the count it refines to,
    /// while the ray tracer draws.
    pub fn spp(&self, switch: &Switch) -> Option<(u32, u32)> {
        switch.ray_traced().then(|| self.progressive.spp())
    }

    /// Saves the frame last drawn (without the HUD), drawn again where a
    /// raster renderer drew it, at the window's size.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn save_shown(
        &self,
        gfx: &mut Gfx,
        world: &World,
        switch: &Switch,
        path: &std::path::Path,
    ) -> anyhow::Result<(u32, u32)> {
        let image = switch::shown_image(gfx, world, switch.kind(), self.shown.as_ref())?;
        crate::screenshot::save(image, path, gfx.window_size())
    }

    /// A page has no files to save a screenshot to.
    #[cfg(target_arch = "wasm32")]
    pub fn save_shown(
        &self,
        _: &mut Gfx,
        _: &World,
        _: &Switch,
        path: &std::path::Path,
    ) -> anyhow::Result<(u32, u32)> {
        anyhow::bail!(
            "cannot save {}: a page has no files to save screenshots to",
            path.display()
        )
    }

    /// Renders the camera's frame and presents it; false when nothing was
    /// presented (minimised, surface not ready).
    pub fn present(&mut self, gfx: &mut Gfx, mut scene: Scene) -> anyhow::Result<bool> {
        if let Some(reason) = gfx.ctx.lost() {
            anyhow::bail!("the GPU device was lost ({reason}); restart raygate play");
        }
        if gfx.minimised {
            return Ok(false);
        }
        let scale = self.scale();
        let Some((texture, suboptimal)) = acquire(gfx, scale)? else {
            return Ok(false);
        };
        let window = gfx.window_size();
        let traced_size = dynres::traced_size(window, scale);
        let settings = self.settings(gfx, &scene, traced_size);
        let frame = scene.world.frame(scene.camera, &settings)?;
        let mut encoder = gfx
            .ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        let sizes = (traced_size, window);
        let renderer_line = self.draw(gfx, &mut scene, &frame, sizes, &mut encoder)?;
        self.shown = Some(frame);
        let view = texture
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        gfx.blit.encode(&mut encoder, &view);
        let figures = Figures {
            traced: traced_size,
            scale,
            target_ms: self.dynamic.as_ref().map(|d| d.target_ms()),
            renderer: renderer_line,
            tracer: gfx.tracer_line.clone(),
            hops: self.hops.clone(),
            rasterised: matches!(scene.switch.kind(), raster::RendererKind::Raster(_)),
            mode: scene.mode.to_owned(),
            // The crosshair's question costs a ray query: asked only while
            // the HUD that shows the answer is up.
            aim: gfx
                .hud
                .visible
                .then(|| gun::aim(scene.world, scene.camera, scene.controls.max_hops))
                .flatten(),
            spp: self.spp(scene.switch),
            ..scene.stats.figures.clone()
        };
        draw_hud(gfx, &mut scene, (&mut encoder, &view, window), &figures);
        gfx.ctx.queue.submit([encoder.finish()]);
        gfx.tracer.after_submit();
        gfx.window.pre_present_notify();
        gfx.ctx.queue.present(texture);
        if suboptimal {
            gfx.surface.configure(&gfx.ctx.device, &gfx.config);
        }
        let errors = gfx.ctx.take_uncaptured_errors();
        if !errors.is_empty() {
            anyhow::bail!("GPU error: {}", errors.join("; "));
        }
        Ok(true)
    }

    /// The next frame's settings at `(width, height)` traced pixels.
    fn settings(&self, gfx: &Gfx, scene: &Scene, (width, height): (u32, u32)) -> RenderSettings {
        let traced = scene.switch.ray_traced();
        RenderSettings {
            width,
            height,
            max_hops: scene.controls.rendered_hops(),
            // The set the tracer refines through, a sample a frame (one
            // where the sums would not fit the device); a raster renderer
            // reads the count as MSAA and draws one.
            samples_per_pixel: match traced && gfx.tracer.can_accumulate(width, height) {
                true => self.progressive.cap(),
                false => 1,
            },
            ..RenderSettings::default()
        }
    }

    /// Brings the renderers up to date with the world, draws `frame` (of
    /// `traced_size` pixels) with the chosen one and blits it for a
    /// `window`-sized surface; returns the line naming what drew.
    fn draw(
        &mut self,
        gfx: &mut Gfx,
        scene: &mut Scene,
        frame: &Frame,
        (traced_size, window): ((u32, u32), (u32, u32)),
        encoder: &mut wgpu::CommandEncoder,
    ) -> anyhow::Result<String> {
        let world = &mut *scene.world;
        let dirty = world.take_dirty();
        let fresh = std::mem::take(&mut self.stale);
        switch::prepare(gfx, world, dirty, fresh, traced_size)?;
        let kind = scene.switch.kind();
        let sample = self.progressive.window_frame(WindowFrame {
            renderer: kind,
            frame,
            output: gfx.tracer.output_generation(),
            dirty,
            fresh,
        });
        if scene.stats.presented.is_multiple_of(PROBE_EVERY) {
            self.hops = hops::probe(world.flat(), frame);
        }
        let renderers = switch::Renderers {
            tracer: &mut gfx.tracer,
            raster: &mut gfx.raster,
            visibility: &mut gfx.visibility,
            ctx: &gfx.ctx,
        };
        let (source, renderer_line) =
            switch::draw(renderers, world, (kind, sample), frame, encoder)?;
        gfx.blit
            .refresh(&gfx.ctx.device, &gfx.ctx.queue, source, window, fresh);
        scene.switch.drew(&renderer_line);
        Ok(renderer_line)
    }
}

/// The HUD over the presented image, and the mapping swap its button
/// asks for (a live edit: the next frame uploads only the link arrays).
fn draw_hud(
    gfx: &mut Gfx,
    scene: &mut Scene,
    (encoder, view, size): (&mut wgpu::CommandEncoder, &wgpu::TextureView, (u32, u32)),
    figures: &Figures,
) {
    let target = Target {
        device: &gfx.ctx.device,
        queue: &gfx.ctx.queue,
        encoder,
        view,
        size,
    };
    gfx.hud.draw(&gfx.window, target, figures, scene.controls);
    if scene.controls.take_swap() {
        let message = match scene.world.swap_doorway_and_window() {
            Ok(n) => format!("{n} links swapped between doorway and window"),
            Err(e) => format!("cannot swap the mappings: {e}"),
        };
        gfx.hud.message(message);
    }
}

/// The surface's next image and whether it is suboptimal (present it, then
/// reconfigure); `None` where there is none to draw this time (the surface
/// was outdated and is reconfigured, or timed out or is occluded).
fn acquire(gfx: &mut Gfx, scale: f64) -> anyhow::Result<Option<(wgpu::SurfaceTexture, bool)>> {
    Ok(match gfx.surface.get_current_texture() {
        wgpu::CurrentSurfaceTexture::Success(t) => Some((t, false)),
        wgpu::CurrentSurfaceTexture::Suboptimal(t) => Some((t, true)),
        wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
            let size = gfx.window.inner_size();
            gfx.resize(size, scale)?;
            None
        }
        wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => None,
        wgpu::CurrentSurfaceTexture::Validation => {
            anyhow::bail!("the window surface reported a validation error");
        }
    })
}
