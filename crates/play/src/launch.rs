//! Starting the window: natively on a level file, in a browser on a
//! page's canvas.

use winit::event_loop::{ControlFlow, EventLoop};
use world::World;

use crate::app::App;
use crate::options::PlayOptions;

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
    app.outcome()
}

/// Runs the window on the page's `canvas` until the page closes; what
/// happens reaches the page through `host`.
#[cfg(target_arch = "wasm32")]
pub fn run_in_browser(
    opts: PlayOptions,
    world: World,
    host: Box<dyn crate::host::Host>,
    canvas: web_sys::HtmlCanvasElement,
) -> anyhow::Result<()> {
    use winit::platform::web::EventLoopExtWebSys as _;
    let app = App::new(opts, world, host)?.on_canvas(canvas);
    let event_loop =
        EventLoop::new().map_err(|e| anyhow::anyhow!("cannot start the page's event loop: {e}"))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    event_loop.spawn_app(app);
    Ok(())
}
