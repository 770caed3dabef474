//! What the HUD shows: the figures of the last frames, the controls that
//! change the render, the message slot, the level's reload error and the
//! help panel.

use egui::{Color32, RichText, Ui};

use super::super::keys::KEYS;

/// The figures the HUD shows, refreshed by the frame loop.
#[derive(Clone, Debug, Default)]
pub struct Figures {
    /// Mean frame time over the last stats period, ms.
    pub frame_ms: f64,
    pub mrays_per_s: f64,
    /// The latest traced frame's counts, of that frame's own size.
    pub counted: Option<Counted>,
    /// The CPU probe's hops histogram of the frame (`hops.rs`).
    pub hops: crate::hops::Histogram,
    /// Kernel time by GPU timestamps, where the adapter has them.
    pub kernel_ms: Option<f64>,
    pub traced: (u32, u32),
    pub scale: f64,
    /// `Some(target ms)` while dynamic resolution runs.
    pub target_ms: Option<f64>,
    /// The renderer's name line.
    pub renderer: String,
    /// The ray tracer and why it was picked.
    pub tracer: String,
    /// A raster renderer drew the frame: the kernel's figures are stale.
    pub rasterised: bool,
    /// `fly` or `walk`, and whether gravity is on.
    pub mode: String,
    /// What a shot at the crosshair would do (`None`: the gun is off).
    pub aim: Option<crate::gun::Aim>,
    /// Samples a pixel in the traced image and the cap it refines to
    /// (`None` for a raster renderer).
    pub spp: Option<(u32, u32)>,
}

/// One traced frame's counts, per its own traced pixels: the counters
/// reach the window frames after they were traced, when the traced size
/// may have changed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Counted {
    pub rays: u64,
    /// Pixels whose sample of that frame passed a portal or a mirror.
    pub portal_pixels: u64,
    pub traced: (u32, u32),
}

impl From<gpu::StatsSnapshot> for Counted {
    fn from(s: gpu::StatsSnapshot) -> Counted {
        Counted {
            rays: s.rays,
            portal_pixels: s.portal_pixels,
            traced: s.traced,
        }
    }
}

impl Counted {
    pub fn rays_per_pixel(&self) -> f64 {
        let (w, h) = self.traced;
        self.rays as f64 / (f64::from(w) * f64::from(h)).max(1.0)
    }

    /// The HUD's line, also the exit line's: `render`'s summary of the
    /// same view at `traced` pixels counts the same portal pixels.
    pub fn line(&self) -> String {
        let (w, h) = self.traced;
        format!(
            "portal pixels {} of {w}x{h}, rays/pixel {:.2}",
            self.portal_pixels,
            self.rays_per_pixel()
        )
    }
}

/// What the HUD's controls change: the window's one hop limit (it starts
/// at `--max-hops`; frames, travel, the gun, balls and scripts all follow
/// it), the portal toggle and the mapping swap the player asks for.
pub struct Controls {
    /// The hop limit while portals are on.
    pub max_hops: u32,
    /// Portals map rays to their exits; off, every portal shows the
    /// terminal colour (a hop limit of 0).
    mapping: bool,
    /// Set when the player asks to swap the doorway and window mappings.
    swap_mapping: bool,
}

impl Controls {
    /// Portals on, at `max_hops`.
    pub fn new(max_hops: u32) -> Controls {
        Controls {
            max_hops,
            mapping: true,
            swap_mapping: false,
        }
    }

    /// The hop limit frames render with: 0 while portals are off.
    pub fn rendered_hops(&self) -> u32 {
        if self.mapping { self.max_hops } else { 0 }
    }

    /// Whether the player asked to swap the mappings since the last call.
    pub fn take_swap(&mut self) -> bool {
        std::mem::take(&mut self.swap_mapping)
    }
}

/// The hop limits the HUD's slider offers.
fn hop_range() -> std::ops::RangeInclusive<u32> {
    0..=trace::limits::MAX_HOPS.min(64)
}

pub fn stats(ui: &mut Ui, f: &Figures, controls: &mut Controls) {
    let fps = if f.frame_ms > 0.0 {
        1e3 / f.frame_ms
    } else {
        0.0
    };
    ui.monospace(format!("{:.1} ms  {fps:.1} fps", f.frame_ms));
    if f.rasterised {
        ui.monospace("rasterised, no rays traced");
    } else {
        ui.monospace(format!("{:.2} Mrays/s", f.mrays_per_s));
        if let Some(k) = f.kernel_ms {
            ui.monospace(format!("kernel {k:.1} ms"));
        }
        if let Some(counted) = &f.counted {
            ui.monospace(counted.line());
        }
    }
    if let Some(spp) = f.spp {
        ui.monospace(spp_line(spp));
    }
    hops(ui, &f.hops);
    let dynamic = match f.target_ms {
        Some(t) => format!("dynamic, target {t:.0} ms"),
        None => "fixed".to_owned(),
    };
    ui.monospace(format!(
        "scale {:.2} ({dynamic}), traced {}x{}",
        f.scale, f.traced.0, f.traced.1
    ));
    ui.monospace(format!("renderer: {}", f.renderer));
    ui.monospace(format!("tracer: {}", f.tracer));
    ui.monospace(format!("mode: {}", f.mode));
    ui.separator();
    ui.add_enabled(
        controls.mapping,
        egui::Slider::new(&mut controls.max_hops, hop_range()).text("max hops"),
    );
    ui.checkbox(&mut controls.mapping, "portals (off: terminal colour)");
    if ui.button("mapping: doorway <-> window").clicked() {
        controls.swap_mapping = true;
    }
}

/// `12/256 spp`, and whether the image is done.
pub fn spp_line((samples, cap): (u32, u32)) -> String {
    if samples >= cap {
        format!("{samples}/{cap} spp, converged")
    } else {
        format!("{samples}/{cap} spp")
    }
}

/// The hops histogram as bars, up to the deepest bin any probe ray
/// reached, and the hop-limit bin.
fn hops(ui: &mut Ui, h: &crate::hops::Histogram) {
    let rays = h.rays();
    if rays == 0 {
        return;
    }
    ui.monospace(format!("hops (a CPU probe of {rays} rays)"));
    let deepest = h.passed.iter().rposition(|&n| n > 0).unwrap_or(0);
    let bins = h.passed[..=deepest]
        .iter()
        .enumerate()
        .map(|(i, &n)| (i.to_string(), n))
        .chain(std::iter::once(("limit".to_owned(), h.hop_limit)));
    for (label, n) in bins {
        ui.horizontal(|ui| {
            ui.monospace(format!("{label:>5}"));
            ui.add(
                egui::ProgressBar::new(n as f32 / rays as f32)
                    .desired_width(120.0)
                    .text(n.to_string()),
            );
        });
    }
}

pub fn message(ui: &mut Ui, text: &str) {
    ui.label(RichText::new(text).color(Color32::YELLOW).strong());
}

pub fn error(ui: &mut Ui, text: &str) {
    ui.label(RichText::new(text).color(Color32::from_rgb(255, 90, 90)));
}

pub fn help(ui: &mut Ui) {
    egui::Grid::new("keys").striped(true).show(ui, |ui| {
        for (keys, what) in KEYS {
            ui.monospace(*keys);
            ui.label(*what);
            ui.end_row();
        }
    });
}

/// The crosshair at the view's centre (where the gun shoots): white where
/// a shot would place a portal, red with the reason where it would be
/// refused.
pub fn crosshair(ui: &Ui, aim: &crate::gun::Aim) {
    use crate::gun::Aim;
    let centre = ui.max_rect().center();
    let (colour, reason) = match aim {
        Aim::Placeable => (Color32::WHITE, None),
        Aim::Refused(why) => (Color32::from_rgb(255, 70, 60), Some(why)),
    };
    // Above the HUD's windows: the centre may lie under one.
    let layer = egui::LayerId::new(egui::Order::Foreground, egui::Id::unique("crosshair"));
    let painter = ui.ctx().layer_painter(layer);
    let stroke = egui::Stroke::new(2.0, colour);
    for (dx, dy) in [(1.0, 0.0), (0.0, 1.0)] {
        let d = egui::vec2(dx, dy);
        painter.line_segment([centre - d * 9.0, centre - d * 3.0], stroke);
        painter.line_segment([centre + d * 3.0, centre + d * 9.0], stroke);
    }
    if let Some(why) = reason {
        painter.text(
            centre + egui::vec2(0.0, 14.0),
            egui::Align2::CENTER_TOP,
            why,
            egui::FontId::proportional(13.0),
            colour,
        );
    }
}
