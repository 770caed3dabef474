//! Command-line values held to the rules the level file's values obey:
//! the camera rules of `scene::camera` and the bounds of `trace::limits`,
//! with messages that say what was expected and what was found. The
//! per-flag parsers run inside clap, so a bad value is refused, naming its
//! flag, before anything is read or allocated.

use glam::DVec3;
use scene::LevelFrame;
use scene::camera::{FOV_RULE, TARGET_RULE, UP_RULE, fov_ok, look_ok, up_ok};
use scene::limits::MAX_COORD;
use trace::limits;

fn whole(s: &str, ok: fn(u32) -> bool, rule: String) -> Result<u32, String> {
    match s.trim().parse::<u32>() {
        Ok(n) if ok(n) => Ok(n),
        _ => Err(format!("expected {rule}, found {s:?}")),
    }
}

/// `--width`, `--height`.
pub fn side(s: &str) -> Result<u32, String> {
    whole(s, limits::side_ok, limits::side_rule())
}

/// `--samples`.
pub fn samples(s: &str) -> Result<u32, String> {
    whole(s, limits::samples_ok, limits::samples_rule())
}

/// `--max-hops`.
pub fn max_hops(s: &str) -> Result<u32, String> {
    whole(s, limits::hops_ok, limits::hops_rule())
}

/// `play --frames`: at least one frame (none would open a window only to
/// close it having shown nothing).
pub fn frames(s: &str) -> Result<u32, String> {
    whole(s, |n| n >= 1, "a number of frames, 1 or more".into())
}

/// `--renderer`: one of [`raster::RendererKind::ALL`] by name.
pub fn renderer(s: &str) -> Result<raster::RendererKind, String> {
    raster::RendererKind::parse(s)
}

/// A vector `x,y,z`. Values starting with a minus sign also work as
/// `--eye=-3.5,0,2` (or `--eye -3.5,0,2`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vector(pub DVec3);

impl std::str::FromStr for Vector {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let parts: Vec<&str> = s.split(',').map(str::trim).collect();
        let [x, y, z] = parts[..] else {
            return Err(format!(
                "expected x,y,z (three comma-separated numbers), found {s:?}"
            ));
        };
        // The bound a level's camera points obey.
        let num = |p: &str| -> Result<f64, String> {
            match p.parse::<f64>() {
                Ok(v) if scene::limits::coordinate_ok(v) => Ok(v),
                _ => Err(format!(
                    "expected a number between -{MAX_COORD:e} and {MAX_COORD:e} in {s:?}, found {p:?}"
                )),
            }
        };
        Ok(Vector(DVec3::new(num(x)?, num(y)?, num(z)?)))
    }
}

/// `--dir`: a direction must have one.
pub fn direction(s: &str) -> Result<Vector, String> {
    let v: Vector = s.parse()?;
    if v.0.try_normalize().is_none() {
        return Err(format!(
            "expected a non-zero direction such as 0,0,1, found {s:?}"
        ));
    }
    Ok(v)
}

/// What a traveller's radius must be, as an error message's "expected ...".
pub const RADIUS_RULE: &str = "a radius in level units, 0 or more, below 1e6";

/// `--radius`.
pub fn radius(s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(r) if (0.0..1e6).contains(&r) => Ok(r),
        _ => Err(format!("expected {RADIUS_RULE}, found {s:?}")),
    }
}

/// `--pixel X,Y`: two whole numbers.
pub fn pixel(s: &str) -> Result<(u32, u32), String> {
    let expected = || format!("expected X,Y (two whole numbers, 0 at the top left), found {s:?}");
    let (x, y) = s.split_once(',').ok_or_else(expected)?;
    let whole = |p: &str| p.trim().parse::<u32>().map_err(|_| expected());
    Ok((whole(x)?, whole(y)?))
}

/// What `render` refuses to combine with a raster renderer: the CPU
/// reference (the raster renderers and the hybrid need a GPU), a sample
/// count MSAA does not offer (`raster::SAMPLE_COUNTS`), more than one
/// sample for the hybrid (one rasterised first hit per pixel), and
/// `--no-oblique` without a raster method.
pub fn renderer_flags(
    renderer: raster::RendererKind,
    cpu: bool,
    samples: u32,
    no_oblique: bool,
) -> anyhow::Result<()> {
    let raster = renderer != raster::RendererKind::RayTraced;
    if raster && cpu {
        anyhow::bail!(
            "--cpu is the ray-traced reference; --renderer {} draws on the GPU: drop one of them",
            renderer.name()
        );
    }
    let hybrid = renderer == raster::RendererKind::Hybrid;
    if hybrid && samples != 1 {
        anyhow::bail!(
            "--renderer hybrid rasterises one first hit per pixel, at its centre, but {samples} samples were asked for \
             (--samples or --quality exact): use --samples 1, or --renderer rt"
        );
    }
    if raster && !raster::SAMPLE_COUNTS.contains(&samples) {
        anyhow::bail!(
            "--renderer {} draws 1 or 4 samples per pixel (MSAA), but {samples} were asked for (--samples or --quality exact): \
             use --samples 1 or 4, or --renderer rt",
            renderer.name()
        );
    }
    if (!raster || hybrid) && no_oblique {
        anyhow::bail!(
            "--no-oblique turns off the raster renderers' oblique near plane; the ray tracer and the hybrid have none: \
             add --renderer raster-texture or raster-stencil, or drop --no-oblique"
        );
    }
    Ok(())
}

/// `--fov`: the rule a level's `% Camera:` field of view obeys.
pub fn fov(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if fov_ok(v) => Ok(v),
        _ => Err(format!("expected {FOV_RULE}, found {s:?}")),
    }
}

/// What a render scale must be, as an error message's "expected ...".
pub const SCALE_RULE: &str = "a fraction of the image size greater than 0 and at most 1";

/// `--scale`. Whether the traced size it gives is at least a pixel is
/// checked with the size ([`traced_size`], `trace::limits::check`).
pub fn scale(s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(v) if v > 0.0 && v <= 1.0 => Ok(v),
        _ => Err(format!("expected {SCALE_RULE}, found {s:?}")),
    }
}

/// What `play --target-ms` must be.
pub const TARGET_MS_RULE: &str = "a frame time in milliseconds from 1 to 1000";

/// `play --target-ms`: the frame time dynamic resolution holds.
pub fn target_ms(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if (1.0..=1000.0).contains(&v) => Ok(v),
        _ => Err(format!("expected {TARGET_MS_RULE}, found {s:?}")),
    }
}

pub use trace::limits::traced_size;

/// Where a camera point came from, for messages; flags speak the level's
/// frame.
pub enum Source<'a> {
    Flag(&'static str, Vector, LevelFrame),
    /// The level's `% Camera:` (or default) camera, engine coordinates.
    Level(&'static str, DVec3, &'a std::path::Path, LevelFrame),
}

impl Source<'_> {
    /// The point in engine coordinates.
    pub fn point(&self) -> DVec3 {
        match self {
            Source::Flag(_, v, frame) => frame.point(v.0.to_array()),
            Source::Level(_, p, ..) => *p,
        }
    }
}

impl std::fmt::Display for Source<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let xyz = |v: DVec3| format!("{},{},{}", v.x, v.y, v.z);
        match self {
            Source::Flag(flag, v, _) => write!(f, "{flag} {}", xyz(v.0)),
            Source::Level(what, p, file, frame) => write!(
                f,
                "the camera {what} {} of {}",
                xyz(frame.to_level(*p)),
                file.display()
            ),
        }
    }
}

/// Refuses an eye and a target that give no view direction, with the words
/// of the level parser's `% Camera:` check.
pub fn look(eye: &Source, target: &Source) -> anyhow::Result<()> {
    anyhow::ensure!(
        look_ok(eye.point(), target.point()),
        "{eye} and {target}: expected {TARGET_RULE}"
    );
    Ok(())
}

/// Refuses an up reference along the view from `eye` to `target` (or
/// zero), with the words of the level parser's `% Camera:` check.
pub fn up(eye: &Source, target: &Source, up: &Source) -> anyhow::Result<()> {
    anyhow::ensure!(
        up_ok(eye.point(), target.point(), up.point()),
        "{up} for the view from {eye} to {target}: expected {UP_RULE}"
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fov_refuses_what_the_level_parser_refuses() {
        for bad in ["nan", "inf", "-inf", "0", "-5", "180", "200", "x"] {
            let err = fov(bad).unwrap_err();
            assert!(err.contains(FOV_RULE) && err.contains(bad), "{err}");
        }
        assert_eq!(fov("45"), Ok(45.0));
    }

    #[test]
    fn whole_numbers_outside_their_bounds_are_refused() {
        for bad in ["0", "-1", "16385", "4294967295", "4294967296", "1.5", ""] {
            assert!(side(bad).is_err(), "{bad}");
        }
        assert_eq!(side("16384"), Ok(16384));
        assert!(samples("0").is_err());
        assert!(samples("65537").is_err());
        assert_eq!(samples("65536"), Ok(65536));
        assert!(max_hops("1025").is_err());
        assert_eq!(max_hops("0"), Ok(0));
    }

    #[test]
    fn target_ms_must_be_a_frame_time_in_range() {
        for bad in ["0", "0.5", "-33", "1000.5", "nan", "inf", "", "33ms"] {
            let err = target_ms(bad).unwrap_err();
            assert!(err.contains(TARGET_MS_RULE), "{err}");
        }
        assert_eq!(target_ms("33"), Ok(33.0));
        assert_eq!(target_ms("1"), Ok(1.0));
        assert_eq!(target_ms("16.7"), Ok(16.7));
    }

    #[test]
    fn scale_must_be_in_zero_to_one() {
        for bad in ["0", "-0.5", "1.01", "nan", "inf"] {
            assert!(scale(bad).is_err(), "{bad}");
        }
        assert_eq!(scale("0.5"), Ok(0.5));
        assert_eq!(traced_size((1280, 720), 0.00001), (0, 0));
    }
}
