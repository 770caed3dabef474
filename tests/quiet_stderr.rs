//! Nothing but raygate's own errors may say `error:`. Where
//! `XDG_RUNTIME_DIR` is unset (servers, CI boxes, containers, ssh
//! sessions), enumerating Vulkan adapters ran Mesa's device-select layer,
//! whose Wayland probe printed `error: XDG_RUNTIME_DIR is invalid or not
//! set in the environment.` on every successful command. `render` (both
//! tracers), `info` and `play --frames` run here with the variable unset
//! and must succeed without one such line (on this project's machines,
//! with Mesa's layer installed, the render test failed before the fix).

#![cfg(target_os = "linux")]

#[path = "common/window.rs"]
mod window;

use std::process::{Command, Output};
use std::time::Duration;

use window::{BIN, Session, describe, played, run_with_limit};

/// Lines of stderr that claim an error.
fn error_lines(out: &Output) -> Vec<String> {
    String::from_utf8_lossy(&out.stderr)
        .lines()
        .filter(|l| l.to_lowercase().contains("error"))
        .map(str::to_owned)
        .collect()
}

fn without_runtime_dir(args: &[&str]) -> Command {
    let mut cmd = Command::new(BIN);
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("NODEVICE_SELECT");
    cmd
}

fn assert_quiet(out: &Output, what: &str) {
    assert!(out.status.success(), "{what} failed:\n{}", describe(out));
    let errors = error_lines(out);
    assert!(
        errors.is_empty(),
        "{what} succeeded but printed {errors:?}:\n{}",
        describe(out)
    );
}

#[test]
fn render_and_info_print_no_error_without_a_runtime_dir() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("quiet-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("scene0.png");
    let out = out.to_str().unwrap();
    let size = ["--width", "64", "--height", "36"];
    for tracer in ["--cpu", "--gpu"] {
        let mut args = vec!["render", "levels/scene0.txt", "-o", out, tracer];
        args.extend(size);
        let what = format!("render {tracer}");
        let run = run_with_limit(without_runtime_dir(&args), Duration::from_secs(120), &what);
        assert_quiet(&run, &what);
    }
    let info = run_with_limit(
        without_runtime_dir(&["info"]),
        Duration::from_secs(60),
        "info",
    );
    assert_quiet(&info, "info");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn play_prints_no_error_without_a_runtime_dir() {
    let s = Session::new("quiet", 700);
    let mut cmd = s.command(&[
        "play",
        "levels/scene0.txt",
        "--width",
        "96",
        "--height",
        "64",
        "--frames",
        "3",
    ]);
    cmd.env_remove("XDG_RUNTIME_DIR")
        .env_remove("NODEVICE_SELECT");
    let out = run_with_limit(cmd, Duration::from_secs(120), "play --frames 3");
    let log = played(out.clone());
    assert!(error_lines(&out).is_empty(), "play printed errors:\n{log}");
}
