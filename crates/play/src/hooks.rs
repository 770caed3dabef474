//! Test hooks of `raygate play`, set through the environment so that they
//! stay out of the command line: a scripted series of window sizes
//! (`RAYGATE_PLAY_SIZES`), a periodic resident-memory report
//! (`RAYGATE_PLAY_MEMORY_EVERY`) and a line per frame
//! (`RAYGATE_PLAY_FRAME_LOG`). `scripts/soak`, the window tests and the
//! window bench drive them.

use std::collections::VecDeque;
use web_time::Instant;

use anyhow::Context as _;

/// The most sizes a storm may ask for (the script is held in memory).
const MAX_STORM: usize = 100_000;
/// Storm sizes stay within a screen the test X server has room for.
const STORM_MAX_WIDTH: u32 = 640;
const STORM_MAX_HEIGHT: u32 = 400;

/// The hooks one window runs with, read from the environment at its
/// start.
pub struct Hooks {
    /// Sizes to resize to, one per presented frame.
    sizes: VecDeque<(u32, u32)>,
    /// A scripted size made the window "minimised" (zero size); the next
    /// tick restores it.
    minimised: bool,
    memory: MemoryReport,
    frame_log: bool,
}

impl Hooks {
    pub fn from_env() -> anyhow::Result<Hooks> {
        Ok(Hooks {
            sizes: resize_script()?,
            minimised: false,
            memory: MemoryReport::from_env()?,
            frame_log: frame_log(),
        })
    }

    /// After the `frames`th presented frame, which began `interval`
    /// seconds after the one before and traced at `scale`: the reports
    /// that are due.
    pub fn presented(&mut self, frames: u32, interval: Option<f64>, scale: f64) {
        self.memory.presented(frames);
        if let Some(seconds) = interval.filter(|_| self.frame_log) {
            let ms = seconds * 1e3;
            eprintln!("raygate play: frame {frames}: {ms:.2} ms, scale {scale:.3}");
        }
    }

    /// The next scripted size, after a presented frame; a size with a zero
    /// side leaves the window minimised until [`Hooks::take_minimised`].
    pub fn next_size(&mut self) -> Option<(u32, u32)> {
        let (w, h) = self.sizes.pop_front()?;
        if w == 0 || h == 0 {
            self.minimised = true;
        }
        Some((w, h))
    }

    /// Whether a scripted zero size is to be restored now.
    pub fn take_minimised(&mut self) -> bool {
        std::mem::take(&mut self.minimised)
    }
}

/// `RAYGATE_PLAY_SIZES`: window sizes to resize to, one after each
/// presented frame, either listed (`WxH,WxH,...`) or a reproducible random
/// storm (`storm:COUNT:SEED`, see [`storm`]). A size with a zero side
/// delivers the zero-size resize a minimised window reports (X11 cannot make
/// one), restored on the next tick; other sizes are real window resizes.
fn resize_script() -> anyhow::Result<VecDeque<(u32, u32)>> {
    let Ok(spec) = std::env::var("RAYGATE_PLAY_SIZES") else {
        return Ok(VecDeque::new());
    };
    if let Some(storm_spec) = spec.trim().strip_prefix("storm:") {
        let (count, seed) = storm_spec
            .split_once(':')
            .context("RAYGATE_PLAY_SIZES: expected storm:COUNT:SEED")?;
        let count: usize = count
            .parse()
            .context("RAYGATE_PLAY_SIZES: storm COUNT must be a whole number")?;
        anyhow::ensure!(
            count <= MAX_STORM,
            "RAYGATE_PLAY_SIZES: a storm of at most {MAX_STORM} sizes, not {count}"
        );
        let seed = seed
            .parse()
            .context("RAYGATE_PLAY_SIZES: storm SEED must be a whole number")?;
        return Ok(storm(count, seed).into());
    }
    spec.split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|s| {
            let (w, h) = s
                .trim()
                .split_once('x')
                .context("RAYGATE_PLAY_SIZES: expected WxH")?;
            Ok((w.parse()?, h.parse()?))
        })
        .collect()
}

/// `count` window sizes drawn from `seed`: the first is 0×0, then about one
/// in ten each of 0×0, a single zero side and 1×1, the rest uniform up to
/// 640×400. The same seed always gives the same storm.
pub fn storm(count: usize, seed: u64) -> Vec<(u32, u32)> {
    let mut state = seed;
    let mut next = move || {
        // SplitMix64: tiny, and its stream is fixed by its definition.
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    (0..count)
        .map(|i| {
            let (kind, a, b) = (next() % 10, next(), next());
            let w = 1 + (a % STORM_MAX_WIDTH as u64) as u32;
            let h = 1 + (b % STORM_MAX_HEIGHT as u64) as u32;
            match kind {
                _ if i == 0 => (0, 0),
                0 => (0, 0),
                1 if a % 2 == 0 => (0, h),
                1 => (w, 0),
                2 => (1, 1),
                _ => (w, h),
            }
        })
        .collect()
}

/// `RAYGATE_PLAY_MEMORY_EVERY=N`: every N presented frames, prints the frame
/// count, the process's resident memory and the mean frame time since the
/// previous report, for `scripts/soak`.
struct MemoryReport {
    every: u32,
    since: Option<(u32, Instant)>,
}

impl MemoryReport {
    fn from_env() -> anyhow::Result<MemoryReport> {
        let Ok(spec) = std::env::var("RAYGATE_PLAY_MEMORY_EVERY") else {
            return Ok(MemoryReport {
                every: 0,
                since: None,
            });
        };
        let every = spec.trim().parse::<u32>().ok().filter(|&n| n > 0);
        let every =
            every.context("RAYGATE_PLAY_MEMORY_EVERY: expected a number of frames above 0")?;
        Ok(MemoryReport { every, since: None })
    }

    /// Called once per presented frame with the running count.
    fn presented(&mut self, frames: u32) {
        if self.every == 0 {
            return;
        }
        let now = Instant::now();
        let (first, start) = *self.since.get_or_insert((frames, now));
        if !frames.is_multiple_of(self.every) {
            return;
        }
        let resident = resident_kib().map_or("unknown".into(), |k| format!("{k} kB"));
        let ms = match frames - first {
            0 => String::new(),
            n => format!(
                ", {:.2} ms/frame",
                (now - start).as_secs_f64() * 1e3 / n as f64
            ),
        };
        eprintln!("raygate play: frame {frames}, resident {resident}{ms}");
        self.since = Some((frames, now));
    }
}

/// `RAYGATE_PLAY_FRAME_LOG=1`: whether to print each presented frame's
/// period (from the previous frame's start to this one's) and traced scale.
fn frame_log() -> bool {
    std::env::var_os("RAYGATE_PLAY_FRAME_LOG").is_some_and(|v| v == "1")
}

/// VmRSS from `/proc/self/status` (Linux only).
fn resident_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// Waits a frame's time natively, while there is nothing to draw; a
/// browser paces the page itself (and cannot sleep).
pub fn idle() {
    #[cfg(not(target_arch = "wasm32"))]
    std::thread::sleep(std::time::Duration::from_millis(16));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn storm_is_reproducible_and_includes_zero_sizes() {
        let a = storm(100, 7);
        assert_eq!(a, storm(100, 7));
        assert_ne!(a, storm(100, 8));
        assert_eq!(a[0], (0, 0));
        assert!(a.iter().filter(|&&s| s == (0, 0)).count() > 1, "{a:?}");
        assert!(a.iter().any(|&(w, h)| (w == 0) != (h == 0)), "{a:?}");
        assert!(a.contains(&(1, 1)), "{a:?}");
        assert!(
            a.iter()
                .all(|&(w, h)| w <= STORM_MAX_WIDTH && h <= STORM_MAX_HEIGHT)
        );
    }

    #[test]
    fn resident_memory_is_readable_on_linux() {
        if cfg!(target_os = "linux") {
            assert!(resident_kib().is_some_and(|k| k > 0));
        }
    }
}
