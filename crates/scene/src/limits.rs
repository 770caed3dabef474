//! The caps on what a level or model file may ask for, in one place. Every
//! count read from a file is checked against these (and against the bytes
//! the file actually has) before anything is allocated for it, so a small
//! or hostile file can never make the loaders run out of memory.

/// Most triangles one mesh, or all the distinct meshes of one level
/// together, may have. Far above any model raygate ships, and low enough
/// that loading that many stays within a few GB of memory.
pub const MAX_TRIANGLES: usize = 1 << 25;

/// Most vertices one mesh file may declare (same reasoning as
/// [`MAX_TRIANGLES`]).
pub const MAX_VERTICES: usize = 1 << 25;

/// Longest line any text format (level, OBJ, PLY header or ASCII payload)
/// may have. Real lines are well under a kilobyte; a longer one is junk,
/// and refusing it early keeps a file without newlines from being read
/// into memory whole.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// Largest level file. Levels are hand-written or exported lists of model
/// lines; this allows hundreds of thousands of them.
pub const MAX_LEVEL_BYTES: u64 = 64 << 20;

/// Largest magnitude of any coordinate: mesh vertices, and positions,
/// scales and camera points in levels. The tracer's `f32` arithmetic
/// overflows on larger values long before.
pub const MAX_COORD: f64 = 1e30;

/// Largest magnitude of any world-space point of a placed model (its box
/// under the instance transform). A little more room than [`MAX_COORD`], so
/// a model at the coordinate limit may still be rotated, and still far
/// below `f32::MAX`.
pub const MAX_WORLD: f64 = 1e32;

/// Brightest light colour component. Any component of 1 or more already
/// saturates a fully white surface, so this is only there to keep the
/// shading sums finite in `f32`.
pub const MAX_LIGHT_COLOUR: f64 = 1e6;

/// Most bytes of a file's text quoted in an error message.
pub const MAX_QUOTED_BYTES: usize = 200;

/// `s` in double quotes, cut to [`MAX_QUOTED_BYTES`] (at a character
/// boundary) with the full length noted, so that an error about a huge
/// token stays short.
pub fn quote(s: &str) -> String {
    format!("\"{}\"", cut(s))
}

/// `s` cut to [`MAX_QUOTED_BYTES`] as in [`quote`], without the quotes.
pub fn cut(s: &str) -> String {
    if s.len() <= MAX_QUOTED_BYTES {
        return s.to_string();
    }
    let mut end = MAX_QUOTED_BYTES;
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}… ({} bytes)", &s[..end], s.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quote_cuts_long_tokens_at_a_character_boundary() {
        assert_eq!(quote("abc"), "\"abc\"");
        let long = "é".repeat(MAX_QUOTED_BYTES);
        let q = quote(&long);
        assert!(q.len() < MAX_QUOTED_BYTES + 40, "{q}");
        assert!(q.ends_with(&format!("… ({} bytes)\"", long.len())), "{q}");
    }
}
