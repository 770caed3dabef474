//! Point queries against triangles in world space, for placing the default
//! light and camera: the distance to a triangle, and whether a point is
//! enclosed by a mesh.

use glam::{DAffine3, DMat3, DVec3};

use crate::mesh::Mesh;

/// Ray directions for the enclosure test: three skewed, roughly orthogonal
/// axes and their opposites. Skewed so that rays from points on a level's
/// usual axis-aligned grid do not run along edges or through vertices.
const RAYS: [DVec3; 3] = [
    DVec3::new(1.0, 0.123_4, 0.056_7),
    DVec3::new(-0.087_1, 1.0, 0.137_9),
    DVec3::new(0.061_3, -0.111_7, 1.0),
];

/// Whether `p` is enclosed by `triangles` (one mesh, in world space): a
/// strict majority of six rays from `p` cross them an odd number of times.
/// A closed mesh gives odd counts on every ray from inside (a ray through
/// an edge may miscount, hence the majority); an open mesh such as a single
/// wall or a floor is crossed by at most the three rays facing it, so it
/// never encloses anything.
pub(super) fn encloses(triangles: impl Iterator<Item = [DVec3; 3]> + Clone, p: DVec3) -> bool {
    let odd = RAYS
        .iter()
        .flat_map(|&d| [d, -d])
        .filter(|&d| {
            let crossings = triangles.clone().filter(|t| crosses(p, d, t)).count();
            crossings % 2 == 1
        })
        .count();
    odd > 3
}

/// Whether the ray `origin + t·dir`, `t > 0`, crosses triangle `t`
/// (Möller–Trumbore, f64, both sides).
fn crosses(origin: DVec3, dir: DVec3, [a, b, c]: &[DVec3; 3]) -> bool {
    let (e1, e2) = (*b - *a, *c - *a);
    let h = dir.cross(e2);
    let det = e1.dot(h);
    if det == 0.0 || !det.is_finite() {
        return false;
    }
    let inv = 1.0 / det;
    let s = origin - *a;
    let u = s.dot(h) * inv;
    if !(0.0..=1.0).contains(&u) {
        return false;
    }
    let q = s.cross(e1);
    let v = dir.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return false;
    }
    e2.dot(q) * inv > 0.0
}

/// A box around `mesh` placed by `x` (its own box, transformed through
/// the absolute values of the linear part); empty at the origin for a mesh
/// without vertices.
pub(super) fn world_box(mesh: &Mesh, x: DAffine3) -> (DVec3, DVec3) {
    let Some(&first) = mesh.positions.first() else {
        return (DVec3::ZERO, DVec3::ZERO);
    };
    let (lo, hi) = mesh
        .positions
        .iter()
        .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p)));
    let (lo, hi) = (lo.as_dvec3(), hi.as_dvec3());
    let centre = x.transform_point3((lo + hi) / 2.0);
    let m = x.matrix3;
    let abs = DMat3::from_cols(m.x_axis.abs(), m.y_axis.abs(), m.z_axis.abs());
    let half = abs * ((hi - lo) / 2.0);
    (centre - half, centre + half)
}

/// Closest point to `p` on triangle `abc` (Ericson, Real-Time Collision
/// Detection, 5.1.5).
pub(super) fn closest_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_point_regions() {
        let (a, b, c) = (DVec3::ZERO, DVec3::X, DVec3::Y);
        let cases = [
            (DVec3::new(0.2, 0.2, 1.0), DVec3::new(0.2, 0.2, 0.0)),
            (DVec3::new(-1.0, -1.0, 0.0), a),
            (DVec3::new(2.0, -0.1, 0.0), b),
            (DVec3::new(0.5, -1.0, 0.0), DVec3::new(0.5, 0.0, 0.0)),
            (DVec3::new(1.0, 1.0, 0.0), DVec3::new(0.5, 0.5, 0.0)),
        ];
        for (p, want) in cases {
            assert!(
                (closest_on_triangle(p, a, b, c) - want).length() < 1e-12,
                "{p}"
            );
        }
    }

    /// The twelve triangles of the cube -1..1.
    fn cube() -> Vec<[DVec3; 3]> {
        let mut out = Vec::new();
        for axis in 0..3 {
            for side in [-1.0, 1.0] {
                let corner = |u: f64, v: f64| {
                    let mut p = [0.0; 3];
                    p[axis] = side;
                    p[(axis + 1) % 3] = u;
                    p[(axis + 2) % 3] = v;
                    DVec3::from_array(p)
                };
                let (a, b, c, d) = (
                    corner(-1., -1.),
                    corner(1., -1.),
                    corner(1., 1.),
                    corner(-1., 1.),
                );
                out.extend([[a, b, c], [a, c, d]]);
            }
        }
        out
    }

    #[test]
    fn a_closed_mesh_encloses_and_an_open_one_does_not() {
        let cube = cube();
        assert!(encloses(cube.iter().copied(), DVec3::ZERO));
        assert!(encloses(cube.iter().copied(), DVec3::new(0.0, 0.6, 0.0)));
        assert!(!encloses(cube.iter().copied(), DVec3::new(0.0, 3.0, 0.0)));
        // One face alone (a wall) encloses nothing, even right beside it.
        let wall = &cube[..2];
        assert!(!encloses(wall.iter().copied(), DVec3::new(-0.5, 0.0, 0.0)));
    }
}
