//! One window frame: the tracer (`frames`) traces the camera's frame at
//! the current scale, the blit puts it on the surface image, the HUD goes over that
//! image only, and the image is presented.

use gpu::wgpu;
use trace::RenderSettings;

use super::gfx::Gfx;
use super::hud::{Controls, Figures, Target};
use super::progressive::WindowFrame;
use super::{App, Resolution, dynres, hops, switch};

/// Frames between the HUD's hop probes (a probe follows its rays on the CPU).
const PROBE_EVERY: u32 = 4;

impl App {
    /// The fraction of each window side traced for the next frame.
    pub(super) fn scale(&self) -> f64 {
        match (&self.dynamic, self.opts.resolution) {
            (Some(control), _) => control.scale(),
            (None, Resolution::Fixed(s)) => s,
            (None, Resolution::Dynamic(_)) => 1.0,
        }
    }

    /// Renders the camera's frame and presents it; false when nothing was
    /// presented (no window, minimised, surface not ready).
    pub(super) fn render_and_present(&mut self) -> anyhow::Result<bool> {
        let scale = self.scale();
        // Taken out for the frame so that the frame's steps can borrow the
        // rest of the app beside it; put back whatever they return.
        let Some(mut gfx) = self.gfx.take() else {
            return Ok(false);
        };
        let presented = self.present(&mut gfx, scale);
        self.gfx = Some(gfx);
        presented
    }

    fn present(&mut self, gfx: &mut Gfx, scale: f64) -> anyhow::Result<bool> {
        if let Some(reason) = gfx.ctx.lost() {
            anyhow::bail!("the GPU device was lost ({reason}); restart raygate play");
        }
        if gfx.minimised {
            return Ok(false);
        }
        let Some((texture, suboptimal)) = acquire(gfx, scale)? else {
            return Ok(false);
        };
        let window = gfx.window_size();
        let traced_size = dynres::traced_size(window, scale);
        let settings = self.settings(gfx, traced_size);
        let frame = self.world.frame(&self.camera, &settings)?;
        let mut encoder = gfx
            .ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        let sizes = (traced_size, window);
        let renderer_line = self.draw(gfx, &frame, sizes, &mut encoder)?;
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
            rasterised: matches!(self.renderer, raster::RendererKind::Raster(_)),
            mode: self.controller.describe().to_owned(),
            // The crosshair's question costs a ray query: asked only while
            // the HUD that shows the answer is up.
            aim: gfx
                .hud
                .visible
                .then(|| super::gun::aim(&self.world, &self.camera, self.max_hops))
                .flatten(),
            spp: (self.renderer == raster::RendererKind::RayTraced).then(|| self.progressive.spp()),
            ..self.stats.figures.clone()
        };
        self.draw_hud(gfx, (&mut encoder, &view, window), &figures);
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
    fn settings(&self, gfx: &Gfx, (width, height): (u32, u32)) -> RenderSettings {
        let traced = self.renderer == raster::RendererKind::RayTraced;
        RenderSettings {
            width,
            height,
            max_hops: if self.mapping { self.max_hops } else { 0 },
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
        frame: &accel::layout::Frame,
        (traced_size, window): ((u32, u32), (u32, u32)),
        encoder: &mut wgpu::CommandEncoder,
    ) -> anyhow::Result<String> {
        let dirty = self.world.take_dirty();
        let fresh = std::mem::take(&mut self.renderer_stale);
        switch::prepare(gfx, &self.world, dirty, fresh, traced_size)?;
        let sample = self.progressive.window_frame(WindowFrame {
            renderer: self.renderer,
            frame,
            output: gfx.tracer.output_generation(),
            dirty,
            fresh,
        });
        if self.stats.presented.is_multiple_of(PROBE_EVERY) {
            self.hops = hops::probe(self.world.flat(), frame);
        }
        let renderers = switch::Renderers {
            tracer: &mut gfx.tracer,
            raster: &mut gfx.raster,
            visibility: &mut gfx.visibility,
            ctx: &gfx.ctx,
        };
        let (source, renderer_line) = switch::draw(
            renderers,
            &self.world,
            (self.renderer, sample),
            frame,
            encoder,
        )?;
        gfx.blit
            .refresh(&gfx.ctx.device, &gfx.ctx.queue, source, window, fresh);
        if self.drawn != Some(self.renderer) {
            // Scripts and their tests read which renderer drew from when.
            eprintln!("raygate play: drawn by {renderer_line}");
            self.drawn = Some(self.renderer);
        }
        Ok(renderer_line)
    }

    /// The HUD over the presented image, and the mapping swap its button
    /// asks for (a live edit: the next frame uploads only the link arrays).
    fn draw_hud(
        &mut self,
        gfx: &mut Gfx,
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
        let mut controls = Controls {
            max_hops: &mut self.max_hops,
            mapping: &mut self.mapping,
            swap_mapping: &mut self.swap_mapping,
            hop_range: 0..=trace::limits::MAX_HOPS.min(64),
        };
        gfx.hud.draw(&gfx.window, target, figures, &mut controls);
        if std::mem::take(&mut self.swap_mapping) {
            let message = match self.world.swap_doorway_and_window() {
                Ok(n) => format!("{n} links swapped between doorway and window"),
                Err(e) => format!("cannot swap the mappings: {e}"),
            };
            gfx.hud.message(message);
        }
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
