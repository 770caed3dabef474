//! Speed against accuracy, measured. For each view a reference image from
//! the CPU reference tracer at high quality (64 hops, 16 samples per pixel);
//! every cheaper setting is timed on the GPU kernel and the CPU reference
//! and scored against it by mean FLIP (nv-flip) and by the fraction of
//! pixels off by more than 2/255. Prints a table per view with the Pareto
//! front over (GPU ms, FLIP) and writes benches/tradeoff_<view>.png.
//! Then the path-traced error-against-samples curve (`convergence.rs`),
//! plotted to benches/tradeoff_convergence.png.
//! `cargo bench --bench tradeoff`; `-- convergence` or `-- fronts` runs
//! one part alone.

#[path = "support/progress.rs"]
mod progress;
use progress::say;

#[path = "tradeoff/convergence.rs"]
mod convergence;
mod support;

use std::path::PathBuf;

use accel::{BuildQuality, SceneAccel};
use image::RgbaImage;
use image::imageops::FilterType;
use support::gpu::GpuTimer;
use support::plot::{pareto, pareto_front};
use support::*;
use trace::RenderSettings;
use world::Camera;

const WIDTH: u32 = 480;
const HEIGHT: u32 = 270;

#[derive(Clone, Copy)]
struct Setting {
    label: &'static str,
    knob: &'static str,
    settings: RenderSettings,
    /// Render at this fraction of the size, then upscale (bilinear).
    scale: f32,
    quality: BuildQuality,
}

fn base() -> RenderSettings {
    RenderSettings {
        width: WIDTH,
        height: HEIGHT,
        ..RenderSettings::default()
    }
}

fn settings_list() -> Vec<Setting> {
    let b = base();
    let s = |label, knob, settings, scale| Setting {
        label,
        knob,
        settings,
        scale,
        quality: BuildQuality::Medium,
    };
    let mut v = Vec::new();
    for (label, hops) in [
        ("hops 1", 1),
        ("hops 2", 2),
        ("hops 4", 4),
        ("hops 8", 8),
        ("hops 16", 16),
        ("hops 32", 32),
        ("hops 64", 64),
    ] {
        v.push(s(
            label,
            "max_hops",
            RenderSettings {
                max_hops: hops,
                ..b
            },
            1.0,
        ));
    }
    for (label, n) in [("spp 4", 4), ("spp 16", 16)] {
        v.push(s(
            label,
            "samples/pixel",
            RenderSettings {
                samples_per_pixel: n,
                ..b
            },
            1.0,
        ));
    }
    for (label, scale) in [("scale 0.5", 0.5), ("scale 0.75", 0.75)] {
        v.push(s(label, "render scale", b, scale));
    }
    for (label, eps) in [
        ("fixed eps 1e-2", 1e-2),
        ("fixed eps 1e-3", 1e-3),
        ("fixed eps 1e-5", 1e-5),
        ("no offset", 0.0),
    ] {
        v.push(s(
            label,
            "ray offset",
            RenderSettings {
                t_min_relative: 0.0,
                t_min_absolute: eps,
                ..b
            },
            1.0,
        ));
    }
    v.push(s(
        "exact MT (tol 0)",
        "intersection",
        RenderSettings {
            edge_tolerance: 0.0,
            ..b
        },
        1.0,
    ));
    v.push(s(
        "MT tol 1e-4",
        "intersection",
        RenderSettings {
            edge_tolerance: 1e-4,
            ..b
        },
        1.0,
    ));
    for q in [BuildQuality::Fastest, BuildQuality::VerySlow] {
        v.push(Setting {
            label: if q == BuildQuality::Fastest {
                "BVH fastest"
            } else {
                "BVH very slow"
            },
            knob: "BVH build",
            settings: b,
            scale: 1.0,
            quality: q,
        });
    }
    v.push(s(
        "hops 4 + scale 0.75",
        "combination",
        RenderSettings { max_hops: 4, ..b },
        0.75,
    ));
    v.push(s(
        "hops 8 + spp 4",
        "combination",
        RenderSettings {
            max_hops: 8,
            samples_per_pixel: 4,
            ..b
        },
        1.0,
    ));
    v.push(s(
        "hops 16 + spp 4 + scale 0.75",
        "combination",
        RenderSettings {
            samples_per_pixel: 4,
            ..b
        },
        0.75,
    ));
    v.push(s(
        "hops 64 + spp 16 (= reference)",
        "combination",
        RenderSettings {
            max_hops: 64,
            samples_per_pixel: 16,
            ..b
        },
        1.0,
    ));
    v
}

/// The `raygate render --quality` preset a row is (src/preset.rs). These
/// views are lit, so `exact` adds bounces there; the row is its hops and
/// samples, and the bounces are the convergence part's.
fn preset_of(label: &str) -> &'static str {
    match label {
        "scale 0.5" => "fast",
        "hops 16" => "balanced",
        "hops 64 + spp 16 (= reference)" => "exact without bounces",
        _ => "",
    }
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

fn upscale(img: RgbaImage) -> RgbaImage {
    if img.dimensions() == (WIDTH, HEIGHT) {
        img
    } else {
        image::imageops::resize(&img, WIDTH, HEIGHT, FilterType::Triangle)
    }
}

fn main() {
    let _bar = progress::shown();
    let runs = runs(3);
    let part: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    if part.as_deref() != Some("convergence") {
        fronts(runs);
    }
    if part.as_deref() != Some("fronts") {
        convergence::run(runs);
    }
}

/// The Pareto fronts of every knob, per view.
fn fronts(runs: usize) {
    let gpu = GpuTimer::new();
    let adapter = gpu.as_ref().map_or("none".to_string(), |g| g.adapter());
    say!("# Speed against accuracy\n");
    say!(
        "Machine: {}. GPU adapter: {adapter}. {WIDTH}x{HEIGHT}; median of {runs} frames. Reference: CPU reference tracer, 64 hops, 16 samples per pixel.\n",
        machine()
    );
    let views = [
        ("corridor", "corridor.txt", None),
        (
            "scene0",
            "scene0-colour.txt",
            Some(([0.0, 0.1, 6.6], [0.0, 0.0, 8.49], 60.0)),
        ),
    ];
    for (name, file, cam) in views {
        let level = level(file);
        let camera = match cam {
            Some((eye, target, fov)) => {
                Camera::look_at(scene::unity::point(eye), scene::unity::point(target), fov)
            }
            None => Camera::from_spec(&level.start_camera()),
        };
        let mut accels: Vec<(BuildQuality, SceneAccel)> = Vec::new();
        let mut accel_for = |q: BuildQuality| -> SceneAccel {
            if let Some((_, a)) = accels.iter().find(|(k, _)| *k == q) {
                return a.clone();
            }
            let mut a = SceneAccel::build(&level, q);
            a.set_origin(camera.eye);
            accels.push((q, a.clone()));
            a
        };
        let reference_settings = RenderSettings {
            max_hops: 64,
            samples_per_pixel: 16,
            ..base()
        };
        let reference_accel = accel_for(BuildQuality::Medium);
        let reference = trace::render(
            &reference_accel.flat,
            &world::frame(&level, &camera, &reference_settings, camera.eye),
        )
        .0;

        say!("## {name} ({file})\n");
        say!("| knob | setting | GPU ms | CPU ms | mean FLIP | pixels > 2/255 | Pareto | preset |");
        say!("|---|---|---|---|---|---|---|---|");
        let mut points = Vec::new();
        let mut rows = Vec::new();
        let mut renderer: Option<(BuildQuality, ::gpu::Renderer)> = None;
        for st in settings_list() {
            let accel = accel_for(st.quality);
            let sized = RenderSettings {
                width: ((WIDTH as f32 * st.scale).round() as u32).max(1),
                height: ((HEIGHT as f32 * st.scale).round() as u32).max(1),
                ..st.settings
            };
            let frame = world::frame(&level, &camera, &sized, camera.eye);
            let cpu_ms = median_ms(runs, || {
                trace::render(&accel.flat, &frame);
            });
            let cpu_image = upscale(trace::render(&accel.flat, &frame).0);
            let (gpu_ms, image) = match &gpu {
                Some(g) => {
                    if renderer.as_ref().is_none_or(|(q, _)| *q != st.quality) {
                        renderer = Some((st.quality, g.renderer(&accel.flat, &frame)));
                    }
                    let r = &mut renderer.as_mut().unwrap().1;
                    if r.size() != (sized.width, sized.height) {
                        r.resize(sized.width, sized.height).unwrap();
                    }
                    let f = GpuTimer::time(r, &frame, runs);
                    (Some(f.ms), upscale(r.render(&frame).unwrap().image))
                }
                None => (None, cpu_image),
            };
            let flip = flip_mean(&reference, &image);
            let wrong = trace::diff::diff(&reference, &image, trace::diff::PARITY_THRESHOLD)
                .differing_fraction();
            let time = gpu_ms.unwrap_or(cpu_ms);
            points.push((st.label.to_string(), time, flip as f64));
            rows.push((st, gpu_ms, cpu_ms, flip, wrong));
        }
        let front = pareto_front(&points);
        for (i, (st, gpu_ms, cpu_ms, flip, wrong)) in rows.iter().enumerate() {
            say!(
                "| {} | {} | {} | {cpu_ms:.1} | {flip:.4} | {:.2}% | {} | {} |",
                st.knob,
                st.label,
                gpu_ms.map_or("—".into(), |m| format!("{m:.1}")),
                wrong * 100.0,
                if front.contains(&i) { "front" } else { "" },
                preset_of(st.label)
            );
        }
        say!();
        let plot =
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("benches/tradeoff_{name}.png"));
        pareto(
            &plot,
            &format!(
                "{name}: GPU ms/frame ({}) against mean FLIP",
                adapter.split(" (").next().unwrap_or("")
            ),
            &points,
            &front,
        )
        .unwrap();
        say!("Plot: benches/tradeoff_{name}.png\n");
    }
}
