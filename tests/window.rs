//! The real window: `raygate play` under Xvfb renders three frames, saves the
//! last presented one, and that screenshot matches `raygate render --cpu`
//! (the CPU reference) of the same view within the parity tolerance: at
//! most 0.1% of pixels differ by more than 2/255.
//!
//! Needs Xvfb (started here when DISPLAY is unset) and a GPU adapter (CI
//! has lavapipe). Without an adapter this test FAILS rather than skips.

#![cfg(target_os = "linux")]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_raygate");
const LEVEL: &str = "levels/scene0-colour.txt";
const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

/// An Xvfb server this test started; killed (by its own pid) on drop.
struct Xvfb {
    child: Child,
    display: String,
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start_xvfb() -> Xvfb {
    // A display number nobody holds: no lock file and no socket.
    let n = (90..200)
        .find(|n| {
            !Path::new(&format!("/tmp/.X{n}-lock")).exists()
                && !Path::new(&format!("/tmp/.X11-unix/X{n}")).exists()
        })
        .expect("a free X display number");
    let display = format!(":{n}");
    let child = Command::new("Xvfb")
        .args([
            display.as_str(),
            "-screen",
            "0",
            "1024x768x24",
            "-nolisten",
            "tcp",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("Xvfb must be installed for the window test (apt-get install xvfb)");
    let mut xvfb = Xvfb { child, display };
    let socket = PathBuf::from(format!("/tmp/.X11-unix/X{n}"));
    let deadline = Instant::now() + Duration::from_secs(20);
    while !socket.exists() {
        if let Ok(Some(status)) = xvfb.child.try_wait() {
            panic!("Xvfb {} exited at start: {status}", xvfb.display);
        }
        assert!(
            Instant::now() < deadline,
            "Xvfb {} did not come up",
            xvfb.display
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    // The socket exists slightly before the server accepts; give it a moment.
    std::thread::sleep(Duration::from_millis(200));
    xvfb
}

/// Runs `cmd` to completion, killing it after `limit`.
fn run_with_limit(mut cmd: Command, limit: Duration, what: &str) -> Output {
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {what}: {e}"));
    let deadline = Instant::now() + limit;
    loop {
        if child.try_wait().expect("wait").is_some() {
            return child.wait_with_output().expect("output");
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let out = child.wait_with_output().expect("output");
            panic!(
                "{what} ran longer than {limit:?}\nstdout:\n{}\nstderr:\n{}",
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn describe(out: &Output) -> String {
    format!(
        "status {}\nstdout:\n{}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

#[test]
fn play_screenshot_matches_the_cpu_reference() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir =
        PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("window-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let runtime = dir.join("xdg-runtime");
    std::fs::create_dir_all(&runtime).expect("runtime dir");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let _ = std::fs::set_permissions(&runtime, std::fs::Permissions::from_mode(0o700));
    }
    let shot = dir.join("play.png");
    let reference = dir.join("render.png");
    let _ = std::fs::remove_file(&shot);

    let xvfb = match std::env::var("DISPLAY") {
        Ok(d) if !d.is_empty() => None,
        _ => Some(start_xvfb()),
    };
    let display = xvfb
        .as_ref()
        .map(|x| x.display.clone())
        .unwrap_or_else(|| std::env::var("DISPLAY").unwrap());

    let mut play = Command::new(BIN);
    play.current_dir(root)
        .args(["play", LEVEL, "--frames", "3", "--screenshot"])
        .arg(&shot)
        .args([
            "--width",
            &WIDTH.to_string(),
            "--height",
            &HEIGHT.to_string(),
        ])
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .env("XDG_RUNTIME_DIR", &runtime);
    let out = run_with_limit(play, Duration::from_secs(300), "raygate play");
    let log = describe(&out);
    assert!(out.status.success(), "raygate play failed:\n{log}");
    assert!(!log.contains("panicked"), "raygate play panicked:\n{log}");
    assert!(
        !log.contains("no GPU adapter found") && !log.contains("no usable GPU adapter"),
        "no GPU adapter: the window test needs one (install mesa-vulkan-drivers):\n{log}"
    );
    assert!(shot.exists(), "raygate play wrote no screenshot:\n{log}");

    let mut render = Command::new(BIN);
    render
        .current_dir(root)
        .args(["render", LEVEL, "--cpu", "--output"])
        .arg(&reference)
        .args([
            "--width",
            &WIDTH.to_string(),
            "--height",
            &HEIGHT.to_string(),
        ])
        .env("XDG_RUNTIME_DIR", &runtime);
    let out = run_with_limit(render, Duration::from_secs(300), "raygate render");
    assert!(
        out.status.success(),
        "raygate render failed:\n{}",
        describe(&out)
    );

    let a = image::open(&shot).expect("screenshot PNG").to_rgba8();
    let b = image::open(&reference).expect("reference PNG").to_rgba8();
    assert_eq!(a.dimensions(), (WIDTH, HEIGHT), "screenshot size:\n{log}");
    assert_eq!(b.dimensions(), (WIDTH, HEIGHT), "reference size");
    let bad = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > 2))
        .count();
    let allowed = (WIDTH * HEIGHT) as usize / 1000;
    assert!(
        bad <= allowed,
        "{bad} of {} pixels differ by more than 2/255 (allowed {allowed}); see {} and {}\n{log}",
        WIDTH * HEIGHT,
        shot.display(),
        reference.display()
    );
    drop(xvfb);
    let _ = std::fs::remove_dir_all(&dir);
}
