//! `play --renderer` and the script's `renderer NAME` draw the window with
//! the raster renderers (crates/raster) as `render --renderer` does: each
//! screenshot matches `render` of the same level and renderer within the
//! parity tolerance (`trace::diff::PARITY_THRESHOLD` /
//! `raster::PARITY_FRACTION`). The window runs under Xvfb.

#![cfg(target_os = "linux")]

#[path = "common/window.rs"]
mod window;

use std::path::{Path, PathBuf};
use std::time::Duration;

use window::{Session, describe, played, run_with_limit};

const LEVEL: &str = "levels/corridor.txt";
const SIZE: [&str; 2] = ["160", "96"];

/// `render --renderer NAME` of `level` at the start view.
fn render(s: &Session, level: &Path, name: &str) -> image::RgbaImage {
    let out = s.dir.join(format!("render-{name}.png"));
    let args = [
        "render",
        level.to_str().unwrap(),
        "--renderer",
        name,
        "--output",
        out.to_str().unwrap(),
        "--width",
        SIZE[0],
        "--height",
        SIZE[1],
    ];
    let run = run_with_limit(s.command(&args), Duration::from_secs(300), "render");
    assert!(run.status.success(), "{}", describe(&run));
    image(&out)
}

fn image(path: &Path) -> image::RgbaImage {
    image::open(path).expect("PNG").to_rgba8()
}

fn play(s: &Session, level: &Path, extra: &[&str]) -> String {
    let mut args = vec![
        "play",
        level.to_str().unwrap(),
        "--width",
        SIZE[0],
        "--height",
        SIZE[1],
    ];
    args.extend_from_slice(extra);
    let out = run_with_limit(s.command(&args), Duration::from_secs(300), "raygate play");
    played(out)
}

fn assert_matches(shot: &image::RgbaImage, reference: &image::RgbaImage, what: &str, log: &str) {
    assert_eq!(shot.dimensions(), reference.dimensions(), "{what}\n{log}");
    let d = trace::diff::diff(shot, reference, trace::diff::PARITY_THRESHOLD);
    assert!(d.within(raster::PARITY_FRACTION), "{what}: {d:?}\n{log}");
}

#[test]
fn play_with_a_raster_renderer_matches_render_with_it() {
    let s = Session::new("renderer", 440);
    let level = s.level_copy(LEVEL);
    let shot = s.dir.join("play.png");
    let log = play(
        &s,
        &level,
        &[
            "--renderer",
            "raster-texture",
            "--frames",
            "2",
            "--screenshot",
            shot.to_str().unwrap(),
        ],
    );
    assert!(
        log.contains("drawn by raster-texture (render pipelines"),
        "{log}"
    );
    let reference = render(&s, &level, "raster-texture");
    assert_matches(&image(&shot), &reference, "raster-texture", &log);
}

#[test]
fn a_script_switches_renderers_mid_run() {
    let s = Session::new("renderer-script", 460);
    let level = s.level_copy(LEVEL);
    let names = ["rt", "raster-texture", "raster-stencil", "hybrid", "rt"];
    let shots: Vec<PathBuf> = (0..names.len())
        .map(|i| s.dir.join(format!("shot{i}.png")))
        .collect();
    let mut script = String::new();
    for (name, shot) in names.iter().zip(&shots) {
        script += &format!("renderer {name}\nscreenshot {}\n", shot.display());
    }
    script += "quit\n";
    let file = s.dir.join("switch.txt");
    std::fs::write(&file, script).unwrap();
    // The hybrid rasterises for the kernel: the window traces with it.
    let log = play(&s, &level, &["--gpu", "--script", file.to_str().unwrap()]);
    let references: Vec<_> = names[..4].iter().map(|n| render(&s, &level, n)).collect();
    for (i, name) in names.iter().enumerate() {
        let reference = &references[i % 4];
        assert_matches(&image(&shots[i]), reference, name, &log);
    }
    // A scripted switch warns as --renderer does of the lighting a raster
    // renderer leaves out (it used to switch in silence).
    for name in ["raster-texture", "raster-stencil"] {
        let warning = format!("warning: the {name} does not trace shadows");
        assert!(log.contains(&warning), "no {warning:?}\n{log}");
    }
    // The raster images match the traced one within the tolerance too, so
    // the log says which renderer drew each stretch, in order.
    let mut rest = log.as_str();
    for name in names {
        let line = match name {
            // Either tracer: tests/play_tracer.rs holds which.
            "rt" => "drawn by rt (".to_owned(),
            "hybrid" => "drawn by hybrid (visibility raster + compute kernel".to_owned(),
            _ => format!("drawn by {name} (render pipelines"),
        };
        let at = rest
            .find(&line)
            .unwrap_or_else(|| panic!("no {line:?} in order\n{log}"));
        rest = &rest[at + line.len()..];
    }
}

#[test]
fn play_refuses_an_unknown_renderer() {
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_raygate"))
        .args(["play", LEVEL, "--renderer", "raster"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success(), "{err}");
    assert!(err.contains("raster-texture"), "{err}");
}

/// An edit shows in the raster renderer's next frame: the cube moved by
/// `set`, drawn by raster-texture, matches `render --renderer
/// raster-texture` of the level the script saved, and not the frame before.
#[test]
fn a_scripted_edit_shows_in_the_next_raster_frame() {
    let s = Session::new("renderer-edit", 480);
    let level = s.level_copy(LEVEL);
    let (before, after, saved) = (
        s.dir.join("before.png"),
        s.dir.join("after.png"),
        s.dir.join("saved.txt"),
    );
    let script = format!(
        "renderer raster-texture\nscreenshot {}\nset 6 0.5 -0.75 5 0 0 0 0.25 0.25 0.25\nscreenshot {}\nsave {}\nquit\n",
        before.display(),
        after.display(),
        saved.display()
    );
    let file = s.dir.join("edit.txt");
    std::fs::write(&file, script).unwrap();
    let log = play(&s, &level, &["--script", file.to_str().unwrap()]);
    let (before, after) = (image(&before), image(&after));
    assert_matches(
        &after,
        &render(&s, &saved, "raster-texture"),
        "edited",
        &log,
    );
    let moved = trace::diff::diff(&before, &after, trace::diff::PARITY_THRESHOLD);
    assert!(
        !moved.within(raster::PARITY_FRACTION),
        "the edit does not show: {moved:?}"
    );
}

/// On the CPU tracer there is no kernel for the hybrid to continue: a
/// script's switch to it is refused with the way out, not drawn wrong.
#[test]
fn the_hybrid_needs_the_kernel() {
    let s = Session::new("renderer-hybrid-cpu", 500);
    let level = s.level_copy(LEVEL);
    let file = s.dir.join("hybrid.txt");
    std::fs::write(&file, "renderer hybrid\nquit\n").unwrap();
    let args = [
        "play",
        level.to_str().unwrap(),
        "--cpu",
        "--script",
        file.to_str().unwrap(),
    ];
    let out = run_with_limit(s.command(&args), Duration::from_secs(120), "raygate play");
    let log = describe(&out);
    assert!(!out.status.success(), "{log}");
    assert!(log.contains("play --gpu uses the kernel"), "{log}");
}

/// A script's switch to a raster renderer names the curved portals in view
/// as `render --renderer` does (the window used to warn of the lighting
/// alone): scene0-colour's start view looks into a sphere portal.
#[test]
fn a_scripted_raster_switch_names_the_curved_portals_in_view() {
    let s = Session::new("renderer-curved", 520);
    let level = s.level_copy("levels/scene0-colour.txt");
    let file = s.dir.join("curved.txt");
    std::fs::write(&file, "renderer raster-texture\nquit\n").unwrap();
    let log = play(&s, &level, &["--script", file.to_str().unwrap()]);
    assert!(
        log.contains("warning: curved portal \"right\" covers"),
        "no curved-portal warning:\n{log}"
    );
}
