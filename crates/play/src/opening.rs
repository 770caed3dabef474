//! Opening the window's GPU side once the event loop resumes: natively
//! at once, in a browser over a few turns of the page's event loop (its
//! adapters and devices are promises).

use std::sync::Arc;

use anyhow::Context as _;
#[cfg(target_arch = "wasm32")]
use gpu::wgpu;
use gpu::{GpuContext, GpuError};
use winit::dpi::PhysicalSize;
use winit::event_loop::ActiveEventLoop;
use winit::window::Window;
use world::World;

use crate::gfx::Gfx;
use crate::options::PlayOptions;

/// How far opening has come.
pub enum Opened {
    /// The GPU side is up.
    Ready(Box<Gfx>),
    /// There is no adapter (a message is printed): a clean exit.
    #[cfg(not(target_arch = "wasm32"))]
    NoAdapter,
    /// Not yet: the browser's device is on its way.
    #[cfg(target_arch = "wasm32")]
    Waiting,
}

/// The window's GPU side on its way.
#[derive(Default)]
pub struct Opening {
    /// The page's canvas, which the window draws on.
    #[cfg(target_arch = "wasm32")]
    canvas: Option<web_sys::HtmlCanvasElement>,
    /// The browser's device, asked for.
    #[cfg(target_arch = "wasm32")]
    connecting: Option<Connecting>,
}

impl Opening {
    /// Opening on the page's `canvas`.
    #[cfg(target_arch = "wasm32")]
    pub fn on_canvas(canvas: web_sys::HtmlCanvasElement) -> Opening {
        Opening {
            canvas: Some(canvas),
            connecting: None,
        }
    }

    /// The event loop resumed: opens the window for `world` as `opts`
    /// asks, with its GPU side natively; a browser's device is asked for
    /// (once) and taken by [`Opening::poll`].
    pub fn resume(
        &mut self,
        event_loop: &ActiveEventLoop,
        world: &World,
        opts: &PlayOptions,
    ) -> anyhow::Result<Opened> {
        let size = (opts.width, opts.height);
        #[cfg(not(target_arch = "wasm32"))]
        {
            let tracer = (opts.backend.as_deref(), opts.forced);
            Ok(match init(event_loop, world, size, tracer)? {
                Some(gfx) => Opened::Ready(Box::new(gfx)),
                None => Opened::NoAdapter,
            })
        }
        #[cfg(target_arch = "wasm32")]
        {
            if self.connecting.is_none() {
                let window = open_window(event_loop, world, size, self.canvas.take())?;
                let backend = opts.backend.clone();
                self.connecting = Some(Connecting::start(window, backend));
            }
            Ok(Opened::Waiting)
        }
    }

    /// The browser's device, once it has come, made into the GPU side
    /// for `world` with the tracer `forced` picks.
    #[cfg(target_arch = "wasm32")]
    pub fn poll(&mut self, world: &World, forced: (bool, bool)) -> anyhow::Result<Opened> {
        let Some(result) = self.connecting.as_ref().and_then(|c| c.take()) else {
            return Ok(Opened::Waiting);
        };
        let window = self.connecting.take().expect("taken from it").window;
        let pair = result?;
        let gfx = Gfx::new(window, pair, world, forced)?;
        Ok(Opened::Ready(Box::new(gfx)))
    }
}

/// Opens the window (on `canvas`, in a browser), titled for `world`.
fn open_window(
    event_loop: &ActiveEventLoop,
    world: &World,
    (w, h): (u32, u32),
    #[cfg(target_arch = "wasm32")] canvas: Option<web_sys::HtmlCanvasElement>,
) -> anyhow::Result<Arc<Window>> {
    let attrs = Window::default_attributes()
        .with_title(format!("raygate - {}", world.level().name))
        .with_inner_size(PhysicalSize::new(w.max(1), h.max(1)));
    #[cfg(target_arch = "wasm32")]
    let attrs = {
        use winit::platform::web::WindowAttributesExtWebSys as _;
        attrs.with_canvas(canvas).with_prevent_default(true)
    };
    Ok(Arc::new(
        event_loop
            .create_window(attrs)
            .context("cannot create the window")?,
    ))
}

/// Opens the window and its GPU objects, the tracer picked by `forced`
/// (`--cpu`, `--gpu`) or else by the window's adapter as `render` picks;
/// `None` (with a message printed) when there is no adapter.
#[cfg(not(target_arch = "wasm32"))]
fn init(
    event_loop: &ActiveEventLoop,
    world: &World,
    size: (u32, u32),
    (backend, forced): (Option<&str>, (bool, bool)),
) -> anyhow::Result<Option<Gfx>> {
    let window = open_window(event_loop, world, size)?;
    let (ctx, surface) = match GpuContext::with_window(backend, window.clone()) {
        Ok(pair) => pair,
        Err(e @ (GpuError::NoAdapter { .. } | GpuError::NoSuitableAdapter { .. })) => {
            eprintln!("raygate play: {e}");
            return Ok(None);
        }
        Err(e) => return Err(e.into()),
    };
    Gfx::new(window, (ctx, surface), world, forced).map(Some)
}

/// A browser's device on its way: adapters and devices come from
/// promises, which resolve after the page returns to its event loop.
#[cfg(target_arch = "wasm32")]
struct Connecting {
    window: Arc<Window>,
    slot: std::rc::Rc<std::cell::RefCell<Option<Connected>>>,
}

#[cfg(target_arch = "wasm32")]
type Connected = Result<(GpuContext, wgpu::Surface<'static>), GpuError>;

#[cfg(target_arch = "wasm32")]
impl Connecting {
    /// Asks the browser for a device that presents to `window`.
    fn start(window: Arc<Window>, backend: Option<String>) -> Connecting {
        let slot = std::rc::Rc::new(std::cell::RefCell::new(None));
        let (filled, target) = (slot.clone(), window.clone());
        wasm_bindgen_futures::spawn_local(async move {
            let result = GpuContext::request_with_window(backend.as_deref(), target.clone()).await;
            *filled.borrow_mut() = Some(result);
            target.request_redraw();
        });
        Connecting { window, slot }
    }

    /// The device and surface (or why there are none), once they came.
    fn take(&self) -> Option<Connected> {
        self.slot.borrow_mut().take()
    }
}
