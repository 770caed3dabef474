//! `raygate render`: a level to a PNG, on the GPU kernel or the CPU
//! reference tracer (by default the one the adapter calls for:
//! `gpu::adapter`).

use std::path::Path;
use std::time::Instant;

use accel::FlatScene;
use anyhow::Context;
use gpu::adapter::{Tracer, TracerChoice};
use image::RgbaImage;
use scene::Level;
use trace::RenderSettings;
use world::{Camera, World};

use crate::cli::{RenderArgs, ViewArgs};
use crate::preset::{Preset, apply_indirect, preset};
use crate::validate::{self, Source};
use play::output;

/// The tracer settings and the output size the view's flags ask for,
/// every bound checked (`trace::limits`): nothing sized by them has been
/// allocated yet.
pub fn resolve_settings(
    view: &ViewArgs,
    preset: &Preset,
) -> anyhow::Result<(RenderSettings, (u32, u32))> {
    let output = (view.width, view.height);
    let scale = view.scale.unwrap_or(preset.scale);
    let (width, height) = validate::traced_size(output, scale);
    let base = preset.settings;
    let settings = RenderSettings {
        width,
        height,
        max_hops: view.max_hops.unwrap_or(base.max_hops),
        samples_per_pixel: view.samples.unwrap_or(base.samples_per_pixel),
        ..base
    };
    trace::limits::check(&settings, output)
        .with_context(|| format!("--width {} --height {} --scale {scale}", output.0, output.1))?;
    Ok((settings, output))
}

/// Refuses `--eye` equal to `--target`, and an `--up` along their view,
/// before the level is read.
pub fn check_view_flags(view: &ViewArgs) -> anyhow::Result<()> {
    if let (Some(eye), Some(target)) = (view.eye, view.target) {
        // Either frame gives the same answers: its flip keeps points apart
        // and directions apart.
        let f = scene::LevelFrame::Unity;
        let (eye, target) = (
            Source::Flag("--eye", eye, f),
            Source::Flag("--target", target, f),
        );
        validate::look(&eye, &target)?;
        if let Some(up) = view.up {
            validate::up(&eye, &target, &Source::Flag("--up", up, f))?;
        }
    }
    Ok(())
}

/// The camera the view's flags ask for, in engine coordinates; what a flag
/// leaves out comes from the level's camera, and the pair must still give
/// a view direction.
pub fn resolve_camera(level: &Level, file: &Path, view: &ViewArgs) -> anyhow::Result<Camera> {
    let start = level.start_camera();
    let f = level.frame;
    let eye = view
        .eye
        .map_or(Source::Level("eye", start.eye, file, f), |v| {
            Source::Flag("--eye", v, f)
        });
    let target = view
        .target
        .map_or(Source::Level("target", start.target, file, f), |v| {
            Source::Flag("--target", v, f)
        });
    validate::look(&eye, &target)?;
    // An up given by the flag or the level must suit the view. The default
    // +Y is only a reference: for a vertical view the camera's basis
    // borrows an axis.
    let up = view.up.map_or(Source::Level("up", start.up, file, f), |v| {
        Source::Flag("--up", v, f)
    });
    if view.up.is_some() || start.up != glam::DVec3::Y {
        validate::up(&eye, &target, &up)?;
    }
    let fov = view.fov.unwrap_or(start.fov_deg);
    Ok(Camera {
        up: up.point(),
        ..Camera::look_at(eye.point(), target.point(), fov)
    })
}

struct Rendered {
    image: RgbaImage,
    rays: u64,
    portal_pixels: u64,
    ms: f64,
    device: String,
}

impl Rendered {
    /// The tracers' ray throughput; the raster renderers trace none.
    fn work(&self) -> String {
        if self.rays == 0 {
            return "rasterised, no rays traced".into();
        }
        let (w, h) = self.image.dimensions();
        format!(
            "{:.2} Mrays/s, {:.2} rays/pixel, {} portal pixels",
            self.rays as f64 / self.ms / 1e3,
            self.rays as f64 / (f64::from(w) * f64::from(h)).max(1.0),
            self.portal_pixels
        )
    }
}

fn render_gpu(
    scene: &FlatScene,
    frame: &accel::layout::Frame,
    backend: Option<&str>,
) -> Result<Rendered, gpu::GpuError> {
    let ctx = gpu::GpuContext::new(backend)?;
    let options = gpu::KernelOptions::for_scene_and_frame(
        gpu::KernelOptions::for_scene(scene, frame.fog_per_hop),
        frame,
    );
    let mut renderer = gpu::Renderer::new(&ctx, scene, options, frame.width, frame.height)?;
    // One frame: the image is the job. Its time includes whatever pipeline
    // compilation the driver defers to the first dispatch (the benches
    // time warm frames).
    let progress = crate::progress::Progress::new("tracing on the GPU");
    let out =
        renderer.render_with_progress(frame, &mut |done, total| progress.update(done, total))?;
    let longest_ms = out.longest_pass_ms();
    Ok(Rendered {
        image: out.image,
        rays: out.rays,
        portal_pixels: out.portal_pixels,
        ms: out.gpu_ms.unwrap_or(out.wall_ms),
        // Both clocks: the dispatch alone (GPU timestamps, where the
        // adapter has them) and the frame's wall time with readback.
        device: match out.gpu_ms {
            Some(gpu_ms) => format!(
                "GPU ({}; {} passes, {gpu_ms:.1} ms by GPU timestamps, longest {:.1} ms; {:.1} ms wall with readback)",
                ctx.adapter_description(),
                out.passes.len(),
                longest_ms,
                out.wall_ms
            ),
            None => format!(
                "GPU ({}; {} passes, longest {:.1} ms; wall time, no timestamp queries)",
                ctx.adapter_description(),
                out.passes.len(),
                longest_ms
            ),
        },
    })
}

/// `--renderer raster-texture|raster-stencil`: the same frame drawn with
/// render pipelines (crates/raster) on the adapter the kernel would use.
fn render_raster(
    scene: &FlatScene,
    frame: &accel::layout::Frame,
    backend: Option<&str>,
    options: raster::RasterOptions,
) -> anyhow::Result<Rendered> {
    let ctx = gpu::GpuContext::new(backend)?;
    let on = raster::open_device(&ctx)?;
    let mut renderer = raster::RasterRenderer::new(on, ctx.adapter_description(), scene)?;
    let out = renderer.render(scene, frame, options)?;
    Ok(Rendered {
        image: out.image,
        rays: 0,
        portal_pixels: 0,
        ms: out.gpu_ms.unwrap_or(out.wall_ms),
        // Both clocks, as for the kernel: the frame's passes by GPU
        // timestamps where the adapter has them, and the wall time.
        device: format!(
            "GPU raster ({}; {} views, {:.1} MiB of render targets; {}{:.1} ms wall with readback)",
            ctx.adapter_description(),
            out.views,
            out.target_bytes as f64 / (1 << 20) as f64,
            out.gpu_ms
                .map_or(String::new(), |g| format!("{g:.1} ms by GPU timestamps, ")),
            out.wall_ms
        ),
    })
}

/// `--renderer hybrid`: the camera view rasterised, everything past its
/// first hits traced by the kernel (crates/raster's hybrid).
fn render_hybrid(
    scene: &FlatScene,
    frame: &accel::layout::Frame,
    backend: Option<&str>,
) -> anyhow::Result<Rendered> {
    let ctx = gpu::GpuContext::new(backend)?;
    let options = gpu::KernelOptions::for_scene_and_frame(
        gpu::KernelOptions::for_scene(scene, frame.fog_per_hop),
        frame,
    );
    let mut renderer =
        raster::HybridRenderer::new(&ctx, scene, options, frame.width, frame.height)?;
    let out = renderer.render(frame)?;
    Ok(Rendered {
        image: out.image,
        rays: out.rays,
        portal_pixels: out.portal_pixels,
        ms: out.wall_ms,
        device: format!(
            "GPU hybrid ({}; visibility raster + {} kernel passes; wall time with readback)",
            ctx.adapter_description(),
            out.passes.len()
        ),
    })
}

fn render_cpu(scene: &FlatScene, frame: &accel::layout::Frame) -> Rendered {
    let t = Instant::now();
    let progress = crate::progress::Progress::new("tracing on the CPU");
    let (image, stats) = trace::render::render_with_progress(scene, frame, &|done, total| {
        progress.update(u64::from(done), u64::from(total))
    });
    Rendered {
        image,
        rays: stats.rays,
        portal_pixels: stats.portal_pixels,
        ms: t.elapsed().as_secs_f64() * 1e3,
        device: "CPU reference".into(),
    }
}

/// `--cpu` or `--gpu` if given, else the tracer the best adapter calls
/// for: found by enumerating adapters, no device is opened for the choice.
fn choose_tracer(args: &RenderArgs) -> anyhow::Result<TracerChoice> {
    play::tracer::choose((args.cpu, args.gpu), || {
        gpu::adapter::best_adapter(args.backend.as_deref())
    })
}

/// The frame by the renderer the flags ask for (on `tracer`, chosen before
/// the level was read, where they ask for rays).
fn render_with(
    args: &RenderArgs,
    tracer: Option<Tracer>,
    scene: &accel::FlatScene,
    frame: &accel::layout::Frame,
) -> anyhow::Result<Rendered> {
    Ok(match (tracer, args.renderer) {
        (_, raster::RendererKind::Raster(method)) => {
            let options = raster::RasterOptions {
                method,
                oblique: !args.no_oblique,
                samples: frame.samples_per_pixel,
            };
            render_raster(scene, frame, args.backend.as_deref(), options)?
        }
        (_, raster::RendererKind::Hybrid) => render_hybrid(scene, frame, args.backend.as_deref())?,
        (Some(Tracer::Cpu), _) => render_cpu(scene, frame),
        _ => render_gpu(scene, frame, args.backend.as_deref())?,
    })
}

pub fn run(args: &RenderArgs) -> anyhow::Result<()> {
    // What the flags alone decide fails before the level is read.
    output::check_target(&args.output, "-o")?;
    let preset = preset(args.quality);
    let (mut settings, (width, height)) = resolve_settings(&args.view, &preset)?;
    check_view_flags(&args.view)?;
    validate::renderer_flags(
        args.renderer,
        args.cpu,
        settings.samples_per_pixel,
        args.no_oblique,
    )?;
    // A raster renderer needs no tracer; the rest pick one before the level is read.
    let choice = match args.renderer {
        raster::RendererKind::Raster(_) | raster::RendererKind::Hybrid => None,
        _ => Some(choose_tracer(args)?),
    };
    let t0 = Instant::now();
    let mut level = Level::load(&args.level)?;
    let loaded = t0.elapsed();
    if !matches!(args.renderer, raster::RendererKind::Raster(_)) {
        apply_indirect(&preset, &mut level, &mut settings, args.view.samples);
        trace::limits::check(&settings, (width, height))?;
    }
    let camera = resolve_camera(&level, &args.level, &args.view)?;
    // Re-origined at the eye (f32 keeps its precision far from the level
    // origin), the BVH depth checked against the traversal stacks.
    let mut world = World::new(level);
    let frame = world.frame(&camera, &settings)?;
    let (scene, times) = (world.flat(), world.accel().times);
    let merged = world.accel().merged_trees();

    play::warnings::empty_models(world.level());
    play::warnings::raster_image(
        args.renderer,
        (world.level(), scene),
        &frame,
        "this image leaves it out; --renderer rt renders it",
    );
    let tracer = choice.as_ref().map(|c| c.tracer);
    let rendered = render_with(args, tracer, scene, &frame)?;
    let work = rendered.work();
    let image = output::at_size(rendered.image, (width, height));
    output::save_png(&image, &args.output)?;
    eprintln!(
        "{}: {} ({}): {}x{} traced at {}x{} on the {} in {:.1} ms ({}); load {:.1} ms, BVH {:.1} ms + {:.2} ms{} -> {}",
        args.level.display(),
        choice
            .as_ref()
            .map_or(args.renderer.name(), |c| play::tracer::name(c.tracer)),
        choice.as_ref().map_or("--renderer", |c| c.why.as_str()),
        width,
        height,
        settings.width,
        settings.height,
        rendered.device,
        rendered.ms,
        work,
        loaded.as_secs_f64() * 1e3,
        times.blas.as_secs_f64() * 1e3,
        times.tlas.as_secs_f64() * 1e3,
        match merged {
            (0, _) => String::new(),
            (1, n) => format!(" ({n} static instances merged into 1 tree)"),
            (trees, n) => format!(" ({n} static instances merged into {trees} trees)"),
        },
        args.output.display()
    );
    Ok(())
}
