//! `raygate render --quality`: the speed/accuracy presets, and the
//! indirect light `exact` adds to a lit level.

use scene::Level;
use trace::RenderSettings;

use crate::cli::Quality;

/// A preset: tracer settings and the render scale, and the indirect light
/// it adds to a level with lights.
pub struct Preset {
    pub settings: RenderSettings,
    pub scale: f32,
    pub indirect: Option<Indirect>,
}

/// Diffuse bounces a preset traces in a level that has lights, and the
/// samples per pixel they need to converge.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Indirect {
    /// At least this many bounces: a level's own `% Bounces:` above it is kept.
    pub bounces: u32,
    /// At least this many samples per pixel, unless `--samples` says otherwise.
    pub samples_per_pixel: u32,
}

/// The presets, read off the measured Pareto fronts (BENCHMARKS.md,
/// "Speed against accuracy"): `fast` is the fronts' cheapest point (half
/// resolution, upscaled), `balanced` their cheapest full-resolution point,
/// `exact` their most accurate (16 samples per pixel, 64 hops). `fast` and
/// `balanced` trace the level's own `% Bounces:`.
///
/// `exact` also traces indirect light where the level has lights: at
/// least [`EXACT_BOUNCES`] diffuse bounces (the level's own count if
/// higher) at [`EXACT_BOUNCE_SAMPLES`] samples per pixel, both read off the
/// measurements in BENCHMARKS.md ("Error against samples with bounces").
/// The noise falls as 1/√n, and the sample count is where, at a couple of
/// bounces, its RMS comes down to about the 8-bit parity threshold
/// (`trace::diff::PARITY_THRESHOLD`); each 4× past it only halves the
/// noise. Stopping after a few bounces is a bias that no sample count
/// removes, and it is largest in a closed room, where no light escapes:
/// the bounce count is the fewest at which, in the dark room, the light
/// still missing is no more than the noise left at that sample count.
/// Each bounce costs another ray and its light paths per sample.
pub fn preset(quality: Quality) -> Preset {
    let base = RenderSettings::default();
    match quality {
        Quality::Fast => Preset {
            settings: base,
            scale: 0.5,
            indirect: None,
        },
        Quality::Balanced => Preset {
            settings: base,
            scale: 1.0,
            indirect: None,
        },
        Quality::Exact => Preset {
            settings: RenderSettings {
                max_hops: 64,
                samples_per_pixel: 16,
                ..base
            },
            scale: 1.0,
            indirect: Some(Indirect {
                bounces: EXACT_BOUNCES,
                samples_per_pixel: EXACT_BOUNCE_SAMPLES,
            }),
        },
    }
}

/// Fewest diffuse bounces `--quality exact` traces in a lit level.
pub const EXACT_BOUNCES: u32 = 12;
/// Samples per pixel `--quality exact` takes when it traces bounces.
pub const EXACT_BOUNCE_SAMPLES: u32 = 256;

/// What `preset` changes in a level the ray tracers render: where a light
/// emits (every level has one: the default light when it names none), its
/// bounces raised to the preset's, and the sample count too unless
/// `--samples` was given. A level whose lights are all black (a furnace
/// room lit by ambient alone) keeps its own bounces. The raster renderers
/// trace no bounces, so they keep the preset's plain settings (and its
/// refusal message).
pub fn apply_indirect(
    preset: &Preset,
    level: &mut Level,
    settings: &mut RenderSettings,
    samples_flag: Option<u32>,
) {
    let Some(indirect) = preset.indirect else {
        return;
    };
    if !level.lights.iter().any(|l| l.colour.max_element() > 0.0) {
        return;
    }
    level.bounces = level.bounces.max(indirect.bounces);
    if samples_flag.is_none() {
        settings.samples_per_pixel = settings.samples_per_pixel.max(indirect.samples_per_pixel);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn level(text: &str) -> Level {
        let models = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("levels/models");
        Level::parse(text, "test-level", &models).unwrap()
    }

    const ROOM: &str = "cube 0 0 0 0 0 0 3 3 3\n";

    /// (bounces, samples) after `apply_indirect`.
    fn applied(quality: Quality, keys: &str, samples_flag: Option<u32>) -> (u32, u32) {
        let preset = preset(quality);
        let mut level = level(&format!("{keys}{ROOM}"));
        let mut settings = RenderSettings {
            samples_per_pixel: samples_flag.unwrap_or(preset.settings.samples_per_pixel),
            ..preset.settings
        };
        apply_indirect(&preset, &mut level, &mut settings, samples_flag);
        (level.bounces, settings.samples_per_pixel)
    }

    #[test]
    fn exact_raises_bounces_and_samples_in_a_lit_level_only() {
        let lit = "% Light: 0 1 0 1 1 1\n";
        let (b, s) = (EXACT_BOUNCES, EXACT_BOUNCE_SAMPLES);
        assert_eq!(applied(Quality::Exact, lit, None), (b, s));
        // The default light counts as a light.
        assert_eq!(applied(Quality::Exact, "", None), (b, s));
        // The level's own count above the preset's is kept, as is --samples.
        let more = format!("% Bounces: {}\n{lit}", b + 3);
        assert_eq!(applied(Quality::Exact, &more, None), (b + 3, s));
        assert_eq!(applied(Quality::Exact, lit, Some(3)), (b, 3));
        // Black lights only: nothing added.
        let black = "% Light: 0 1 0 0 0 0\n% Bounces: 1\n";
        assert_eq!(applied(Quality::Exact, black, None), (1, 16));
        // fast and balanced keep the level's bounces and their sample count.
        for q in [Quality::Fast, Quality::Balanced] {
            assert_eq!(applied(q, lit, None), (0, 1));
            assert_eq!(applied(q, &more, None), (b + 3, 1));
        }
    }
}
