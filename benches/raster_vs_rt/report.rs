//! The four renderers' rows as Markdown tables, and the lines of a sweep's
//! plot.

use crate::progress::say;

use crate::measure::{Measured, Outcome, RENDERERS, Stats};
use crate::support::plot::Series;

const MIB: f64 = (1u64 << 20) as f64;

/// The table's header, `first` naming the swept value.
pub fn header(first: &str) {
    say!(
        "| {first} | views | rt GPU ms | texture GPU ms | stencil GPU ms | hybrid GPU ms | \
         safety ms rt / hybrid | rt off / FLIP | texture off / FLIP | stencil off / FLIP | \
         hybrid off / FLIP | MiB rt / texture / stencil / hybrid / CPU |"
    );
    say!("|{}", " --- |".repeat(12));
}

/// `median / p95 (wall median)`: GPU time by timestamps, then the wall
/// clock with the readback.
fn time(m: &Measured) -> String {
    let gpu =
        |s: Option<Stats>| s.map_or("n/a".into(), |s| format!("{:.2} / {:.2}", s.median, s.p95));
    format!("{} ({:.1})", gpu(m.gpu), m.wall.median)
}

fn error(m: &Measured) -> String {
    format!("{:.2}% / {:.4}", 100.0 * m.off, m.flip)
}

fn cell(o: &Outcome, f: impl Fn(&Measured) -> String) -> String {
    match o {
        Ok(m) => f(m),
        Err(e) => e.clone(),
    }
}

/// One row: the four renderers' times, errors and allocations, and the CPU
/// tracer's bytes.
pub fn row(label: &str, cells: &[Outcome; 4], cpu_bytes: u64) {
    let views = cells[1]
        .as_ref()
        .or(cells[2].as_ref())
        .map_or("-".into(), |m| m.views.to_string());
    let times: Vec<String> = cells.iter().map(|c| cell(c, time)).collect();
    let errors: Vec<String> = cells.iter().map(|c| cell(c, error)).collect();
    let safety = |o: &Outcome| match o {
        Ok(Measured {
            safety: Some(s), ..
        }) => format!("{:.2}", s.median),
        _ => "-".into(),
    };
    let mib = |o: &Outcome| match o {
        Ok(Measured { bytes: Some(b), .. }) => format!("{:.1}", *b as f64 / MIB),
        _ => "-".into(),
    };
    let memory: Vec<String> = cells.iter().map(mib).collect();
    say!(
        "| {label} | {views} | {} | {} / {} | {} | {} / {:.1} |",
        times.join(" | "),
        safety(&cells[0]),
        safety(&cells[3]),
        errors.join(" | "),
        memory.join(" / "),
        cpu_bytes as f64 / MIB
    );
}

/// One line per renderer of a sweep: x and the GPU medians (a renderer
/// that refused a frame has no point there).
#[derive(Default)]
pub struct Sweep {
    points: [Vec<(f64, f64)>; 4],
}

impl Sweep {
    pub fn push(&mut self, x: f64, cells: &[Outcome; 4]) {
        for (line, c) in self.points.iter_mut().zip(cells) {
            if let Ok(Measured { gpu: Some(s), .. }) = c {
                line.push((x, s.median));
            }
        }
    }

    /// The sweep's lines, each named by its renderer and `suffix`.
    pub fn series(self, suffix: &str) -> Vec<Series> {
        RENDERERS
            .iter()
            .zip(self.points)
            .map(|(name, points)| Series {
                name: format!("{name}{suffix}"),
                points,
            })
            .collect()
    }
}
