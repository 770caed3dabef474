//! Loading a level: large.txt (its text and the OBJ/PLY models it names)
//! against the same content as one `.glb`, measured interleaved in one run
//! so that both see the same machine. Prints medians and 95th percentiles
//! and the glTF / text ratio of the medians; exits non-zero past 1.5×.
//!
//!   cargo bench --bench load [-- ROUNDS]

#[path = "support/progress.rs"]
mod progress;
use progress::say;

use std::path::{Path, PathBuf};
use std::time::Instant;

use scene::Level;

/// Most the `.glb` may take, as a multiple of the text level's time.
const MAX_RATIO: f64 = 1.5;

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i]
}

fn time_ms(path: &Path) -> f64 {
    progress::tick();
    let start = Instant::now();
    let level = Level::load(path).unwrap_or_else(|e| panic!("{e}"));
    let ms = start.elapsed().as_secs_f64() * 1e3;
    std::hint::black_box(level);
    ms
}

fn main() {
    let _bar = progress::shown();
    let rounds: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(30);
    let text = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("levels/large.txt");
    let level = Level::load(&text).unwrap_or_else(|e| panic!("{e}"));
    let glb = std::env::temp_dir().join(format!("raygate-load-{}.glb", std::process::id()));
    let bytes = scene::gltf::to_glb(&level).unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(&glb, &bytes).unwrap_or_else(|e| panic!("{e}"));
    // One untimed load each fills the file cache for both.
    time_ms(&text);
    time_ms(&glb);
    let (mut t, mut g) = (Vec::new(), Vec::new());
    for round in 0..rounds {
        // Alternate which goes first, so neither always follows the other.
        if round % 2 == 0 {
            t.push(time_ms(&text));
            g.push(time_ms(&glb));
        } else {
            g.push(time_ms(&glb));
            t.push(time_ms(&text));
        }
    }
    let _ = std::fs::remove_file(&glb);
    for v in [&mut t, &mut g] {
        v.sort_by(f64::total_cmp);
    }
    let tris: usize = level.meshes.iter().map(|m| m.triangles.len()).sum();
    say!(
        "large.txt: {} instances, {} meshes, {tris} triangles; .glb of {} bytes; {rounds} rounds, interleaved",
        level.instances.len(),
        level.meshes.len(),
        bytes.len()
    );
    say!("{:<10} {:>10} {:>10}", "load", "median ms", "p95 ms");
    say!(
        "{:<10} {:>10.2} {:>10.2}",
        "text",
        percentile(&t, 0.5),
        percentile(&t, 0.95)
    );
    say!(
        "{:<10} {:>10.2} {:>10.2}",
        "glb",
        percentile(&g, 0.5),
        percentile(&g, 0.95)
    );
    let ratio = percentile(&g, 0.5) / percentile(&t, 0.5);
    say!("glb / text (medians): {ratio:.2} (at most {MAX_RATIO})");
    if ratio > MAX_RATIO {
        std::process::exit(1);
    }
}
