//! A bench's progress on a terminal: a bar counting the timed runs, and
//! `say!`, which prints a line of the bench's report with
//! the bar lifted so that the two never mix. Off a terminal there is no
//! bar and `say!` is `println!`.

use std::io::IsTerminal;
use std::sync::OnceLock;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// The bar, made on first use: drawn from the start, since a bench always
/// runs long, and kept moving between timed runs.
fn progress() -> &'static ProgressBar {
    static PROGRESS: OnceLock<ProgressBar> = OnceLock::new();
    PROGRESS.get_or_init(|| {
        if !std::io::stderr().is_terminal() {
            return ProgressBar::hidden();
        }
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
        if let Ok(style) =
            ProgressStyle::with_template("{msg} {spinner} {pos} timed runs, {elapsed}")
        {
            bar.set_style(style);
        }
        bar.set_message(bench_name());
        bar.enable_steady_tick(Duration::from_millis(250));
        bar
    })
}

/// The running bench's name: its executable's, less cargo's hash.
fn bench_name() -> String {
    let exe = std::env::args().next().unwrap_or_default();
    let file = std::path::Path::new(&exe)
        .file_name()
        .map_or_else(String::new, |f| f.to_string_lossy().into_owned());
    match file.rsplit_once('-') {
        Some((name, hash)) if hash.chars().all(|c| c.is_ascii_hexdigit()) => name.to_owned(),
        _ => file,
    }
}

/// One timed run finished.
pub fn tick() {
    progress().inc(1);
}

/// Clears the bar when the bench ends, so that it leaves no line behind.
pub struct Shown;

impl Drop for Shown {
    fn drop(&mut self) {
        progress().finish_and_clear();
    }
}

/// The bar, from the bench's start until the returned guard drops.
pub fn shown() -> Shown {
    progress();
    Shown
}

/// Runs `f`, which prints, with the bar lifted off the terminal.
pub fn suspend<R>(f: impl FnOnce() -> R) -> R {
    progress().suspend(f)
}

/// `println!` for a bench's report, around the progress bar.
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::progress::suspend(|| println!($($arg)*))
    };
}
pub(crate) use say;
