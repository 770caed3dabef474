//! BVH build quality against build time, traversal time and the frame-time
//! break-even point (CPU reference tracer). `cargo bench --bench bvh_build`.

mod support;

use accel::{BuildQuality, SceneAccel};
use support::*;
use trace::{Camera, RenderSettings};

/// Bottom-level build time of each distinct mesh, Medium quality.
fn per_mesh(runs: usize) {
    println!("## Bottom-level build per mesh (Medium, median of {runs})\n");
    println!("| level | mesh | triangles | build ms |");
    println!("|---|---|---|---|");
    for name in ["scene0.txt", "bunny-igea.txt"] {
        let level = level(name);
        let mut total = 0.0;
        for (mesh, model) in level.meshes.iter().zip(&level.mesh_names) {
            let ms = median_ms(runs, || {
                accel::MeshBvh::build(mesh, BuildQuality::Medium);
            });
            total += ms;
            println!("| {name} | {model} | {} | {ms:.2} |", mesh.triangles.len());
        }
        println!(
            "| {name} | all {} meshes | | {total:.2} |",
            level.meshes.len()
        );
    }
    println!();
}

fn main() {
    let runs = runs(5);
    per_mesh(runs);
    println!(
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
        println!(
            "## {name} ({} instances, {tris} instance triangles, {w}x{h})\n",
            level.instances.len()
        );
        println!(
            "| quality | BLAS build ms | TLAS build ms | max depth | CPU frame ms | break-even vs fastest (frames) |"
        );
        println!("|---|---|---|---|---|---|");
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
            let frame = trace::frame(&level, &camera, &settings, accel.origin());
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
            println!(
                "| {q:?} | {:.2} | {:.3} | {} | {frame_ms:.1} | {break_even} |",
                median(&mut blas),
                median(&mut tlas),
                accel.flat.blas_depth.max(accel.flat.tlas_depth),
            );
        }
        println!();
    }
}
