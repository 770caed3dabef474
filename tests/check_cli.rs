//! `raygate check LEVEL [--script FILE]`: exit 0 and a one-line summary
//! when a render and the script would run, exit 1 with every problem (with
//! `file:line:column`) otherwise; never a GPU adapter. Every run has
//! `WGPU_BACKEND` naming a backend that does not exist, which `render`
//! refuses as soon as it looks for an adapter, and no display.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("check-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn check(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_raygate"))
        .arg("check")
        .args(args)
        .env("WGPU_BACKEND", "no-such-backend")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("raygate runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn a_render_under_the_bogus_backend_fails_so_the_checks_prove_no_adapter() {
    let dir = scratch("render");
    let png = dir.join("x.png");
    let out = Command::new(env!("CARGO_BIN_EXE_raygate"))
        .args([
            "render",
            "levels/corridor.txt",
            "--width",
            "4",
            "--height",
            "4",
            "-o",
        ])
        .arg(&png)
        .env("WGPU_BACKEND", "no-such-backend")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("unknown backend"), "{stderr}");
}

#[test]
fn every_shipped_level_checks_with_a_one_line_summary() {
    for level in [
        "scene0.txt",
        "scene0-colour.txt",
        "corridor.txt",
        "gun-room.txt",
        "dark-room.txt",
    ] {
        let path = format!("levels/{level}");
        let out = check(&[&path]);
        let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
        assert_eq!(out.status.code(), Some(0), "{level}: {stderr}");
        assert_eq!(stdout.lines().count(), 1, "{stdout}");
        assert!(stdout.starts_with(&format!("{path}: ok: ")), "{stdout}");
    }
}

#[test]
fn a_level_error_is_reported_with_its_place() {
    let dir = scratch("level");
    let level = dir.join("bad.txt");
    std::fs::write(&level, "% ModelCount: 1\ncube 0 0 nan 0 0 0 1 1 1\n").unwrap();
    let out = check(&[level.to_str().unwrap()]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains(&format!("{}:2:10: ", level.display())),
        "{stderr}"
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn a_script_is_checked_against_the_world_it_will_have() {
    let dir = scratch("script");
    let good = dir.join("good.txt");
    std::fs::write(
        &good,
        "place 1\nset portal1 0 1 0 0 0 0 1 1 1\nplace 2\nlink portal1 portal2\nquit\n",
    )
    .unwrap();
    let out = check(&["levels/gun-room.txt", "--script", good.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains("script ok: 5 commands"),
        "{}",
        text(&out.stdout)
    );

    let bad = dir.join("bad.txt");
    let d = dir.display();
    std::fs::write(
        &bad,
        format!(
            "link 0 1\nsave {d}/none/x.txt\nscreenshot {d}/x.gif\nset ghost 0 0 0 0 0 0 1 1 1\n"
        ),
    )
    .unwrap();
    let out = check(&["levels/gun-room.txt", "--script", bad.to_str().unwrap()]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    let b = bad.display();
    for want in [
        ":1:6: link: ",
        ":2:6: save ",
        ":3:12: screenshot ",
        ":4:5: set: no instance \"ghost\"",
    ] {
        assert!(
            stderr.contains(&format!("error: {b}{want}")),
            "no {want:?} in\n{stderr}"
        );
    }
    assert!(stderr.contains("5 problem(s) found"), "{stderr}");

    let unparsed = dir.join("unparsed.txt");
    std::fs::write(&unparsed, "pose\njump\n").unwrap();
    let out = check(&[
        "levels/gun-room.txt",
        "--script",
        unparsed.to_str().unwrap(),
    ]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains(&format!("{}:2:1: unknown command", unparsed.display())),
        "{stderr}"
    );
}
