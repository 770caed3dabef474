//! `raygate play`'s level hot reload under Xvfb: while a script keeps the
//! window running, the test saves a broken level (reported on stderr, the
//! last good world kept, the window goes on) and then a good one (taken).
//! The module's own tests (crates/play/src/reload.rs) cover debouncing and saves
//! by rename without a window. Both tracers (`--gpu`, `--cpu`).

#![cfg(target_os = "linux")]

#[path = "common/window.rs"]
mod window;

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::Stdio;
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

use window::Session;

const LEVEL: &str = "% ModelCount: 1\n% Camera: 0 0 -5 0 0 0\ncube 0 0 0 0 0 0 1 1 1\n";
const MOVED: &str = "% ModelCount: 1\n% Camera: 0 0 -5 0 0 0\ncube 1 0 0 0 0 0 1 1 1\n";
const BROKEN: &str = "% ModelCount: 1\ncube 0 0 0 0 0 0 1 1\n";

/// Waits for a stderr line containing `want`; returns the lines seen.
fn wait_for(lines: &Receiver<String>, want: &str, seen: &mut Vec<String>) -> bool {
    let deadline = Instant::now() + Duration::from_secs(120);
    while Instant::now() < deadline {
        match lines.recv_timeout(Duration::from_millis(100)) {
            Ok(line) => {
                let hit = line.contains(want);
                seen.push(line);
                if hit {
                    return true;
                }
            }
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {}
            Err(_) => return false,
        }
    }
    false
}

#[test]
fn a_saved_level_is_reloaded_on_the_kernel() {
    a_saved_level_is_reloaded_and_a_broken_one_reported_and_kept("--gpu", 320);
}

#[test]
fn a_saved_level_is_reloaded_on_the_cpu_tracer() {
    a_saved_level_is_reloaded_and_a_broken_one_reported_and_kept("--cpu", 330);
}

fn a_saved_level_is_reloaded_and_a_broken_one_reported_and_kept(tracer: &str, display: u32) {
    let s = Session::new(&format!("reload{tracer}"), display);
    let level = s.dir.join("level.txt");
    std::fs::write(&level, LEVEL).unwrap();
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("levels/models");
    std::os::unix::fs::symlink(models, s.dir.join("models")).unwrap();
    let script = s.dir.join("long.script");
    // Long enough for both saves; the test ends it once they are seen.
    std::fs::write(&script, "wait 1000000\n").unwrap();
    let args = [
        "play",
        level.to_str().unwrap(),
        "--script",
        script.to_str().unwrap(),
        "--width",
        "48",
        "--height",
        "32",
        tracer,
    ];
    let mut child = s
        .command(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("raygate play");
    let stderr = child.stderr.take().unwrap();
    let (send, lines) = channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if send.send(line).is_err() {
                break;
            }
        }
    });
    let mut seen = Vec::new();
    let opened = wait_for(&lines, "raygate play: level on", &mut seen);
    let mut outcome = Err("the window did not open");
    if opened {
        std::fs::write(&level, BROKEN).unwrap();
        outcome = if !wait_for(&lines, "keeping the last good level", &mut seen) {
            Err("the broken level was not reported")
        } else {
            std::fs::write(&level, MOVED).unwrap();
            if wait_for(&lines, "reloaded", &mut seen) {
                Ok(())
            } else {
                Err("the good level was not reloaded")
            }
        };
    }
    // Our own child, by its handle.
    let still_running = matches!(child.try_wait(), Ok(None));
    let _ = child.kill();
    let _ = child.wait();
    let log = seen.join("\n");
    if let Err(why) = outcome {
        panic!("{why}:\n{log}");
    }
    assert!(still_running, "the window stopped:\n{log}");
    let report = seen
        .iter()
        .find(|l| l.contains("keeping the last good level"))
        .unwrap();
    // The error names the file and line, as loading it would.
    assert!(report.contains("level.txt:2"), "{report}");
    assert!(!log.contains("panicked"), "{log}");
}
