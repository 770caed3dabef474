//! The benches' progress (`benches/support/progress.rs`): on a terminal a
//! bar that counts the timed runs, the report's lines printed whole around
//! it, and the bar cleared at the end; off a terminal the report alone.
//! This test binary plays the bench: its ignored `a_report` test ticks and
//! prints as a bench does, run by the two tests below on a pipe and on a
//! pseudo-terminal (util-linux's `script`).

#[path = "../benches/support/progress.rs"]
mod progress;

use progress::say;
use std::process::Command;
use std::time::Duration;

const ROWS: usize = 5;

#[test]
#[ignore = "the bench the tests below run"]
fn a_report() {
    let _bar = progress::shown();
    for row in 0..ROWS {
        // Long enough for the bar's steady tick to draw between rows.
        std::thread::sleep(Duration::from_millis(300));
        progress::tick();
        say!("| row {row} |");
    }
}

/// This binary running `a_report` alone.
fn report_args() -> (String, [&'static str; 4]) {
    let exe = std::env::current_exe().unwrap().display().to_string();
    (exe, ["a_report", "--exact", "--ignored", "--nocapture"])
}

/// What a terminal shows of `text`, line by line: a carriage return goes
/// back to the line's start and the line clear empties it, so only what
/// follows the last of them stays.
fn visible(text: &str) -> Vec<String> {
    text.split('\n')
        .map(|l| {
            let l = l.trim_end_matches('\r');
            let shown = l.rsplit('\r').next().unwrap_or(l);
            shown.replace("\x1b[2K", "")
        })
        .collect()
}

/// The lines that name a row.
fn rows(lines: &[String]) -> Vec<String> {
    lines
        .iter()
        .filter(|l| l.contains("| row "))
        .cloned()
        .collect()
}

fn expected_rows() -> Vec<String> {
    (0..ROWS).map(|row| format!("| row {row} |")).collect()
}

#[test]
fn off_a_terminal_a_bench_prints_its_report_alone() {
    let (exe, args) = report_args();
    let out = Command::new(exe).args(args).output().unwrap();
    assert!(out.status.success(), "{out:?}");
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert_eq!(rows(&visible(&stdout)), expected_rows(), "{stdout}");
    assert!(
        !stderr.contains("timed runs") && !stderr.contains('\r'),
        "{stderr:?}"
    );
}

#[test]
fn on_a_terminal_a_bench_shows_a_bar_between_whole_lines() {
    let (exe, args) = report_args();
    let out = Command::new("script")
        .args(["-qec", &format!("{exe} {}", args.join(" ")), "/dev/null"])
        .output()
        .expect("util-linux's script runs the bench on a pseudo-terminal");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("timed runs"), "no bar:\n{text:?}");
    let shown = visible(&text);
    // Each row on a line of its own, never run into the bar's text, and
    // the bar gone at the end: every line it drew was cleared.
    assert_eq!(rows(&shown), expected_rows(), "{text:?}");
    assert!(
        !shown.iter().any(|l| l.contains("timed runs")),
        "a bar left on the screen:\n{text:?}"
    );
}
