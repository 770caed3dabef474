//! Vertex normals and degenerate-triangle removal shared by the loaders.

use glam::{DVec3, Vec3};

/// Normal given to a vertex no triangle defines a direction for.
pub(crate) const FALLBACK_NORMAL: Vec3 = Vec3::Y;

/// A triangle's corners, or `None` when an index is out of range.
fn corners(positions: &[Vec3], [a, b, c]: [u32; 3]) -> Option<[Vec3; 3]> {
    let at = |i: u32| positions.get(i as usize).copied();
    Some([at(a)?, at(b)?, at(c)?])
}

/// Whether a triangle would be useless to the tracer: a repeated or
/// out-of-range index, or a cross product (in `f32`, as the tracer sees it)
/// that is zero or not finite.
pub(crate) fn is_degenerate(positions: &[Vec3], t: [u32; 3]) -> bool {
    if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
        return true;
    }
    match corners(positions, t) {
        Some([a, b, c]) => {
            let n = (b - a).cross(c - a);
            !n.is_finite() || n == Vec3::ZERO
        }
        None => true,
    }
}

/// Removes degenerate triangles (see the `Mesh` invariants) in place, keeping
/// the order of the others, and returns how many were removed.
pub fn drop_degenerate_triangles(positions: &[Vec3], triangles: &mut Vec<[u32; 3]>) -> usize {
    let before = triangles.len();
    triangles.retain(|&t| !is_degenerate(positions, t));
    before - triangles.len()
}

/// Smooth, area-weighted vertex normals: each vertex gets the normalised sum
/// of the unnormalised cross products of the triangles using it.
///
/// Sums run in `f64` so large or tiny coordinates neither overflow nor
/// vanish. A vertex with no usable triangle gets +Y; the result is always
/// finite and unit length. Triangles with an out-of-range index are skipped.
pub fn smooth_vertex_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
    let mut sums = vec![DVec3::ZERO; positions.len()];
    for &t in triangles {
        let Some([a, b, c]) = corners(positions, t).map(|c| c.map(Vec3::as_dvec3)) else {
            continue;
        };
        let n = (b - a).cross(c - a);
        if !n.is_finite() {
            continue;
        }
        for i in t {
            sums[i as usize] += n;
        }
    }
    sums.into_iter().map(unit_or_fallback).collect()
}

/// Normalises `v`, or returns [`FALLBACK_NORMAL`] when it has no direction.
pub(crate) fn unit_or_fallback(v: DVec3) -> Vec3 {
    // Scaling by the largest component first keeps the length computable.
    let m = v.abs().max_element();
    if !(m.is_finite() && m > 0.0) {
        return FALLBACK_NORMAL;
    }
    let n = (v / m).normalize().as_vec3();
    if n.is_finite() && n != Vec3::ZERO {
        n
    } else {
        FALLBACK_NORMAL
    }
}

/// A file's normal made unit length: kept bit for bit when it already is,
/// `None` when it is zero or not finite.
pub(crate) fn clean_file_normal(n: Vec3) -> Option<Vec3> {
    if !n.is_finite() || n == Vec3::ZERO {
        return None;
    }
    if (n.length_squared() - 1.0).abs() <= 1e-6 {
        return Some(n);
    }
    Some(unit_or_fallback(n.as_dvec3()))
}

/// Uses `file` normals where they are valid and computes smooth ones for the
/// rest (all of them when `file` is `None` or of the wrong length).
pub(crate) fn resolve_normals(
    positions: &[Vec3],
    triangles: &[[u32; 3]],
    file: Option<Vec<Vec3>>,
) -> Vec<Vec3> {
    let Some(mut file) = file.filter(|f| f.len() == positions.len()) else {
        return smooth_vertex_normals(positions, triangles);
    };
    let mut computed: Option<Vec<Vec3>> = None;
    for (i, n) in file.iter_mut().enumerate() {
        match clean_file_normal(*n) {
            Some(clean) => *n = clean,
            None => {
                let c = computed.get_or_insert_with(|| smooth_vertex_normals(positions, triangles));
                *n = c[i];
            }
        }
    }
    file
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unused_vertex_gets_fallback() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        let n = smooth_vertex_normals(&p, &[[0, 1, 2]]);
        assert_eq!(n[0], Vec3::Z);
        assert_eq!(n[3], FALLBACK_NORMAL);
    }

    #[test]
    fn tiny_and_huge_triangles_give_unit_normals() {
        for s in [1e-30_f32, 1e30] {
            let p = [Vec3::ZERO, Vec3::X * s, Vec3::Y * s];
            let n = smooth_vertex_normals(&p, &[[0, 1, 2]]);
            assert!(
                n.iter().all(|n| (n.length() - 1.0).abs() < 1e-6),
                "{s}: {n:?}"
            );
        }
    }

    #[test]
    fn drops_repeated_collinear_and_out_of_range() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::X * 2.0];
        let mut t = vec![[0, 1, 2], [0, 0, 1], [0, 1, 3], [0, 1, 9]];
        assert_eq!(drop_degenerate_triangles(&p, &mut t), 3);
        assert_eq!(t, vec![[0, 1, 2]]);
    }
}
