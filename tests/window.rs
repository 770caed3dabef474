//! The real window: `raygate play` under Xvfb renders a few frames, saves
//! the last presented one, and that screenshot matches `raygate render
//! --cpu` (the CPU reference) of the same view within the parity
//! tolerance: at most 0.1% of pixels differ by more than 2/255.
//!
//! Needs Xvfb (started here when DISPLAY is unset) and a GPU adapter (CI
//! has lavapipe). Without an adapter these tests FAIL rather than skip.

#![cfg(target_os = "linux")]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_raygate");
const LEVEL: &str = "levels/scene0-colour.txt";
const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

/// An Xvfb server a test started; stopped (by its own pid) on drop.
struct Xvfb {
    child: Child,
    number: u32,
    display: String,
    /// It came up, so the display's lock file and socket are its own.
    up: bool,
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        // SIGTERM lets Xvfb remove its lock file and socket; SIGKILL only
        // if it does not go.
        let _ = Command::new("kill")
            .arg(self.child.id().to_string())
            .status();
        let deadline = Instant::now() + Duration::from_secs(5);
        while matches!(self.child.try_wait(), Ok(None)) && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(20));
        }
        if matches!(self.child.try_wait(), Ok(None)) {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
        let n = self.number;
        if !self.up {
            return;
        }
        let _ = std::fs::remove_file(format!("/tmp/.X{n}-lock"));
        let _ = std::fs::remove_file(format!("/tmp/.X11-unix/X{n}"));
    }
}

/// Starts Xvfb on the first display number from `first` it can hold; a
/// number taken meanwhile (another test or process) just moves it on.
fn start_xvfb(first: u32) -> Xvfb {
    for n in first..first + 100 {
        if Path::new(&format!("/tmp/.X{n}-lock")).exists()
            || Path::new(&format!("/tmp/.X11-unix/X{n}")).exists()
        {
            continue;
        }
        if let Some(x) = try_xvfb(n) {
            return x;
        }
    }
    panic!("could not start Xvfb on any display from :{first}");
}

fn try_xvfb(n: u32) -> Option<Xvfb> {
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
        .expect("Xvfb must be installed for the window tests (apt-get install xvfb)");
    let mut xvfb = Xvfb {
        child,
        number: n,
        display,
        up: false,
    };
    let socket = PathBuf::from(format!("/tmp/.X11-unix/X{n}"));
    let deadline = Instant::now() + Duration::from_secs(20);
    while !socket.exists() {
        if let Ok(Some(_)) = xvfb.child.try_wait() {
            return None;
        }
        assert!(
            Instant::now() < deadline,
            "Xvfb {} did not come up",
            xvfb.display
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    // The socket appears slightly before the server accepts.
    std::thread::sleep(Duration::from_millis(200));
    match xvfb.child.try_wait() {
        Ok(None) => {
            xvfb.up = true;
            Some(xvfb)
        }
        _ => None,
    }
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
            panic!("{what} ran longer than {limit:?}\n{}", describe(&out));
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

/// A scratch folder, an X display and the environment for `raygate`.
struct Session {
    dir: PathBuf,
    runtime: PathBuf,
    display: String,
    _xvfb: Option<Xvfb>,
}

impl Session {
    fn new(name: &str, first_display: u32) -> Session {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("window-{name}-{}", std::process::id()));
        let runtime = dir.join("xdg-runtime");
        std::fs::create_dir_all(&runtime).expect("temp dir");
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(&runtime, std::fs::Permissions::from_mode(0o700));
        }
        let xvfb = match std::env::var("DISPLAY") {
            Ok(d) if !d.is_empty() => None,
            _ => Some(start_xvfb(first_display)),
        };
        let display = match &xvfb {
            Some(x) => x.display.clone(),
            None => std::env::var("DISPLAY").unwrap(),
        };
        Session {
            dir,
            runtime,
            display,
            _xvfb: xvfb,
        }
    }

    fn command(&self, args: &[&str]) -> Command {
        let mut cmd = Command::new(BIN);
        cmd.current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(args)
            .env("DISPLAY", &self.display)
            .env_remove("WAYLAND_DISPLAY")
            .env_remove("RAYGATE_PLAY_SIZES")
            .env("XDG_RUNTIME_DIR", &self.runtime);
        cmd
    }

    /// `raygate play` to a screenshot; returns the log.
    fn play(&self, shot: &Path, args: &[&str], env: &[(&str, &str)]) -> String {
        let _ = std::fs::remove_file(shot);
        let mut cmd = self.command(&["play", LEVEL, "--screenshot", shot.to_str().unwrap()]);
        cmd.args(args);
        for (k, v) in env {
            cmd.env(k, v);
        }
        let out = run_with_limit(cmd, Duration::from_secs(300), "raygate play");
        let log = describe(&out);
        assert!(
            !log.contains("no GPU adapter found") && !log.contains("no usable GPU adapter"),
            "no GPU adapter: the window tests need one (install mesa-vulkan-drivers):\n{log}"
        );
        assert!(out.status.success(), "raygate play failed:\n{log}");
        assert!(!log.contains("panicked"), "raygate play panicked:\n{log}");
        assert!(shot.exists(), "raygate play wrote no screenshot:\n{log}");
        log
    }

    /// The CPU reference of the level's start view at `WIDTH`×`HEIGHT`.
    fn reference(&self, out: &Path) {
        let size = [WIDTH.to_string(), HEIGHT.to_string()];
        let cmd = self.command(&[
            "render",
            LEVEL,
            "--cpu",
            "--output",
            out.to_str().unwrap(),
            "--width",
            &size[0],
            "--height",
            &size[1],
        ]);
        let out = run_with_limit(cmd, Duration::from_secs(300), "raygate render");
        assert!(
            out.status.success(),
            "raygate render failed:\n{}",
            describe(&out)
        );
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}

fn assert_parity(shot: &Path, reference: &Path, log: &str) {
    let a = image::open(shot).expect("screenshot PNG").to_rgba8();
    let b = image::open(reference).expect("reference PNG").to_rgba8();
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
}

#[test]
fn play_screenshot_matches_the_cpu_reference() {
    let s = Session::new("plain", 90);
    let (shot, reference) = (s.dir.join("play.png"), s.dir.join("render.png"));
    let size = [WIDTH.to_string(), HEIGHT.to_string()];
    let log = s.play(
        &shot,
        &["--frames", "3", "--width", &size[0], "--height", &size[1]],
        &[],
    );
    s.reference(&reference);
    assert_parity(&shot, &reference, &log);
}

/// Real resizes and zero-size (minimised) resizes between frames recreate
/// the surface and the storage texture without a crash; the frame after
/// the last resize still matches the reference.
#[test]
fn play_survives_resizes_including_to_zero() {
    let s = Session::new("resize", 140);
    let (shot, reference) = (s.dir.join("play.png"), s.dir.join("render.png"));
    let sizes = format!("0x0,200x120,0x0,96x54,0x0,{WIDTH}x{HEIGHT}");
    let log = s.play(
        &shot,
        &["--frames", "9", "--width", "300", "--height", "170"],
        &[("RAYGATE_PLAY_SIZES", &sizes)],
    );
    s.reference(&reference);
    assert_parity(&shot, &reference, &log);
}

/// A backend with no adapters (Metal does not exist on Linux): the
/// how-to-get-an-adapter message and a clean exit, not a crash.
#[test]
fn play_without_an_adapter_says_how_to_get_one() {
    let s = Session::new("noadapter", 190);
    let cmd = s.command(&["play", LEVEL, "--frames", "1", "--backend", "metal"]);
    let out = run_with_limit(cmd, Duration::from_secs(120), "raygate play");
    let log = describe(&out);
    assert!(
        out.status.success(),
        "no adapter should exit cleanly:\n{log}"
    );
    assert!(log.contains("no GPU adapter found"), "{log}");
    assert!(
        log.contains("sudo apt-get install mesa-vulkan-drivers"),
        "{log}"
    );
    assert!(!log.contains("panicked"), "{log}");
}
