//! A render past about a second draws a progress bar on a terminal and
//! nothing extra anywhere else. Both runs trace the same work on the CPU
//! tracer, several seconds on a 2-core machine (well past the bar's one
//! second); the terminal is a pseudo-terminal from
//! util-linux's `script`.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_raygate");

fn render_args(out: &std::path::Path) -> Vec<String> {
    [
        "render",
        "levels/scene0-colour.txt",
        "--cpu",
        "--samples",
        "32",
        "--width",
        "960",
        "--height",
        "540",
        "-o",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([out.display().to_string()])
    .collect()
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("progress-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn nothing_extra_when_stderr_is_not_a_terminal() {
    let dir = scratch("pipe");
    let out = Command::new(BIN)
        .args(render_args(&dir.join("p.png")))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !err.contains('\r') && !err.contains("tracing on"),
        "{err:?}"
    );
}

#[test]
fn a_long_render_shows_a_bar_on_a_terminal() {
    let dir = scratch("tty");
    let args = render_args(&dir.join("p.png")).join(" ");
    let out = Command::new("script")
        .args(["-qec", &format!("{BIN} {args}"), "/dev/null"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("util-linux's script runs the render on a pseudo-terminal");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(
        text.contains("tracing on the CPU ["),
        "no bar on the terminal:\n{text}"
    );
    assert!(
        text.contains("cpu tracer (--cpu)"),
        "the summary follows:\n{text}"
    );
}
