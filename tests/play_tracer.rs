//! Which tracer `raygate play` draws with: by default the one `render`
//! picks on this machine (the CPU tracer on a CPU adapter such as lavapipe,
//! the kernel on a GPU), named with the same reason; `--gpu` and `--cpu`
//! force one, and both together are refused before any window opens. The
//! window's title names the tracer and why (read with `xwininfo`, from
//! x11-utils).

#![cfg(target_os = "linux")]

#[path = "common/window.rs"]
mod window;

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use window::{Session, describe, played, run_with_limit};

const LEVEL: &str = "levels/scene0-colour.txt";

/// The log of `play LEVEL` for two small frames, `extra` flags added.
fn play(s: &Session, extra: &[&str]) -> String {
    let args = [
        &[
            "play", LEVEL, "--frames", "2", "--width", "64", "--height", "36",
        ],
        extra,
    ]
    .concat();
    played(run_with_limit(
        s.command(&args),
        Duration::from_secs(120),
        "raygate play",
    ))
}

/// `cpu tracer (why)` or `gpu kernel (why)` from `render`'s summary line
/// (`LEVEL: CHOICE: WxH traced ...`).
fn render_choice(s: &Session) -> String {
    let png = s.dir.join("choice.png");
    let args = [
        "render",
        LEVEL,
        "--width",
        "32",
        "--height",
        "18",
        "-o",
        png.to_str().unwrap(),
    ];
    let out = run_with_limit(s.command(&args), Duration::from_secs(120), "render");
    assert!(out.status.success(), "{}", describe(&out));
    let log = String::from_utf8_lossy(&out.stderr).to_string();
    let line = log
        .lines()
        .find(|l| l.starts_with(&format!("{LEVEL}: ")))
        .unwrap_or_else(|| panic!("no summary line:\n{log}"));
    let rest = &line[LEVEL.len() + 2..];
    let end = rest
        .find("): ")
        .unwrap_or_else(|| panic!("no choice in {line}"));
    rest[..end + 1].to_owned()
}

#[test]
fn play_picks_the_tracer_render_picks_and_says_why() {
    let s = Session::new("tracer", 760);
    let choice = render_choice(&s);
    let log = play(&s, &[]);
    let said = format!("raygate play: scene0-colour: {choice}");
    assert!(log.contains(&said), "play should say {said:?}:\n{log}");
    let best = gpu::adapter::best_adapter(None).expect("the window tests need an adapter");
    if gpu::adapter::is_cpu_adapter(&best) {
        // This machine's case (lavapipe): the CPU tracer, and why.
        assert!(choice.starts_with("cpu tracer (adapter "), "{choice}");
        assert!(
            choice.ends_with("is a CPU adapter; --gpu to use it)"),
            "{choice}"
        );
        assert!(log.contains("drawn by rt (cpu tracer"), "{log}");
    } else {
        assert!(choice.starts_with("gpu kernel (adapter "), "{choice}");
        assert!(log.contains("drawn by rt (compute kernel"), "{log}");
    }
}

#[test]
fn the_flags_force_a_tracer() {
    let s = Session::new("tracer-flags", 780);
    let kernel = play(&s, &["--gpu"]);
    assert!(
        kernel.contains("scene0-colour: gpu kernel (--gpu)"),
        "{kernel}"
    );
    assert!(kernel.contains("drawn by rt (compute kernel"), "{kernel}");
    let cpu = play(&s, &["--cpu"]);
    assert!(cpu.contains("scene0-colour: cpu tracer (--cpu)"), "{cpu}");
    assert!(cpu.contains("drawn by rt (cpu tracer"), "{cpu}");
}

#[test]
fn cpu_and_gpu_together_are_refused_before_the_window() {
    let run = std::process::Command::new(window::BIN)
        .args(["play", LEVEL, "--cpu", "--gpu"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env_remove("DISPLAY")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success(), "{err}");
    assert!(err.contains("'--cpu' cannot be used with '--gpu'"), "{err}");
}

/// The titles of the windows on the session's display.
fn window_names(s: &Session) -> String {
    let out = Command::new("xwininfo")
        .args(["-root", "-tree"])
        .env("DISPLAY", &s.display)
        .output()
        .expect("xwininfo (apt-get install x11-utils) for the title test");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn the_window_title_names_the_tracer_and_why() {
    let s = Session::new("tracer-title", 800);
    let script = s.dir.join("wait.script");
    std::fs::write(&script, "wait 1000000\n").unwrap();
    let args = [
        "play", LEVEL, "--width", "64", "--height", "36", "--cpu", "--script",
    ];
    let mut child = s
        .command(&args)
        .arg(&script)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("raygate play");
    // The title's figures come twice a second, after the tracer's name.
    let want = "raygate - scene0-colour - cpu tracer (--cpu) - ";
    let deadline = Instant::now() + Duration::from_secs(60);
    let (found, names) = loop {
        let names = window_names(&s);
        if names
            .lines()
            .any(|l| l.contains(want) && l.contains(" ms/frame"))
        {
            break (true, names);
        }
        if Instant::now() > deadline || matches!(child.try_wait(), Ok(Some(_))) {
            break (false, names);
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let _ = child.kill();
    let _ = child.wait();
    assert!(
        found,
        "no window titled {want:?}... with its figures:\n{names}"
    );
}
