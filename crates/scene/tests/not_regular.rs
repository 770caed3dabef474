//! Paths that exist but are not regular files: a level or model that is a
//! FIFO, a folder, a device or a broken symbolic link is named for what it
//! is (never "unknown model"), and never opened, so a FIFO cannot block.

#![cfg(unix)]

use std::fs;
use std::path::{Path, PathBuf};

use scene::Level;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("scene-not-regular-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(dir.join("models")).unwrap();
    dir
}

fn mkfifo(path: &Path) {
    let made = std::process::Command::new("mkfifo").arg(path).status();
    assert!(made.unwrap().success());
}

/// Loads a level naming model `x` from `dir`; the error's text.
fn load_x(dir: &Path) -> String {
    let level = dir.join("level.txt");
    fs::write(&level, "% ModelCount: 1\nx 0 0 0 0 0 0 1 1 1\n").unwrap();
    Level::load(&level).expect_err("refused").to_string()
}

#[test]
fn a_model_that_is_not_a_file_is_named_for_what_it_is() {
    let dir = scratch("models");
    let x = dir.join("models/x.obj");
    mkfifo(&x);
    let err = load_x(&dir);
    assert!(
        err.contains("level.txt:2:1") && err.contains("is a FIFO"),
        "{err}"
    );
    fs::remove_file(&x).unwrap();
    fs::create_dir(&x).unwrap();
    let err = load_x(&dir);
    assert!(err.contains("is a folder"), "{err}");
    fs::remove_dir(&x).unwrap();
    std::os::unix::fs::symlink("/dev/null", &x).unwrap();
    let err = load_x(&dir);
    assert!(err.contains("is a device"), "{err}");
    fs::remove_file(&x).unwrap();
    std::os::unix::fs::symlink(dir.join("elsewhere/x.obj"), &x).unwrap();
    let err = load_x(&dir);
    assert!(err.contains("a broken symbolic link to"), "{err}");
    assert!(!err.contains("unknown model"), "{err}");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_level_that_is_a_fifo_is_refused_without_opening_it() {
    let dir = scratch("level");
    let level = dir.join("level.txt");
    mkfifo(&level);
    let err = Level::load(&level).expect_err("refused").to_string();
    assert!(
        err.contains("expected a regular file, found a FIFO"),
        "{err}"
    );
    fs::remove_dir_all(&dir).unwrap();
}
