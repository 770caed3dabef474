//! `raygate ray` follows mirrors as the tracer does: a ray that
//! hits a `mirror=R` instance continues reflected, the segment reports the
//! reflectance, and the mirror hop counts against `--max-hops` like a
//! portal hop.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

/// A mirror (reflectance 0.75) in the plane z = 0 facing +z, and a wall in
/// the plane z = 4 facing it, both 6×6 about the z axis (level coordinates).
const LEVEL: &str = "% Light: 0 1 2 1 1 1\n\
    planeforward 0 0 0 0 0 0 3 3 1 mirror=0.75\n\
    planeback 0 0 4 0 0 0 3 3 1\n";

/// Written once per test process (the tests run in parallel).
fn level_file() -> &'static Path {
    static FILE: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    FILE.get_or_init(write_level)
}

fn write_level() -> PathBuf {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("raygate-ray-mirror-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let models = dir.join("models");
    if !models.exists() {
        std::os::unix::fs::symlink(repo.join("levels/models"), &models).unwrap();
    }
    let path = dir.join("mirror.txt");
    std::fs::write(&path, LEVEL).unwrap();
    path
}

fn ray(extra: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_raygate"))
        .arg("ray")
        .arg(level_file())
        .args(["--eye=0,0,2", "--dir=0.2,0,-1"])
        .args(extra)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn vec3(v: &Value) -> [f64; 3] {
    [0, 1, 2].map(|i| v[i].as_f64().expect("a number"))
}

fn assert_near(a: [f64; 3], b: [f64; 3], what: &str) {
    assert!(
        (0..3).all(|i| (a[i] - b[i]).abs() < 1e-4),
        "{what}: {a:?}, expected {b:?}"
    );
}

#[test]
fn a_ray_reflects_off_a_mirror_and_the_segment_says_so() {
    let v = ray(&[]);
    let segments = v["segments"].as_array().unwrap();
    assert_eq!(segments.len(), 2, "{v}");
    let (first, second) = (&segments[0], &segments[1]);
    // Direction (0.2, 0, −1) from z = 2 meets the mirror at x = 0.4, leaves
    // reflected along (0.2, 0, 1) and meets the wall at x = 1.2.
    assert_eq!(first["portal"], false);
    assert_eq!(first["mirror"].as_f64(), Some(0.75));
    assert_near(vec3(&first["point"]), [0.4, 0.0, 0.0], "mirror hit");
    assert_near(vec3(&second["origin"]), [0.4, 0.0, 0.0], "reflected origin");
    let d = 1.04f64.sqrt();
    assert_near(
        vec3(&second["direction"]),
        [0.2 / d, 0.0, 1.0 / d],
        "reflected direction",
    );
    assert_near(vec3(&second["point"]), [1.2, 0.0, 4.0], "wall hit");
    assert!(second["mirror"].is_null(), "{second}");
    assert_eq!(v["end"], "surface");
}

#[test]
fn a_mirror_hop_counts_against_max_hops() {
    let v = ray(&["--max-hops", "0"]);
    let segments = v["segments"].as_array().unwrap();
    assert_eq!(segments.len(), 1, "{v}");
    assert_eq!(segments[0]["mirror"].as_f64(), Some(0.75));
    assert_eq!(v["end"], "hop-limit");
}
