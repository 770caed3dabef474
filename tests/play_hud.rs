//! The HUD's per-frame figures describe the frame they come from, at any
//! traced scale and any step of progressive refinement: in scene0-colour's
//! start view (a portal sphere fills part of it), `play` traced at half
//! scale and refining (each window frame one sample of the set) reports
//! the portal pixels and rays per pixel that `render` gives for the same
//! view at the traced size, on the kernel (`--gpu`) and on the CPU tracer
//! (`--cpu`). Its counters used to count only sample 0, so the HUD read 0
//! portal pixels from the second frame of a refining view.
//!
//! Tolerance: a window frame's sample is jittered within the pixel and
//! `render --samples 1` traces the pixel centre, so pixels on the portal's
//! outline may differ: the counts must agree within 8% (the outline's
//! share at this size) and the rays per pixel within 8%.

#![cfg(target_os = "linux")]

#[path = "common/summary.rs"]
mod summary;
#[path = "common/window.rs"]
mod window;

use std::time::Duration;

use window::{Session, describe, played, run_with_limit};

const LEVEL: &str = "levels/scene0-colour.txt";

/// `(portal pixels, width, height, rays per pixel)` from a line holding
/// `portal pixels P of WxH, rays/pixel R`.
fn hud_counts(log: &str) -> (u64, u32, u32, f64) {
    let line = log
        .lines()
        .find(|l| l.contains("HUD: portal pixels"))
        .unwrap_or_else(|| panic!("no HUD counts in the exit line:\n{log}"));
    let rest = line.split("HUD: portal pixels ").nth(1).unwrap();
    let words: Vec<&str> = rest.split([' ', ',']).filter(|w| !w.is_empty()).collect();
    // ["P", "of", "WxH", "rays/pixel", "R"]
    let (w, h) = words[2].split_once('x').unwrap();
    (
        words[0].parse().unwrap(),
        w.parse().unwrap(),
        h.parse().unwrap(),
        words[4].parse().unwrap(),
    )
}

/// `(portal pixels, rays per pixel)` from `render`'s summary.
fn render_counts(summary: &str) -> (u64, f64) {
    (
        summary::figure(summary, " portal pixels") as u64,
        summary::figure(summary, " rays/pixel"),
    )
}

fn close(a: f64, b: f64, fraction: f64) -> bool {
    (a - b).abs() <= fraction * b.max(1.0)
}

#[test]
fn hud_counts_on_the_kernel_are_the_traced_frames_own() {
    hud_counts_are_the_traced_frames_own("--gpu", 720);
}

#[test]
fn hud_counts_on_the_cpu_tracer_are_the_traced_frames_own() {
    hud_counts_are_the_traced_frames_own("--cpu", 740);
}

fn hud_counts_are_the_traced_frames_own(tracer: &str, display: u32) {
    let s = Session::new(&format!("hud{tracer}"), display);
    let args = [
        "play", LEVEL, "--width", "192", "--height", "108", "--scale", "0.5", "--frames", "24",
        tracer,
    ];
    let out = run_with_limit(s.command(&args), Duration::from_secs(180), "play");
    let log = played(out);
    let (portal, w, h, rays) = hud_counts(&log);
    assert_eq!((w, h), (96, 54), "the traced size at scale 0.5:\n{log}");

    let png = s.dir.join("view.png");
    let (ws, hs) = (w.to_string(), h.to_string());
    let render = [
        "render",
        LEVEL,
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
    let out = run_with_limit(s.command(&render), Duration::from_secs(60), "render");
    assert!(out.status.success(), "{}", describe(&out));
    let summary =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    let (expected_portal, expected_rays) = render_counts(&summary);
    assert!(
        expected_portal > 150,
        "the portal sphere must fill part of the view: {summary}"
    );
    assert!(
        close(portal as f64, expected_portal as f64, 0.08),
        "HUD portal pixels {portal}, render {expected_portal}\n{log}\n{summary}"
    );
    assert!(
        close(rays, expected_rays, 0.08),
        "HUD rays/pixel {rays}, render {expected_rays}\n{log}\n{summary}"
    );
}
