//! `raygate play LEVEL`: the ray tracer live in a window, and what every
//! front end (the command line, the browser) shares with it.
//!
//! Each frame the tracer `render` would pick (the kernel on a GPU, the CPU
//! tracer on a CPU adapter; `--gpu`/`--cpu` force one: [`frames`]) writes
//! the window's output texture, a fullscreen triangle copies it onto the
//! surface (upscaling when fewer
//! pixels were traced: `--scale`, or dynamic resolution holding
//! `--target-ms`), and the HUD is drawn over the surface image only, so
//! screenshots never carry it. Fly or walk (F) through portals: motion is
//! travel steps through portals before the frame is built, so the frame
//! that crosses already shows the mapped view. The level file is watched
//! and reloaded when saved, keeping the camera. While nothing changes the
//! ray-traced image refines, a sample a frame, up to `--max-samples`
//! ([`progressive`]). Keys: [`keys::KEYS`].
//! `--frames N` exits after N presented frames; `--screenshot` saves the
//! last one.

use std::path::PathBuf;
use web_time::Instant;

use winit::dpi::PhysicalSize;
use winit::event_loop::ActiveEventLoop;
use world::{Camera, World};

mod blit;
mod controller;
mod cpu_frames;
pub mod dynres;
mod events;
mod frames;
mod gfx;
mod gun;
mod hooks;
mod hops;
pub mod host;
mod hud;
mod keys;
mod launch;
mod motion;
mod options;
pub mod output;
pub mod pose;
pub mod precheck;
mod present;
pub mod progressive;
#[cfg(not(target_arch = "wasm32"))]
mod reload;
mod runner;
#[cfg(not(target_arch = "wasm32"))]
mod screenshot;
pub mod script;
mod stats;
mod switch;
pub mod tracer;
pub mod warnings;

use controller::{Controller, Input};
use dynres::DynamicScale;
use gfx::Gfx;
#[cfg(not(target_arch = "wasm32"))]
pub use host::FileHost;
pub use host::{Host, News, Offered};
#[cfg(not(target_arch = "wasm32"))]
pub use launch::run;
#[cfg(target_arch = "wasm32")]
pub use launch::run_in_browser;
use motion::Carried;
pub use options::{PlayOptions, Resolution};
use progressive::Progressive;
use runner::{After, Runner};
use stats::FrameStats;

/// What the window does about lighting a raster renderer leaves out.
pub const RASTER_REMEDY: &str = "the window leaves it out until R selects rt";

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
    /// The page's canvas, which the window draws on.
    #[cfg(target_arch = "wasm32")]
    canvas: Option<web_sys::HtmlCanvasElement>,
    /// The browser's device, on its way (adapters and devices are promises).
    #[cfg(target_arch = "wasm32")]
    connecting: Option<gfx::Connecting>,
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
    /// Bench hook (`RAYGATE_PLAY_FRAME_LOG`).
    frame_log: bool,
    /// The script made the window "minimised" (zero size); the next tick
    /// restores it.
    script_minimised: bool,
    /// The portal gun's last message (the HUD's slot).
    gun: gun::Gun,
    /// The window's one hop limit, the HUD's (starts at `--max-hops`):
    /// frames, travel, the gun, balls and scripts all follow it.
    max_hops: u32,
    /// The HUD's mapping toggle: off renders with a hop limit of 0.
    mapping: bool,
    /// The HUD asked to swap every doorway link with a window link.
    swap_mapping: bool,
    /// Where the window runs: new levels come from it, news goes to it.
    host: Box<dyn Host>,
    /// A reloaded world: the renderer must be built anew.
    renderer_stale: bool,
    dynamic: Option<DynamicScale>,
    /// The renderer drawing the frames (R switches).
    renderer: raster::RendererKind,
    /// The frame last drawn (a raster screenshot draws it again).
    shown: Option<accel::layout::Frame>,
    /// The renderer that drew the last frame.
    drawn: Option<raster::RendererKind>,
    /// The HUD's hops histogram, probed every few frames.
    hops: hops::Histogram,
    /// How far the still image has refined.
    progressive: Progressive,
}

/// `world` ready for the window: camera-relative coordinates, as `raygate
/// render` uses (f32 keeps its precision near the eye wherever the level
/// sits), re-expressed around the eye once it has moved a twentieth of the
/// level; nothing dirty (a renderer uploads everything at its start).
fn prepared(mut world: World, camera: &Camera) -> World {
    let (lo, hi) = world.level().bounds();
    world.set_origin(camera.eye);
    world.set_reorigin_distance(((hi - lo).length() * 0.05).max(1.0));
    world.take_dirty();
    world
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        self.host.tell(News::Failed(&format!("{e:#}")));
        if self.error.is_none() {
            self.error = Some(e);
        }
        self.finished = true;
        event_loop.exit();
    }

    fn resize(&mut self, size: PhysicalSize<u32>) -> anyhow::Result<()> {
        let scale = self.scale();
        match self.gfx.as_mut() {
            Some(gfx) => gfx.resize(size, scale),
            None => Ok(()),
        }
    }

    /// Moves the camera by the controller before the frame is built, so
    /// the frame shows the mapped pose.
    fn update_camera(&mut self, dt: f64) {
        self.controller.step(
            &self.world,
            &mut self.camera,
            &mut self.carried,
            &mut self.input,
            dt,
            self.max_hops,
        );
    }

    /// Takes a level the host offers (a reload keeps the camera, another
    /// level brings its own) or reports why not, keeping the last good world.
    fn poll_level(&mut self) {
        let Some(result) = self.host.poll_level() else {
            return;
        };
        let hud = self.gfx.as_mut().map(|g| &mut g.hud);
        match result {
            Ok(offered) => {
                let (mut world, message) = match offered {
                    host::Offered::Reloaded(world) => {
                        (world, format!("reloaded {}", self.opts.level.display()))
                    }
                    host::Offered::Opened(world) => {
                        self.camera = world.camera();
                        self.carried = Carried::default();
                        let message = format!("opened {}", world.level().name);
                        (world, message)
                    }
                };
                eprintln!("raygate play: {message}");
                gun::arm(&mut world, self.host.gun_models());
                self.world = prepared(world, &self.camera);
                self.renderer_stale = true;
                if let Some(hud) = hud {
                    hud.level_error = None;
                    hud.message(message);
                }
            }
            Err(e) => {
                eprintln!("raygate play: {e}; keeping the last good level");
                self.host.tell(News::LevelRefused(&e));
                if let Some(hud) = hud {
                    hud.level_error = Some(format!("{e}\n(keeping the last good level)"));
                }
            }
        }
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        let now = Instant::now();
        let interval = self.last_frame.map(|t| (now - t).as_secs_f64());
        self.last_frame = Some(now);
        if let (Some(control), Some(seconds)) = (self.dynamic.as_mut(), interval)
            && self.progressive.traced()
        {
            // The whole interval: the frame time the scale must bring down.
            // A converged frame traces nothing and is not measured
            // (`progressive`).
            control.record(seconds * 1e3);
        }
        // Motion takes at most a quarter second a frame: a stall is not
        // one long leap.
        let dt = interval.map_or(0.0, |s| s.min(0.25));
        self.poll_level();
        if let Some(runner) = self.runner.as_mut() {
            let max_hops = self.max_hops;
            let world = &mut self.world;
            let gun = &mut self.gun;
            match runner.step(world, &mut self.camera, &mut self.carried, gun, max_hops)? {
                After::Render => {}
                After::Pose(json) => self.host.tell(News::Pose(&json)),
                After::Screenshot(path) => self.pending_shot = Some(path),
                After::Switch(kind) => {
                    self.set_renderer(kind)?;
                    self.warn_raster(kind);
                }
                After::Quit => return self.finish(event_loop),
            }
        } else {
            self.update_camera(dt);
        }
        self.world.step_balls(self.max_hops);
        if !self.render_and_present()? {
            return Ok(());
        }
        if let Some(path) = self.pending_shot.take()
            && let Some((w, h)) = self.save_shown(&path)?
        {
            eprintln!("raygate play: screenshot {w}x{h} → {}", path.display());
        }
        let scale = self.scale();
        let Some(gfx) = self.gfx.as_mut() else {
            return Ok(());
        };
        let name = format!("{} - {}", self.world.level().name, gfx.tracer_line);
        let spp =
            (self.renderer == raster::RendererKind::RayTraced).then(|| self.progressive.spp());
        self.stats
            .presented(now, &mut gfx.tracer, &gfx.window, &name, (scale, spp));
        self.memory.presented(self.stats.presented);
        let pose = runner::level_pose(&self.camera, &self.carried, self.world.level().frame);
        self.host.tell(News::Presented {
            frames: self.stats.presented,
            pose: &pose,
            renderer: self.renderer.name(),
        });
        if let Some(seconds) = interval.filter(|_| self.frame_log) {
            let frame = self.stats.presented;
            let ms = seconds * 1e3;
            eprintln!("raygate play: frame {frame}: {ms:.2} ms, scale {scale:.3}");
        }
        self.next_scripted_size()?;
        if self.opts.frames.is_some_and(|n| self.stats.presented >= n) {
            self.finish(event_loop)?;
        }
        Ok(())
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
        if let Some(path) = self.opts.screenshot.clone()
            && let Some((w, h)) = self.save_shown(&path)?
        {
            eprintln!(
                "raygate play: {} frames, screenshot {w}x{h} -> {}",
                self.stats.presented,
                path.display()
            );
        }
        Ok(())
    }

    /// Saves the frame last shown (without the HUD) at the window's size;
    /// `None` without a window.
    #[cfg(not(target_arch = "wasm32"))]
    fn save_shown(&mut self, path: &std::path::Path) -> anyhow::Result<Option<(u32, u32)>> {
        let Some(gfx) = self.gfx.as_mut() else {
            return Ok(None);
        };
        let image = switch::shown_image(gfx, &self.world, self.renderer, self.shown.as_ref())?;
        screenshot::save(image, path, gfx.window_size()).map(Some)
    }

    /// A page has no files to save a screenshot to.
    #[cfg(target_arch = "wasm32")]
    fn save_shown(&mut self, path: &std::path::Path) -> anyhow::Result<Option<(u32, u32)>> {
        anyhow::bail!(
            "cannot save {}: a page has no files to save screenshots to",
            path.display()
        )
    }
}
