//! `raygate ray LEVEL --pixel X,Y`: the path of the ray that one pixel of
//! `render`'s image traces. The oracle is `render` itself: over a whole
//! small image, the pixels whose `--pixel` path passes a portal or a
//! mirror first are exactly as many as the portal pixels `render --cpu`
//! counts for that image (a camera that differed, by a flipped row, a
//! half-pixel shift or another aspect, would move the portal sphere's
//! outline and the count). Tolerance: one pixel, for a ray whose f32
//! origin moves by an ulp in the level-coordinate round trip and crosses
//! the outline.

#[path = "common/summary.rs"]
mod summary;

use std::process::{Command, Output};

use serde_json::Value;

const LEVEL: &str = "levels/scene0-colour.txt";
const SIZE: (u32, u32) = (24, 14);

fn raygate(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_raygate"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("raygate runs")
}

fn pixel_path(x: u32, y: u32, size: (u32, u32)) -> Value {
    level_pixel_path(LEVEL, x, y, size)
}

fn level_pixel_path(level: &str, x: u32, y: u32, (w, h): (u32, u32)) -> Value {
    let (pixel, w, h) = (format!("{x},{y}"), w.to_string(), h.to_string());
    let args = [
        "ray", level, "--pixel", &pixel, "--width", &w, "--height", &h,
    ];
    let out = raygate(&args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

/// Whether the path's first surface passed the ray on (a portal or a
/// mirror: one hop).
fn first_hit_hops(path: &Value) -> bool {
    let first = &path["segments"][0];
    first["portal"].as_bool() == Some(true) || first["mirror"].as_f64().is_some()
}

fn render_portal_pixels(level: &str, (w, h): (u32, u32)) -> u64 {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let png = dir.join(format!("ray-pixel-{}.png", std::process::id()));
    let (ws, hs) = (w.to_string(), h.to_string());
    let args = [
        "render",
        level,
        "--cpu",
        "--samples",
        "1",
        "--width",
        &ws,
        "--height",
        &hs,
        "-o",
        png.to_str().unwrap(),
    ];
    let out = raygate(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_file(&png);
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    summary::figure(&text, " portal pixels") as u64
}

/// The level's pixels whose `--pixel` path hops first, and `render`'s
/// portal pixels, at [`SIZE`].
fn counts(level: &str) -> (usize, u64) {
    let (w, h) = SIZE;
    let pixels: Vec<(u32, u32)> = (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).collect();
    let halves = pixels.chunks(pixels.len().div_ceil(2));
    let hopped: usize = std::thread::scope(|s| {
        let workers: Vec<_> = halves
            .map(|part| {
                s.spawn(move || {
                    part.iter()
                        .filter(|&&(x, y)| first_hit_hops(&level_pixel_path(level, x, y, SIZE)))
                        .count()
                })
            })
            .collect();
        workers.into_iter().map(|w| w.join().unwrap()).sum()
    });
    (hopped, render_portal_pixels(level, SIZE))
}

#[test]
fn pixel_paths_count_the_portal_pixels_render_counts() {
    // A portal sphere at the view's centre, and the dark room's doorway
    // portal off it.
    for level in [LEVEL, "levels/dark-room.txt"] {
        let (hopped, expected) = counts(level);
        assert!(
            expected > 5,
            "{level}: the portal must fill part of the view"
        );
        assert!(
            (hopped as i64 - expected as i64).abs() <= 1,
            "{level}: --pixel paths through a portal: {hopped}, render's portal pixels: {expected}"
        );
    }
}

#[test]
fn the_centre_pixel_sees_through_the_right_hand_sphere() {
    // The level camera looks at the right-hand sphere's centre, and through
    // it (doorway mapping) into the left half of the room.
    let path = pixel_path(80, 45, (160, 90));
    let segments = path["segments"].as_array().unwrap();
    assert_eq!(segments[0]["name"], "right", "{path}");
    assert!(
        segments.len() >= 2,
        "the ray goes on through the portal: {path}"
    );
    assert_eq!(path["pixel"], serde_json::json!([80, 45]));
    // It starts at the level camera's eye, `% Camera: 0 0.25 2.5 ...`.
    let origin: Vec<f64> = segments[0]["origin"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(
        origin
            .iter()
            .zip([0.0, 0.25, 2.5])
            .all(|(a, b)| (a - b).abs() < 1e-5),
        "{origin:?}"
    );
}

#[test]
fn pixels_off_the_image_and_mixed_modes_are_refused() {
    let out = raygate(&[
        "ray", LEVEL, "--pixel", "160,45", "--width", "160", "--height", "90",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--pixel 160,45") && err.contains("160x90"),
        "{err}"
    );
    let out = raygate(&["ray", LEVEL, "--pixel", "1,2", "--eye", "0,0,0"]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = raygate(&["ray", LEVEL, "--pixel", "1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("expected X,Y"));
    let out = raygate(&[
        "ray", LEVEL, "--width", "20", "--eye", "0,0,0", "--dir", "0,0,1",
    ]);
    assert_eq!(out.status.code(), Some(1), "--width belongs to --pixel");
    assert!(String::from_utf8_lossy(&out.stderr).contains("--width and --height"));
}
