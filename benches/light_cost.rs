//! What each lighting feature costs, on both tracers in one run:
//! shadows off (the seed's lighting), shadows with light hops 0, 1, 2 and
//! 4, a mirror, and one diffuse bounce, each frame rendered by the kernel
//! with the lean pipeline its scene and frame pick and by the CPU
//! reference. `cargo bench --bench light_cost` (`RAYGATE_BENCH_RUNS`,
//! default 5; `RAYGATE_BENCH_SIZE=WxH`, default 320x180).

#[path = "support/progress.rs"]
mod progress;
use progress::say;

mod support;

use accel::layout::Frame;
use support::gpu::GpuTimer;
use support::*;

/// A variant: its name and what it changes in the start view's frame and
/// scene.
type Variant = (&'static str, fn(&mut Frame, &mut accel::FlatScene));

const VARIANTS: [Variant; 8] = [
    ("shadows off", |f, _| f.shadows = 0),
    ("LightHops 0", |f, _| f.light_hops = 0),
    ("LightHops 1", |f, _| f.light_hops = 1),
    ("LightHops 2", |f, _| f.light_hops = 2),
    ("LightHops 4", |f, _| f.light_hops = 4),
    ("LightHops 2 + mirror", |f, s| {
        f.light_hops = 2;
        make_a_mirror(s);
    }),
    ("LightHops 2 + Bounces 1", |f, _| {
        f.light_hops = 2;
        f.bounces = 1;
    }),
    ("LightHops 2 + Bounces 1, 4 spp", |f, _| {
        f.light_hops = 2;
        f.bounces = 1;
        f.samples_per_pixel = 4;
    }),
];

/// The largest non-portal instance becomes a half mirror.
fn make_a_mirror(scene: &mut accel::FlatScene) {
    let det = |i: &accel::layout::Instance| {
        let m = accel::rows_to_affine(&i.world_from_object);
        m.matrix3.determinant().abs()
    };
    if let Some(i) = scene
        .instances
        .iter_mut()
        .filter(|i| i.link == accel::layout::NO_LINK)
        .max_by(|a, b| det(a).total_cmp(&det(b)))
    {
        i.mirror = 0.5;
    }
}

fn main() {
    let _bar = progress::shown();
    let runs = runs(5);
    let (width, height) = size_from_env("RAYGATE_BENCH_SIZE", (320, 180));
    let gpu = GpuTimer::new();
    say!("# Cost of the lighting features\n");
    say!(
        "Machine: {}. GPU adapter: {}. {width}x{height}, median of {runs} frames; CPU: the reference tracer on every core.\n",
        machine(),
        gpu.as_ref().map_or("none".into(), |g| g.adapter())
    );
    say!("| level | variant | light paths | kernel ms | × shadows off | CPU ms | × shadows off |");
    say!("|---|---|---|---|---|---|---|");
    for name in ["scene0-colour.txt", "dark-room.txt"] {
        let (_, accel, start) = start_view(name, width, height);
        let mut base = None;
        for (variant, change) in VARIANTS {
            let mut frame = start;
            let mut scene = accel.flat.clone();
            change(&mut frame, &mut scene);
            let paths = accel::LightPaths::new(&scene, &frame).paths.len();
            let kernel_ms = gpu.as_ref().map(|g| {
                let mut renderer = g.renderer(&scene, &frame);
                GpuTimer::time(&mut renderer, &frame, runs).ms
            });
            let cpu_ms = median_ms(runs, || {
                std::hint::black_box(trace::render(&scene, &frame));
            });
            let (k0, c0) = *base.get_or_insert((kernel_ms, cpu_ms));
            let fmt = |ms: Option<f64>, ms0: Option<f64>| match (ms, ms0) {
                (Some(ms), Some(ms0)) => format!("{ms:.1} | {:.2}×", ms / ms0),
                _ => "– | –".into(),
            };
            say!(
                "| {name} | {variant} | {paths} | {} | {} |",
                fmt(kernel_ms, k0),
                fmt(Some(cpu_ms), Some(c0))
            );
        }
    }
}
