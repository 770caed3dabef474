//! One window frame: the kernel traces the camera's frame at the current
//! scale, the blit puts it on the surface image, the HUD goes over that
//! image only, and the image is presented.

use gpu::wgpu;
use trace::RenderSettings;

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
        let Some(gfx) = self.gfx.as_mut() else {
            return Ok(false);
        };
        if let Some(reason) = gfx.ctx.lost() {
            anyhow::bail!("the GPU device was lost ({reason}); restart raygate play");
        }
        if gfx.minimised {
            return Ok(false);
        }
        let (texture, suboptimal) = match gfx.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t) => (t, false),
            // Present this one, reconfigure once it is gone.
            wgpu::CurrentSurfaceTexture::Suboptimal(t) => (t, true),
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                let size = gfx.window.inner_size();
                gfx.resize(size, scale)?;
                return Ok(false);
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(false);
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                anyhow::bail!("the window surface reported a validation error");
            }
        };
        let window = gfx.window_size();
        let (width, height) = dynres::traced_size(window, scale);
        let traced = self.renderer == raster::RendererKind::RayTraced;
        let settings = RenderSettings {
            width,
            height,
            max_hops: if self.mapping { self.max_hops } else { 0 },
            // The set the kernel refines through, a sample a frame (one
            // where the sums would not fit the device); a raster renderer
            // reads the count as MSAA and draws one.
            samples_per_pixel: match traced && gfx.renderer.can_accumulate(width, height) {
                true => self.progressive.cap(),
                false => 1,
            },
            ..RenderSettings::default()
        };
        let frame = self.world.frame(&self.camera, &settings)?;
        let dirty = self.world.take_dirty();
        let fresh = std::mem::take(&mut self.renderer_stale);
        switch::prepare(gfx, &self.world, dirty, fresh, (width, height))?;
        let sample = self.progressive.window_frame(WindowFrame {
            renderer: self.renderer,
            frame: &frame,
            output: gfx.renderer.output_generation(),
            dirty,
            fresh,
        });
        self.shown = Some(frame);
        if self.stats.presented.is_multiple_of(PROBE_EVERY) {
            self.hops = hops::probe(self.world.flat(), &frame);
        }
        let mut encoder = gfx
            .ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        let renderers = switch::Renderers {
            kernel: &mut gfx.renderer,
            raster: &mut gfx.raster,
            ctx: &gfx.ctx,
        };
        let (source, renderer_line) = switch::draw(
            renderers,
            &self.world,
            (self.renderer, sample),
            &frame,
            &mut encoder,
        )?;
        gfx.blit
            .refresh(&gfx.ctx.device, &gfx.ctx.queue, source, window, fresh);
        if self.drawn != Some(self.renderer) {
            // Scripts and their tests read which renderer drew from when.
            eprintln!("raygate play: drawn by {renderer_line}");
            self.drawn = Some(self.renderer);
        }
        let view = texture
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        gfx.blit.encode(&mut encoder, &view);
        let figures = Figures {
            traced: (width, height),
            scale,
            target_ms: self.dynamic.as_ref().map(|d| d.target_ms()),
            renderer: renderer_line,
            hops: self.hops.clone(),
            rasterised: self.renderer != raster::RendererKind::RayTraced,
            mode: self.controller.describe().to_owned(),
            spp: traced.then(|| self.progressive.spp()),
            ..self.stats.figures.clone()
        };
        let mut controls = Controls {
            max_hops: &mut self.max_hops,
            mapping: &mut self.mapping,
            swap_mapping: &mut self.swap_mapping,
            hop_range: 0..=trace::limits::MAX_HOPS.min(64),
        };
        let target = Target {
            device: &gfx.ctx.device,
            queue: &gfx.ctx.queue,
            encoder: &mut encoder,
            view: &view,
            size: window,
        };
        gfx.hud.draw(&gfx.window, target, &figures, &mut controls);
        if std::mem::take(&mut self.swap_mapping) {
            // A live edit: the next frame uploads only the link arrays.
            let message = match self.world.swap_doorway_and_window() {
                Ok(n) => format!("{n} links swapped between doorway and window"),
                Err(e) => format!("cannot swap the mappings: {e}"),
            };
            gfx.hud.message(message);
        }
        gfx.ctx.queue.submit([encoder.finish()]);
        gfx.renderer.after_submit();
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
}
