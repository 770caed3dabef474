//! `raygate play --script` refuses what its script would fail on before
//! any window opens (these runs have no display at all): each command is
//! checked against the world the script will have at that point, with
//! `file:line:column`. Also `--frames 0` and a byte-order mark.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("precheck-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `play` with no display: only what comes before the window can run.
fn play(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_raygate"))
        .arg("play")
        .args(args)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("raygate runs")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn script(dir: &Path, text: &str) -> PathBuf {
    let path = dir.join("s.txt");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn script_commands_that_would_fail_are_refused_before_the_window() {
    let dir = scratch("refused");
    let d = dir.display();
    let text = format!(
        "pose\nsave {d}/missing/x.txt\nsave {d}\nset nothing 0 0 0 0 0 0 1 1 1\nlink 0 1\n"
    );
    let s = script(&dir, &text);
    let out = play(&["levels/corridor.txt", "--script", s.to_str().unwrap()]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    let s = s.display();
    for want in [
        format!("{s}:2:6: save {d}/missing/x.txt: expected an existing folder"),
        format!("{s}:3:6: save {d}: expected a new or a regular file, found a folder"),
        format!("{s}:4:5: set: no instance \"nothing\""),
        format!("{s}:5:6: link: instance \"0\" (0) is not a portal"),
    ] {
        assert!(err.contains(&want), "no {want:?} in\n{err}");
    }
    assert!(!err.contains("cannot open a window"), "{err}");
}

#[test]
fn a_script_with_a_byte_order_mark_parses() {
    let dir = scratch("bom");
    // The mark skipped, the error is the second line's, not "unknown command".
    let s = script(&dir, "\u{feff}pose\nset nothing 0 0 0 0 0 0 1 1 1\n");
    let out = play(&["levels/corridor.txt", "--script", s.to_str().unwrap()]);
    let err = stderr(&out);
    assert!(err.contains(":2:5: set: no instance"), "{err}");
}

#[test]
fn zero_frames_are_refused() {
    let out = play(&["levels/corridor.txt", "--frames", "0"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("expected a number of frames, 1 or more"),
        "{err}"
    );
}
