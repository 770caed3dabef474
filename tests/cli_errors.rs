//! Bad command-line values and failed writes, through the real binary.
//!
//! A value the flags alone can judge is tried against a level that does
//! not exist: the run must refuse the value, not report the missing file,
//! which proves the check comes before any work. Every render that does
//! run is on the CPU (`--cpu`), a few pixels wide.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use accel::layout::MAX_SAMPLES_PER_PIXEL;
use scene::camera::{FOV_RULE, TARGET_RULE};
use trace::limits::{MAX_HOPS, MAX_IMAGE_BYTES, MAX_SIDE};

const BIN: &str = env!("CARGO_BIN_EXE_raygate");

/// A level path that does not exist.
const MISSING: &str = "no-such-level.txt";

struct Run {
    success: bool,
    stderr: String,
}

fn raygate(args: &[&str]) -> Run {
    let out = Command::new(BIN)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run raygate");
    Run {
        success: out.status.success(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// Asserts the run failed and its message contains every one of `words`.
fn refused(run: &Run, words: &[&str]) {
    assert!(
        !run.success,
        "expected a failure, got success:\n{}",
        run.stderr
    );
    for w in words {
        assert!(run.stderr.contains(w), "expected {w:?} in:\n{}", run.stderr);
    }
    assert!(
        !run.stderr.contains("cannot read level"),
        "the value must be refused before the level is read:\n{}",
        run.stderr
    );
}

/// An empty folder of its own for a test's outputs.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("raygate-cli-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn level(name: &str) -> String {
    format!("levels/{name}")
}

#[test]
fn fields_of_view_the_level_parser_refuses_are_refused() {
    for fov in ["nan", "inf", "0", "-5", "200"] {
        let run = raygate(&["render", MISSING, "--fov", fov]);
        refused(&run, &["--fov", FOV_RULE, fov]);
    }
}

#[test]
fn zero_sizes_and_sample_counts_are_refused_not_clamped() {
    for flag in ["--width", "--height", "--samples"] {
        let run = raygate(&["render", MISSING, flag, "0"]);
        refused(&run, &[flag, "expected", "from 1 to"]);
    }
    let run = raygate(&["play", MISSING, "--width", "0"]);
    refused(&run, &["--width", "from 1 to"]);
}

#[test]
fn sample_counts_above_the_bound_are_refused() {
    let over = (MAX_SAMPLES_PER_PIXEL + 1).to_string();
    let run = raygate(&["render", MISSING, "--samples", &over]);
    refused(
        &run,
        &["--samples", &format!("from 1 to {MAX_SAMPLES_PER_PIXEL}")],
    );
}

#[test]
fn images_too_large_are_refused_before_anything_is_allocated() {
    let side = MAX_SIDE.to_string();
    let budget = format!("at most {} MiB", MAX_IMAGE_BYTES >> 20);
    // The same checks on both tracers' paths.
    for tracer in ["--cpu", "--gpu"] {
        for args in [
            ["--width", "100000", "--height", "100000"],
            ["--width", "4294967295", "--height", "1"],
        ] {
            let run = raygate(&[&["render", MISSING, tracer][..], &args].concat());
            refused(&run, &[args[0], &side]);
        }
        // Each side allowed, the memory they need together not.
        let run = raygate(&[
            "render", MISSING, tracer, "--width", &side, "--height", &side,
        ]);
        refused(&run, &["--width", "MiB of image buffers", &budget]);
    }
    // The same on the window's path.
    let run = raygate(&["play", MISSING, "--width", &side, "--height", &side]);
    refused(&run, &[&budget]);
}

#[test]
fn a_scale_that_traces_less_than_a_pixel_is_refused() {
    let run = raygate(&["render", MISSING, "--cpu", "--scale", "0.00001"]);
    refused(&run, &["--scale 0.00001", "traced image 0x0", "from 1 to"]);
    for bad in ["0", "1.5", "nan"] {
        let run = raygate(&["render", MISSING, "--scale", bad]);
        refused(&run, &["--scale", "at most 1"]);
    }
}

#[test]
fn hop_limits_above_the_bound_are_refused() {
    let rule = format!("from 0 to {MAX_HOPS}");
    let run = raygate(&["render", MISSING, "--cpu", "--max-hops", "4294967295"]);
    refused(&run, &["--max-hops", &rule]);
    let run = raygate(&["play", MISSING, "--max-hops", "4294967295"]);
    refused(&run, &["--max-hops", &rule]);
    // The corridor's axis ray loops for as many hops as it is allowed.
    let over = (MAX_HOPS + 1).to_string();
    let dir = scratch("hops");
    let out = dir.join("corridor.png");
    let out = out.to_str().unwrap();
    let corridor = level("corridor.txt");
    let tiny = ["--cpu", "--width", "3", "--height", "3", "-o", out];
    let run = raygate(&[&["render", &corridor, "--max-hops", &over][..], &tiny].concat());
    refused(&run, &["--max-hops", &rule]);
    assert!(entries(&dir).is_empty());
    // The bound itself is allowed and finishes.
    let at = MAX_HOPS.to_string();
    let run = raygate(&[&["render", &corridor, "--max-hops", &at][..], &tiny].concat());
    assert!(run.success, "{}", run.stderr);
    assert_eq!(entries(&dir), ["corridor.png"]);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn camera_points_a_level_could_not_hold_are_refused() {
    // The level's coordinate bound (scene::limits::MAX_COORD), NaN, and
    // anything but three numbers.
    for flag in ["--eye", "--target"] {
        for bad in ["1e31,0,0", "nan,0,0", "1,2"] {
            let run = raygate(&["render", MISSING, flag, bad]);
            refused(&run, &[flag, "expected", bad]);
        }
    }
}

#[test]
fn an_eye_on_its_target_is_refused_wherever_each_comes_from() {
    // Both from flags: refused before the level is read.
    let run = raygate(&["render", MISSING, "--eye", "1,2,3", "--target", "1,2,3"]);
    refused(&run, &["--eye 1,2,3", "--target 1,2,3", TARGET_RULE]);

    // One from a flag, the other from the level's `% Camera:` line.
    let dir = scratch("look");
    let out = dir.join("out.png");
    let out = out.to_str().unwrap();
    let tiny = ["--cpu", "--width", "4", "--height", "4", "-o", out];
    let colour = level("scene0-colour.txt");
    let run = raygate(&[&["render", &colour, "--eye", "0,0,8.49"][..], &tiny].concat());
    refused(
        &run,
        &["--eye 0,0,8.49", "camera target 0,0,8.49", TARGET_RULE],
    );
    let corridor = level("corridor.txt");
    let run = raygate(&[&["render", &corridor, "--target", "0,0,1.5"][..], &tiny].concat());
    refused(
        &run,
        &["camera eye 0,0,1.5", "--target 0,0,1.5", TARGET_RULE],
    );
    assert!(entries(&dir).is_empty(), "a refused view writes nothing");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unsupported_format_is_refused_before_rendering_and_creates_nothing() {
    let dir = scratch("format");
    let colour = level("scene0-colour.txt");
    for name in ["out.jpg", "out.exr", "out"] {
        let out = dir.join(name);
        let tiny = ["--cpu", "--width", "4", "--height", "4"];
        let run = raygate(&[&["render", &colour, "-o", out.to_str().unwrap()][..], &tiny].concat());
        refused(&run, &["-o", name, ".png"]);
        assert!(
            !run.stderr.contains("traced at"),
            "nothing rendered:\n{}",
            run.stderr
        );
    }
    assert!(entries(&dir).is_empty(), "{:?}", entries(&dir));
    let shot = dir.join("shot.jpg");
    let run = raygate(&["play", MISSING, "--screenshot", shot.to_str().unwrap()]);
    refused(&run, &["--screenshot", ".png"]);
    // The extension's case does not matter.
    let upper = dir.join("OUT.PNG");
    let run = raygate(&[
        "render",
        &colour,
        "--cpu",
        "--width",
        "4",
        "--height",
        "4",
        "-o",
        upper.to_str().unwrap(),
    ]);
    assert!(run.success, "{}", run.stderr);
    assert_eq!(entries(&dir), ["OUT.PNG"]);
    fs::remove_dir_all(&dir).unwrap();
}

/// A write that fails partway, as on a full disk: the file-size limit
/// (`ulimit -f`, with SIGXFSZ ignored so the write returns EFBIG) stops
/// the PNG after 1 KiB. The 64x64 PNG is larger than that but smaller than
/// the write buffer, the case whose error used to be lost.
#[cfg(unix)]
#[test]
fn a_write_that_fails_midway_is_reported_and_keeps_the_old_file() {
    let dir = scratch("full");
    let out = dir.join("out.png");
    fs::write(&out, b"old").unwrap();
    let script = format!(
        "trap '' XFSZ; ulimit -f 2; exec \"$0\" render {} --cpu --width 64 --height 64 -o \"$1\"",
        level("scene0-colour.txt")
    );
    let status = Command::new("sh")
        .args(["-c", &script, BIN, out.to_str().unwrap()])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run sh");
    let stderr = String::from_utf8_lossy(&status.stderr);
    assert!(
        !status.status.success(),
        "the failed write must be an error:\n{stderr}"
    );
    assert!(stderr.contains("cannot write"), "{stderr}");
    assert_eq!(
        fs::read(&out).unwrap(),
        b"old",
        "the old file must be untouched"
    );
    assert_eq!(entries(&dir), ["out.png"], "no temporary file left behind");
    fs::remove_dir_all(&dir).unwrap();
}

/// Under a file-size limit alone (SIGXFSZ at its default, which kills the
/// process) the render used to die and leave `.out.png.tmp-*` behind.
/// raygate ignores the signal itself: the write fails with "File too
/// large", is reported, and the temporary file is removed.
#[cfg(unix)]
#[test]
fn a_file_size_limit_is_reported_not_fatal() {
    let dir = scratch("xfsz");
    let out = dir.join("out.png");
    fs::write(&out, b"old").unwrap();
    let script = format!(
        "ulimit -f 2; exec \"$0\" render {} --cpu --width 64 --height 64 -o \"$1\"",
        level("scene0-colour.txt")
    );
    let run = Command::new("sh")
        .args(["-c", &script, BIN, out.to_str().unwrap()])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run sh");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(
        run.status.code(),
        Some(1),
        "an error, not a signal:\n{stderr}"
    );
    assert!(stderr.contains("File too large"), "{stderr}");
    assert_eq!(fs::read(&out).unwrap(), b"old");
    assert_eq!(entries(&dir), ["out.png"], "no temporary file left behind");
    fs::remove_dir_all(&dir).unwrap();
}
