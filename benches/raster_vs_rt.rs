//! The ray-traced portals against the two raster methods and the hybrid
//! (rasterised first hits, traced beyond) in one engine, on one adapter,
//! timed alike (`measure`): GPU time from timestamp queries around each
//! frame's passes, the kernel's safety work (poison clear, unwritten-pixel
//! scan) apart, wall time with the readback; warm-up frames, then
//! `RAYGATE_BENCH_RUNS` (default 15) frames of each, the four interleaved
//! round by round; median and p95. Each row gives the error against the
//! converged CPU reference (share of pixels more than 2/255 off, mean
//! FLIP) and the bytes each renderer allocated on the device (its
//! allocator's report, around making and warming it up), the CPU tracer's
//! arrays beside them.
//!
//! The sweeps (`sweeps`): recursion depth on a chain and on a branching
//! tree, portal pairs in view, resolution, triangle count, distance to a
//! flat and a sphere portal, MSAA against traced samples, curved portals;
//! then where the hybrid overtakes rt by the share of portal pixels
//! (`crossover`). Writes benches/raster_vs_rt.png (ray traced, render
//! texture, stencil: a flat and a sphere portal) and line plots of the GPU
//! medians against distance, depth and portal pairs
//! (benches/raster_vs_rt_{distance,depth,tree,pairs}.png).
//!
//! `cargo bench --bench raster_vs_rt [-- PART]`, PART one of depth, pairs,
//! distance, resolution, triangles, msaa, curved, figure, behind,
//! crossover (all by default); `RAYGATE_BENCH_FULL=1` for every depth,
//! sizes to 1920x1080 and the large level.

#[path = "support/progress.rs"]
mod progress;
use progress::say;

#[path = "raster_vs_rt/crossover.rs"]
mod crossover;
#[path = "raster_vs_rt/levels.rs"]
mod levels;
#[path = "raster_vs_rt/measure.rs"]
mod measure;
#[path = "raster_vs_rt/report.rs"]
mod report;
mod support;
#[path = "raster_vs_rt/sweeps.rs"]
mod sweeps;

use accel::layout::Frame;
use accel::{BuildQuality, FlatScene, SceneAccel};
use image::RgbaImage;
use levels::{camera, frame_at, pairs_level};
use raster::{Method, RasterOptions, RasterRenderer};
use support::plot::{Series, lines};
use support::*;
use trace::diff::{PARITY_THRESHOLD, diff};

const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;
const SIZE: (u32, u32) = (WIDTH, HEIGHT);

/// Portals a converged reference goes through: past this every portal
/// view in the bench's levels is far below a pixel.
const CONVERGED_HOPS: u32 = 64;

pub struct Bench {
    ctx: ::gpu::GpuContext,
    on: raster::RasterDevice,
    runs: usize,
}

/// The CPU reference with the lighting the raster renderers have
/// (shadows, light hops and bounces off), so errors compare like with
/// like; `samples` per pixel, and deep enough to have converged.
fn converged(scene: &FlatScene, frame: &Frame, samples: u32) -> RgbaImage {
    let frame = Frame {
        max_hops: CONVERGED_HOPS,
        samples_per_pixel: samples,
        ..trace::light::seed_lighting(frame)
    };
    trace::render(scene, &frame).0
}

/// The reference at the frame's own depth (what a renderer going that
/// deep should draw).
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

fn plot(bench: &Bench, file: &str, what: &str, x_label: &str, series: &[Series]) {
    let adapter = bench.ctx.adapter_description();
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("benches")
        .join(file);
    lines(
        &path,
        &format!(
            "GPU ms/frame against {what} ({WIDTH}x{HEIGHT}, GPU: {})",
            adapter.split(" (").next().unwrap_or("")
        ),
        x_label,
        "ms / frame (median of GPU timestamps)",
        series,
    )
    .unwrap_or_else(|e| panic!("plot {}: {e}", path.display()));
    say!("\nPlot: {}", path.display());
}

fn frame_for(level: &scene::Level, accel: &SceneAccel, cam: &world::Camera, hops: u32) -> Frame {
    frame_at(level, accel, cam, hops, SIZE)
}

/// A section of the bench that draws no plot.
type Part = fn(&Bench);

fn main() {
    let _bar = progress::shown();
    let runs = runs(15);
    let ctx =
        ::gpu::GpuContext::new(None).unwrap_or_else(|e| panic!("raster_vs_rt needs a GPU: {e}"));
    let on = raster::open_device(&ctx).unwrap();
    let bench = Bench { ctx, on, runs };
    say!("# Ray-traced, raster and hybrid portals\n");
    say!(
        "Machine: {}. GPU adapter: {}. {WIDTH}x{HEIGHT} unless a row says otherwise; {runs} frames of each \
         renderer after a warm-up, interleaved round by round. Times: GPU ms by timestamps around the \
         frame's passes, median / p95 (wall-clock median with readback in brackets); safety: the \
         kernel's poison clear (GPU) plus its unwritten-pixel scan (host), median, not in its GPU time. \
         Error: share of pixels more than 2/255 off the converged CPU reference ({CONVERGED_HOPS} hops), \
         and mean FLIP. MiB: what each renderer allocated on the device (allocator report), and the \
         CPU tracer's arrays and image.\n",
        machine(),
        bench.ctx.adapter_description()
    );
    let part: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let wanted = |name: &str| part.as_deref().is_none_or(|p| p == name);
    if wanted("depth") {
        let (chain, tree) = sweeps::depth(&bench);
        let x = "max_hops (recursion depth)";
        let what = "recursion depth (a chain: the corridor's facing portals)";
        plot(&bench, "raster_vs_rt_depth.png", what, x, &chain.series(""));
        let what = "recursion depth (a branching tree: two portals in every view)";
        plot(&bench, "raster_vs_rt_tree.png", what, x, &tree.series(""));
    }
    if wanted("pairs") {
        let pairs = sweeps::pairs(&bench).series("");
        let what = "portal pairs in view (max_hops 2)";
        plot(
            &bench,
            "raster_vs_rt_pairs.png",
            what,
            "portal pairs in view",
            &pairs,
        );
    }
    if wanted("distance") {
        let distance = sweeps::distance(&bench);
        let what = "distance to a portal (max_hops 16)";
        let x = "camera distance to the portal plane (level units)";
        plot(&bench, "raster_vs_rt_distance.png", what, x, &distance);
    }
    let parts: [(&str, Part); 6] = [
        ("resolution", sweeps::resolution),
        ("triangles", sweeps::triangles),
        ("msaa", sweeps::msaa),
        ("curved", sweeps::curved),
        ("figure", figure),
        ("behind", behind_the_exit),
    ];
    for (name, run) in parts {
        if wanted(name) {
            run(&bench);
        }
    }
    if wanted("crossover") {
        crossover::sweep(&bench.ctx, runs);
    }
}

/// Both raster methods' error, oblique near plane on and off, where a box
/// stands between a flat exit portal and the camera that looks out of it.
fn behind_the_exit(bench: &Bench) {
    say!("\n## What stands behind a flat exit portal, oblique near plane off (max_hops 16)\n");
    let flat = pairs_level(1, "cube 30 0 -17.5 0 30 0 0.3 0.3 0.3 albedo=1,0,1\n");
    let flat_accel = SceneAccel::build(&flat, BuildQuality::default());
    let cam = camera([0.0, 0.0, 2.0], [0.0, 0.0, 6.0], 60.0);
    let frame = frame_for(&flat, &flat_accel, &cam, 16);
    let reference = reference(&flat_accel.flat, &frame);
    say!("| method | oblique | off / FLIP |\n| --- | --- | --- |");
    let scene = &flat_accel.flat;
    for method in [Method::Texture, Method::Stencil] {
        for oblique in [true, false] {
            let mut r =
                RasterRenderer::new(bench.on.clone(), bench.ctx.adapter_description(), scene)
                    .unwrap();
            let options = RasterOptions {
                oblique,
                ..RasterOptions::new(method)
            };
            let image = r.render(scene, &frame, options).unwrap().image;
            say!(
                "| {method:?} | {oblique} | {:.2}% / {:.4} |",
                100.0 * diff(&image, &reference, PARITY_THRESHOLD).differing_fraction(),
                flip_mean(&reference, &image)
            );
        }
    }
}

/// Rows: a flat portal pair and scene0's sphere portal; columns: the
/// kernel, render texture, stencil.
fn figure(bench: &Bench) {
    let flat = &pairs_level(1, "");
    let flat_accel = &SceneAccel::build(flat, BuildQuality::default());
    let sphere = &level("scene0-colour.txt");
    let sphere_accel = &SceneAccel::build(sphere, BuildQuality::default());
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
    say!(
        "\nFigure: {} (columns: ray traced, render texture, stencil; rows: flat pair, scene0 sphere).",
        path.display()
    );
}
