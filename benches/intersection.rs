//! What each ray-triangle test costs and leaks: Möller–Trumbore exact,
//! Möller–Trumbore with the engine's conservative edge tolerance, and the
//! Woop–Benthin–Wald watertight test, on the CPU over the same rays: rays
//! aimed exactly at every vertex and edge of a closed mesh from inside it,
//! each tested against every triangle (brute force, so only the triangle
//! test is timed). `cargo bench --bench intersection`.

#[path = "support/progress.rs"]
mod progress;
use progress::say;

mod support;

use std::time::Instant;

use accel::layout::Triangle;
use glam::Vec3;
use support::*;
use trace::intersect::{moller_trumbore, watertight};

fn main() {
    let _bar = progress::shown();
    let runs = runs(7);
    let level = level("scene0.txt");
    let index = level
        .mesh_names
        .iter()
        .position(|n| n == "sphere")
        .expect("scene0 has the sphere");
    let mesh = &level.meshes[index];
    let tris: Vec<Triangle> = mesh
        .triangles
        .iter()
        .map(|t| {
            let p = |i: u32| mesh.positions[i as usize].extend(0.0).to_array();
            Triangle {
                v0: p(t[0]),
                v1: p(t[1]),
                v2: p(t[2]),
            }
        })
        .collect();
    // From the centre at every vertex and at 5 points along every edge.
    let origin = Vec3::new(0.013, -0.007, 0.011);
    let mut targets: Vec<Vec3> = mesh.positions.clone();
    for t in &mesh.triangles {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            let (a, b) = (mesh.positions[a as usize], mesh.positions[b as usize]);
            targets.extend((1..=5).map(|k| a.lerp(b, k as f32 / 6.0)));
        }
    }
    let dirs: Vec<Vec3> = targets.iter().map(|&t| (t - origin).normalize()).collect();

    type Test<'a> = (&'a str, Box<dyn Fn(&Triangle, Vec3) -> bool>);
    let tests: [Test; 3] = [
        (
            "Möller–Trumbore, exact",
            Box::new(move |t, d| moller_trumbore(t, origin, d, 0.0, f32::MAX, 0.0).is_some()),
        ),
        (
            "Möller–Trumbore, tolerance 1e-5 (engine)",
            Box::new(move |t, d| moller_trumbore(t, origin, d, 0.0, f32::MAX, 1e-5).is_some()),
        ),
        (
            "Woop–Benthin–Wald watertight",
            Box::new(move |t, d| watertight(t, origin, d, 0.0, f32::MAX).is_some()),
        ),
    ];
    let mut times = vec![Vec::new(); tests.len()];
    let mut leaks = vec![0usize; tests.len()];
    // Interleaved rounds: machine drift hits every test alike.
    for _ in 0..runs {
        progress::tick();
        for (i, (_, test)) in tests.iter().enumerate() {
            let start = Instant::now();
            let mut missed = 0;
            for &d in &dirs {
                let hit = tris.iter().fold(false, |h, t| h | test(t, d));
                missed += !hit as usize;
            }
            times[i].push(start.elapsed().as_secs_f64() * 1e9 / (dirs.len() * tris.len()) as f64);
            leaks[i] = missed;
        }
    }
    say!("# Ray-triangle tests: cost and leaks\n");
    say!(
        "Machine: {}. {} rays aimed at the vertices and edges of the flat UV sphere ({} triangles) from inside; median of {runs} rounds.\n",
        machine(),
        dirs.len(),
        tris.len()
    );
    say!("| test | ns per ray-triangle test | relative | rays that slip through |");
    say!("|---|---|---|---|");
    let base = median(&mut times[0].clone());
    for (i, (name, _)) in tests.iter().enumerate() {
        let ns = median(&mut times[i]);
        say!("| {name} | {ns:.2} | {:.2}× | {} |", ns / base, leaks[i]);
    }
    say!();
}
