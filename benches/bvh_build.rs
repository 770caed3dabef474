//! BVH build quality against build time, traversal time and the frame-time
//! break-even point (CPU reference tracer), and build times of the inputs
//! that used to degenerate. `cargo bench --bench bvh_build [-- SECTION...]`
//! with sections `per-mesh`, `quality`, `extremes` (default: all).

#[path = "support/progress.rs"]
mod progress;
use progress::say;

mod support;

use std::path::PathBuf;

use accel::{BuildQuality, MeshBvh, SceneAccel};
use glam::Vec3;
use scene::{Level, Mesh};
use support::*;
use trace::RenderSettings;
use world::Camera;

/// Unit cubes at `positions` (level coordinates).
fn cubes(positions: impl Iterator<Item = [f64; 3]>) -> Level {
    let mut text = String::new();
    for [x, y, z] in positions {
        text.push_str(&format!("cube {x} {y} {z} 0 0 0 1 1 1\n"));
    }
    let models = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("levels/models");
    Level::parse(&text, "cubes", &models).unwrap_or_else(|e| panic!("{e}"))
}

/// A convex polygon of `corners` fanned from one corner: long thin
/// triangles sharing a vertex.
fn fan(corners: usize) -> Mesh {
    let positions: Vec<Vec3> = (0..corners)
        .map(|k| {
            let a = std::f32::consts::TAU * k as f32 / corners as f32;
            Vec3::new(a.cos(), a.sin(), 0.0)
        })
        .collect();
    Mesh {
        normals: vec![Vec3::Z; corners],
        triangles: (1..corners as u32 - 1).map(|k| [0, k, k + 1]).collect(),
        positions,
    }
}

/// Top-level builds of many instances (`SceneAccel::build`'s top-level
/// time) and the bottom level of the polygon fan, Medium quality.
fn extremes(runs: usize) {
    say!("## Inputs that used to degenerate (Medium, median of {runs})\n");
    say!("| input | primitives | build ms | depth |");
    say!("|---|---|---|---|");
    let grid = |i: usize| [3.0 * (i % 317) as f64, 0.0, 3.0 * (i / 317) as f64];
    let levels: [(&str, Level); 6] = [
        (
            "instances in a row",
            cubes((0..10_000).map(|i| [3.0 * i as f64, 0.0, 0.0])),
        ),
        (
            "instances in a row",
            cubes((0..30_000).map(|i| [3.0 * i as f64, 0.0, 0.0])),
        ),
        (
            "instances in a row",
            cubes((0..100_000).map(|i| [3.0 * i as f64, 0.0, 0.0])),
        ),
        ("instances on a grid", cubes((0..100_000).map(grid))),
        (
            "coincident instances",
            cubes(std::iter::repeat_n([0.0; 3], 100_000)),
        ),
        (
            "nearly coincident instances",
            cubes((0..100_000).map(|i| [i as f64 * 1e-9, 0.0, 0.0])),
        ),
    ];
    for (what, level) in &levels {
        let mut times = Vec::new();
        let mut depth = 0;
        for _ in 0..runs {
            let accel = SceneAccel::build(level, BuildQuality::Medium);
            times.push(accel.times.tlas.as_secs_f64() * 1e3);
            depth = accel.flat.tlas_depth;
        }
        let n = level.instances.len();
        say!(
            "| {what} (top level) | {n} | {:.2} | {depth} |",
            median(&mut times)
        );
    }
    let mesh = fan(50_000);
    let mut depth = 0;
    let ms = median_ms(runs, || {
        depth = MeshBvh::build(&mesh, BuildQuality::Medium).depth
    });
    say!(
        "| 50,000-corner polygon fan (mesh) | {} | {ms:.2} | {depth} |",
        mesh.triangles.len()
    );
    say!();
}

/// Bottom-level build time of each distinct mesh, Medium quality, against
/// obvhs' Medium build (what accel used before) of the same triangles, the
/// two interleaved so both see the same machine load.
fn per_mesh(runs: usize) {
    say!("## Bottom-level build per mesh (Medium, median of {runs})\n");
    say!("| level | mesh | triangles | build ms | obvhs Medium ms | depth | obvhs depth |");
    say!("|---|---|---|---|---|---|---|");
    for name in ["scene0.txt", "bunny-igea.txt"] {
        let level = level(name);
        let (mut total, mut total_obvhs) = (0.0, 0.0);
        for (mesh, model) in level.meshes.iter().zip(&level.mesh_names) {
            let tris: Vec<obvhs::triangle::Triangle> = mesh
                .triangles
                .iter()
                .map(|t| {
                    let [v0, v1, v2] = t.map(|i| mesh.positions[i as usize].into());
                    obvhs::triangle::Triangle { v0, v1, v2 }
                })
                .collect();
            let (mut ours, mut theirs) = (Vec::new(), Vec::new());
            let (mut depth, mut obvhs_depth) = (0, 0);
            for _ in 0..runs {
                ours.push(median_ms(1, || {
                    depth = accel::MeshBvh::build(mesh, BuildQuality::Medium).depth;
                }));
                theirs.push(median_ms(1, || {
                    let params = obvhs::BvhBuildParams::medium_build();
                    let bvh = obvhs::bvh2::builder::build_bvh2_from_tris(
                        &tris,
                        params,
                        &mut Default::default(),
                    );
                    obvhs_depth = bvh.depth(0);
                }));
            }
            let (ms, obvhs_ms) = (median(&mut ours), median(&mut theirs));
            total += ms;
            total_obvhs += obvhs_ms;
            say!(
                "| {name} | {model} | {} | {ms:.2} | {obvhs_ms:.2} | {depth} | {obvhs_depth} |",
                mesh.triangles.len()
            );
        }
        say!(
            "| {name} | all {} meshes | | {total:.2} | {total_obvhs:.2} | | |",
            level.meshes.len()
        );
    }
    say!();
}

fn main() {
    let _bar = progress::shown();
    let runs = runs(5);
    let sections: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let wanted = |s: &str| sections.is_empty() || sections.iter().any(|a| a == s);
    if wanted("per-mesh") {
        per_mesh(runs);
    }
    if wanted("extremes") {
        extremes(runs);
    }
    if wanted("quality") {
        quality(runs);
    }
}

/// Each quality's build time against its frame time on three levels.
fn quality(runs: usize) {
    say!(
        "# BVH build quality (CPU reference tracer, {}; median of {runs})\n",
        machine()
    );
    for (name, w, h) in [
        ("scene0-colour.txt", 640, 360),
        ("bunny-igea.txt", 640, 360),
        ("bunny-portal.txt", 640, 360),
    ] {
        let level = level(name);
        let tris: usize = level
            .instances
            .iter()
            .map(|i| level.meshes[i.mesh].triangles.len())
            .sum();
        say!(
            "## {name} ({} instances, {tris} instance triangles, {w}x{h})\n",
            level.instances.len()
        );
        say!(
            "| quality | BLAS build ms | TLAS build ms | max depth | CPU frame ms | break-even vs fastest (frames) |"
        );
        say!("|---|---|---|---|---|---|");
        let camera = Camera::from_spec(&level.start_camera());
        let settings = RenderSettings {
            width: w,
            height: h,
            ..RenderSettings::default()
        };
        let mut fastest: Option<(f64, f64)> = None;
        for q in BuildQuality::ALL {
            let mut blas = Vec::new();
            let mut tlas = Vec::new();
            let mut accel = None;
            for _ in 0..runs {
                let a = SceneAccel::build(&level, q);
                blas.push(a.times.blas.as_secs_f64() * 1e3);
                tlas.push(a.times.tlas.as_secs_f64() * 1e3);
                accel = Some(a);
            }
            let accel = accel.unwrap();
            let frame = world::frame(&level, &camera, &settings, accel.origin());
            let frame_ms = median_ms(runs, || {
                trace::render(&accel.flat, &frame);
            });
            let build = median(&mut blas) + median(&mut tlas);
            let break_even = match fastest {
                None => {
                    fastest = Some((build, frame_ms));
                    "—".to_string()
                }
                Some((b0, f0)) if frame_ms < f0 => format!("{:.0}", (build - b0) / (f0 - frame_ms)),
                Some(_) => "never (not faster)".to_string(),
            };
            say!(
                "| {q:?} | {:.2} | {:.3} | {} | {frame_ms:.1} | {break_even} |",
                median(&mut blas),
                median(&mut tlas),
                accel.flat.blas_depth.max(accel.flat.tlas_depth),
            );
        }
        say!();
    }
}
