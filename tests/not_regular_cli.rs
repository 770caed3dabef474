//! Through the binary: a FIFO where a level or an image goes is refused at
//! once (it used to hang), and a model with no usable triangle warns
//! instead of rendering black in silence.

#![cfg(unix)]

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::Duration;

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("not-regular-{name}"));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(dir.join("models")).unwrap();
    dir
}

fn mkfifo(path: &Path) {
    let made = Command::new("mkfifo").arg(path).status();
    assert!(made.unwrap().success());
}

/// Runs raygate, killed after 20 s so that a hang fails instead of waiting.
fn raygate(args: &[&str]) -> Output {
    let child = Command::new("timeout")
        .arg(Duration::from_secs(20).as_secs().to_string())
        .arg(env!("CARGO_BIN_EXE_raygate"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("raygate runs");
    assert_ne!(child.status.code(), Some(124), "{args:?} hung");
    child
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

const TINY: [&str; 5] = ["--cpu", "--width", "8", "--height", "8"];

#[test]
fn a_fifo_level_or_image_is_refused_at_once() {
    let dir = scratch("fifo");
    let level = dir.join("level.txt");
    mkfifo(&level);
    let png = dir.join("x.png");
    let out = raygate(
        &[
            &["render", level.to_str().unwrap(), "-o"],
            &[png.to_str().unwrap()][..],
            &TINY,
        ]
        .concat(),
    );
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("found a FIFO"), "{}", stderr(&out));
    mkfifo(&png);
    let out = raygate(
        &[
            &["render", "levels/scene0.txt", "-o", png.to_str().unwrap()][..],
            &TINY,
        ]
        .concat(),
    );
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("found a FIFO"), "{}", stderr(&out));
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_model_without_a_usable_triangle_warns() {
    let dir = scratch("degenerate");
    // Three points on a line: the one face is degenerate and dropped.
    fs::write(
        dir.join("models/line.obj"),
        "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n",
    )
    .unwrap();
    let level = dir.join("level.txt");
    fs::write(&level, "% ModelCount: 1\nline 0 0 0 0 0 0 1 1 1\n").unwrap();
    let png = dir.join("x.png");
    let out = raygate(
        &[
            &[
                "render",
                level.to_str().unwrap(),
                "-o",
                png.to_str().unwrap(),
            ][..],
            &TINY,
        ]
        .concat(),
    );
    let err = stderr(&out);
    assert!(
        err.contains("warning: model \"line\" has no triangle that is not degenerate"),
        "{err}"
    );
    fs::remove_dir_all(&dir).unwrap();
}
