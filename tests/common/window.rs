//! The window tests' X server and process plumbing: an Xvfb started per
//! test (unless DISPLAY is set), `raygate` commands run against it with a
//! time limit, and a scratch folder per test. Included by the window test
//! files (and the window bench) with `#[path]`, so each binary gets its
//! own copy.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

pub const BIN: &str = env!("CARGO_BIN_EXE_raygate");

/// An Xvfb server a test started; stopped (by its own pid) on drop.
pub struct Xvfb {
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

/// The test screen: room for the tests' windows.
const TEST_SCREEN: &str = "1024x768x24";

/// Starts Xvfb on the first display number from `first` it can hold; a
/// number taken meanwhile (another test or process) just moves it on.
pub fn start_xvfb(first: u32) -> Xvfb {
    start_xvfb_screen(first, TEST_SCREEN)
}

/// [`start_xvfb`] with a screen of `screen` (`WxHxDEPTH`).
pub fn start_xvfb_screen(first: u32, screen: &str) -> Xvfb {
    for n in first..first + 100 {
        if Path::new(&format!("/tmp/.X{n}-lock")).exists()
            || Path::new(&format!("/tmp/.X11-unix/X{n}")).exists()
        {
            continue;
        }
        if let Some(x) = try_xvfb(n, screen) {
            return x;
        }
    }
    panic!("could not start Xvfb on any display from :{first}");
}

fn try_xvfb(n: u32, screen: &str) -> Option<Xvfb> {
    let display = format!(":{n}");
    let child = Command::new("Xvfb")
        .args([display.as_str(), "-screen", "0", screen, "-nolisten", "tcp"])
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
pub fn run_with_limit(mut cmd: Command, limit: Duration, what: &str) -> Output {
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

pub fn describe(out: &Output) -> String {
    format!(
        "status {}\nstdout:\n{}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// The log of a finished `raygate play`, which must have found an adapter,
/// succeeded and not panicked.
pub fn played(out: Output) -> String {
    let log = describe(&out);
    assert!(
        !log.contains("no GPU adapter found") && !log.contains("no usable GPU adapter"),
        "no GPU adapter: the window tests need one (install mesa-vulkan-drivers):\n{log}"
    );
    assert!(out.status.success(), "raygate play failed:\n{log}");
    assert!(!log.contains("panicked"), "raygate play panicked:\n{log}");
    log
}

/// A scratch folder, an X display and the environment for `raygate`.
pub struct Session {
    pub dir: PathBuf,
    pub runtime: PathBuf,
    pub display: String,
    _xvfb: Option<Xvfb>,
}

impl Session {
    /// `level` copied into the scratch folder beside a link to the models,
    /// so that what a session saves there finds them too.
    #[allow(dead_code)]
    pub fn level_copy(&self, level: &str) -> PathBuf {
        let name = Path::new(level).file_name().expect("a level file");
        let copy = self.dir.join(name);
        std::fs::copy(level, &copy).expect("the copy");
        let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("levels/models");
        let _ = std::os::unix::fs::symlink(models, self.dir.join("models"));
        copy
    }

    pub fn new(name: &str, first_display: u32) -> Session {
        Session::with_screen(name, first_display, TEST_SCREEN)
    }

    /// [`Session::new`] on an X screen of `screen` (`WxHxDEPTH`) where it
    /// starts the server.
    pub fn with_screen(name: &str, first_display: u32, screen: &str) -> Session {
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
            _ => Some(start_xvfb_screen(first_display, screen)),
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

    pub fn command(&self, args: &[&str]) -> Command {
        let mut cmd = Command::new(BIN);
        cmd.current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(args)
            .env("DISPLAY", &self.display)
            .env_remove("WAYLAND_DISPLAY")
            .env_remove("RAYGATE_PLAY_SIZES")
            .env("XDG_RUNTIME_DIR", &self.runtime);
        cmd
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}
