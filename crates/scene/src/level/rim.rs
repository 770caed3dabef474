//! `% PortalRim: on | off | r,g,b r,g,b`: whether the portal gun's two
//! portals show a rim, and in which colours (the first portal's, then the
//! second's). A level that does not say has the rims on in
//! [`DEFAULT_PORTAL_RIM`].

use glam::Vec3;

use super::error::LevelError;
use super::tokens::{Line, Tok};
use crate::limits::quote;

/// The gun's portal colours, first and second: blue and orange.
pub const DEFAULT_PORTAL_RIM: [Vec3; 2] = [Vec3::new(0.1, 0.4, 1.0), Vec3::new(1.0, 0.5, 0.1)];

const EXPECTED: &str = "on, off or two colours r,g,b r,g,b after PortalRim";
const COLOUR: &str = "a PortalRim colour r,g,b (three numbers from 0 to 1, no spaces)";

/// The rim colours the key's values give, `None` for `off`.
pub(super) fn portal_rim(line: &Line, values: &[Tok]) -> Result<Option<[Vec3; 2]>, LevelError> {
    match values {
        [t] if t.text.eq_ignore_ascii_case("on") => Ok(Some(DEFAULT_PORTAL_RIM)),
        [t] if t.text.eq_ignore_ascii_case("off") => Ok(None),
        [a, b] => Ok(Some([colour(line, a)?, colour(line, b)?])),
        [] => Err(line.expected(line.end, EXPECTED, "end of line".into())),
        [t] => Err(line.expected(t.col, EXPECTED, quote(t.text))),
        [_, _, extra, ..] => Err(line.expected(extra.col, EXPECTED, quote(extra.text))),
    }
}

fn colour(line: &Line, tok: &Tok) -> Result<Vec3, LevelError> {
    let bad = || line.expected(tok.col, COLOUR, quote(tok.text));
    let parts: Vec<&str> = tok.text.split(',').collect();
    let [r, g, b] = parts[..] else {
        return Err(bad());
    };
    let channel = |p: &str| match p.parse::<f32>() {
        Ok(v) if (0.0..=1.0).contains(&v) => Ok(v),
        _ => Err(bad()),
    };
    Ok(Vec3::new(channel(r)?, channel(g)?, channel(b)?))
}

/// The key's text for `rim`, as a saved level writes it.
pub fn portal_rim_text(rim: Option<[Vec3; 2]>) -> String {
    match rim {
        None => "off".into(),
        Some(c) => c
            .iter()
            .map(|c| format!("{},{},{}", c.x, c.y, c.z))
            .collect::<Vec<_>>()
            .join(" "),
    }
}
