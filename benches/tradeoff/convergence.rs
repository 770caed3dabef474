//! Error against samples with diffuse bounces: the dark room with
//! `% Bounces: 2` on the CPU reference tracer at 1, 4, 16, 64 and 256
//! samples per pixel against a high-sample render of the same frame, RMS
//! error and mean FLIP, and the slope of log error against log samples
//! (Monte Carlo noise falls as 1/√n: slope −0.5). On the CPU reference
//! only: the curve is the estimator's, which the kernel matches within the
//! parity tolerance (tests/light_gpu.rs), and the kernel's time on a CPU
//! adapter says little.
//!
//! Then the bias of stopping after a few bounces: the same frame at 0 to 12
//! bounces against the most the tracer takes.
//!
//! Small by default so the bench stays short: `RAYGATE_CONVERGENCE_SIZE`
//! (`WxH`) and `RAYGATE_CONVERGENCE_REFERENCE` (samples of the reference)
//! make it larger; `RAYGATE_CONVERGENCE_BOUNCES` measures the curve at
//! another bounce count (plotted to `tradeoff_convergence_b<N>.png`).

use crate::progress::say;

use std::path::PathBuf;

use accel::{BuildQuality, SceneAccel};
use image::RgbaImage;

use super::flip_mean;
use crate::support::plot::{Series, log_log};
use crate::support::{level, median_ms, size_from_env};
use trace::RenderSettings;
use world::Camera;

/// The sample counts of the curve.
pub const SAMPLES: [u32; 5] = [1, 4, 16, 64, 256];
/// Bounces of the measured level by default (the dark room has none of
/// its own).
pub const BOUNCES: u32 = 2;

fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Root mean square difference over every colour channel, in 1/255 units.
pub fn rms(a: &RgbaImage, b: &RgbaImage) -> f64 {
    let (mut sum, mut n) = (0.0f64, 0u64);
    for (p, q) in a.pixels().zip(b.pixels()) {
        for c in 0..3 {
            let d = p[c] as f64 - q[c] as f64;
            sum += d * d;
            n += 1;
        }
    }
    (sum / n.max(1) as f64).sqrt()
}

/// Least-squares slope of ln y against ln x.
pub fn log_log_slope(points: &[(f64, f64)]) -> f64 {
    let logs: Vec<(f64, f64)> = points.iter().map(|&(x, y)| (x.ln(), y.ln())).collect();
    let n = logs.len() as f64;
    let (mx, my) = logs
        .iter()
        .fold((0.0, 0.0), |(a, b), &(x, y)| (a + x / n, b + y / n));
    let (sxy, sxx) = logs.iter().fold((0.0, 0.0), |(a, b), &(x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    sxy / sxx
}

pub fn run(runs: usize) {
    let (width, height) = size_from_env("RAYGATE_CONVERGENCE_SIZE", (64, 36));
    let reference_samples: u32 = env_or("RAYGATE_CONVERGENCE_REFERENCE", 4096);
    let bounces: u32 = env_or("RAYGATE_CONVERGENCE_BOUNCES", BOUNCES);
    let render_at = renderer(width, height);
    let render = |samples| render_at(samples, bounces);
    let t = std::time::Instant::now();
    let reference = render(reference_samples);
    let reference_s = t.elapsed().as_secs_f64();

    say!("## Error against samples with bounces (dark-room.txt, % Bounces: {bounces})\n");
    say!(
        "CPU reference tracer, {width}x{height}, 64 hops; reference: {reference_samples} samples per pixel ({reference_s:.1} s); median of {runs} renders.\n"
    );
    say!("| samples/pixel | CPU ms | RMS error (1/255) | 1/√n from 1 sample | mean FLIP |");
    say!("|---|---|---|---|---|");
    let (mut rms_points, mut flip_points) = (Vec::new(), Vec::new());
    for n in SAMPLES {
        let ms = median_ms(runs, || {
            render(n);
        });
        let image = render(n);
        let e = rms(&reference, &image);
        let flip = flip_mean(&reference, &image) as f64;
        let expected = rms_points
            .first()
            .map_or(e, |&(_, e1): &(f64, f64)| e1 / (n as f64).sqrt());
        say!("| {n} | {ms:.1} | {e:.2} | {expected:.2} | {flip:.4} |");
        rms_points.push((n as f64, e));
        flip_points.push((n as f64, flip));
    }
    let (rms_slope, flip_slope) = (log_log_slope(&rms_points), log_log_slope(&flip_points));
    say!(
        "\nFitted log-log slope: RMS error {rms_slope:.3}, mean FLIP {flip_slope:.3} (1/√n: −0.5).\n"
    );
    let e1 = rms_points[0].1;
    let expected = Series {
        name: "1/√n through the 1-sample RMS".into(),
        points: SAMPLES
            .iter()
            .map(|&n| (n as f64, e1 / (n as f64).sqrt()))
            .collect(),
    };
    let name = match bounces {
        BOUNCES => "tradeoff_convergence.png".to_string(),
        b => format!("tradeoff_convergence_b{b}.png"),
    };
    let plot = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("benches")
        .join(&name);
    log_log(
        &plot,
        &format!("dark room, {bounces} bounces, {width}x{height}: error against samples (CPU)"),
        "samples per pixel",
        "error against the reference",
        &[
            (
                Series {
                    name: format!("RMS error, 1/255 (slope {rms_slope:.2})"),
                    points: rms_points,
                },
                false,
            ),
            (expected, true),
            (
                Series {
                    name: format!("mean FLIP (slope {flip_slope:.2})"),
                    points: flip_points,
                },
                false,
            ),
        ],
    )
    .unwrap();
    say!("Plot: benches/{name}\n");
    bounce_depth(|b| render_at(BOUNCE_DEPTH_SAMPLES, b), runs);
}

/// Samples per pixel of the bounce-depth table.
const BOUNCE_DEPTH_SAMPLES: u32 = 64;
/// The deepest bounce count, the table's reference.
const DEEPEST: u32 = scene::limits::MAX_BOUNCES;

/// The dark room's start view on the CPU reference at 64 hops, as a
/// function of (samples per pixel, bounces).
fn renderer(width: u32, height: u32) -> impl Fn(u32, u32) -> RgbaImage {
    let base = level("dark-room.txt");
    let camera = Camera::from_spec(&base.start_camera());
    let mut accel = SceneAccel::build(&base, BuildQuality::Medium);
    accel.set_origin(camera.eye);
    move |samples, bounces| {
        let level = scene::Level {
            bounces,
            ..base.clone()
        };
        let settings = RenderSettings {
            width,
            height,
            max_hops: 64,
            samples_per_pixel: samples,
            ..RenderSettings::default()
        };
        let frame = world::frame(&level, &camera, &settings, camera.eye);
        trace::render(&accel.flat, &frame).0
    }
}

/// How much light the bounces past each count still carry: every count
/// rendered with the same samples (so the same first segments, and the
/// difference is the deeper bounces' light, not noise) against
/// [`DEEPEST`] bounces.
fn bounce_depth(render: impl Fn(u32) -> RgbaImage, runs: usize) {
    let deepest = render(DEEPEST);
    let mean = |img: &RgbaImage| {
        img.pixels()
            .map(|p| (p[0] as f64 + p[1] as f64 + p[2] as f64) / 3.0)
            .sum::<f64>()
            / (img.width() * img.height()) as f64
    };
    say!(
        "Bounce depth: the same frame at {BOUNCE_DEPTH_SAMPLES} samples per pixel against {DEEPEST} bounces (mean pixel {:.1}/255).\n",
        mean(&deepest)
    );
    say!("| bounces | CPU ms | mean light missing (1/255) | RMS difference (1/255) |");
    say!("|---|---|---|---|");
    for b in [0, 1, 2, 4, 8, 12] {
        let ms = median_ms(runs, || {
            render(b);
        });
        let image = render(b);
        let (mut sum, mut n) = (0.0f64, 0u64);
        for (p, q) in deepest.pixels().zip(image.pixels()) {
            for c in 0..3 {
                sum += p[c] as f64 - q[c] as f64;
                n += 1;
            }
        }
        say!(
            "| {b} | {ms:.1} | {:.2} | {:.2} |",
            sum / n as f64,
            rms(&deepest, &image)
        );
    }
    say!();
}
