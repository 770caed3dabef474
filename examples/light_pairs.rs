//! Writes the dark room (levels/dark-room.txt) with 1 to 4 portal
//! pairs between its rooms at `% LightHops:` 0, 1 and 2, for measuring how
//! the cost of light through portals grows with the number of pairs
//! (BENCHMARKS.md section 15b). Every extra pair is a smaller
//! quad on the same two walls as the level's own, beside it, so light from
//! the lamp reaches the dark room through each.
//!
//! `cargo run --release --example light_pairs -- DIR` writes
//! `DIR/pairs-P-hops-N.txt` and a `DIR/models` link to the levels' models;
//! then, per file, the section's callgrind command:
//!
//! ```text
//! RAYON_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!     target/release/raygate render DIR/pairs-P-hops-N.txt --cpu -o o.png --width 160 --height 90
//! ```
//!
//! A level whose light paths pass `scene::limits::MAX_LIGHT_PATHS` is
//! refused at load, which the same command shows.

use std::path::{Path, PathBuf};

/// Centre (y, z) of each extra pair's quads on the walls x = ∓5, and the
/// quads' half size: clear of the level's own portal (y 0.5..2.5,
/// z −1..1), of each other and of the room's walls.
const EXTRA: [(f64, f64); 3] = [(1.5, -2.2), (1.5, 2.2), (3.2, 0.0)];
const HALF: f64 = 0.5;

fn level_text(base: &str, pairs: usize, hops: u32) -> String {
    let extra = pairs - 1;
    let mut out = String::new();
    for line in base.lines() {
        if let Some(count) = line.strip_prefix("% ModelCount: ") {
            let count: usize = count.trim().parse().expect("ModelCount");
            out += &format!("% ModelCount: {}\n", count + 2 * extra);
        } else if line.starts_with("% LightHops:") {
            out += &format!("% LightHops: {hops}\n");
        } else {
            out += line;
            out.push('\n');
            if line.starts_with("% Link:") {
                for i in 0..extra {
                    out += &format!("% Link: lamp-side-{i} dark-side-{i} doorway\n");
                }
            }
        }
    }
    for (i, (y, z)) in EXTRA.iter().take(extra).enumerate() {
        out += &format!(
            "planeright -5 {y} {z} 0 180 0 1 {HALF} {HALF} portal=true name=lamp-side-{i}\n\
             planeright 5 {y} {z} 0 0 0 1 {HALF} {HALF} portal=true name=dark-side-{i}\n"
        );
    }
    out
}

fn main() {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .expect("usage: light_pairs DIR (where to write the levels)"),
    );
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let base = std::fs::read_to_string(repo.join("levels/dark-room.txt")).unwrap();
    std::fs::create_dir_all(&dir).unwrap();
    let models = dir.join("models");
    if !models.exists() {
        std::os::unix::fs::symlink(repo.join("levels/models"), &models).unwrap();
    }
    for pairs in [1, 2, 3, 4] {
        for hops in [0, 1, 2] {
            let path = dir.join(format!("pairs-{pairs}-hops-{hops}.txt"));
            std::fs::write(&path, level_text(&base, pairs, hops)).unwrap();
            let chains = scene::limits::light_chains(pairs, hops);
            println!(
                "{}: {pairs} pairs, LightHops {hops}, {chains} chains per light",
                path.display()
            );
        }
    }
}
