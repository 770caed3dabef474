//! `raygate play --script`: a scripted walk through scene0's right sphere
//! portal under Xvfb, on the kernel (`--gpu`) and on the CPU tracer
//! (`--cpu`). The printed pose equals `raygate walk` for the same motion;
//! the screenshot matches `raygate render --cpu` of the level the script
//! saved (which starts at the pose) within the parity tolerance
//! (`trace::diff::PARITY_THRESHOLD` / `PARITY_FRACTION`). A script that does
//! not parse fails before any window opens, naming file:line:column.

#![cfg(target_os = "linux")]

#[path = "common/window.rs"]
mod window;

use std::path::Path;
use std::time::Duration;

use serde_json::Value;
use window::{Session, describe, played, run_with_limit};

const WIDTH: u32 = 160;
const HEIGHT: u32 = 90;

/// scene0 starting at the walk example: eye (0,0,6) looking at the
/// right sphere portal's centre (0,0,8.49).
fn level_at_walk_start(s: &Session) -> std::path::PathBuf {
    let text = std::fs::read_to_string("levels/scene0.txt").expect("scene0");
    let text = text.replacen(
        "% ModelCount",
        "% Camera: 0 0 6 0 0 8.49 60\n% ModelCount",
        1,
    );
    let level = s.dir.join("start.txt");
    std::fs::write(&level, text).unwrap();
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("levels/models");
    std::os::unix::fs::symlink(models, s.dir.join("models")).unwrap();
    level
}

fn vec3(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("an array");
    [0, 1, 2].map(|i| a[i].as_f64().expect("a number"))
}

/// Two poses agree: vectors and scale to `tol`, the crossing count exactly.
fn assert_same_pose(play: &Value, walk: &Value, tol: f64) {
    for key in ["eye", "forward", "up"] {
        let (a, b) = (vec3(&play[key]), vec3(&walk[key]));
        assert!(
            (0..3).all(|i| (a[i] - b[i]).abs() <= tol),
            "{key}: play {a:?}, walk {b:?}"
        );
    }
    let (a, b) = (play["scale"].as_f64(), walk["scale"].as_f64());
    assert!((a.unwrap() - b.unwrap()).abs() <= tol, "scale {a:?} {b:?}");
    assert_eq!(play["crossed"], walk["crossed"], "play {play}, walk {walk}");
}

fn stdout_json_lines(out: &std::process::Output) -> Vec<Value> {
    let text = String::from_utf8_lossy(&out.stdout);
    text.lines()
        .map(|line| serde_json::from_str(line).unwrap_or_else(|e| panic!("{e}: {text}")))
        .collect()
}

fn stdout_json(out: &std::process::Output) -> Value {
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().last().unwrap_or("");
    serde_json::from_str(line).unwrap_or_else(|e| panic!("{e}: {text}"))
}

#[test]
fn scripted_walk_on_the_kernel_matches_walk_and_render() {
    scripted_walk_through_the_right_sphere_matches_walk_and_render("--gpu", 230);
}

#[test]
fn scripted_walk_on_the_cpu_tracer_matches_walk_and_render() {
    scripted_walk_through_the_right_sphere_matches_walk_and_render("--cpu", 340);
}

fn scripted_walk_through_the_right_sphere_matches_walk_and_render(tracer: &str, display: u32) {
    let s = Session::new(&format!("script{tracer}"), display);
    let level = level_at_walk_start(&s);
    let (shot, saved, reference) = (
        s.dir.join("after.png"),
        s.dir.join("saved.txt"),
        s.dir.join("reference.png"),
    );
    // A turn right (Unity's sense: forward +Z becomes +X) and back, then the
    // walk example's move (0,0,4) along forward.
    let script = format!(
        "turn 90 0\npose\nturn -90 0\nwait 2\nmove 4 0 0\npose\nscreenshot {}\nsave {}\nquit\n",
        shot.display(),
        saved.display()
    );
    let script_path = s.dir.join("walk.script");
    std::fs::write(&script_path, script).unwrap();
    let size = [WIDTH.to_string(), HEIGHT.to_string()];
    let args = [
        "play",
        level.to_str().unwrap(),
        "--script",
        script_path.to_str().unwrap(),
        "--width",
        &size[0],
        "--height",
        &size[1],
        tracer,
    ];
    let out = run_with_limit(s.command(&args), Duration::from_secs(300), "raygate play");
    let poses = stdout_json_lines(&out);
    let log = played(out);
    assert_eq!(poses.len(), 2, "two pose lines:\n{log}");
    // Each file the script writes is named as it is written.
    for (what, path) in [("screenshot", &shot), ("saved", &saved)] {
        let line = format!("→ {}", path.display());
        assert!(
            log.lines().any(|l| l.contains(what) && l.ends_with(&line)),
            "no {what} line for {}:\n{log}",
            path.display()
        );
    }
    let turned = vec3(&poses[0]["forward"]);
    assert!(
        (turned[0] - 1.0).abs() < 1e-9 && turned[2].abs() < 1e-9,
        "turn 90 0 from +Z faces {turned:?}, expected +X"
    );
    let play_pose = poses[1].clone();

    let walk_args = [
        "walk",
        level.to_str().unwrap(),
        "--eye=0,0,6",
        "--target=0,0,8.49",
        "--move=0,0,4",
    ];
    let walk = run_with_limit(s.command(&walk_args), Duration::from_secs(120), "walk");
    assert!(walk.status.success(), "{}", describe(&walk));
    let walk_pose = stdout_json(&walk);
    assert_eq!(walk_pose["crossed"], 1, "{walk_pose}");
    assert_same_pose(&play_pose, &walk_pose, 1e-4);

    let render_args = [
        "render",
        saved.to_str().unwrap(),
        "--cpu",
        "--output",
        reference.to_str().unwrap(),
        "--width",
        &size[0],
        "--height",
        &size[1],
    ];
    let render = run_with_limit(s.command(&render_args), Duration::from_secs(300), "render");
    assert!(render.status.success(), "{}", describe(&render));
    let a = image::open(&shot).expect("screenshot PNG").to_rgba8();
    let b = image::open(&reference).expect("reference PNG").to_rgba8();
    assert_eq!(a.dimensions(), b.dimensions(), "{log}");
    let diff = trace::diff::diff(&a, &b, trace::diff::PARITY_THRESHOLD);
    assert!(
        diff.within(trace::diff::PARITY_FRACTION),
        "{:?}: screenshot {} against render {}\n{log}",
        diff,
        shot.display(),
        reference.display()
    );
}

#[test]
fn a_script_that_does_not_parse_fails_before_the_window() {
    let s = Session::new("script-error", 260);
    let script = s.dir.join("bad.script");
    std::fs::write(&script, "turn 90 0\nmove 1 two 0\n").unwrap();
    let args = [
        "play",
        "levels/scene0.txt",
        "--script",
        script.to_str().unwrap(),
    ];
    let out = run_with_limit(s.command(&args), Duration::from_secs(60), "raygate play");
    let log = describe(&out);
    assert!(!out.status.success(), "{log}");
    let want = format!(
        "{}:2:8: expected a finite number for right",
        script.display()
    );
    assert!(log.contains(&want), "{log}");
    assert!(
        !log.contains("raygate play: scene0"),
        "a window opened:\n{log}"
    );
}

/// A step that ends inside the left sphere (the exit) and the next step out
/// of it: the exit stays ignored across frames, so the two steps end where
/// one `walk` of their sum does, instead of falling back through the sphere.
#[test]
fn a_camera_left_inside_the_exit_sphere_walks_out_of_it_next_frame() {
    let s = Session::new("script-inside", 290);
    let level = level_at_walk_start(&s);
    let script_path = s.dir.join("inside.script");
    std::fs::write(&script_path, "move 1.5 0 0\nmove 3 0 0\npose\n").unwrap();
    let args = [
        "play",
        level.to_str().unwrap(),
        "--script",
        script_path.to_str().unwrap(),
        "--width",
        "64",
        "--height",
        "36",
    ];
    let out = run_with_limit(s.command(&args), Duration::from_secs(300), "raygate play");
    let play_pose = stdout_json(&out);
    played(out);
    let walk_args = [
        "walk",
        level.to_str().unwrap(),
        "--eye=0,0,6",
        "--target=0,0,8.49",
        "--move=0,0,4.5",
    ];
    let walk = run_with_limit(s.command(&walk_args), Duration::from_secs(120), "walk");
    assert!(walk.status.success(), "{}", describe(&walk));
    let walk_pose = stdout_json(&walk);
    let (a, b) = (vec3(&play_pose["eye"]), vec3(&walk_pose["eye"]));
    assert!(
        (0..3).all(|i| (a[i] - b[i]).abs() <= 1e-4),
        "two steps end at {a:?}, one walk at {b:?}"
    );
}

/// `set` and `link` edit the live world: the frame after them shows the
/// edit (it no longer matches the unedited level) and matches the CPU
/// render of the level the script saved, within the parity tolerance.
#[test]
fn scripted_edits_show_in_the_next_frame_and_in_the_saved_level() {
    let s = Session::new("script-edit", 320);
    let level = level_at_walk_start(&s);
    let (shot, saved) = (s.dir.join("edited.png"), s.dir.join("edited.txt"));
    let (edited_ref, unedited_ref) = (s.dir.join("edited-ref.png"), s.dir.join("unedited.png"));
    // The right sphere portal moves left and shrinks; the pair becomes a window.
    let script = format!(
        "set 15 -0.8 0.2 8.49 0 0 0 0.7 0.7 0.7\nlink 14 15 window\nscreenshot {}\nsave {}\n",
        shot.display(),
        saved.display()
    );
    let script_path = s.dir.join("edit.script");
    std::fs::write(&script_path, script).unwrap();
    let size = [WIDTH.to_string(), HEIGHT.to_string()];
    let level_arg = level.to_str().unwrap();
    let args = [
        "play",
        level_arg,
        "--script",
        script_path.to_str().unwrap(),
        "--width",
        &size[0],
        "--height",
        &size[1],
    ];
    let out = run_with_limit(s.command(&args), Duration::from_secs(300), "raygate play");
    let log = played(out);
    let render = |level: &Path, output: &Path| {
        let args = [
            "render",
            level.to_str().unwrap(),
            "--cpu",
            "--output",
            output.to_str().unwrap(),
            "--width",
            &size[0],
            "--height",
            &size[1],
        ];
        let out = run_with_limit(s.command(&args), Duration::from_secs(300), "render");
        assert!(out.status.success(), "{}", describe(&out));
        image::open(output).expect("PNG").to_rgba8()
    };
    let played_image = image::open(&shot).expect("screenshot PNG").to_rgba8();
    let edited = trace::diff::diff(
        &played_image,
        &render(&saved, &edited_ref),
        trace::diff::PARITY_THRESHOLD,
    );
    assert!(
        edited.within(trace::diff::PARITY_FRACTION),
        "{edited:?}\n{log}"
    );
    let unedited = trace::diff::diff(
        &played_image,
        &render(&level, &unedited_ref),
        trace::diff::PARITY_THRESHOLD,
    );
    assert!(
        !unedited.within(trace::diff::PARITY_FRACTION),
        "the edit does not show: {unedited:?}"
    );
}
