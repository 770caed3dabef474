//! `raygate render`: a level to a PNG, on the GPU kernel or the CPU
//! reference tracer.

use std::time::Instant;

use accel::{BuildQuality, SceneAccel};
use anyhow::Context;
use image::RgbaImage;
use scene::Level;
use trace::{Camera, RenderSettings};

use crate::cli::{Quality, RenderArgs, ViewArgs};

/// A preset: tracer settings and the render scale.
pub struct Preset {
    pub settings: RenderSettings,
    pub scale: f32,
}

/// The presets, read off the measured Pareto fronts (BENCHMARKS.md,
/// "Speed against accuracy"): `fast` is the fronts' cheapest point (half
/// resolution, upscaled), `balanced` their cheapest full-resolution point,
/// `exact` their most accurate (16 samples per pixel, 64 hops).
pub fn preset(quality: Quality) -> Preset {
    let base = RenderSettings::default();
    match quality {
        Quality::Fast => Preset {
            settings: base,
            scale: 0.5,
        },
        Quality::Balanced => Preset {
            settings: base,
            scale: 1.0,
        },
        Quality::Exact => Preset {
            settings: RenderSettings {
                max_hops: 64,
                samples_per_pixel: 16,
                ..base
            },
            scale: 1.0,
        },
    }
}

/// The camera and settings a view's flags ask for, in engine coordinates.
pub fn resolve_view(
    level: &Level,
    view: &ViewArgs,
    base: RenderSettings,
) -> (Camera, RenderSettings) {
    let start = level.start_camera();
    let eye = view
        .eye
        .map_or(start.eye, |v| scene::unity::point(v.0.to_array()));
    let target = view
        .target
        .map_or(start.target, |v| scene::unity::point(v.0.to_array()));
    let fov = view.fov.unwrap_or(start.fov_deg);
    let settings = RenderSettings {
        width: view.width.max(1),
        height: view.height.max(1),
        max_hops: view.max_hops.unwrap_or(base.max_hops),
        samples_per_pixel: view.samples.unwrap_or(base.samples_per_pixel).max(1),
        ..base
    };
    (Camera::look_at(eye, target, fov), settings)
}

struct Rendered {
    image: RgbaImage,
    rays: u64,
    portal_pixels: u64,
    ms: f64,
    device: String,
}

fn render_gpu(
    accel: &SceneAccel,
    frame: &accel::layout::Frame,
    backend: Option<&str>,
) -> Result<Rendered, gpu::GpuError> {
    let ctx = gpu::GpuContext::new(backend)?;
    let options = gpu::KernelOptions::for_scene(&accel.flat, frame.fog_per_hop);
    let mut renderer = gpu::Renderer::new(&ctx, &accel.flat, options, frame.width, frame.height)?;
    // The first frame pays for pipeline compilation; time the second.
    renderer.render(frame)?;
    let out = renderer.render(frame)?;
    Ok(Rendered {
        image: out.image,
        rays: out.rays,
        portal_pixels: out.portal_pixels,
        ms: out.gpu_ms.unwrap_or(out.wall_ms),
        // Both clocks: the dispatch alone (GPU timestamps, where the
        // adapter has them) and the frame's wall time with readback.
        device: match out.gpu_ms {
            Some(gpu_ms) => format!(
                "GPU ({}; dispatch {gpu_ms:.1} ms by GPU timestamps, {:.1} ms wall with readback)",
                ctx.adapter_description(),
                out.wall_ms
            ),
            None => format!(
                "GPU ({}; wall time, no timestamp queries)",
                ctx.adapter_description()
            ),
        },
    })
}

fn render_cpu(accel: &SceneAccel, frame: &accel::layout::Frame) -> Rendered {
    let t = Instant::now();
    let (image, stats) = trace::render(&accel.flat, frame);
    Rendered {
        image,
        rays: stats.rays,
        portal_pixels: stats.portal_pixels,
        ms: t.elapsed().as_secs_f64() * 1e3,
        device: "CPU reference".into(),
    }
}

pub fn run(args: &RenderArgs) -> anyhow::Result<()> {
    // Fail before the work, not after it.
    if let Some(dir) = args.output.parent().filter(|d| !d.as_os_str().is_empty()) {
        anyhow::ensure!(
            dir.is_dir(),
            "cannot write {}: {} is not a folder",
            args.output.display(),
            dir.display()
        );
    }
    let t0 = Instant::now();
    let level = Level::load(&args.level)?;
    let loaded = t0.elapsed();
    let mut accel = SceneAccel::build(&level, BuildQuality::default());
    let preset = preset(args.quality);
    let scale = args.view.scale.unwrap_or(preset.scale);
    anyhow::ensure!(
        scale > 0.0 && scale <= 1.0,
        "--scale must be in (0, 1], found {scale}"
    );
    let (camera, settings) = resolve_view(&level, &args.view, preset.settings);
    let (width, height) = (settings.width, settings.height);
    let settings = RenderSettings {
        width: ((width as f32 * scale).round() as u32).max(1),
        height: ((height as f32 * scale).round() as u32).max(1),
        ..settings
    };
    // Camera-relative coordinates keep f32 precision far from the origin.
    accel.set_origin(camera.eye);
    let frame = trace::frame(&level, &camera, &settings, accel.origin());
    // Both tracers walk the trees with fixed-size stacks.
    accel
        .flat
        .check_depth(trace::traverse::STACK_SIZE as u32)
        .map_err(anyhow::Error::msg)?;

    let rendered = if args.cpu {
        render_cpu(&accel, &frame)
    } else {
        match render_gpu(&accel, &frame, args.backend.as_deref()) {
            Ok(r) => r,
            Err(
                e @ (gpu::GpuError::NoAdapter { .. } | gpu::GpuError::NoSuitableAdapter { .. }),
            ) if !args.gpu => {
                eprintln!(
                    "note: {e}; rendering on the CPU reference instead (--gpu makes this an error)"
                );
                render_cpu(&accel, &frame)
            }
            Err(e) => return Err(e.into()),
        }
    };
    let image = if (settings.width, settings.height) == (width, height) {
        rendered.image
    } else {
        image::imageops::resize(
            &rendered.image,
            width,
            height,
            image::imageops::FilterType::Triangle,
        )
    };
    image
        .save(&args.output)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    eprintln!(
        "{}: {}x{} traced at {}x{} on the {} in {:.1} ms ({:.2} Mrays/s, {} portal pixels); load {:.1} ms, BVH {:.1} ms + {:.2} ms -> {}",
        args.level.display(),
        width,
        height,
        settings.width,
        settings.height,
        rendered.device,
        rendered.ms,
        rendered.rays as f64 / rendered.ms / 1e3,
        rendered.portal_pixels,
        loaded.as_secs_f64() * 1e3,
        accel.times.blas.as_secs_f64() * 1e3,
        accel.times.tlas.as_secs_f64() * 1e3,
        args.output.display()
    );
    Ok(())
}
