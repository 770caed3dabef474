//! Short versions of `scripts/soak` for CI: `raygate play` under Xvfb keeps
//! its resident memory flat over a few hundred frames, and survives a
//! reproducible storm of 100 random window sizes, zero sizes among them.
//!
//! Needs Xvfb (started here when DISPLAY is unset) and a GPU adapter (CI
//! has lavapipe). Without an adapter these tests FAIL rather than skip.

#![cfg(target_os = "linux")]

#[path = "common/window.rs"]
mod window;

use std::time::Duration;

use window::{Session, played, run_with_limit};

const LEVEL: &str = "levels/scene0-colour.txt";

fn play(s: &Session, frames: u32, env: &[(&str, &str)]) -> String {
    let frames = frames.to_string();
    let mut cmd = s.command(&[
        "play", LEVEL, "--width", "160", "--height", "90", "--frames", &frames,
    ]);
    for (k, v) in env {
        cmd.env(k, v);
    }
    let out = run_with_limit(cmd, Duration::from_secs(600), "raygate play");
    played(out)
}

/// `(frame, resident kB)` from the `RAYGATE_PLAY_MEMORY_EVERY` reports.
fn resident(log: &str) -> Vec<(u32, u64)> {
    log.lines()
        .filter_map(|l| {
            let rest = l.strip_prefix("raygate play: frame ")?;
            let (frame, rest) = rest.split_once(", resident ")?;
            let kb = rest.split_once(" kB")?.0;
            Some((frame.parse().ok()?, kb.parse().ok()?))
        })
        .collect()
}

/// Resident memory grows by less than 5% from frame 100 to frame 300 (the
/// soak's criterion, on a shorter run). Lavapipe built a shader variant per
/// dispatch for the kernel's uniform-bounded loops and kept them all, which
/// grew the process by a large fraction of its size every hundred frames.
#[test]
fn play_resident_memory_stays_flat() {
    let s = Session::new("soak", 240);
    let log = play(&s, 300, &[("RAYGATE_PLAY_MEMORY_EVERY", "100")]);
    let samples = resident(&log);
    let at = |frame: u32| {
        samples
            .iter()
            .find(|s| s.0 == frame)
            .unwrap_or_else(|| panic!("no memory report at frame {frame}:\n{log}"))
            .1
    };
    let (early, late) = (at(100), at(300));
    let growth = (late as f64 - early as f64) / early as f64;
    assert!(
        growth < 0.05,
        "resident memory grew {:.1}% from frame 100 ({early} kB) to 300 ({late} kB):\n{log}",
        growth * 100.0
    );
}

/// 100 random sizes from a fixed seed (0×0, one zero side, 1×1 and sizes up
/// to 640×400), one per frame: the surface and storage texture follow every
/// one without a crash or a GPU error.
#[test]
fn play_survives_a_resize_storm() {
    let s = Session::new("storm", 290);
    play(&s, 150, &[("RAYGATE_PLAY_SIZES", "storm:100:1")]);
}
