//! The real window: `raygate play` under Xvfb renders a few frames, saves
//! the last presented one, and that screenshot matches `raygate render
//! --cpu` (the CPU reference) of the same view within the parity
//! tolerance: at most 0.1% of pixels differ by more than 2/255, on the
//! kernel (`--gpu`) and on the CPU tracer (`--cpu`), where it is exact.
//!
//! Needs Xvfb (started here when DISPLAY is unset) and a GPU adapter (CI
//! has lavapipe). Without an adapter these tests FAIL rather than skip.

#![cfg(target_os = "linux")]

#[path = "common/window.rs"]
mod window;

use std::path::Path;
use std::time::Duration;

use window::{Session, describe, played, run_with_limit};
const LEVEL: &str = "levels/scene0-colour.txt";
const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

impl Session {
    /// `raygate play` to a screenshot; returns the log.
    fn play(&self, shot: &Path, args: &[&str], env: &[(&str, &str)]) -> String {
        let _ = std::fs::remove_file(shot);
        let mut cmd = self.command(&["play", LEVEL, "--screenshot", shot.to_str().unwrap()]);
        cmd.args(args);
        for (k, v) in env {
            cmd.env(k, v);
        }
        let out = run_with_limit(cmd, Duration::from_secs(300), "raygate play");
        let log = played(out);
        assert!(shot.exists(), "raygate play wrote no screenshot:\n{log}");
        log
    }

    /// The CPU reference of the level's start view at `WIDTH`×`HEIGHT`,
    /// every lighting feature of the level included.
    fn reference(&self, out: &Path) {
        let size = [WIDTH.to_string(), HEIGHT.to_string()];
        let cmd = self.command(&[
            "render",
            LEVEL,
            "--cpu",
            "--output",
            out.to_str().unwrap(),
            "--width",
            &size[0],
            "--height",
            &size[1],
        ]);
        let out = run_with_limit(cmd, Duration::from_secs(300), "raygate render");
        assert!(
            out.status.success(),
            "raygate render failed:\n{}",
            describe(&out)
        );
    }
}

fn assert_parity(shot: &Path, reference: &Path, log: &str) {
    let a = image::open(shot).expect("screenshot PNG").to_rgba8();
    let b = image::open(reference).expect("reference PNG").to_rgba8();
    assert_eq!(a.dimensions(), (WIDTH, HEIGHT), "screenshot size:\n{log}");
    assert_eq!(b.dimensions(), (WIDTH, HEIGHT), "reference size");
    // The project's one parity rule (`trace::diff`).
    let d = trace::diff::diff(&a, &b, trace::diff::PARITY_THRESHOLD);
    assert!(
        d.within(trace::diff::PARITY_FRACTION),
        "{} of {} pixels differ by more than {}/255; see {} and {}\n{log}",
        d.differing,
        d.pixels,
        trace::diff::PARITY_THRESHOLD,
        shot.display(),
        reference.display()
    );
}

/// `play` with `tracer` (`--cpu` or `--gpu`) against the CPU reference.
fn play_screenshot_matches_the_cpu_reference(tracer: &str, display: u32) {
    let s = Session::new(&format!("plain{tracer}"), display);
    let (shot, reference) = (s.dir.join("play.png"), s.dir.join("render.png"));
    let size = [WIDTH.to_string(), HEIGHT.to_string()];
    let log = s.play(
        &shot,
        &[
            "--frames", "3", "--width", &size[0], "--height", &size[1], tracer,
        ],
        &[],
    );
    s.reference(&reference);
    assert_parity(&shot, &reference, &log);
    if tracer == "--cpu" {
        let a = image::open(&shot).expect("screenshot PNG").to_rgba8();
        let b = image::open(&reference).expect("reference PNG").to_rgba8();
        assert!(
            a == b,
            "the CPU tracer's window frame is its render:\n{log}"
        );
    }
}

#[test]
fn play_screenshot_on_the_kernel_matches_the_cpu_reference() {
    play_screenshot_matches_the_cpu_reference("--gpu", 90);
}

#[test]
fn play_screenshot_on_the_cpu_tracer_is_the_cpu_reference() {
    play_screenshot_matches_the_cpu_reference("--cpu", 110);
}

/// Real resizes and zero-size (minimised) resizes between frames recreate
/// the surface and the storage texture without a crash; the frame after
/// the last resize still matches the reference.
#[test]
fn play_survives_resizes_including_to_zero() {
    let s = Session::new("resize", 140);
    let (shot, reference) = (s.dir.join("play.png"), s.dir.join("render.png"));
    let sizes = format!("0x0,200x120,0x0,96x54,0x0,{WIDTH}x{HEIGHT}");
    let log = s.play(
        &shot,
        &["--frames", "9", "--width", "300", "--height", "170"],
        &[("RAYGATE_PLAY_SIZES", &sizes)],
    );
    s.reference(&reference);
    assert_parity(&shot, &reference, &log);
}

/// A backend with no adapters (Metal does not exist on Linux): the
/// how-to-get-an-adapter message and a clean exit, not a crash.
#[test]
fn play_without_an_adapter_says_how_to_get_one() {
    let s = Session::new("noadapter", 190);
    let cmd = s.command(&["play", LEVEL, "--frames", "1", "--backend", "metal"]);
    let out = run_with_limit(cmd, Duration::from_secs(120), "raygate play");
    let log = describe(&out);
    assert!(
        out.status.success(),
        "no adapter should exit cleanly:\n{log}"
    );
    assert!(log.contains("no GPU adapter found"), "{log}");
    assert!(
        log.contains("sudo apt-get install mesa-vulkan-drivers"),
        "{log}"
    );
    assert!(!log.contains("panicked"), "{log}");
}
