//! The window's GPU side: surface, device, the tracer's frames and blit,
//! created once the event loop resumes (`opening`) and reconfigured on
//! resize. The device serves the surface, blit and HUD whichever tracer
//! draws.

use std::sync::Arc;

use anyhow::Context as _;
use gpu::GpuContext;
use gpu::wgpu;
use winit::dpi::PhysicalSize;
use winit::window::{CursorGrabMode, Window};
use world::World;

use super::blit::{Blit, pick_format};
use super::dynres;
use super::frames::FrameSource;
use super::hud::Hud;

/// Fields drop in declaration order: GPU objects, then the surface, then
/// the device, the window last (drivers crash tearing down a swapchain
/// after its device or window).
pub struct Gfx {
    pub hud: Hud,
    /// The ray tracer's frames (the kernel or the CPU tracer).
    pub tracer: FrameSource,
    /// `cpu tracer (why)`: the tracer and why, for the HUD and the title.
    pub tracer_line: String,
    /// The raster renderer, made on the first switch to a raster method.
    pub raster: Option<raster::RasterRenderer>,
    /// The hybrid's raster pass (with `raster`), made on the first switch
    /// to the hybrid.
    pub visibility: Option<raster::VisibilityPass>,
    pub blit: Blit,
    pub surface: wgpu::Surface<'static>,
    pub config: wgpu::SurfaceConfiguration,
    pub ctx: GpuContext,
    pub window: Arc<Window>,
    /// A zero-sized window: nothing is rendered until it comes back.
    pub minimised: bool,
}

impl Gfx {
    /// The window's GPU objects on `ctx`, presenting to `surface`.
    pub fn new(
        window: Arc<Window>,
        (ctx, surface): (GpuContext, wgpu::Surface<'static>),
        world: &World,
        forced: (bool, bool),
    ) -> anyhow::Result<Gfx> {
        let caps = surface.get_capabilities(&ctx.adapter);
        let (format, srgb_target) =
            pick_format(&caps.formats).context("the surface offers no formats for this adapter")?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            color_space: wgpu::SurfaceColorSpace::Auto,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
        };
        let minimised = size.width == 0 || size.height == 0;
        if !minimised {
            surface.configure(&ctx.device, &config);
        }
        let choice = crate::tracer::choose(forced, || Ok(ctx.info.clone()))?;
        let size = (config.width, config.height);
        let tracer = FrameSource::new(choice.tracer, &ctx, world.flat(), size)?;
        let blit = Blit::new(&ctx.device, format, srgb_target, tracer.source());
        let hud = Hud::new(&window, &ctx.device, format);
        let tracer_line = crate::tracer::line(&choice);
        window.set_title(&format!("raygate - {} - {tracer_line}", world.level().name));
        eprintln!(
            "raygate play: {} on {} ({:?} surface{}){}",
            world.level().name,
            ctx.adapter_description(),
            format,
            if srgb_target {
                ", decoded in the blit"
            } else {
                ""
            },
            if ctx.has_timestamps() {
                ", GPU timestamps"
            } else {
                ""
            }
        );
        // Tests and the window bench read which tracer draws, and why.
        eprintln!("raygate play: {}: {tracer_line}", world.level().name);
        Ok(Gfx {
            hud,
            tracer,
            tracer_line,
            raster: None,
            visibility: None,
            blit,
            surface,
            config,
            ctx,
            window,
            minimised,
        })
    }

    /// Locks (else confines) the cursor to the window and hides it, or
    /// frees and shows it; false where the window refuses to hold it.
    pub fn capture_cursor(&self, on: bool) -> bool {
        let window = &self.window;
        if on {
            let grabbed = window
                .set_cursor_grab(CursorGrabMode::Locked)
                .or_else(|_| window.set_cursor_grab(CursorGrabMode::Confined));
            if grabbed.is_err() {
                return false;
            }
            window.set_cursor_visible(false);
        } else {
            let _ = window.set_cursor_grab(CursorGrabMode::None);
            window.set_cursor_visible(true);
        }
        true
    }

    /// The surface's size, pixels.
    pub fn window_size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    /// Reconfigures for a window of `size`, traced at `scale`.
    pub fn resize(&mut self, size: PhysicalSize<u32>, scale: f64) -> anyhow::Result<()> {
        if size.width == 0 || size.height == 0 {
            self.minimised = true;
            return Ok(());
        }
        // The storage texture first: it checks the size against the
        // device limits, so an impossible size is an error, not a
        // misconfigured surface.
        let traced = dynres::traced_size((size.width, size.height), scale);
        self.tracer.resize(&self.ctx, traced)?;
        self.minimised = false;
        self.config.width = size.width;
        self.config.height = size.height;
        self.surface.configure(&self.ctx.device, &self.config);
        Ok(())
    }
}
