//! The window's event handling: resume opens the GPU side, window and
//! device events feed the HUD and the controller's input (the keys of
//! [`super::keys::KEYS`]), each redraw renders a frame.

use winit::application::ApplicationHandler;
use winit::event::{DeviceEvent, DeviceId, ElementState, KeyEvent, MouseButton, WindowEvent};
use winit::event_loop::ActiveEventLoop;
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::WindowId;

use winit::window::CursorGrabMode;

use super::{App, Controller, gfx};

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_some() || self.finished {
            return;
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            let size = (self.opts.width, self.opts.height);
            let tracer = (self.opts.backend.as_deref(), self.opts.forced);
            match gfx::init(event_loop, &self.world, size, tracer) {
                Ok(Some(gfx)) => self.started(event_loop, gfx),
                // No adapter: the message is printed; a clean exit.
                Ok(None) => {
                    self.finished = true;
                    event_loop.exit();
                }
                Err(e) => self.fail(event_loop, e),
            }
        }
        #[cfg(target_arch = "wasm32")]
        if self.connecting.is_none() {
            let size = (self.opts.width, self.opts.height);
            match gfx::open_window(event_loop, &self.world, size, self.canvas.take()) {
                Ok(window) => {
                    let backend = self.opts.backend.clone();
                    self.connecting = Some(gfx::Connecting::start(window, backend));
                }
                Err(e) => self.fail(event_loop, e),
            }
        }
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
        match event {
            WindowEvent::CloseRequested => {
                self.finished = true;
                event_loop.exit();
            }
            WindowEvent::Resized(size) => {
                if let Err(e) = self.resize(size) {
                    self.fail(event_loop, e);
                }
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.redraw(event_loop) {
                    self.fail(event_loop, e);
                }
            }
            WindowEvent::KeyboardInput {
                event:
                    KeyEvent {
                        physical_key: PhysicalKey::Code(code),
                        state,
                        repeat,
                        ..
                    },
                ..
            } => match (code, state) {
                (KeyCode::Escape, ElementState::Pressed) => {
                    self.finished = true;
                    event_loop.exit();
                }
                (super::gun::THROW_KEY, ElementState::Pressed) if !repeat => self.on_throw(),
                (KeyCode::Tab, ElementState::Pressed) if !repeat => {
                    let on = !self.input.captured;
                    self.set_capture(on);
                }
                (
                    KeyCode::KeyF | KeyCode::KeyG | KeyCode::KeyH | KeyCode::KeyR | KeyCode::F1,
                    ElementState::Pressed,
                ) if !repeat => {
                    self.toggle(code);
                }
                (code, ElementState::Pressed) => {
                    self.input.held.insert(code);
                }
                (code, ElementState::Released) => {
                    self.input.held.remove(&code);
                }
            },
            WindowEvent::Focused(false) => {
                self.input.held.clear();
                self.input.looking = false;
                if self.input.captured {
                    self.set_capture(false);
                }
            }
            WindowEvent::MouseInput {
                button,
                state: ElementState::Pressed,
                ..
            } if button != MouseButton::Left || self.input.captured => self.on_click(button),
            WindowEvent::MouseInput {
                button: MouseButton::Left,
                state,
                ..
            } => {
                self.input.looking = state == ElementState::Pressed;
            }
            WindowEvent::CursorMoved { position, .. } => {
                let p = (position.x, position.y);
                if let Some(prev) = self.input.cursor
                    && self.input.looking
                    && !self.input.captured
                {
                    self.input.look.0 += p.0 - prev.0;
                    self.input.look.1 += p.1 - prev.1;
                }
                self.input.cursor = Some(p);
            }
            _ => {}
        }
    }

    fn device_event(&mut self, _event_loop: &ActiveEventLoop, _id: DeviceId, event: DeviceEvent) {
        if let DeviceEvent::MouseMotion { delta } = event
            && self.input.captured
        {
            self.input.look.0 += delta.0;
            self.input.look.1 += delta.1;
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        #[cfg(target_arch = "wasm32")]
        self.connected(event_loop);
        if self.script_minimised {
            self.script_minimised = false;
            idle();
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
                idle();
            }
            gfx.window.request_redraw();
        }
    }
}

/// Waits a frame's time natively; a browser paces the page itself (and
/// cannot sleep).
fn idle() {
    #[cfg(not(target_arch = "wasm32"))]
    std::thread::sleep(std::time::Duration::from_millis(16));
}

impl App {
    /// The GPU side is up: the first frame is asked for and `--renderer`
    /// checked against what this adapter can draw.
    fn started(&mut self, event_loop: &ActiveEventLoop, mut gfx: gfx::Gfx) {
        gfx.window.request_redraw();
        gfx.hud.visible = self.opts.hud;
        let tracer = gfx.tracer_line.clone();
        self.gfx = Some(gfx);
        let level = self.world.level().name.clone();
        self.host.tell(crate::News::Started {
            level: &level,
            tracer: &tracer,
        });
        // `--renderer`: refused here where this adapter cannot draw it.
        if let Err(e) = self.set_renderer(self.renderer) {
            self.fail(event_loop, e.context("--renderer"));
        }
    }

    /// Takes the browser's device once it has come.
    #[cfg(target_arch = "wasm32")]
    fn connected(&mut self, event_loop: &ActiveEventLoop) {
        let Some(result) = self.connecting.as_ref().and_then(|c| c.take()) else {
            return;
        };
        let window = self.connecting.take().expect("taken from it").window;
        let made = result
            .map_err(anyhow::Error::from)
            .and_then(|pair| gfx::Gfx::new(window, pair, &self.world, self.opts.forced));
        match made {
            Ok(gfx) => self.started(event_loop, gfx),
            Err(e) => self.fail(event_loop, e),
        }
    }

    /// The toggle keys: F fly/walk, G gravity, H help, R renderer, F1 the HUD.
    fn toggle(&mut self, key: KeyCode) {
        match key {
            KeyCode::KeyF => self.controller.toggle(&mut self.camera),
            KeyCode::KeyG => {
                if let Controller::Walk(walk) = &mut self.controller {
                    walk.gravity = !walk.gravity;
                }
            }
            KeyCode::KeyH => {
                if let Some(gfx) = self.gfx.as_mut() {
                    gfx.hud.help = !gfx.hud.help;
                    gfx.hud.visible |= gfx.hud.help;
                }
            }
            KeyCode::KeyR => self.cycle_renderer(),
            KeyCode::F1 => {
                if let Some(gfx) = self.gfx.as_mut() {
                    gfx.hud.visible = !gfx.hud.visible;
                }
            }
            _ => {}
        }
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
