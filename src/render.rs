//! `raygate render`: a level to a PNG.

use std::time::Instant;

use accel::{BuildQuality, SceneAccel};
use anyhow::Context;
use scene::Level;
use trace::{Camera, RenderSettings};

use crate::cli::{RenderArgs, ViewArgs};

/// The camera and settings a view's flags ask for, in engine coordinates.
pub fn resolve_view(level: &Level, view: &ViewArgs) -> (Camera, RenderSettings) {
    let start = level.start_camera();
    let eye = view
        .eye
        .map_or(start.eye, |v| scene::unity::point(v.0.to_array()));
    let target = view
        .target
        .map_or(start.target, |v| scene::unity::point(v.0.to_array()));
    let fov = view.fov.unwrap_or(start.fov_deg);
    let defaults = RenderSettings::default();
    let settings = RenderSettings {
        width: view.width.max(1),
        height: view.height.max(1),
        max_hops: view.max_hops.unwrap_or(defaults.max_hops),
        samples_per_axis: view.samples.unwrap_or(1).max(1),
        ..defaults
    };
    (Camera::look_at(eye, target, fov), settings)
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
    let (camera, settings) = resolve_view(&level, &args.view);
    // Camera-relative coordinates keep f32 precision far from the origin.
    accel.set_origin(camera.eye);
    let frame = trace::frame(&level, &camera, &settings, accel.origin());
    let t1 = Instant::now();
    let (image, stats) = trace::render(&accel.flat, &frame);
    let traced = t1.elapsed();
    image
        .save(&args.output)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    eprintln!(
        "{}: {}x{} on the CPU reference in {:.1} ms ({:.2} Mrays/s, {} portal pixels); load {:.1} ms, BVH {:.1} ms + {:.2} ms -> {}",
        args.level.display(),
        settings.width,
        settings.height,
        traced.as_secs_f64() * 1e3,
        stats.rays as f64 / traced.as_secs_f64() / 1e6,
        stats.portal_pixels,
        loaded.as_secs_f64() * 1e3,
        accel.times.blas.as_secs_f64() * 1e3,
        accel.times.tlas.as_secs_f64() * 1e3,
        args.output.display()
    );
    Ok(())
}
