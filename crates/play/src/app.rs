//! The window's app, which winit drives: it composes the parts that own
//! the window's state (the pilot's camera and input, the gun, the HUD's
//! controls, the renderer switch, the frames, the statistics, the test
//! hooks, the GPU side and its opening) and calls down into them; none of
//! them knows the app.

use std::path::{Path, PathBuf};
use web_time::Instant;

use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{DeviceEvent, DeviceId, WindowEvent};
use winit::event_loop::ActiveEventLoop;
use winit::keyboard::KeyCode;
use winit::window::WindowId;
use world::World;

use crate::events::{self, Action};
use crate::gfx::Gfx;
use crate::gun::Gun;
use crate::hooks::{self, Hooks};
use crate::host::{Host, News};
use crate::hud::Controls;
use crate::level;
use crate::opening::{Opened, Opening};
use crate::options::PlayOptions;
use crate::pilot::Pilot;
use crate::present::{Frames, Scene};
use crate::runner::{After, Runner};
use crate::stats::FrameStats;
use crate::switch::{self, Switch};

pub struct App {
    opts: PlayOptions,
    /// Where the window runs: new levels come from it, news goes to it.
    host: Box<dyn Host>,
    world: World,
    pilot: Pilot,
    /// `--script`: drives the camera instead of the input.
    runner: Option<Runner>,
    /// A scripted screenshot waiting for a presented frame.
    pending_shot: Option<PathBuf>,
    gun: Gun,
    controls: Controls,
    switch: Switch,
    frames: Frames,
    stats: FrameStats,
    hooks: Hooks,
    opening: Opening,
    gfx: Option<Gfx>,
    error: Option<anyhow::Error>,
    finished: bool,
}

impl App {
    /// The window's state for `world`, before any window or GPU exists:
    /// the gun armed, warnings printed, a script checked against it.
    pub fn new(
        mut opts: PlayOptions,
        world: World,
        mut host: Box<dyn Host>,
    ) -> anyhow::Result<App> {
        let (lo, hi) = world.level().bounds();
        let size = (hi - lo).length();
        let camera = world.camera();
        let world = level::first(world, &camera, host.as_mut(), &opts)?;
        let runner = opts.script.take().map(|s| Runner::new(s.commands()));
        Ok(App {
            pilot: Pilot::new(camera, (size * 0.15).max(0.5)),
            runner,
            pending_shot: None,
            gun: Gun::default(),
            controls: Controls::new(opts.max_hops),
            switch: Switch::new(opts.renderer),
            frames: Frames::new(opts.resolution, opts.max_samples),
            stats: FrameStats::default(),
            hooks: Hooks::from_env()?,
            opening: Opening::default(),
            gfx: None,
            error: None,
            finished: false,
            opts,
            world,
            host,
        })
    }

    /// The window draws on the page's `canvas`.
    #[cfg(target_arch = "wasm32")]
    pub fn on_canvas(mut self, canvas: web_sys::HtmlCanvasElement) -> App {
        self.opening = Opening::on_canvas(canvas);
        self
    }

    /// How the run ended, once the event loop is over, after the exit
    /// line.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn outcome(self) -> anyhow::Result<()> {
        let message = self.gfx.as_ref().and_then(|g| g.hud.last_message());
        if let Some(line) = self.stats.summary(message) {
            eprintln!("{line}");
        }
        match self.error {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        self.host.tell(News::Failed(&format!("{e:#}")));
        if self.error.is_none() {
            self.error = Some(e);
        }
        self.exit(event_loop);
    }

    fn exit(&mut self, event_loop: &ActiveEventLoop) {
        self.finished = true;
        event_loop.exit();
    }

    fn resize(&mut self, size: PhysicalSize<u32>) -> anyhow::Result<()> {
        let scale = self.frames.scale();
        match self.gfx.as_mut() {
            Some(gfx) => gfx.resize(size, scale),
            None => Ok(()),
        }
    }

    /// What a window event asks for.
    fn act(&mut self, event_loop: &ActiveEventLoop, action: Action) -> anyhow::Result<()> {
        let hops = self.controls.max_hops;
        let (world, camera) = (&mut self.world, &self.pilot.camera);
        match action {
            Action::Close => self.exit(event_loop),
            Action::Resized(size) => self.resize(size)?,
            Action::Redraw => self.redraw(event_loop)?,
            Action::Throw => self.gun.throw(world, camera, hops),
            Action::Click(button) => self.gun.click(button, world, camera, hops),
            Action::Capture(on) => {
                if let Some(gfx) = &self.gfx
                    && gfx.capture_cursor(on)
                {
                    self.pilot.input.captured = on;
                }
            }
            Action::Toggle(key) => self.toggle(key),
        }
        Ok(())
    }

    /// The toggle keys: F fly/walk, G gravity, H help, R renderer, F1 the HUD.
    fn toggle(&mut self, key: KeyCode) {
        match (key, self.gfx.as_mut()) {
            (KeyCode::KeyF, _) => self.pilot.toggle_walk(),
            (KeyCode::KeyG, _) => self.pilot.toggle_gravity(),
            (KeyCode::KeyH, Some(gfx)) => gfx.hud.toggle_help(),
            (KeyCode::KeyR, Some(gfx)) => self.switch.cycle(gfx, self.controls.max_hops),
            (KeyCode::F1, Some(gfx)) => gfx.hud.toggle(),
            _ => {}
        }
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
                let (world, camera, message) = level::taken(offered, &self.opts.level);
                if let Some(camera) = camera {
                    self.pilot.enter(camera);
                }
                eprintln!("raygate play: {message}");
                self.host.tell(News::Took {
                    level: &world.level().name,
                });
                self.world = level::ready(world, &self.pilot.camera, self.host.as_mut());
                self.frames.world_replaced();
                if let Some(hud) = hud {
                    hud.level_taken(message);
                }
            }
            Err(e) => {
                eprintln!("raygate play: {e}; keeping the last good level");
                self.host.tell(News::LevelRefused(&e));
                if let Some(hud) = hud {
                    hud.level_refused(&e);
                }
            }
        }
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        let now = Instant::now();
        let interval = self.stats.redraw_interval(now);
        self.frames.measured(interval);
        // Motion takes at most a quarter second a frame: a stall is not
        // one long leap.
        let dt = interval.map_or(0.0, |s| s.min(0.25));
        self.poll_level();
        let hops = self.controls.max_hops;
        if let Some(runner) = self.runner.as_mut() {
            let (world, pilot) = (&mut self.world, &mut self.pilot);
            let (camera, carried) = (&mut pilot.camera, &mut pilot.carried);
            match runner.step(world, camera, carried, &mut self.gun, hops)? {
                After::Render => {}
                After::Pose(json) => self.host.tell(News::Pose(&json)),
                After::Screenshot(path) => self.pending_shot = Some(path),
                After::Switch(kind) => {
                    self.switch.set(kind, self.gfx.as_ref(), hops)?;
                    switch::warn_raster(kind, &self.world, &self.pilot.camera);
                }
                After::Quit => return self.finish(event_loop),
            }
        } else {
            self.pilot.step(&self.world, dt, hops);
        }
        self.world.step_balls(hops);
        let Some(gfx) = self.gfx.as_mut() else {
            return Ok(());
        };
        // What the gun said (a click or a script's shot) shows on the HUD.
        if let Some(message) = self.gun.message.take() {
            gfx.hud.message(message);
        }
        let scene = Scene {
            world: &mut self.world,
            camera: &self.pilot.camera,
            mode: self.pilot.mode(),
            controls: &mut self.controls,
            switch: &mut self.switch,
            stats: &self.stats,
        };
        if !self.frames.present(gfx, scene)? {
            return Ok(());
        }
        if let Some(path) = self.pending_shot.take()
            && let Some((w, h)) = self.save_shown(&path)?
        {
            eprintln!("raygate play: screenshot {w}x{h} → {}", path.display());
        }
        self.presented(event_loop, now, interval)
    }

    /// A frame begun at `now`, `interval` seconds after the one before,
    /// was presented: the statistics, the news, the hooks, and the exit
    /// after `--frames`.
    fn presented(
        &mut self,
        event_loop: &ActiveEventLoop,
        now: Instant,
        interval: Option<f64>,
    ) -> anyhow::Result<()> {
        let scale = self.frames.scale();
        let Some(gfx) = self.gfx.as_mut() else {
            return Ok(());
        };
        let name = format!("{} - {}", self.world.level().name, gfx.tracer_line);
        let spp = self.frames.spp(&self.switch);
        self.stats
            .presented(now, &mut gfx.tracer, &gfx.window, &name, (scale, spp));
        let frames = self.stats.presented;
        self.hooks.presented(frames, interval, scale);
        self.host.tell(News::Presented {
            frames,
            pose: &self.pilot.pose(self.world.level().frame),
            renderer: self.switch.kind().name(),
        });
        match self.hooks.next_size() {
            Some((w, h)) if w == 0 || h == 0 => self.resize(PhysicalSize::new(0, 0))?,
            Some((w, h)) => {
                let _ = gfx.window.request_inner_size(PhysicalSize::new(w, h));
            }
            None => {}
        }
        if self.opts.frames.is_some_and(|n| frames >= n) {
            self.finish(event_loop)?;
        }
        Ok(())
    }

    /// Saves the screenshot (the storage texture just blitted) and exits.
    fn finish(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        self.exit(event_loop);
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
    fn save_shown(&mut self, path: &Path) -> anyhow::Result<Option<(u32, u32)>> {
        let Some(gfx) = self.gfx.as_mut() else {
            return Ok(None);
        };
        self.frames
            .save_shown(gfx, &self.world, &self.switch, path)
            .map(Some)
    }

    /// The GPU side is up: the first frame is asked for and `--renderer`
    /// checked against what this adapter can draw.
    fn started(&mut self, event_loop: &ActiveEventLoop, gfx: Gfx) {
        gfx.window.request_redraw();
        let gfx = self.gfx.insert(gfx);
        gfx.hud.visible = self.opts.hud;
        self.host.tell(News::Started {
            level: &self.world.level().name,
            tracer: &gfx.tracer_line,
        });
        // `--renderer`: refused here where this adapter cannot draw it.
        let kind = self.switch.kind();
        if let Err(e) = self.switch.set(kind, Some(&*gfx), self.controls.max_hops) {
            self.fail(event_loop, e.context("--renderer"));
        }
    }

    /// What opening the GPU side came to.
    fn opened(&mut self, event_loop: &ActiveEventLoop, opened: anyhow::Result<Opened>) {
        match opened {
            Ok(Opened::Ready(gfx)) => self.started(event_loop, *gfx),
            #[cfg(not(target_arch = "wasm32"))]
            Ok(Opened::NoAdapter) => self.exit(event_loop),
            #[cfg(target_arch = "wasm32")]
            Ok(Opened::Waiting) => {}
            Err(e) => self.fail(event_loop, e),
        }
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_some() || self.finished {
            return;
        }
        let opened = self.opening.resume(event_loop, &self.world, &self.opts);
        self.opened(event_loop, opened);
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        if self.finished {
            return;
        }
        if let Some(gfx) = self.gfx.as_mut()
            && gfx.hud.on_event(&gfx.window, &event)
        {
            // A click or scroll on the HUD is the HUD's.
            return;
        }
        if let Some(action) = events::window_event(&event, &mut self.pilot.input)
            && let Err(e) = self.act(event_loop, action)
        {
            self.fail(event_loop, e);
        }
    }

    fn device_event(&mut self, _event_loop: &ActiveEventLoop, _id: DeviceId, event: DeviceEvent) {
        events::device_event(&event, &mut self.pilot.input);
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        #[cfg(target_arch = "wasm32")]
        {
            let opened = self.opening.poll(&self.world, self.opts.forced);
            self.opened(event_loop, opened);
        }
        if self.hooks.take_minimised() {
            hooks::idle();
            if let Some(size) = self.gfx.as_ref().map(|g| g.window.inner_size())
                && let Err(e) = self.resize(size)
            {
                self.fail(event_loop, e);
            }
        }
        if let Some(gfx) = &self.gfx
            && !self.finished
        {
            if gfx.minimised {
                // Nothing to draw; don't spin.
                hooks::idle();
            }
            gfx.window.request_redraw();
        }
    }
}
