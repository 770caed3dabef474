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

/// Largest glTF file, and largest buffer one may name: a glTF level
/// carries its meshes, so it has room for meshes near [`MAX_TRIANGLES`]
/// (12 bytes a vertex, 12 an indexed triangle).
pub const MAX_GLTF_BYTES: u64 = 1 << 30;

/// Largest JSON part of a glTF level (the whole `.gltf`, or a `.glb`'s
/// JSON chunk): it describes nodes, materials and lights, about a kilobyte
/// each, while the bulk data lives in buffers. Held as a JSON tree it takes
/// some 40 times its size, so this keeps a hostile one within a gigabyte.
pub const MAX_GLTF_JSON_BYTES: u64 = 16 << 20;

/// Largest magnitude of any coordinate: mesh vertices, and positions,
/// scales and camera points in levels. The tracer's `f32` arithmetic
/// overflows on larger values long before.
pub const MAX_COORD: f64 = 1e30;

/// Largest magnitude of any world-space point of a placed model (its box
/// under the instance transform). A little more room than [`MAX_COORD`], so
/// a model at the coordinate limit may still be rotated, and still far
/// below `f32::MAX`.
pub const MAX_WORLD: f64 = 1e32;

/// Whether `v` is a coordinate every interface accepts: finite and within
/// ±[`MAX_COORD`] (level numbers, `--eye`, a step's displacement).
pub fn coordinate_ok(v: f64) -> bool {
    v.is_finite() && v.abs() <= MAX_COORD
}

/// Most a portal link may scale what passes it (and the least, its
/// inverse), and the widest range of sizes one travel step may leave a
/// body in. A body's lengths, squared to normalise its directions, must
/// stay well inside `f32`'s range (about 1e-38 to 3e38): past a factor of
/// 1e6 either way the rounding of a crossing already shows, and after a
/// few crossings the squares underflow to 0 and the pose becomes NaN.
pub const MAX_TRAVEL_SCALE: f64 = 1e6;

/// Whether a size relative to the start (a link's scale factor, or a
/// travelling body's scale) may be travelled in `f32`: finite, within a
/// factor of [`MAX_TRAVEL_SCALE`] of 1 either way.
pub fn travel_scale_ok(scale: f64) -> bool {
    scale.is_finite() && (1.0 / MAX_TRAVEL_SCALE..=MAX_TRAVEL_SCALE).contains(&scale)
}

/// Brightest light colour component. Any component of 1 or more already
/// saturates a fully white surface, so this is only there to keep the
/// shading sums finite in `f32`.
pub const MAX_LIGHT_COLOUR: f64 = 1e6;

/// Most point lights a level may have: both tracers shade with a fixed
/// array of this many (`accel::layout::Frame::lights`).
pub const MAX_LIGHTS: usize = 4;

/// Most portals a light path may pass (`% LightHops:`). Each hop multiplies
/// the light paths a shading point traces by up to the number of directed
/// links less one, so the bound is small.
pub const MAX_LIGHT_HOPS: u32 = 8;

/// Most diffuse bounces a path may take (`% Bounces:`).
pub const MAX_BOUNCES: u32 = 16;

/// Most light paths (a light directly, or through one chain of portals)
/// a shading point samples: lights × (1 + chains). A level asking for
/// more is refused at load; a world edited past it (links added at run
/// time) keeps the shortest chains first, in link order.
pub const MAX_LIGHT_PATHS: u64 = 64;

/// The chains of 1 to `hops` directed links a light path can follow in a
/// level with `pairs` portal pairs: `D = 2 · pairs` directed links, each
/// followed by any link but the one that enters the portal just left (a
/// continued ray ignores its exit portal for its first segment), so
/// `D · (D − 1)^(k − 1)` chains of `k` links. Saturates at `u64::MAX`.
pub fn light_chains(pairs: usize, hops: u32) -> u64 {
    let d = 2 * pairs as u64;
    let mut total = 0u64;
    let mut of_length = d;
    for _ in 0..hops {
        total = total.saturating_add(of_length);
        of_length = of_length.saturating_mul(d.saturating_sub(1));
    }
    total
}

/// Light paths a shading point samples: each light directly and through
/// every chain of up to `hops` links ([`light_chains`]).
pub fn light_paths(lights: usize, pairs: usize, hops: u32) -> u64 {
    (lights as u64).saturating_mul(light_chains(pairs, hops).saturating_add(1))
}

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

    #[test]
    fn light_chains_count_directed_links_without_backtracking() {
        assert_eq!(light_chains(0, 4), 0);
        assert_eq!(light_chains(1, 0), 0);
        // One pair: A→B or B→A, repeated (facing portals).
        assert_eq!(light_chains(1, 3), 6);
        // Two pairs: 4 + 4·3.
        assert_eq!(light_chains(2, 2), 16);
        assert_eq!(light_chains(1 << 40, 8), u64::MAX);
    }
}
