//! The ray-traced portals against the two raster methods in one engine, on
//! one adapter: frame time against recursion depth (the facing-portal
//! corridor), against the number of portal pairs in view and against the
//! distance to a portal, with the hybrid (rasterised first hits, traced
//! beyond) beside them; each image's error against the CPU
//! reference (share of pixels more than 2/255 off, mean FLIP); the render
//! targets each raster method needs; writes benches/raster_vs_rt.png, a
//! side-by-side figure (ray traced, render texture, stencil) of a flat and a
//! sphere portal, and line plots of the renderers' frame times
//! against distance, depth and portal pairs (benches/raster_vs_rt_distance.png,
//! raster_vs_rt_depth.png, raster_vs_rt_pairs.png); then where the hybrid
//! overtakes rt against the share of portal pixels (`crossover`).
//! `cargo bench --bench raster_vs_rt`.
//!
//! Times are wall clock per frame including the readback for every
//! renderer, median of `RAYGATE_BENCH_RUNS` (default 5) frames after a
//! warm-up frame: one clock for all four, although the kernel and the
//! raster renderers now report GPU timestamps too (`gpu_ms`), because the
//! hybrid's cover only its kernel passes.

#[path = "raster_vs_rt/crossover.rs"]
mod crossover;
mod support;

use accel::layout::Frame;
use accel::{BuildQuality, FlatScene, SceneAccel};
use image::RgbaImage;
use raster::{Method, RasterOptions, RasterRenderer};
use support::plot::{Series, lines};
use support::*;
use trace::diff::{PARITY_THRESHOLD, diff};

const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

struct Bench {
    ctx: ::gpu::GpuContext,
    on: raster::RasterDevice,
    runs: usize,
}

/// One renderer's result on one frame.
struct Row {
    ms: f64,
    off: f64,
    flip: f32,
    mib: f64,
    views: usize,
}

/// The CPU reference with the lighting the kernel and the raster renderers
/// have (shadows, light hops and bounces off), so errors compare like with
/// like.
fn reference(scene: &FlatScene, frame: &Frame) -> RgbaImage {
    trace::render(scene, &trace::light::seed_lighting(frame)).0
}

fn flip_mean(reference: &RgbaImage, test: &RgbaImage) -> f32 {
    let rgb = |img: &RgbaImage| {
        img.pixels()
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect::<Vec<u8>>()
    };
    let (r, t) = (rgb(reference), rgb(test));
    let a = nv_flip::FlipImageRgb8::with_data(reference.width(), reference.height(), &r);
    let b = nv_flip::FlipImageRgb8::with_data(test.width(), test.height(), &t);
    let err = nv_flip::flip(a, b, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    nv_flip::FlipPool::from_image(&err).mean()
}

impl Bench {
    /// The kernel with the raster renderers' lighting (the seed's: no
    /// shadow rays), so that the three draw the same image and the row
    /// times the portals, not the kernel's extra lighting.
    fn rt(&self, scene: &FlatScene, frame: &Frame, reference: &RgbaImage) -> Row {
        let frame = &trace::light::seed_lighting(frame);
        let options = ::gpu::KernelOptions::for_scene(scene, frame.fog_per_hop);
        let mut r =
            ::gpu::Renderer::new(&self.ctx, scene, options, frame.width, frame.height).unwrap();
        let mut image = r.render(frame).unwrap().image;
        let ms = median_ms(self.runs, || image = r.render(frame).unwrap().image);
        Row {
            ms,
            off: diff(&image, reference, PARITY_THRESHOLD).differing_fraction(),
            flip: flip_mean(reference, &image),
            mib: 0.0,
            views: 1,
        }
    }

    /// The hybrid with the same seed lighting as [`Bench::rt`].
    fn hybrid(&self, scene: &FlatScene, frame: &Frame, reference: &RgbaImage) -> Row {
        let frame = &trace::light::seed_lighting(frame);
        let options = ::gpu::KernelOptions::for_scene(scene, frame.fog_per_hop);
        let mut r =
            raster::HybridRenderer::new(&self.ctx, scene, options, frame.width, frame.height)
                .unwrap();
        let mut image = r.render(frame).unwrap().image;
        let ms = median_ms(self.runs, || image = r.render(frame).unwrap().image);
        Row {
            ms,
            off: diff(&image, reference, PARITY_THRESHOLD).differing_fraction(),
            flip: flip_mean(reference, &image),
            mib: 0.0,
            views: 1,
        }
    }

    fn raster(
        &self,
        scene: &FlatScene,
        frame: &Frame,
        method: Method,
        oblique: bool,
        reference: &RgbaImage,
    ) -> Row {
        let mut r =
            RasterRenderer::new(self.on.clone(), self.ctx.adapter_description(), scene).unwrap();
        let options = RasterOptions {
            oblique,
            ..RasterOptions::new(method)
        };
        let mut out = r.render(scene, frame, options).unwrap();
        let ms = median_ms(self.runs, || out = r.render(scene, frame, options).unwrap());
        Row {
            ms,
            off: diff(&out.image, reference, PARITY_THRESHOLD).differing_fraction(),
            flip: flip_mean(reference, &out.image),
            mib: out.target_bytes as f64 / (1u64 << 20) as f64,
            views: out.views,
        }
    }

    /// One table row: the four renderers on one frame; returns their
    /// median ms in `RENDERERS` order.
    fn row(&self, label: &str, accel: &SceneAccel, frame: &Frame) -> [f64; 4] {
        let reference = reference(&accel.flat, frame);
        let rt = self.rt(&accel.flat, frame, &reference);
        let tex = self.raster(&accel.flat, frame, Method::Texture, true, &reference);
        let st = self.raster(&accel.flat, frame, Method::Stencil, true, &reference);
        let hy = self.hybrid(&accel.flat, frame, &reference);
        println!(
            "| {label} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {:.2}% / {:.4} | {:.2}% / {:.4} | {:.2}% / {:.4} | {:.2}% / {:.4} | {:.1} | {:.1} |",
            rt.ms,
            tex.ms,
            st.ms,
            hy.ms,
            tex.views,
            100.0 * rt.off,
            rt.flip,
            100.0 * tex.off,
            tex.flip,
            100.0 * st.off,
            st.flip,
            100.0 * hy.off,
            hy.flip,
            tex.mib,
            st.mib
        );
        [rt.ms, tex.ms, st.ms, hy.ms]
    }
}

/// The renderers in the order `Bench::row` returns their times.
const RENDERERS: [&str; 4] = ["rt", "raster-texture", "raster-stencil", "hybrid"];

/// One line per renderer of a sweep: x and the four medians.
#[derive(Default)]
struct Sweep {
    points: [Vec<(f64, f64)>; 4],
}

impl Sweep {
    fn push(&mut self, x: f64, ms: [f64; 4]) {
        for (line, ms) in self.points.iter_mut().zip(ms) {
            line.push((x, ms));
        }
    }

    /// The sweep's lines, each named by its renderer and `suffix`.
    fn series(self, suffix: &str) -> Vec<Series> {
        RENDERERS
            .iter()
            .zip(self.points)
            .map(|(name, points)| Series {
                name: format!("{name}{suffix}"),
                points,
            })
            .collect()
    }
}

fn plot(adapter: &str, file: &str, what: &str, x_label: &str, series: &[Series]) {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("benches")
        .join(file);
    lines(
        &path,
        &format!(
            "ms/frame against {what} ({WIDTH}x{HEIGHT}, GPU: {})",
            adapter.split(" (").next().unwrap_or("")
        ),
        x_label,
        "ms / frame (median, wall clock with readback)",
        series,
    )
    .unwrap_or_else(|e| panic!("plot {}: {e}", path.display()));
    println!("\nPlot: {}", path.display());
}

fn header(first: &str) {
    println!(
        "| {first} | rt ms | texture ms | stencil ms | hybrid ms | views | rt off / FLIP | texture off / FLIP | stencil off / FLIP | hybrid off / FLIP | texture MiB | stencil MiB |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
}

fn frame_for(level: &scene::Level, accel: &SceneAccel, cam: &world::Camera, hops: u32) -> Frame {
    let s = trace::RenderSettings {
        width: WIDTH,
        height: HEIGHT,
        max_hops: hops,
        ..Default::default()
    };
    world::frame(level, cam, &s, accel.origin())
}

fn camera(eye: [f64; 3], target: [f64; 3], fov: f64) -> world::Camera {
    world::Camera::look_at(scene::unity::point(eye), scene::unity::point(target), fov)
}

/// `n` flat portal pairs side by side in front of the camera; each exit
/// looks out over its own coloured cube on a floor.
fn pairs_level(n: usize, extra: &str) -> scene::Level {
    let mut text = String::from("% Light: 0 4 0 1 1 1\n% Ambient: 0.15\n");
    for i in 0..n {
        text += &format!("% Link: a{i} b{i} doorway\n");
    }
    text += "planeup 0 -1.5 0 0 0 0 40 1 40 albedo=0.6,0.6,0.6\n";
    let columns = (n as f64).sqrt().ceil() as usize;
    for i in 0..n {
        let (col, row) = ((i % columns) as f64, (i / columns) as f64);
        let x = (col - (columns as f64 - 1.0) / 2.0) * 2.5;
        let y = row * 2.2 - 0.5;
        text += &format!("planeforward {x} {y} 6 0 0 0 1 1 1 portal=true name=a{i}\n");
        let bx = 30.0 + 12.0 * i as f64;
        text += &format!("planeforward {bx} 0 -20 0 0 0 1 1 1 portal=true name=b{i}\n");
        let c = (i as f64 * 0.37) % 1.0;
        text += &format!(
            "cube {bx} -1 -24 0 30 0 0.5 0.5 0.5 albedo={c},0.5,{}\n",
            1.0 - c
        );
    }
    text += extra;
    let models = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("levels/models");
    scene::Level::parse(&text, "pairs", &models).unwrap_or_else(|e| panic!("{e}"))
}

fn main() {
    let runs = runs(5);
    let ctx =
        ::gpu::GpuContext::new(None).unwrap_or_else(|e| panic!("raster_vs_rt needs a GPU: {e}"));
    let on = raster::open_device(&ctx).unwrap();
    let bench = Bench { ctx, on, runs };
    println!("# Ray-traced against raster portals\n");
    println!(
        "Machine: {}. GPU adapter: {}. {WIDTH}x{HEIGHT}, median of {runs} frames (wall clock with readback). \
         Error: share of pixels more than 2/255 off the CPU reference, and mean FLIP. MiB: render targets.\n",
        machine(),
        bench.ctx.adapter_description()
    );

    let depth = depth_sweep(&bench);
    let pairs = pairs_sweep(&bench);
    println!("\n## Distance to a portal (max_hops 16)\n");
    header("level, distance");
    let flat = pairs_level(1, "");
    let flat_accel = SceneAccel::build(&flat, BuildQuality::default());
    let flat_distance = flat_distance_sweep(&bench, &flat, &flat_accel);
    let sphere = level("scene0-colour.txt");
    let sphere_accel = SceneAccel::build(&sphere, BuildQuality::default());
    let sphere_distance = sphere_distance_sweep(&bench, &sphere, &sphere_accel);

    let adapter = bench.ctx.adapter_description();
    let mut distance = flat_distance.series(", flat pair");
    distance.extend(sphere_distance.series(", scene0 sphere"));
    plot(
        &adapter,
        "raster_vs_rt_distance.png",
        "distance to a portal (max_hops 16)",
        "camera distance to the portal plane (level units)",
        &distance,
    );
    plot(
        &adapter,
        "raster_vs_rt_depth.png",
        "recursion depth (corridor, facing portals)",
        "max_hops (recursion depth)",
        &depth.series(""),
    );
    plot(
        &adapter,
        "raster_vs_rt_pairs.png",
        "portal pairs in view (max_hops 2)",
        "portal pairs in view",
        &pairs.series(""),
    );

    figure(&bench, &flat, &flat_accel, &sphere, &sphere_accel);
    behind_the_exit(&bench);
    crossover::sweep(&bench.ctx, runs);
}

/// Frame time against max_hops in the corridor of facing portals.
fn depth_sweep(bench: &Bench) -> Sweep {
    println!("## Recursion depth (levels/corridor.txt, facing portals)\n");
    header("max_hops");
    let corridor = level("corridor.txt");
    let accel = SceneAccel::build(&corridor, BuildQuality::default());
    let cam = camera([0.0, 0.0, 5.0], [0.0, 0.0, 10.0], 60.0);
    let mut depth = Sweep::default();
    for hops in 1..=8 {
        let ms = bench.row(
            &hops.to_string(),
            &accel,
            &frame_for(&corridor, &accel, &cam, hops),
        );
        depth.push(hops.into(), ms);
    }
    depth
}

/// Frame time against the number of portal pairs in view.
fn pairs_sweep(bench: &Bench) -> Sweep {
    println!("\n## Portal pairs in view (max_hops 2)\n");
    header("pairs");
    let mut pairs = Sweep::default();
    for n in [1, 2, 4, 8, 16] {
        let lvl = pairs_level(n, "");
        let accel = SceneAccel::build(&lvl, BuildQuality::default());
        let cam = camera([0.0, 0.5, -4.0], [0.0, 0.5, 6.0], 60.0);
        let ms = bench.row(&n.to_string(), &accel, &frame_for(&lvl, &accel, &cam, 2));
        pairs.push(n as f64, ms);
    }
    pairs
}

/// Frame time against the camera's distance to a flat portal.
fn flat_distance_sweep(bench: &Bench, flat: &scene::Level, accel: &SceneAccel) -> Sweep {
    let mut sweep = Sweep::default();
    for d in [8.0, 4.0, 2.0, 1.0, 0.5] {
        let cam = camera([0.0, 0.0, 6.0 - d], [0.0, 0.0, 6.0], 60.0);
        let ms = bench.row(
            &format!("flat pair, {d}"),
            accel,
            &frame_for(flat, accel, &cam, 16),
        );
        sweep.push(d, ms);
    }
    sweep
}

/// Frame time against the camera's distance to scene0's sphere portal.
fn sphere_distance_sweep(bench: &Bench, sphere: &scene::Level, accel: &SceneAccel) -> Sweep {
    let mut sweep = Sweep::default();
    for d in [6.0, 3.0, 2.0, 1.5] {
        let cam = camera([0.0, 0.02 * d, 8.49 - d], [0.0, 0.0, 8.49], 60.0);
        let ms = bench.row(
            &format!("scene0 sphere, {d}"),
            accel,
            &frame_for(sphere, accel, &cam, 16),
        );
        sweep.push(d, ms);
    }
    sweep
}

/// Both raster methods' error, oblique near plane on and off, where a box
/// stands between a flat exit portal and the camera that looks out of it.
fn behind_the_exit(bench: &Bench) {
    println!("\n## What stands behind a flat exit portal, oblique near plane off (max_hops 16)\n");
    let flat = pairs_level(1, "cube 30 0 -17.5 0 30 0 0.3 0.3 0.3 albedo=1,0,1\n");
    let flat_accel = SceneAccel::build(&flat, BuildQuality::default());
    let cam = camera([0.0, 0.0, 2.0], [0.0, 0.0, 6.0], 60.0);
    let frame = frame_for(&flat, &flat_accel, &cam, 16);
    let reference = reference(&flat_accel.flat, &frame);
    println!("| method | oblique | off / FLIP |\n| --- | --- | --- |");
    for method in [Method::Texture, Method::Stencil] {
        for oblique in [true, false] {
            let r = bench.raster(&flat_accel.flat, &frame, method, oblique, &reference);
            println!(
                "| {method:?} | {oblique} | {:.2}% / {:.4} |",
                100.0 * r.off,
                r.flip
            );
        }
    }
}

/// Rows: a flat portal pair and scene0's sphere portal; columns: the
/// kernel, render texture, stencil.
fn figure(
    bench: &Bench,
    flat: &scene::Level,
    flat_accel: &SceneAccel,
    sphere: &scene::Level,
    sphere_accel: &SceneAccel,
) {
    let views = [
        (
            flat,
            flat_accel,
            camera([0.0, 0.3, 3.0], [0.0, 0.0, 6.0], 60.0),
        ),
        (
            sphere,
            sphere_accel,
            camera([0.0, 0.06, 5.49], [0.0, 0.0, 8.49], 60.0),
        ),
    ];
    let mut out = RgbaImage::new(3 * WIDTH, 2 * HEIGHT);
    for (row, (lvl, accel, cam)) in views.iter().enumerate() {
        let frame = frame_for(lvl, accel, cam, 16);
        let options = ::gpu::KernelOptions::for_scene(&accel.flat, frame.fog_per_hop);
        let mut rt = ::gpu::Renderer::new(&bench.ctx, &accel.flat, options, WIDTH, HEIGHT).unwrap();
        let mut images = vec![
            rt.render(&trace::light::seed_lighting(&frame))
                .unwrap()
                .image,
        ];
        for method in [Method::Texture, Method::Stencil] {
            let mut r = RasterRenderer::new(
                bench.on.clone(),
                bench.ctx.adapter_description(),
                &accel.flat,
            )
            .unwrap();
            images.push(
                r.render(&accel.flat, &frame, RasterOptions::new(method))
                    .unwrap()
                    .image,
            );
        }
        for (col, img) in images.iter().enumerate() {
            image::imageops::replace(
                &mut out,
                img,
                (col as u32 * WIDTH).into(),
                (row as u32 * HEIGHT).into(),
            );
        }
    }
    let path =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("benches/raster_vs_rt.png");
    out.save(&path).unwrap();
    println!(
        "\nFigure: {} (columns: ray traced, render texture, stencil; rows: flat pair, scene0 sphere).",
        path.display()
    );
}
