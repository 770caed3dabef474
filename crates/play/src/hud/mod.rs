//! The HUD (egui): drawn onto the swapchain image after the blit, so the
//! kernel's output texture, which screenshots read, never carries it.
//! Hidden, it records nothing.

use std::time::Duration;

use web_time::Instant;

use gpu::wgpu;
use winit::event::WindowEvent;
use winit::window::Window;

mod fonts;
mod panel;

pub use panel::{Controls, Counted, Figures, spp_line};

/// How long a message stays up.
pub const MESSAGE_TIME: Duration = Duration::from_secs(4);

pub struct Hud {
    ctx: egui::Context,
    state: egui_winit::State,
    renderer: egui_wgpu::Renderer,
    /// The whole HUD (F1).
    pub visible: bool,
    /// The help panel (H).
    help: bool,
    message: Option<(String, Instant)>,
    /// The last message shown, kept after it leaves the screen for the
    /// exit line.
    last_message: Option<String>,
    /// The last level reload's error, until a good one.
    level_error: Option<String>,
}

/// What one HUD frame draws onto.
pub struct Target<'a> {
    pub device: &'a wgpu::Device,
    pub queue: &'a wgpu::Queue,
    pub encoder: &'a mut wgpu::CommandEncoder,
    pub view: &'a wgpu::TextureView,
    pub size: (u32, u32),
}

impl Hud {
    pub fn new(window: &Window, device: &wgpu::Device, format: wgpu::TextureFormat) -> Hud {
        let ctx = egui::Context::default();
        ctx.set_fonts(fonts::definitions());
        let max_texture = device.limits().max_texture_dimension_2d as usize;
        let state = egui_winit::State::new(
            ctx.clone(),
            egui::ViewportId::ROOT,
            window,
            Some(window.scale_factor() as f32),
            None,
            Some(max_texture),
        );
        let renderer =
            egui_wgpu::Renderer::new(device, format, egui_wgpu::RendererOptions::default());
        Hud {
            ctx,
            state,
            renderer,
            visible: true,
            help: false,
            message: None,
            last_message: None,
            level_error: None,
        }
    }

    /// Shows `text` for [`MESSAGE_TIME`] (portal-gun refusals and the like).
    pub fn message(&mut self, text: String) {
        self.last_message = Some(text.clone());
        self.message = Some((text, Instant::now()));
    }

    /// The last message the HUD was given, shown or since gone (for the
    /// exit line, which a page does not print).
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    pub fn last_message(&self) -> Option<&str> {
        self.last_message.as_deref()
    }

    /// H: the help panel, which brings the HUD up with it.
    pub fn toggle_help(&mut self) {
        self.help = !self.help;
        self.visible |= self.help;
    }

    /// F1: the whole HUD.
    pub fn toggle(&mut self) {
        self.visible = !self.visible;
    }

    /// A level was taken: its reload error is gone, and `text` says what
    /// came.
    pub fn level_taken(&mut self, text: String) {
        self.level_error = None;
        self.message(text);
    }

    /// A level offered did not load (`error`); the last good one stays.
    pub fn level_refused(&mut self, error: &str) {
        self.level_error = Some(format!("{error}\n(keeping the last good level)"));
    }

    /// Feeds a window event to egui; true when the pointer is over the HUD
    /// (the event is then the HUD's, not the camera's).
    pub fn on_event(&mut self, window: &Window, event: &WindowEvent) -> bool {
        if !self.visible {
            return false;
        }
        let response = self.state.on_window_event(window, event);
        let pointer = matches!(
            event,
            WindowEvent::MouseInput { .. } | WindowEvent::MouseWheel { .. }
        );
        pointer && response.consumed && self.ctx.is_pointer_over_egui()
    }

    /// Records the HUD over `target.view` (loaded, not cleared).
    pub fn draw(
        &mut self,
        window: &Window,
        target: Target,
        figures: &Figures,
        controls: &mut Controls,
    ) {
        if !self.visible {
            return;
        }
        let mut output = self.lay_out(window, figures, controls);
        let platform = std::mem::take(&mut output.platform_output);
        self.state.handle_platform_output(window, platform);
        self.record(target, output);
    }

    /// This frame's panels, crosshair and messages, laid out by egui.
    fn lay_out(
        &mut self,
        window: &Window,
        figures: &Figures,
        controls: &mut Controls,
    ) -> egui::FullOutput {
        if self
            .message
            .as_ref()
            .is_some_and(|(_, at)| at.elapsed() > MESSAGE_TIME)
        {
            self.message = None;
        }
        let input = self.state.take_egui_input(window);
        let (help, message, error) = (self.help, self.message.clone(), self.level_error.clone());
        self.ctx.run_ui(input, |ui| {
            if let Some(aim) = &figures.aim {
                panel::crosshair(ui, aim);
            }
            let ctx = ui.ctx().clone();
            egui::Window::new("raygate")
                .default_pos([8.0, 8.0])
                .resizable(false)
                .show(&ctx, |ui| {
                    panel::stats(ui, figures, controls);
                    if let Some((text, _)) = &message {
                        panel::message(ui, text);
                    }
                    if let Some(text) = &error {
                        panel::error(ui, text);
                    }
                });
            if help {
                egui::Window::new("keys (H)")
                    .default_pos([8.0, 300.0])
                    .resizable(false)
                    .show(&ctx, panel::help);
            }
        })
    }

    /// Uploads `output`'s textures and meshes and records their pass.
    fn record(&mut self, target: Target, output: egui::FullOutput) {
        let jobs = self.ctx.tessellate(output.shapes, output.pixels_per_point);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [target.size.0, target.size.1],
            pixels_per_point: output.pixels_per_point,
        };
        for (id, deltas) in &output.textures_delta.set {
            for delta in deltas {
                self.renderer
                    .update_texture(target.device, target.queue, *id, delta);
            }
        }
        let extra = self.renderer.update_buffers(
            target.device,
            target.queue,
            target.encoder,
            &jobs,
            &screen,
        );
        debug_assert!(extra.is_empty(), "the HUD has no paint callbacks");
        {
            let load = wgpu::LoadOp::Load;
            let mut pass = gpu::plain::colour_pass(target.encoder, "hud", target.view, load, None)
                .forget_lifetime();
            self.renderer.render(&mut pass, &jobs, &screen);
        }
        for id in &output.textures_delta.free {
            self.renderer.free_texture(id);
        }
    }
}
