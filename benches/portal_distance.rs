//! Frame time against distance to a portal (the seed's Figure 18), on the
//! GPU kernel and the CPU reference in one run, plus the primary-ray
//! throughput of the kernel against obvhs' own single-threaded CPU
//! traversal of the same rays. Sweeps scene0's sphere, the bunny portal
//! and a door of the large level (`levels/large.txt`).
//! `cargo bench --bench portal_distance` (fewer frames per point with
//! `RAYGATE_BENCH_RUNS`); writes benches/portal_distance.png.

#[path = "support/progress.rs"]
mod progress;
use progress::say;

mod support;

use std::path::PathBuf;
use std::time::Instant;

use accel::{BuildQuality, SceneAccel};
use glam::{DVec3, Vec3A};
use support::gpu::GpuTimer;
use support::plot::{Series, lines};
use support::*;
use trace::RenderSettings;
use world::Camera;

const WIDTH: u32 = 640;
const HEIGHT: u32 = 360;

struct Sweep {
    level: &'static str,
    /// Portal centre and the direction the camera backs away along (level
    /// coordinates), and the portal's radius-ish size (distance 0 = centre).
    centre: [f64; 3],
    away: [f64; 3],
    distances: &'static [f64],
}

const SWEEPS: [Sweep; 3] = [
    Sweep {
        level: "scene0-colour.txt",
        centre: [0.0, 0.0, 8.49],
        away: [0.0, 0.02, -1.0],
        distances: &[10.0, 8.0, 6.0, 4.0, 3.0, 2.0, 1.5, 1.2, 1.05],
    },
    Sweep {
        level: "bunny-portal.txt",
        centre: [0.0, 0.8, 0.0],
        away: [0.0, 0.1, -1.0],
        distances: &[12.0, 8.0, 6.0, 4.0, 3.0, 2.0, 1.5, 1.0, 0.7],
    },
    // Room (0, 0)'s east door, walked up to from the west wall: the
    // doorways along the row line up, so the door shows the rooms beyond.
    Sweep {
        level: "large.txt",
        centre: [11.98, 1.5, 6.0],
        away: [-1.0, 0.02, 0.0],
        distances: &[10.0, 8.0, 6.0, 4.0, 3.0, 2.0, 1.5, 1.0, 0.6],
    },
];

fn main() {
    let _bar = progress::shown();
    let runs = runs(5);
    let gpu = GpuTimer::new();
    let adapter = gpu.as_ref().map_or("none".to_string(), |g| g.adapter());
    say!("# Portal distance sweep\n");
    say!(
        "Machine: {}. GPU adapter: {adapter}. {WIDTH}x{HEIGHT}, max_hops 16, median of {runs} frames.\n",
        machine()
    );
    let mut series = Vec::new();
    for sweep in &SWEEPS {
        let started = Instant::now();
        let level = level(sweep.level);
        let mut accel = SceneAccel::build(&level, BuildQuality::default());
        say!("## {}\n", sweep.level);
        say!(
            "| distance | portal pixels | rays / pixel | GPU ms/frame | GPU Mrays/s | CPU ms/frame | CPU Mrays/s |"
        );
        say!("|---|---|---|---|---|---|---|");
        let centre = scene::unity::point(sweep.centre);
        let away = scene::unity::point(sweep.away).normalize();
        let settings = RenderSettings {
            width: WIDTH,
            height: HEIGHT,
            ..RenderSettings::default()
        };
        let mut renderer = None;
        let (mut gpu_pts, mut cpu_pts) = (Vec::new(), Vec::new());
        for &d in sweep.distances {
            let cam = Camera::look_at(centre + away * d, centre, 60.0);
            accel.set_origin(cam.eye);
            let frame = world::frame(&level, &cam, &settings, accel.origin());
            let cpu_ms = median_ms(runs, || {
                trace::render(&accel.flat, &frame);
            });
            let (_, stats) = trace::render(&accel.flat, &frame);
            let pixels = (WIDTH * HEIGHT) as f64;
            let gpu_cols = match &gpu {
                Some(g) => {
                    let r = renderer.get_or_insert_with(|| g.renderer(&accel.flat, &frame));
                    r.update_dynamic(&accel.flat).unwrap();
                    let f = GpuTimer::time(r, &frame, runs);
                    // The kernel counts its own rays; a pixel on a portal's
                    // rim may round the other way, nothing more.
                    let drift = f.rays.abs_diff(stats.rays) as f64 / stats.rays as f64;
                    assert!(
                        drift < 1e-3,
                        "GPU traced {} rays, CPU {}",
                        f.rays,
                        stats.rays
                    );
                    gpu_pts.push((d, f.ms));
                    format!("{:.1} | {:.2}", f.ms, f.rays as f64 / f.ms / 1e3)
                }
                None => "— | —".into(),
            };
            cpu_pts.push((d, cpu_ms));
            say!(
                "| {d} | {:.1}% | {:.3} | {gpu_cols} | {cpu_ms:.1} | {:.2} |",
                100.0 * stats.portal_pixels as f64 / pixels,
                stats.rays as f64 / pixels,
                stats.rays as f64 / cpu_ms / 1e3
            );
        }
        say!(
            "\nSweep time (load, build, every frame): {:.0} s\n",
            started.elapsed().as_secs_f64()
        );
        if !gpu_pts.is_empty() {
            series.push(Series {
                name: format!("{} GPU", sweep.level),
                points: gpu_pts,
            });
        }
        series.push(Series {
            name: format!("{} CPU", sweep.level),
            points: cpu_pts,
        });
    }
    let plot = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("benches/portal_distance.png");
    lines(
        &plot,
        &format!(
            "ms/frame against distance to the portal ({WIDTH}x{HEIGHT}, GPU: {})",
            adapter.split(" (").next().unwrap_or("")
        ),
        "camera distance to portal centre",
        "ms / frame",
        &series,
    )
    .unwrap();
    say!("Plot: benches/portal_distance.png\n");

    primary_throughput(gpu.as_ref(), runs);
}

/// Primary rays alone, portal-free views at 1280x720: kernel Mrays/s
/// against obvhs' Bvh2 traversal of the same world-space rays on one core.
fn primary_throughput(gpu: Option<&GpuTimer>, runs: usize) {
    say!("## Primary rays, 1280x720, portal-free\n");
    say!(
        "| view | triangles | GPU Mrays/s | CPU reference Mrays/s (all cores) | obvhs Bvh2 Mrays/s (1 thread) | GPU / obvhs |"
    );
    say!("|---|---|---|---|---|---|");
    let level = level("bunny-igea.txt");
    let views = [
        ("bunny", 0usize, [-1.2, 0.75, -2.6], [-1.2, 0.75, 0.0]),
        ("igea", 1usize, [1.1, 1.0, -2.2], [1.1, 1.0, 0.0]),
    ];
    for (name, instance, eye, target) in views {
        let mut accel = SceneAccel::build(&level, BuildQuality::default());
        let cam = Camera::look_at(scene::unity::point(eye), scene::unity::point(target), 40.0);
        accel.set_origin(cam.eye);
        let settings = RenderSettings {
            width: 1280,
            height: 720,
            max_hops: 0,
            ..RenderSettings::default()
        };
        let frame = world::frame(&level, &cam, &settings, accel.origin());
        let rays = (1280 * 720) as f64;
        let gpu_mrays = gpu.map(|g| {
            let mut r = g.renderer(&accel.flat, &frame);
            let f = GpuTimer::time(&mut r, &frame, runs);
            f.rays as f64 / f.ms / 1e3
        });
        let cpu_ms = median_ms(runs, || {
            trace::render(&accel.flat, &frame);
        });

        // obvhs over the mesh's triangles placed in the same (camera-
        // relative) world space, traversing the very same primary rays.
        let inst = &level.instances[instance];
        let mut to_world = inst.world_from_object;
        to_world.translation -= accel.origin();
        let mesh = &level.meshes[inst.mesh];
        let tris: Vec<obvhs::triangle::Triangle> = mesh
            .triangles
            .iter()
            .map(|t| {
                let p = |i: u32| {
                    Vec3A::from(
                        to_world
                            .transform_point3(mesh.positions[i as usize].as_dvec3())
                            .as_vec3(),
                    )
                };
                obvhs::triangle::Triangle {
                    v0: p(t[0]),
                    v1: p(t[1]),
                    v2: p(t[2]),
                }
            })
            .collect();
        let bvh = obvhs::bvh2::builder::build_bvh2_from_tris(
            &tris,
            obvhs::BvhBuildParams::medium_build(),
            &mut Default::default(),
        );
        let ordered: Vec<_> = bvh
            .primitive_indices
            .iter()
            .map(|&i| tris[i as usize])
            .collect();
        let primary: Vec<obvhs::ray::Ray> = (0..720)
            .flat_map(|y| (0..1280).map(move |x| (x, y)))
            .map(|(x, y)| {
                let r = trace::primary_ray(&frame, x, y, 0);
                obvhs::ray::Ray::new_inf(r.origin.into(), r.dir.into())
            })
            .collect();
        let mut hits = 0usize;
        let obvhs_ms = median_ms(runs, || {
            hits = 0;
            let t = Instant::now();
            for ray in &primary {
                let mut hit = obvhs::ray::RayHit::none();
                if bvh.ray_traverse(*ray, &mut hit, |r, id| ordered[id].intersect(r)) {
                    hits += 1;
                }
            }
            std::hint::black_box(t);
        });
        let obvhs_mrays = rays / obvhs_ms / 1e3;
        let (gpu_col, ratio) = match gpu_mrays {
            Some(g) => (format!("{g:.2}"), format!("{:.2}×", g / obvhs_mrays)),
            None => ("—".into(), "—".into()),
        };
        say!(
            "| {name} ({:.0}% of rays hit it) | {} | {gpu_col} | {:.2} | {obvhs_mrays:.2} | {ratio} |",
            100.0 * hits as f64 / rays,
            mesh.triangles.len(),
            rays / cpu_ms / 1e3,
        );
        let _ = DVec3::ZERO;
    }
    say!();
}
