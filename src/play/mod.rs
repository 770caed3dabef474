//! `raygate play LEVEL`: the kernel live in a window.
//!
//! Each frame the compute kernel writes the renderer's storage texture and
//! a fullscreen triangle copies it texel for texel onto the surface (a
//! non-sRGB surface where there is one, else the blit decodes so the
//! displayed bytes still equal the PNG's). WASD moves, Space/C rise and
//! sink, Shift is faster, holding the left mouse button (or Tab to capture
//! the cursor) looks around, Esc quits. Motion is one travel step through
//! portals per frame, so flying into a portal carries position,
//! orientation and scale through it in the frame that crosses.
//! `--frames N` exits after N presented frames; `--screenshot` saves the
//! last one.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context as _;
use gpu::wgpu;
use scene::Level;
use trace::RenderSettings;
use winit::dpi::PhysicalSize;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::CursorGrabMode;
use world::{Camera, World};

mod blit;
mod controller;
mod events;
mod gfx;
mod gun;
mod hooks;
mod motion;
mod runner;
mod screenshot;
pub mod script;
mod stats;

use controller::{Controller, Fly, Input};
use gfx::Gfx;
use motion::Carried;
use runner::{After, Runner};
use stats::FrameStats;

/// What `raygate play` was asked to do.
#[derive(Clone, Debug)]
pub struct PlayOptions {
    pub level: PathBuf,
    pub width: u32,
    pub height: u32,
    /// Exit after this many presented frames.
    pub frames: Option<u32>,
    /// Save the last presented frame here (PNG).
    pub screenshot: Option<PathBuf>,
    /// `vulkan`, `gl`, `metal` or `dx12`; else `WGPU_BACKEND`, else any.
    pub backend: Option<String>,
    pub max_hops: u32,
    /// Commands replayed one per frame instead of keyboard and mouse.
    pub script: Option<Vec<script::Command>>,
}

/// Runs the window until Esc, close, or `--frames` frames.
pub fn run(mut opts: PlayOptions) -> anyhow::Result<()> {
    let level = Level::load(&opts.level)
        .with_context(|| format!("cannot load {}", opts.level.display()))?;
    let (lo, hi) = level.bounds();
    let size = (hi - lo).length();
    let mut world = World::new(level);
    gun::arm(&mut world, &opts.level);
    let camera = world.camera();
    // Camera-relative coordinates, as `raygate render` uses: f32 keeps its
    // precision near the eye wherever the level sits; re-expressed around
    // the eye once it has moved a twentieth of the level.
    world.set_origin(camera.eye);
    world.set_reorigin_distance((size * 0.05).max(1.0));
    // The renderer uploads everything at its start.
    world.take_dirty();
    let first = world.frame(&camera, &RenderSettings::default())?;
    let mut missing = trace::light::features_beyond_the_seed(world.flat(), &first);
    missing.retain(|f| gpu::KERNEL_LACKS.contains(f));
    if !missing.is_empty() {
        // Say what the window leaves out.
        eprintln!(
            "warning: the GPU kernel does not trace {} yet: the window leaves it out; `raygate render --cpu` renders it",
            missing.join(", ")
        );
    }
    let speed = (size * 0.15).max(0.5);

    let event_loop = EventLoop::new().map_err(|e| {
        anyhow::anyhow!(
            "cannot open a window: {e} (no display? set DISPLAY or WAYLAND_DISPLAY, or run under \
             `xvfb-run`)"
        )
    })?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let runner = opts.script.take().map(Runner::new);
    if let Some(runner) = &runner {
        runner.check(&world)?;
    }
    let mut app = App {
        opts,
        runner,
        pending_shot: None,
        world,
        camera,
        carried: Carried::default(),
        controller: Controller::Fly(Fly { speed }),
        gfx: None,
        error: None,
        input: Input::default(),
        last_frame: None,
        stats: FrameStats::default(),
        finished: false,
        resize_script: hooks::resize_script()?,
        memory: hooks::MemoryReport::from_env()?,
        script_minimised: false,
        gun: gun::Gun::default(),
    };
    event_loop
        .run_app(&mut app)
        .context("window event loop failed")?;
    if let Some(line) = app.stats.summary() {
        eprintln!("{line}");
    }
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

struct App {
    opts: PlayOptions,
    /// `--script`: drives the camera instead of the input.
    runner: Option<Runner>,
    /// A scripted screenshot waiting for a presented frame.
    pending_shot: Option<PathBuf>,
    world: World,
    camera: Camera,
    /// Scale and exit portal carried between travel steps.
    carried: Carried,
    controller: Controller,
    gfx: Option<Gfx>,
    error: Option<anyhow::Error>,
    input: Input,
    last_frame: Option<Instant>,
    stats: FrameStats,
    finished: bool,
    /// Test hook (`RAYGATE_PLAY_SIZES`): sizes to resize to, one per
    /// presented frame.
    resize_script: std::collections::VecDeque<(u32, u32)>,
    /// Test hook (`RAYGATE_PLAY_MEMORY_EVERY`).
    memory: hooks::MemoryReport,
    /// The script made the window "minimised" (zero size); the next tick
    /// restores it.
    script_minimised: bool,
    /// The portal gun's last message (the HUD's slot).
    gun: gun::Gun,
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        if self.error.is_none() {
            self.error = Some(e);
        }
        self.finished = true;
        event_loop.exit();
    }

    fn resize(&mut self, size: PhysicalSize<u32>) -> anyhow::Result<()> {
        match self.gfx.as_mut() {
            Some(gfx) => gfx.resize(size),
            None => Ok(()),
        }
    }

    /// Applies the controller's turn, then moves the camera through
    /// portals before the frame is built, so the frame shows the mapped pose.
    fn update_camera(&mut self, dt: f64) {
        let Some(displacement) = self.controller.step(&mut self.camera, &mut self.input, dt) else {
            // Untouched: keep the start camera bit for bit.
            return;
        };
        if displacement == glam::DVec3::ZERO {
            return;
        }
        let step = displacement * self.carried.scale;
        self.camera = motion::travel_camera(
            &self.world,
            &self.camera,
            &mut self.carried,
            step,
            self.opts.max_hops,
        );
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        let now = Instant::now();
        let dt = self
            .last_frame
            .map_or(0.0, |t| (now - t).as_secs_f64().min(0.25));
        self.last_frame = Some(now);
        if let Some(runner) = self.runner.as_mut() {
            let max_hops = self.opts.max_hops;
            let world = &mut self.world;
            let gun = &mut self.gun;
            match runner.step(world, &mut self.camera, &mut self.carried, gun, max_hops)? {
                After::Render => {}
                After::Screenshot(path) => self.pending_shot = Some(path),
                After::Quit => return self.finish(event_loop),
            }
        } else {
            self.update_camera(dt);
        }
        self.world.step_balls(self.opts.max_hops);
        if !self.render_and_present()? {
            return Ok(());
        }
        if let (Some(path), Some(gfx)) = (self.pending_shot.take(), &self.gfx) {
            screenshot::save(&gfx.renderer, &path)?;
        }
        let Some(gfx) = self.gfx.as_mut() else {
            return Ok(());
        };
        let name = &self.world.level().name;
        self.stats
            .presented(now, &mut gfx.renderer, &gfx.window, name);
        self.memory.presented(self.stats.presented);
        self.next_scripted_size()?;
        if self.opts.frames.is_some_and(|n| self.stats.presented >= n) {
            self.finish(event_loop)?;
        }
        Ok(())
    }

    /// Renders the camera's frame and presents it; false when nothing was
    /// presented (no window, minimised, surface not ready).
    fn render_and_present(&mut self) -> anyhow::Result<bool> {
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
                gfx.resize(size)?;
                return Ok(false);
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(false);
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                anyhow::bail!("the window surface reported a validation error");
            }
        };
        let settings = RenderSettings {
            width: gfx.config.width,
            height: gfx.config.height,
            max_hops: self.opts.max_hops,
            ..RenderSettings::default()
        };
        let frame = self.world.frame(&self.camera, &settings)?;
        let dirty = self.world.take_dirty();
        gfx.renderer.update(self.world.flat(), dirty)?;
        let mut encoder = gfx
            .ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        gfx.renderer.encode_frame(&mut encoder, &frame)?;
        gfx.blit.refresh(&gfx.ctx.device, &gfx.renderer);
        let view = texture
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        gfx.blit.encode(&mut encoder, &view);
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

    /// The `RAYGATE_PLAY_SIZES` hook: the next size, after each presented frame.
    fn next_scripted_size(&mut self) -> anyhow::Result<()> {
        if let Some((w, h)) = self.resize_script.pop_front() {
            if w == 0 || h == 0 {
                self.script_minimised = true;
                self.resize(PhysicalSize::new(0, 0))?;
            } else if let Some(gfx) = &self.gfx {
                let _ = gfx.window.request_inner_size(PhysicalSize::new(w, h));
            }
        }
        Ok(())
    }

    /// Saves the screenshot (the storage texture just blitted) and exits.
    fn finish(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        self.finished = true;
        event_loop.exit();
        if let (Some(path), Some(gfx)) = (&self.opts.screenshot, &self.gfx) {
            let (w, h) = screenshot::save(&gfx.renderer, path)?;
            eprintln!(
                "raygate play: {} frames, screenshot {w}x{h} -> {}",
                self.stats.presented,
                path.display()
            );
        }
        Ok(())
    }

    fn set_capture(&mut self, on: bool) {
        let Some(gfx) = &self.gfx else { return };
        let window = &gfx.window;
        if on {
            let grabbed = window
                .set_cursor_grab(CursorGrabMode::Locked)
                .or_else(|_| window.set_cursor_grab(CursorGrabMode::Confined));
            if grabbed.is_err() {
                return;
            }
            window.set_cursor_visible(false);
        } else {
            let _ = window.set_cursor_grab(CursorGrabMode::None);
            window.set_cursor_visible(true);
        }
        self.input.captured = on;
    }
}
