//! Where the hybrid overtakes the tracer: both render the level's own
//! lighting (shadow rays included, as `render` does) while the camera
//! walks up to a portal, so the share of pixels whose first hit is a
//! portal grows from a few percent to the whole screen. The hybrid saves
//! the primary rays' traversal of every pixel it rasterises and pays for a
//! raster pass of the whole scene; past the portal both trace the same.
//! Frames of the two renderers alternate round by round, so machine noise
//! falls on both alike; both are timed by GPU timestamps around their
//! frame's passes (the hybrid's raster pass included, the poison clear of
//! either not), median and p95, the wall clock's median beside them.

use crate::progress::say;

use accel::layout::Frame;
use accel::{BuildQuality, SceneAccel};
use trace::diff::{PARITY_THRESHOLD, diff};

use crate::measure::Stats;
use crate::support::level;
use crate::{HEIGHT, WIDTH, camera, frame_for, pairs_level};

/// Both renderers' GPU and wall times on one frame, and the hybrid's
/// raster pass alone (inside its GPU time).
struct Timing {
    rt: Stats,
    hybrid: Stats,
    raster_pass: Stats,
    rt_wall: Stats,
    hybrid_wall: Stats,
}

/// One view: the portal share, both lightings' timings and the hybrid's
/// error against the CPU reference with the level's lighting.
struct Point {
    share: f64,
    seed: Timing,
    lit: Timing,
    off: f64,
}

/// Both renderers on `frame`, alternating; the portal share and the
/// hybrid's last image.
fn time(
    ctx: &::gpu::GpuContext,
    accel: &SceneAccel,
    frame: &Frame,
    runs: usize,
) -> (Timing, f64, image::RgbaImage) {
    let scene = &accel.flat;
    let options = ::gpu::KernelOptions::for_scene_and_frame(
        ::gpu::KernelOptions::for_scene(scene, frame.fog_per_hop),
        frame,
    );
    let mut rt = ::gpu::Renderer::new(ctx, scene, options, WIDTH, HEIGHT).unwrap();
    let mut hybrid = raster::HybridRenderer::new(ctx, scene, options, WIDTH, HEIGHT).unwrap();
    // Warm-up: pipelines built and first dispatches compiled.
    let traced = rt.render(frame).unwrap();
    rt.render(frame).unwrap();
    hybrid.render(frame).unwrap();
    let mut image = hybrid.render(frame).unwrap().image;
    let mut ms: [Vec<f64>; 5] = Default::default();
    for round in 0..runs {
        crate::progress::tick();
        // Who goes first alternates too.
        for turn in 0..2 {
            if (round + turn) % 2 == 0 {
                let out = rt.render(frame).unwrap();
                ms[0].extend(out.gpu_ms);
                ms[2].push(out.wall_ms);
            } else {
                let out = hybrid.render(frame).unwrap();
                ms[1].extend(out.gpu_ms);
                ms[3].push(out.wall_ms);
                ms[4].extend(hybrid.visibility_gpu_ms());
                image = out.image;
            }
        }
    }
    let stats = |v: &[f64]| Stats::of(v).expect("GPU timestamps on both renderers");
    let timing = Timing {
        rt: stats(&ms[0]),
        hybrid: stats(&ms[1]),
        raster_pass: stats(&ms[4]),
        rt_wall: stats(&ms[2]),
        hybrid_wall: stats(&ms[3]),
    };
    let share = traced.portal_pixels as f64 / f64::from(WIDTH * HEIGHT);
    (timing, share, image)
}

fn measure(ctx: &::gpu::GpuContext, accel: &SceneAccel, frame: &Frame, runs: usize) -> Point {
    let (seed, share, _) = time(ctx, accel, &trace::light::seed_lighting(frame), runs);
    let (lit, _, image) = time(ctx, accel, frame, runs);
    let reference = trace::render(&accel.flat, frame).0;
    Point {
        share,
        seed,
        lit,
        off: diff(&image, &reference, PARITY_THRESHOLD).differing_fraction(),
    }
}

fn print(label: &str, p: &Point) {
    let t = |t: &Timing| {
        format!(
            "{:.2} / {:.2} ({:.1}) | {:.2} / {:.2} ({:.1}) | {:.2} | {:.2}",
            t.rt.median,
            t.rt.p95,
            t.rt_wall.median,
            t.hybrid.median,
            t.hybrid.p95,
            t.hybrid_wall.median,
            t.raster_pass.median,
            t.hybrid.median / t.rt.median
        )
    };
    say!(
        "| {label} | {:.1}% | {} | {} | {:.3}% |",
        100.0 * p.share,
        t(&p.seed),
        t(&p.lit),
        100.0 * p.off
    );
}

/// The crossover table: a flat portal pair, scene0's sphere portal and a
/// portal-free view of two large meshes (the raster pass at its dearest).
pub fn sweep(ctx: &::gpu::GpuContext, runs: usize) {
    say!("\n## Hybrid against rt by portal-pixel share (max_hops 16)\n");
    say!(
        "GPU ms median / p95 (wall median); the hybrid's raster pass alone (median, inside its GPU time); hybrid / rt of the GPU medians.\n"
    );
    say!(
        "| level, distance | portal pixels | seed-lit rt ms | hybrid ms | its raster pass | hybrid / rt | lit rt ms | hybrid ms | its raster pass | hybrid / rt | hybrid off (lit) |"
    );
    say!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    let flat = pairs_level(1, "");
    let accel = SceneAccel::build(&flat, BuildQuality::default());
    for d in [16.0, 4.0, 2.0, 1.0, 0.5] {
        let cam = camera([0.0, 0.0, 6.0 - d], [0.0, 0.0, 6.0], 60.0);
        let p = measure(ctx, &accel, &frame_for(&flat, &accel, &cam, 16), runs);
        print(&format!("flat pair, {d}"), &p);
    }
    let sphere = level("scene0-colour.txt");
    let accel = SceneAccel::build(&sphere, BuildQuality::default());
    for d in [6.0, 4.0, 3.0, 2.0, 1.5, 1.2] {
        let cam = camera([0.0, 0.02 * d, 8.49 - d], [0.0, 0.0, 8.49], 60.0);
        let p = measure(ctx, &accel, &frame_for(&sphere, &accel, &cam, 16), runs);
        print(&format!("scene0 sphere, {d}"), &p);
    }
    let meshes = level("bunny-closeup.txt");
    let accel = SceneAccel::build(&meshes, BuildQuality::default());
    let cam = world::Camera::from_spec(&meshes.start_camera());
    let p = measure(ctx, &accel, &frame_for(&meshes, &accel, &cam, 16), runs);
    print("bunny-closeup, start", &p);
}
