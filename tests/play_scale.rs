//! `play --scale` means what `render --scale` means: the kernel traces that
//! fraction of each side and the image is upscaled (bilinear) to the full
//! size, so a screenshot at `--scale 0.5` matches `render --cpu --scale 0.5`
//! within the parity tolerance (`trace::diff::PARITY_THRESHOLD` /
//! `PARITY_FRACTION`), and differs from the full-scale one. The window runs
//! under Xvfb; the flag checks need none.

#![cfg(target_os = "linux")]

#[path = "common/window.rs"]
mod window;

use std::path::Path;
use std::time::Duration;

use window::{Session, describe, played, run_with_limit};

const LEVEL: &str = "levels/scene0.txt";
const SIZE: [&str; 2] = ["160", "96"];

fn render(s: &Session, level: &Path, out: &Path, scale: &str) {
    let args = [
        "render",
        level.to_str().unwrap(),
        "--cpu",
        "--output",
        out.to_str().unwrap(),
        "--width",
        SIZE[0],
        "--height",
        SIZE[1],
        "--scale",
        scale,
    ];
    let run = run_with_limit(s.command(&args), Duration::from_secs(300), "render");
    assert!(run.status.success(), "{}", describe(&run));
}

fn image(path: &Path) -> image::RgbaImage {
    image::open(path).expect("PNG").to_rgba8()
}

#[test]
fn a_scaled_play_screenshot_matches_a_scaled_render() {
    let s = Session::new("scale", 350);
    let (shot, half, full) = (
        s.dir.join("play.png"),
        s.dir.join("half.png"),
        s.dir.join("full.png"),
    );
    let level = s.level_copy(LEVEL);
    let args = [
        "play",
        level.to_str().unwrap(),
        "--frames",
        "2",
        "--scale",
        "0.5",
        "--screenshot",
        shot.to_str().unwrap(),
        "--width",
        SIZE[0],
        "--height",
        SIZE[1],
    ];
    let out = run_with_limit(s.command(&args), Duration::from_secs(300), "raygate play");
    let log = played(out);
    assert!(log.contains("mean scale 0.50"), "{log}");
    render(&s, &level, &half, "0.5");
    render(&s, &level, &full, "1");
    let (a, b, c) = (image(&shot), image(&half), image(&full));
    assert_eq!(a.dimensions(), (160, 96), "{log}");
    let same = trace::diff::diff(&a, &b, trace::diff::PARITY_THRESHOLD);
    assert!(same.within(trace::diff::PARITY_FRACTION), "{same:?}\n{log}");
    let other = trace::diff::diff(&a, &c, trace::diff::PARITY_THRESHOLD);
    assert!(!other.within(trace::diff::PARITY_FRACTION), "{other:?}");
}

/// The window's frames feed the controller: a target no tracer meets
/// (1 ms, in a window whose smallest traced size, 160×90, takes longer
/// than that: the CPU tracer's frames of a 64×36 window at a quarter scale
/// fell inside the dead band) brings the scale down to its minimum in
/// bounded steps, and frames shown in the exit line; `--script` and
/// `--screenshot` runs without `--target-ms` stay at full scale.
#[test]
fn dynamic_resolution_lowers_the_scale_towards_the_target() {
    let s = Session::new("dynres", 410);
    let run = |extra: &[&str]| {
        let args = [
            &["play", LEVEL, "--width", "640", "--height", "360"][..],
            extra,
        ]
        .concat();
        played(run_with_limit(
            s.command(&args),
            Duration::from_secs(300),
            "raygate play",
        ))
    };
    let log = run(&["--frames", "70", "--target-ms", "1"]);
    assert!(log.contains("last 0.25"), "{log}");
    let shot = s.dir.join("shot.png");
    let log = run(&["--frames", "70", "--screenshot", shot.to_str().unwrap()]);
    assert!(log.contains("mean scale 1.00, last 1.00"), "{log}");
}

#[test]
fn play_refuses_a_bad_target_time_and_one_with_a_fixed_scale() {
    let s = Session::new("scale-flags", 380);
    for (args, want) in [
        (
            &["--target-ms", "0"][..],
            "expected a frame time in milliseconds from 1 to 1000",
        ),
        (&["--target-ms", "nan"][..], "found \"nan\""),
        (
            &["--target-ms", "33", "--scale", "0.5"][..],
            "cannot be used with",
        ),
        (&["--scale", "0"][..], "greater than 0 and at most 1"),
    ] {
        let out = run_with_limit(
            s.command(&[&["play", LEVEL][..], args].concat()),
            Duration::from_secs(60),
            "raygate play",
        );
        let log = describe(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {log}");
        assert!(log.contains(want), "{args:?}: {log}");
    }
}
