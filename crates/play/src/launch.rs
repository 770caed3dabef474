//! Starting the window: natively on a level file, in a browser on a
//! page's canvas, and the state both start from.

use winit::event_loop::{ControlFlow, EventLoop};
use world::World;

use crate::controller::{Controller, Fly, Input};
use crate::dynres::DynamicScale;
use crate::motion::Carried;
use crate::progressive::Progressive;
use crate::runner::Runner;
use crate::stats::FrameStats;
use crate::{
    App, Host, PlayOptions, RASTER_REMEDY, Resolution, gun, hooks, hops, precheck, prepared,
};

/// Runs the window until Esc, close, or `--frames` frames.
#[cfg(not(target_arch = "wasm32"))]
pub fn run(opts: PlayOptions) -> anyhow::Result<()> {
    use anyhow::Context as _;
    use scene::Level;

    let level = Level::load(&opts.level)
        .with_context(|| format!("cannot load {}", opts.level.display()))?;
    let host = Box::new(crate::host::FileHost::new(&opts.level));
    let mut app = App::new(opts, World::new(level), host)?;
    let event_loop = EventLoop::new().map_err(|e| {
        anyhow::anyhow!(
            "cannot open a window: {e} (no display? set DISPLAY or WAYLAND_DISPLAY, or run under \
             `xvfb-run`)"
        )
    })?;
    event_loop.set_control_flow(ControlFlow::Poll);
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

/// Runs the window on the page's `canvas` until the page closes; what
/// happens reaches the page through `host`.
#[cfg(target_arch = "wasm32")]
pub fn run_in_browser(
    opts: PlayOptions,
    world: World,
    host: Box<dyn Host>,
    canvas: web_sys::HtmlCanvasElement,
) -> anyhow::Result<()> {
    use winit::platform::web::EventLoopExtWebSys as _;
    let mut app = App::new(opts, world, host)?;
    app.canvas = Some(canvas);
    let event_loop =
        EventLoop::new().map_err(|e| anyhow::anyhow!("cannot start the page's event loop: {e}"))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    event_loop.spawn_app(app);
    Ok(())
}

impl App {
    /// The window's state for `world`, before any window or GPU exists:
    /// the gun armed, warnings printed, a script checked against it.
    fn new(
        mut opts: PlayOptions,
        mut world: World,
        mut host: Box<dyn Host>,
    ) -> anyhow::Result<App> {
        let (lo, hi) = world.level().bounds();
        let size = (hi - lo).length();
        gun::arm(&mut world, host.gun_models());
        let camera = world.camera();
        let mut world = prepared(world, &camera);
        let first = world.frame(&camera, &trace::RenderSettings::default())?;
        crate::warnings::empty_models(world.level());
        crate::warnings::raster_image(
            opts.renderer,
            (world.level(), world.flat()),
            &first,
            RASTER_REMEDY,
        );
        // Before any window or display is needed.
        if let Some(script) = &opts.script {
            precheck::enforce(script, &world)?;
        }
        let speed = (size * 0.15).max(0.5);
        let dynamic = match opts.resolution {
            Resolution::Dynamic(target) => Some(DynamicScale::new(target)),
            Resolution::Fixed(_) => None,
        };
        let runner = opts.script.take().map(|s| Runner::new(s.commands()));
        let max_hops = opts.max_hops;
        let progressive = Progressive::new(opts.max_samples);
        let renderer = opts.renderer;
        Ok(App {
            opts,
            runner,
            pending_shot: None,
            world,
            camera,
            carried: Carried::default(),
            controller: Controller::Fly(Fly { speed }),
            gfx: None,
            #[cfg(target_arch = "wasm32")]
            canvas: None,
            #[cfg(target_arch = "wasm32")]
            connecting: None,
            error: None,
            input: Input::default(),
            last_frame: None,
            stats: FrameStats::default(),
            finished: false,
            resize_script: hooks::resize_script()?,
            memory: hooks::MemoryReport::from_env()?,
            frame_log: hooks::frame_log(),
            script_minimised: false,
            gun: gun::Gun::default(),
            max_hops,
            mapping: true,
            swap_mapping: false,
            host,
            renderer_stale: false,
            dynamic,
            renderer,
            shown: None,
            drawn: None,
            hops: hops::Histogram::default(),
            progressive,
        })
    }
}
