//! `raygate play LEVEL`: the kernel live in a window.
//!
//! Each frame the compute kernel writes the renderer's storage texture and
//! a fullscreen triangle copies it texel for texel onto the surface (a
//! non-sRGB surface where there is one, else the blit decodes so the
//! displayed bytes still equal the PNG's). WASD moves, Space/C rise and
//! sink, Shift is faster, holding the left mouse button (or Tab to capture
//! the cursor) looks around, Esc quits. `--frames N` exits after N
//! presented frames; `--screenshot` saves the last one.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::Context as _;
use glam::DVec3;
use gpu::wgpu;
use gpu::{GpuContext, GpuError, KernelOptions, Renderer};
use scene::Level;
use trace::RenderSettings;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{DeviceEvent, DeviceId, ElementState, KeyEvent, MouseButton, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{CursorGrabMode, Window, WindowId};
use world::{Camera, World};

mod hooks;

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
}

/// The blit shader (`wgsl/blit.wgsl`).
const BLIT_WGSL: &str = include_str!("../wgsl/blit.wgsl");

/// Runs the window until Esc, close, or `--frames` frames.
pub fn run(opts: PlayOptions) -> anyhow::Result<()> {
    let level = Level::load(&opts.level)
        .with_context(|| format!("cannot load {}", opts.level.display()))?;
    let (lo, hi) = level.bounds();
    let size = (hi - lo).length();
    let mut world = World::new(level);
    let camera = world.camera();
    // Camera-relative coordinates, as `raygate render` uses: f32 keeps its
    // precision near the eye wherever the level sits; re-expressed around
    // the eye once it has moved a twentieth of the level.
    world.set_origin(camera.eye);
    world.set_reorigin_distance((size * 0.05).max(1.0));
    // The renderer uploads everything at its start.
    world.take_dirty();
    let speed = (size * 0.15).max(0.5);

    let event_loop = EventLoop::new().map_err(|e| {
        anyhow::anyhow!(
            "cannot open a window: {e} (no display? set DISPLAY or WAYLAND_DISPLAY, or run under \
             `xvfb-run`)"
        )
    })?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut app = App {
        opts,
        world,
        camera,
        speed,
        gfx: None,
        error: None,
        input: Input::default(),
        presented: 0,
        presents: None,
        last_frame: None,
        title: TitleStats::default(),
        finished: false,
        resize_script: hooks::resize_script()?,
        memory: hooks::MemoryReport::from_env()?,
        script_minimised: false,
    };
    event_loop
        .run_app(&mut app)
        .context("window event loop failed")?;
    if let Some((first, last)) = app.presents
        && app.presented > 1
    {
        let ms = (last - first).as_secs_f64() * 1e3 / (app.presented - 1) as f64;
        eprintln!(
            "raygate play: {} frames presented, {ms:.1} ms/frame",
            app.presented
        );
    }
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

#[derive(Default)]
struct Input {
    held: std::collections::HashSet<KeyCode>,
    looking: bool,
    captured: bool,
    cursor: Option<(f64, f64)>,
    /// Mouse movement not yet applied, pixels.
    look: (f64, f64),
}

#[derive(Default)]
struct TitleStats {
    since: Option<Instant>,
    frames: u32,
}

/// Fields drop in declaration order: GPU objects, then the surface, then
/// the device, the window last (drivers crash tearing down a swapchain
/// after its device or window).
struct Gfx {
    renderer: Renderer,
    blit: wgpu::RenderPipeline,
    blit_layout: wgpu::BindGroupLayout,
    blit_group: wgpu::BindGroup,
    blit_generation: u64,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    ctx: GpuContext,
    window: Arc<Window>,
    /// A zero-sized window: nothing is rendered until it comes back.
    minimised: bool,
}

struct App {
    opts: PlayOptions,
    world: World,
    camera: Camera,
    /// World units per second.
    speed: f64,
    gfx: Option<Gfx>,
    error: Option<anyhow::Error>,
    input: Input,
    presented: u32,
    /// When the first and the latest frame were presented.
    presents: Option<(Instant, Instant)>,
    last_frame: Option<Instant>,
    title: TitleStats,
    finished: bool,
    /// Test hook (`RAYGATE_PLAY_SIZES`): sizes to resize to, one per
    /// presented frame.
    resize_script: std::collections::VecDeque<(u32, u32)>,
    /// Test hook (`RAYGATE_PLAY_MEMORY_EVERY`).
    memory: hooks::MemoryReport,
    /// The script made the window "minimised" (zero size); the next tick
    /// restores it.
    script_minimised: bool,
}

/// A surface format whose stored bytes are the shader's output: non-sRGB
/// where offered (second value false), else an sRGB one the blit decodes
/// for (true).
fn pick_format(formats: &[wgpu::TextureFormat]) -> Option<(wgpu::TextureFormat, bool)> {
    let preferred = [
        wgpu::TextureFormat::Bgra8Unorm,
        wgpu::TextureFormat::Rgba8Unorm,
    ];
    if let Some(f) = preferred.iter().find(|f| formats.contains(f)) {
        return Some((*f, false));
    }
    if let Some(f) = formats.iter().find(|f| !f.is_srgb()) {
        return Some((*f, false));
    }
    formats.first().map(|f| (*f, true))
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        if self.error.is_none() {
            self.error = Some(e);
        }
        self.finished = true;
        event_loop.exit();
    }

    fn init(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<Option<Gfx>> {
        let (w, h) = (self.opts.width.max(1), self.opts.height.max(1));
        let attrs = Window::default_attributes()
            .with_title(format!("raygate - {}", self.world.level().name))
            .with_inner_size(PhysicalSize::new(w, h));
        let window = Arc::new(
            event_loop
                .create_window(attrs)
                .context("cannot create the window")?,
        );
        let (ctx, surface) =
            match GpuContext::with_window(self.opts.backend.as_deref(), window.clone()) {
                Ok(pair) => pair,
                Err(e @ (GpuError::NoAdapter { .. } | GpuError::NoSuitableAdapter { .. })) => {
                    eprintln!("raygate play: {e}");
                    return Ok(None);
                }
                Err(e) => return Err(e.into()),
            };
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
        let renderer = Renderer::new(
            &ctx,
            self.world.flat(),
            KernelOptions::ALL,
            config.width,
            config.height,
        )?;

        let device = &ctx.device;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("blit"),
            source: wgpu::ShaderSource::Wgsl(BLIT_WGSL.into()),
        });
        let blit_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("blit"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("blit"),
            bind_group_layouts: &[Some(&blit_layout)],
            immediate_size: 0,
        });
        let constants = [("SRGB_TARGET", if srgb_target { 1.0 } else { 0.0 })];
        let blit = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("blit"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs"),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &constants,
                    ..Default::default()
                },
                targets: &[Some(wgpu::ColorTargetState {
                    format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let blit_group = blit_bind_group(device, &blit_layout, &renderer);
        let blit_generation = renderer.output_generation();
        eprintln!(
            "raygate play: {} on {} ({:?} surface{}){}",
            self.world.level().name,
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
        Ok(Some(Gfx {
            window,
            ctx,
            surface,
            config,
            renderer,
            blit,
            blit_layout,
            blit_group,
            blit_generation,
            minimised,
        }))
    }

    fn resize(&mut self, size: PhysicalSize<u32>) -> anyhow::Result<()> {
        let Some(gfx) = self.gfx.as_mut() else {
            return Ok(());
        };
        if size.width == 0 || size.height == 0 {
            gfx.minimised = true;
            return Ok(());
        }
        // The storage texture first: it checks the size against the
        // device limits, so an impossible size is an error, not a
        // misconfigured surface.
        gfx.renderer.resize(size.width, size.height)?;
        gfx.minimised = false;
        gfx.config.width = size.width;
        gfx.config.height = size.height;
        gfx.surface.configure(&gfx.ctx.device, &gfx.config);
        Ok(())
    }

    /// Applies held keys and mouse movement since the last frame.
    fn update_camera(&mut self, dt: f64) {
        let keys = &self.input.held;
        let axis = |pos: KeyCode, neg: KeyCode| {
            (keys.contains(&pos) as i32 - keys.contains(&neg) as i32) as f64
        };
        let forward_amount = axis(KeyCode::KeyW, KeyCode::KeyS);
        let right_amount = axis(KeyCode::KeyD, KeyCode::KeyA);
        let up_amount = axis(KeyCode::Space, KeyCode::KeyC);
        let (dx, dy) = std::mem::take(&mut self.input.look);
        if forward_amount == 0.0
            && right_amount == 0.0
            && up_amount == 0.0
            && dx == 0.0
            && dy == 0.0
        {
            // Untouched: keep the start camera bit for bit.
            return;
        }
        if dx != 0.0 || dy != 0.0 {
            let f = self.camera.forward;
            let mut yaw = f.x.atan2(-f.z);
            let mut pitch = f.y.clamp(-1.0, 1.0).asin();
            let sensitivity = 0.003;
            yaw += dx * sensitivity;
            pitch = (pitch - dy * sensitivity).clamp(-1.55, 1.55);
            self.camera.forward = DVec3::new(
                yaw.sin() * pitch.cos(),
                pitch.sin(),
                -yaw.cos() * pitch.cos(),
            );
        }
        let fast = keys.contains(&KeyCode::ShiftLeft) || keys.contains(&KeyCode::ShiftRight);
        let step = self.speed * dt * if fast { 3.0 } else { 1.0 };
        let (right, _) = self.camera.basis();
        let flat_forward = DVec3::new(self.camera.forward.x, 0.0, self.camera.forward.z)
            .try_normalize()
            .unwrap_or(self.camera.forward);
        self.camera.eye +=
            (flat_forward * forward_amount + right * right_amount + DVec3::Y * up_amount) * step;
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        let now = Instant::now();
        let dt = self
            .last_frame
            .map_or(0.0, |t| (now - t).as_secs_f64().min(0.25));
        self.last_frame = Some(now);
        self.update_camera(dt);
        let Some(gfx) = self.gfx.as_mut() else {
            return Ok(());
        };
        if let Some(reason) = gfx.ctx.lost() {
            anyhow::bail!("the GPU device was lost ({reason}); restart raygate play");
        }
        if gfx.minimised {
            return Ok(());
        }
        let (texture, suboptimal) = match gfx.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t) => (t, false),
            // Present this one, reconfigure once it is gone.
            wgpu::CurrentSurfaceTexture::Suboptimal(t) => (t, true),
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                let size = gfx.window.inner_size();
                self.resize(size)?;
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                anyhow::bail!("the window surface reported a validation error");
            }
        };
        let (w, h) = (gfx.config.width, gfx.config.height);
        let settings = RenderSettings {
            width: w,
            height: h,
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
        if gfx.renderer.output_generation() != gfx.blit_generation {
            gfx.blit_group = blit_bind_group(&gfx.ctx.device, &gfx.blit_layout, &gfx.renderer);
            gfx.blit_generation = gfx.renderer.output_generation();
        }
        let view = texture
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("blit"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&gfx.blit);
            pass.set_bind_group(0, &gfx.blit_group, &[]);
            pass.draw(0..3, 0..1);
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
        self.presented += 1;
        self.memory.presented(self.presented);
        let now_presented = Instant::now();
        let first = self.presents.map_or(now_presented, |(first, _)| first);
        self.presents = Some((first, now_presented));

        // Title: frame time and Mrays/s, twice a second.
        let stats = gfx.renderer.poll_stats();
        let t = &mut self.title;
        let since = *t.since.get_or_insert(now);
        t.frames += 1;
        let elapsed = now.duration_since(since);
        if elapsed >= Duration::from_millis(500) {
            let ms = elapsed.as_secs_f64() * 1e3 / t.frames as f64;
            let rays_per_frame = stats.map_or(0, |s| s.rays) as f64;
            let gpu = stats
                .and_then(|s| s.gpu_ms)
                .map_or(String::new(), |g| format!(", kernel {g:.1} ms"));
            gfx.window.set_title(&format!(
                "raygate - {} - {ms:.1} ms/frame, {:.2} Mrays/s{gpu} ({w}x{h})",
                self.world.level().name,
                rays_per_frame / (ms / 1e3) / 1e6,
            ));
            *t = TitleStats::default();
            t.since = Some(now);
        }

        if let Some((w, h)) = self.resize_script.pop_front() {
            if w == 0 || h == 0 {
                self.script_minimised = true;
                self.resize(PhysicalSize::new(0, 0))?;
            } else if let Some(gfx) = &self.gfx {
                let _ = gfx.window.request_inner_size(PhysicalSize::new(w, h));
            }
        }
        if self.opts.frames.is_some_and(|n| self.presented >= n) {
            self.finish(event_loop)?;
        }
        Ok(())
    }

    /// Saves the screenshot (the storage texture just blitted) and exits.
    fn finish(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        self.finished = true;
        event_loop.exit();
        if let (Some(path), Some(gfx)) = (&self.opts.screenshot, &self.gfx) {
            let image = gfx.renderer.read_output()?;
            crate::output::save_png(&image, path)?;
            eprintln!(
                "raygate play: {} frames, screenshot {}x{} -> {}",
                self.presented,
                image.width(),
                image.height(),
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

fn blit_bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    renderer: &Renderer,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("blit"),
        layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::TextureView(renderer.output_view()),
        }],
    })
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_some() || self.finished {
            return;
        }
        match self.init(event_loop) {
            Ok(Some(gfx)) => {
                gfx.window.request_redraw();
                self.gfx = Some(gfx);
            }
            // No adapter: the message is printed; a clean exit.
            Ok(None) => {
                self.finished = true;
                event_loop.exit();
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        if self.finished {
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
                (KeyCode::Tab, ElementState::Pressed) if !repeat => {
                    let on = !self.input.captured;
                    self.set_capture(on);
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
        if self.script_minimised {
            self.script_minimised = false;
            std::thread::sleep(Duration::from_millis(16));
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
                std::thread::sleep(Duration::from_millis(16));
            }
            gfx.window.request_redraw();
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn blit_shader_validates() {
        gpu::shader::validate_source(super::BLIT_WGSL).unwrap_or_else(|e| panic!("{e}"));
    }
}
