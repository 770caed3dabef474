//! `% Key: value` lines: lights, ambient, fog, terminal colour, camera,
//! the model count; a link line is handed to `links`.

use std::collections::HashMap;

use glam::Vec3;

use super::error::{LevelError, LevelErrorKind as K};
use super::links::Links;
use super::tokens::{Line, Tok, tokens};
use super::{CameraSpec, Fog, PointLight};
use crate::limits::{MAX_BOUNCES, MAX_COORD, MAX_LIGHT_COLOUR, MAX_LIGHT_HOPS, quote};
use crate::unity;

pub use crate::limits::MAX_LIGHTS;

/// The range of each side of `% PortalSize: w h`, level units: small
/// enough to stay far within f32's range once placed, large enough to be
/// more than rounding.
pub const PORTAL_SIZE_RANGE: (f64, f64) = (1e-3, 1e6);

const KEYS: [&str; 12] = [
    "ModelCount",
    "PortalSize",
    "Link",
    "Light",
    "Ambient",
    "Fog",
    "Terminal",
    "Camera",
    "Shadows",
    "LightHops",
    "Bounces",
    "PortalRim",
];

/// What the `%` lines set, as far as the file has gone. Links are the one
/// key kept apart ([`Links`]): they are resolved against the instances at
/// the end.
pub(super) struct Keys {
    pub lights: Vec<PointLight>,
    pub ambient: f32,
    pub fog: Fog,
    pub terminal: Option<Vec3>,
    pub camera: Option<CameraSpec>,
    pub portal_size: Option<[f64; 2]>,
    pub shadows: bool,
    pub light_hops: u32,
    pub bounces: u32,
    pub portal_rim: Option<[Vec3; 2]>,
    /// Line and column of `% LightHops:`'s value, for the light-path cap.
    pub light_hops_at: Option<(usize, usize)>,
    /// Declared count, with the line and column of its value.
    pub model_count: Option<(usize, usize, usize)>,
    /// Line each single-use key was first given on.
    seen: HashMap<&'static str, usize>,
}

/// A `% Key: value` line's key (one of `KEYS`, any case), its column and
/// its value tokens.
fn split_key<'a>(
    line: &Line,
    raw: &'a str,
) -> Result<(&'static str, usize, Vec<Tok<'a>>), LevelError> {
    let col_of = |byte: usize| raw[..byte].chars().count() + 1;
    let after = raw.len() - raw.trim_start().len() + 1; // just past '%'
    let rest = &raw[after..];
    let Some(colon) = rest.find(':') else {
        let first = tokens(rest, col_of(after) - 1);
        let found = first
            .first()
            .map_or("end of line".into(), |t| quote(t.text));
        let col = first.first().map_or(line.end, |t| t.col);
        return Err(line.expected(col, "\"% Key: value\"", found));
    };
    let key_text = rest[..colon].trim();
    let key_col = col_of(after + (colon - rest[..colon].trim_start().len()));
    let values = tokens(&rest[colon + 1..], col_of(after + colon + 1) - 1);
    match KEYS.iter().find(|k| k.eq_ignore_ascii_case(key_text)) {
        Some(&key) => Ok((key, key_col, values)),
        None => Err(line.err(
            key_col,
            K::UnknownKey {
                key: key_text.to_string(),
            },
        )),
    }
}

impl Keys {
    /// What a level that sets no key has.
    pub(super) fn new() -> Keys {
        Keys {
            lights: Vec::new(),
            ambient: 0.1,
            fog: Fog {
                colour: Vec3::ZERO,
                per_hop: 0.0,
            },
            terminal: None,
            camera: None,
            portal_size: None,
            shadows: true,
            light_hops: super::DEFAULT_LIGHT_HOPS,
            bounces: 0,
            portal_rim: Some(super::rim::DEFAULT_PORTAL_RIM),
            light_hops_at: None,
            model_count: None,
            seen: HashMap::new(),
        }
    }

    /// One `% Key: value` line; a `% Link:` goes to `links`.
    pub(super) fn key<'a>(
        &mut self,
        line: &Line,
        raw: &'a str,
        links: &mut Links<'a>,
    ) -> Result<(), LevelError> {
        let (key, key_col, values) = split_key(line, raw)?;
        if !matches!(key, "Link" | "Light") {
            if let Some(&first_line) = self.seen.get(key) {
                return Err(line.err(
                    key_col,
                    K::DuplicateKey {
                        key: key.to_string(),
                        first_line,
                    },
                ));
            }
            self.seen.insert(key, line.number);
        }
        match key {
            "ModelCount" => self.model_count(line, &values),
            "Link" => links.line(line, &values),
            "Light" => self.light(line, key_col, &values),
            _ => self.setting(line, key, key_col, &values),
        }
    }

    /// A key that sets one of the level's settings.
    fn setting(
        &mut self,
        line: &Line,
        key: &'static str,
        key_col: usize,
        values: &[Tok],
    ) -> Result<(), LevelError> {
        match key {
            "Ambient" => {
                line.numbers(key, values, &["a"], 1)?;
                self.ambient = line.ranged(values[0], "Ambient a", (0.0, 1.0))? as f32;
                Ok(())
            }
            "Fog" => {
                line.numbers(key, values, &["r", "g", "b", "per_hop"], 3)?;
                let colour = line.colour(key, values, 1.0)?;
                let per_hop = match values.get(3) {
                    Some(t) => line.ranged(*t, "Fog per_hop", (0.0, 1.0))? as f32,
                    None => 0.0,
                };
                self.fog = Fog { colour, per_hop };
                Ok(())
            }
            "PortalSize" => {
                line.numbers(key, values, &["w", "h"], 2)?;
                let w = line.ranged(values[0], "PortalSize w", PORTAL_SIZE_RANGE)?;
                let h = line.ranged(values[1], "PortalSize h", PORTAL_SIZE_RANGE)?;
                self.portal_size = Some([w, h]);
                Ok(())
            }
            "Terminal" => {
                line.numbers(key, values, &["r", "g", "b"], 3)?;
                self.terminal = Some(line.colour(key, values, 1.0)?);
                Ok(())
            }
            "Shadows" => {
                self.shadows = match values[..] {
                    [t] if t.text.eq_ignore_ascii_case("on") => true,
                    [t] if t.text.eq_ignore_ascii_case("off") => false,
                    _ => return Err(one_word(line, values, "on or off after Shadows")),
                };
                Ok(())
            }
            "LightHops" => {
                self.light_hops = whole(line, key, values, MAX_LIGHT_HOPS)?;
                self.light_hops_at = Some((line.number, values[0].col));
                Ok(())
            }
            "Bounces" => {
                self.bounces = whole(line, key, values, MAX_BOUNCES)?;
                Ok(())
            }
            "PortalRim" => {
                self.portal_rim = super::rim::portal_rim(line, values)?;
                Ok(())
            }
            _ => self.camera(line, key_col, values),
        }
    }

    fn model_count(&mut self, line: &Line, values: &[Tok]) -> Result<(), LevelError> {
        let expected = "one whole number after ModelCount";
        match values {
            [t] => match t.text.parse::<usize>() {
                Ok(n) => {
                    self.model_count = Some((n, line.number, t.col));
                    Ok(())
                }
                Err(_) => Err(line.expected(t.col, expected, quote(t.text))),
            },
            [] => Err(line.expected(line.end, expected, "end of line".into())),
            [_, extra, ..] => Err(line.expected(extra.col, expected, quote(extra.text))),
        }
    }

    fn light(&mut self, line: &Line, key_col: usize, values: &[Tok]) -> Result<(), LevelError> {
        if self.lights.len() == MAX_LIGHTS {
            return Err(line.err(key_col, K::TooManyLights { max: MAX_LIGHTS }));
        }
        let names = ["x", "y", "z", "r", "g", "b", "radius"];
        let v = line.numbers("Light", values, &names, 6)?;
        let radius = match values.get(6) {
            Some(t) => line.ranged(*t, "Light radius", (0.0, MAX_COORD))? as f32,
            None => 0.0,
        };
        self.lights.push(PointLight {
            position: unity::point([v[0], v[1], v[2]]),
            colour: line.colour("Light", &values[3..6], MAX_LIGHT_COLOUR)?,
            radius,
        });
        Ok(())
    }

    fn camera(&mut self, line: &Line, key_col: usize, values: &[Tok]) -> Result<(), LevelError> {
        let names = [
            "ex", "ey", "ez", "tx", "ty", "tz", "fov_deg", "ux", "uy", "uz",
        ];
        let v = line.numbers("Camera", values, &names, 6)?;
        if matches!(values.len(), 8 | 9) {
            let expected =
                "6, 7 or 10 numbers after Camera: ex ey ez tx ty tz [fov_deg [ux uy uz]]";
            return Err(line.expected(line.end, expected, values.len().to_string()));
        }
        let fov_deg = match values.get(6) {
            Some(t) => {
                if !crate::camera::fov_ok(v[6]) {
                    return Err(line.expected(t.col, crate::camera::FOV_RULE, quote(t.text)));
                }
                v[6]
            }
            None => crate::camera::DEFAULT_FOV_DEG,
        };
        let eye = unity::point([v[0], v[1], v[2]]);
        let target = unity::point([v[3], v[4], v[5]]);
        if !crate::camera::look_ok(eye, target) {
            return Err(line.expected(
                key_col,
                crate::camera::TARGET_RULE,
                "the same point".into(),
            ));
        }
        // Only an up the line gives must suit the view: with the default +Y
        // a camera may look straight up or down (its basis then borrows an
        // axis; see world::Camera::basis).
        let up = match (v.get(7..10), values.get(7..10)) {
            (Some(u), Some(toks)) => {
                let up = unity::point([u[0], u[1], u[2]]);
                if !crate::camera::up_ok(eye, target, up) {
                    let found = toks.iter().map(|t| t.text).collect::<Vec<_>>().join(" ");
                    return Err(line.expected(toks[0].col, crate::camera::UP_RULE, quote(&found)));
                }
                up
            }
            _ => glam::DVec3::Y,
        };
        self.camera = Some(CameraSpec {
            eye,
            target,
            fov_deg,
            up,
        });
        Ok(())
    }
}

/// An "expected one word" error at the first token too many or missing.
fn one_word(line: &Line, values: &[Tok], expected: &str) -> LevelError {
    match values {
        [] => line.expected(line.end, expected, "end of line".into()),
        [t] => line.expected(t.col, expected, quote(t.text)),
        [_, extra, ..] => line.expected(extra.col, expected, quote(extra.text)),
    }
}

/// One whole number in `0..=max` after `key`.
fn whole(line: &Line, key: &str, values: &[Tok], max: u32) -> Result<u32, LevelError> {
    let expected = format!("one whole number from 0 to {max} after {key}");
    match values {
        [t] => match t.text.parse::<u32>() {
            Ok(n) if n <= max => Ok(n),
            _ => Err(line.expected(t.col, expected, quote(t.text))),
        },
        _ => Err(one_word(line, values, &expected)),
    }
}
