//! Frame statistics: the window title and the HUD's figures (frame time,
//! Mrays/s, kernel time, scale, samples per pixel, twice a second) and the
//! frame times printed at exit.

use std::time::Duration;

use web_time::Instant;

use super::frames::FrameSource;
use winit::window::Window;

use super::hud::{Counted, Figures, spp_line};

/// How often the title is rewritten.
const TITLE_PERIOD: Duration = Duration::from_millis(500);

#[derive(Default)]
pub struct FrameStats {
    /// Frames presented in all.
    pub presented: u32,
    /// When the latest redraw began.
    last_redraw: Option<Instant>,
    /// When the first and the latest frame were presented.
    presents: Option<(Instant, Instant)>,
    title_since: Option<Instant>,
    title_frames: u32,
    /// The latest period's figures, for the HUD.
    pub figures: Figures,
    /// Scales of the frames presented, for the exit line.
    scale_sum: f64,
    last_scale: f64,
}

impl FrameStats {
    /// A redraw begins at `now`: the seconds since the previous one began
    /// (`None` for the first).
    pub fn redraw_interval(&mut self, now: Instant) -> Option<f64> {
        let interval = self.last_redraw.map(|t| (now - t).as_secs_f64());
        self.last_redraw = Some(now);
        interval
    }

    /// Records one presented frame (begun at `now`) and refreshes the title,
    /// which names the level and the tracer (`name`), when its period has
    /// passed.
    pub fn presented(
        &mut self,
        now: Instant,
        renderer: &mut FrameSource,
        window: &Window,
        name: &str,
        (scale, spp): (f64, Option<(u32, u32)>),
    ) {
        self.presented += 1;
        self.scale_sum += scale;
        self.last_scale = scale;
        let presented_at = Instant::now();
        let first = self.presents.map_or(presented_at, |(first, _)| first);
        self.presents = Some((first, presented_at));

        let stats = renderer.poll_stats();
        // Counts describe one traced frame, not a period: kept as soon as
        // they arrive.
        self.figures.counted = stats.map(Counted::from);
        let since = *self.title_since.get_or_insert(now);
        self.title_frames += 1;
        let elapsed = now.duration_since(since);
        if elapsed < TITLE_PERIOD {
            return;
        }
        let ms = elapsed.as_secs_f64() * 1e3 / self.title_frames as f64;
        // A converged image is not traced: no rays per second, but what
        // the shown image holds is still what its last traced frame counted.
        let converged = spp.is_some_and(|(n, cap)| n >= cap);
        let tracing = stats.filter(|_| !converged);
        let rays_per_frame = tracing.map_or(0, |s| s.rays) as f64;
        let gpu = tracing
            .and_then(|s| s.gpu_ms)
            .map_or(String::new(), |g| format!(", kernel {g:.1} ms"));
        let (w, h) = renderer.size();
        let mrays = rays_per_frame / (ms / 1e3) / 1e6;
        let spp = spp.map_or(String::new(), |spp| format!(", {}", spp_line(spp)));
        window.set_title(&format!(
            "raygate - {name} - {ms:.1} ms/frame, {mrays:.2} Mrays/s{gpu}, scale {scale:.2} ({w}x{h}){spp}",
        ));
        self.figures = Figures {
            frame_ms: ms,
            mrays_per_s: mrays,
            counted: self.figures.counted,
            kernel_ms: tracing.and_then(|s| s.gpu_ms),
            ..Figures::default()
        };
        self.title_since = Some(now);
        self.title_frames = 0;
    }

    /// The exit line: frames presented and their mean period, the HUD's
    /// per-frame counts as they stood and the last message it showed.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn summary(&self, message: Option<&str>) -> Option<String> {
        let (first, last) = self.presents?;
        if self.presented < 2 {
            return None;
        }
        let ms = (last - first).as_secs_f64() * 1e3 / (self.presented - 1) as f64;
        let counted = self
            .figures
            .counted
            .map_or(String::new(), |c| format!("; HUD: {}", c.line()));
        let said = message.map_or(String::new(), |m| format!("; HUD message: {m}"));
        Some(format!(
            "raygate play: {} frames presented, {ms:.1} ms/frame, mean scale {:.2}, last {:.2}{counted}{said}",
            self.presented,
            self.scale_sum / self.presented as f64,
            self.last_scale
        ))
    }
}
