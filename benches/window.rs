//! The window's frame time per tracer: `raygate play --script` under Xvfb
//! at 1280×720, each level with its own lighting, dynamic resolution
//! holding the window's default target (33 ms), the camera turning back
//! and forth so that every frame traces (a still view converges and stops
//! tracing). For each level and tracer (`--cpu`, `--gpu`): the median and
//! p95 frame period (`RAYGATE_PLAY_FRAME_LOG`: one frame's start to the
//! next one's) and the traced scale held, over the frames after a warm-up
//! (dynamic resolution's descent from full scale, pipeline compilation).
//! Tracers interleave round by round, `RAYGATE_BENCH_RUNS` rounds (2) of
//! `RAYGATE_BENCH_FRAMES` measured frames a run (72).
//! `cargo bench --bench window`

#[path = "support/progress.rs"]
mod progress;
use progress::say;

#[path = "support/mod.rs"]
mod support;
#[path = "../tests/common/window.rs"]
mod window;

use std::time::Duration;

use window::{Session, played, run_with_limit};

const LEVELS: [&str; 2] = ["levels/scene0-colour.txt", "levels/corridor.txt"];
const TRACERS: [(&str, &str); 2] = [("cpu tracer", "--cpu"), ("gpu kernel", "--gpu")];
const SIZE: (u32, u32) = (1280, 720);
const TARGET_MS: &str = "33";
/// Frames left out: from full scale to the 0.25 floor takes dynamic
/// resolution about 7 steps of 6 frames.
const WARM_UP: u32 = 48;
/// Degrees the camera turns a frame, and frames before it turns back.
const TURN: f64 = 0.5;
const SWING: u32 = 24;

/// One presented frame of a run: its period, ms, and its traced scale.
#[derive(Clone, Copy)]
struct Frame {
    ms: f64,
    scale: f64,
}

/// The script: the camera swinging left and right, a turn a frame.
fn script(frames: u32) -> String {
    let turns = (0..frames).map(|i| {
        let sign = if (i / SWING).is_multiple_of(2) {
            1.0
        } else {
            -1.0
        };
        format!("turn {} 0\n", sign * TURN)
    });
    turns.collect::<String>() + "quit\n"
}

/// The frames after the warm-up of one `play` run, and its log.
fn run(s: &Session, level: &str, flag: &str, measured: u32) -> (Vec<Frame>, String) {
    let file = s.dir.join("swing.script");
    std::fs::write(&file, script(WARM_UP + measured)).unwrap();
    let (w, h) = (SIZE.0.to_string(), SIZE.1.to_string());
    let args = [
        "play",
        level,
        "--width",
        &w,
        "--height",
        &h,
        "--target-ms",
        TARGET_MS,
        "--script",
        file.to_str().unwrap(),
        flag,
    ];
    let mut cmd = s.command(&args);
    cmd.env("RAYGATE_PLAY_FRAME_LOG", "1");
    let log = played(run_with_limit(
        cmd,
        Duration::from_secs(900),
        "raygate play",
    ));
    let frames = log
        .lines()
        .filter_map(frame_line)
        .filter(|&(n, _)| n > WARM_UP)
        .map(|(_, f)| f)
        .collect();
    (frames, log)
}

/// `raygate play: frame N: MS ms, scale S`.
fn frame_line(line: &str) -> Option<(u32, Frame)> {
    let rest = line.strip_prefix("raygate play: frame ")?;
    let (n, rest) = rest.split_once(": ")?;
    let (ms, scale) = rest.split_once(" ms, scale ")?;
    let frame = Frame {
        ms: ms.parse().ok()?,
        scale: scale.trim().parse().ok()?,
    };
    Some((n.parse().ok()?, frame))
}

/// The `q` quantile of `values` (nearest rank).
fn quantile(values: &[f64], q: f64) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[rank - 1]
}

/// The window's adapter from a `play` log.
fn adapter(log: &str) -> Option<String> {
    let line = log
        .lines()
        .find(|l| l.contains(" on ") && l.contains(" surface"))?;
    let (_, rest) = line.split_once(" on ")?;
    Some(rest.split(" (Vulkan").next().unwrap_or(rest).to_owned())
}

fn load() -> String {
    std::fs::read_to_string("/proc/loadavg").map_or("unknown".into(), |s| {
        s.split_whitespace().take(3).collect::<Vec<_>>().join(" ")
    })
}

fn row(level: &str, tracer: &str, frames: &[Frame]) {
    let ms: Vec<f64> = frames.iter().map(|f| f.ms).collect();
    let scales: Vec<f64> = frames.iter().map(|f| f.scale).collect();
    let scale = quantile(&scales, 0.5);
    let (lo, hi) = (quantile(&scales, 0.0), quantile(&scales, 1.0));
    let (w, h) = (
        (f64::from(SIZE.0) * scale).round(),
        (f64::from(SIZE.1) * scale).round(),
    );
    let name = level.trim_start_matches("levels/").trim_end_matches(".txt");
    say!(
        "| {name} | {tracer} | {} | {:.1} | {:.1} | {scale:.2} ({lo:.2}–{hi:.2}) | {w}×{h} |",
        frames.len(),
        quantile(&ms, 0.5),
        quantile(&ms, 0.95),
    );
}

fn main() {
    let _bar = progress::shown();
    let rounds = support::runs(2);
    let measured = std::env::var("RAYGATE_BENCH_FRAMES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(72);
    let s = Session::with_screen("bench-window", 900, "1920x1080x24");
    let mut results = vec![vec![Vec::new(); TRACERS.len()]; LEVELS.len()];
    let mut adapter_line = None;
    let load_before = load();
    for round in 0..rounds {
        for (l, level) in LEVELS.iter().enumerate() {
            for (t, (name, flag)) in TRACERS.iter().enumerate() {
                let (frames, log) = run(&s, level, flag, measured);
                assert!(!frames.is_empty(), "no frame lines:\n{log}");
                progress::tick();
                progress::suspend(|| {
                    eprintln!("round {round}: {level} {name}: {} frames", frames.len())
                });
                adapter_line = adapter_line.or_else(|| adapter(&log));
                results[l][t].extend(frames);
            }
        }
    }
    say!("# Window frame time per tracer\n");
    say!(
        "Machine: {}. Window adapter: {}. {}×{} window, dynamic resolution \
         holding {TARGET_MS} ms, the camera turning {TURN}° a frame; {rounds} \
         interleaved rounds of {measured} frames after {WARM_UP} warm-up frames \
         each. Load average {load_before} before, {} after.\n",
        support::machine(),
        adapter_line.unwrap_or_else(|| "unknown".into()),
        SIZE.0,
        SIZE.1,
        load()
    );
    say!(
        "| level | tracer | frames | median ms | p95 ms | scale held (median, min–max) | traced at median |"
    );
    say!("|---|---|---|---|---|---|---|");
    for (l, level) in LEVELS.iter().enumerate() {
        for (t, (name, _)) in TRACERS.iter().enumerate() {
            row(level, name, &results[l][t]);
        }
    }
}
