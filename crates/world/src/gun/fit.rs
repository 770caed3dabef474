//! Fitting a portal on a surface: its basis (upright on walls, turned to
//! the shot on floors), sliding it inside the surface's patch, and the
//! Euler angles of a placement.

use glam::{DMat3, DVec2, DVec3};

use super::surface::{Surface, covered};

/// A surface whose normal is within about 2.6° of vertical is a floor or
/// ceiling: the portal is turned to the shot instead of kept upright.
const FLOOR_NORMAL_Y: f64 = 0.999;

/// The portal's (right, up) on a surface with unit `normal` hit along
/// `dir`: upright on walls (up = level +Y projected onto the plane); on
/// floors and ceilings turned to the shot (up = `dir` projected, else
/// level +Z, else +X, for a shot straight along the normal).
pub(super) fn portal_basis(normal: DVec3, dir: DVec3) -> (DVec3, DVec3) {
    let project = |v: DVec3| (v - normal * normal.dot(v)).try_normalize();
    let up = if normal.y.abs() < FLOOR_NORMAL_Y {
        project(DVec3::Y)
    } else {
        project(dir)
    };
    let up = up
        .or_else(|| project(DVec3::Z))
        .or_else(|| project(DVec3::X))
        .expect("a unit normal is orthogonal to at most one axis");
    (up.cross(normal), up)
}

/// The portal's centre in the surface's (right, up) basis about its
/// point, slid from the hit to fit: clamped inside the patch's extent,
/// then its four corners and centre checked to lie on the patch. Also
/// how far it was slid. `None` where it does not fit.
pub(super) fn slide(
    surface: &Surface,
    right: DVec3,
    up: DVec3,
    size: [f64; 2],
    hit: DVec3,
) -> Option<(DVec2, f64)> {
    let triangles = surface.flat(right, up);
    let (lo, hi) = triangles.iter().flatten().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let half = DVec2::new(size[0], size[1]) / 2.0;
    let tol = surface.tolerance;
    if hi.x - lo.x < size[0] - tol || hi.y - lo.y < size[1] - tol {
        return None;
    }
    let from = DVec2::new(
        (hit - surface.point).dot(right),
        (hit - surface.point).dot(up),
    );
    // Where the extent is narrower than the portal (within tolerance) its
    // middle is the only place.
    let clamp = |v: f64, lo: f64, hi: f64| {
        if lo > hi {
            (lo + hi) / 2.0
        } else {
            v.clamp(lo, hi)
        }
    };
    let centre = DVec2::new(
        clamp(from.x, lo.x + half.x, hi.x - half.x),
        clamp(from.y, lo.y + half.y, hi.y - half.y),
    );
    let probes = [
        centre,
        centre + DVec2::new(-half.x, -half.y),
        centre + DVec2::new(half.x, -half.y),
        centre + DVec2::new(half.x, half.y),
        centre + DVec2::new(-half.x, half.y),
    ];
    probes
        .iter()
        .all(|&q| covered(&triangles, q, tol))
        .then(|| (centre, (centre - from).length()))
}

/// Unity Euler angles (degrees; `R = Ry·Rx·Rz`) of the rotation whose
/// columns are the images of the level axes. At the poles (a portal on a
/// floor or ceiling, `Rx = ∓90°`) only `ry − rz` or `ry + rz` is defined,
/// and `rz` is taken as 0.
pub fn unity_euler_deg(r: DMat3) -> [f64; 3] {
    scene::unity::unity_euler_deg(r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use scene::unity;

    #[test]
    fn euler_angles_rebuild_the_rotation_even_at_the_poles() {
        for deg in [
            [10.0, 20.0, 30.0],
            [-90.0, 37.0, 0.0],
            [90.0, -120.0, 0.0],
            [0.0, 180.0, 0.0],
            [45.0, 0.0, -60.0],
        ] {
            let r = unity::unity_rotation(deg);
            let back = unity::unity_rotation(unity_euler_deg(r));
            assert!(
                (back - r).abs().to_cols_array().iter().all(|&e| e < 1e-12),
                "{deg:?}"
            );
        }
    }

    #[test]
    fn basis_is_upright_on_walls_and_turned_to_the_shot_on_floors() {
        let (right, up) = portal_basis(DVec3::X, DVec3::new(-1.0, -0.3, 0.2));
        assert!((up - DVec3::Y).length() < 1e-12);
        assert!((right - DVec3::Y.cross(DVec3::X)).length() < 1e-12);
        let (_, up) = portal_basis(DVec3::Y, DVec3::new(0.3, -1.0, 0.4));
        assert!((up - DVec3::new(0.6, 0.0, 0.8)).length() < 1e-12);
    }
}
