//! A progress bar for a render that runs past about a second, drawn on
//! stderr only when stderr is a terminal: a pipe, a log or CI gets nothing
//! extra. Shown late so that quick renders (most of them) never flash one.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How long work runs before its bar appears.
pub const SHOW_AFTER: Duration = Duration::from_secs(1);

/// Whether a bar should be drawn now: on a terminal, past [`SHOW_AFTER`].
pub fn should_show(terminal: bool, elapsed: Duration) -> bool {
    terminal && elapsed >= SHOW_AFTER
}

/// One piece of work's bar; [`Progress::update`] may be called from any
/// thread.
pub struct Progress {
    bar: ProgressBar,
    start: Instant,
    terminal: bool,
    shown: AtomicBool,
}

impl Progress {
    /// A bar for `what` (e.g. "tracing"), hidden until it is worth drawing.
    pub fn new(what: &'static str) -> Progress {
        let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::hidden());
        if let Ok(style) =
            ProgressStyle::with_template("{msg} [{bar:40}] {percent:>3}% {elapsed} (eta {eta})")
        {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_message(what);
        Progress {
            bar,
            start: Instant::now(),
            terminal: std::io::stderr().is_terminal(),
            shown: AtomicBool::new(false),
        }
    }

    /// `done` of `total` units of work finished.
    pub fn update(&self, done: u64, total: u64) {
        if !self.shown.load(Ordering::Relaxed) {
            if !should_show(self.terminal, self.start.elapsed()) {
                return;
            }
            if !self.shown.swap(true, Ordering::Relaxed) {
                self.bar.set_draw_target(ProgressDrawTarget::stderr());
            }
        }
        self.bar.set_length(total);
        self.bar.set_position(done.min(total));
    }
}

impl Drop for Progress {
    /// The bar leaves no line behind: the summary follows as ever.
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bar_shows_only_on_a_terminal_and_only_late() {
        assert!(!should_show(false, Duration::from_secs(60)));
        assert!(!should_show(true, Duration::from_millis(500)));
        assert!(should_show(true, SHOW_AFTER));
    }
}
