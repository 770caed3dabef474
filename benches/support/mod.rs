//! Timing helpers shared by the benches: medians of repeated runs, since
//! these machines are noisy.
#![allow(dead_code)]

pub mod gpu;
pub mod plot;

use std::path::PathBuf;
use std::time::Instant;

use scene::Level;

pub fn level(name: &str) -> Level {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("levels")
        .join(name);
    Level::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A level's start view at `width`×`height`, camera-relative: the level,
/// its acceleration data and the frame both tracers render.
pub fn start_view(
    name: &str,
    width: u32,
    height: u32,
) -> (Level, accel::SceneAccel, accel::layout::Frame) {
    let mut world = world::World::new(level(name));
    let settings = trace::RenderSettings {
        width,
        height,
        ..trace::RenderSettings::default()
    };
    let frame = world
        .frame(&world.camera(), &settings)
        .unwrap_or_else(|e| panic!("{e}"));
    (world.level().clone(), world.accel().clone(), frame)
}

/// Median wall time of `runs` calls of `f`, in milliseconds.
pub fn median_ms(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..runs.max(1))
        .map(|_| {
            let t = Instant::now();
            f();
            let ms = t.elapsed().as_secs_f64() * 1e3;
            crate::progress::tick();
            ms
        })
        .collect();
    median(&mut times)
}

pub fn median(values: &mut [f64]) -> f64 {
    values.sort_by(|a, b| a.total_cmp(b));
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// Runs count from `RAYGATE_BENCH_RUNS`, else `default`.
pub fn runs(default: usize) -> usize {
    std::env::var("RAYGATE_BENCH_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// A `WxH` size from environment variable `var`, else `default`.
pub fn size_from_env(var: &str, default: (u32, u32)) -> (u32, u32) {
    std::env::var(var)
        .ok()
        .and_then(|s| {
            let (w, h) = s.split_once('x')?;
            Some((w.parse().ok()?, h.parse().ok()?))
        })
        .unwrap_or(default)
}

pub fn machine() -> String {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    format!("{cpu}, {cores} cores")
}
