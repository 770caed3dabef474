//! Unity-to-engine conversion.
//!
//! Unity is left-handed, Y up; the engine is right-handed, Y up. Negating Z
//! (`F = diag(1, 1, -1)`) maps one onto the other, so a Unity transform `X`
//! becomes `F·X·F` in the engine. Model files are already in the engine
//! frame, which is why `F` appears on both sides.

use glam::{DAffine3, DMat3, DVec3};

const FLIP: DVec3 = DVec3::new(1.0, 1.0, -1.0);

/// A position in level (Unity) coordinates, in engine coordinates.
pub fn point(p: [f64; 3]) -> DVec3 {
    DVec3::from_array(p) * FLIP
}

/// A direction in level (Unity) coordinates, in engine coordinates.
pub fn direction(d: [f64; 3]) -> DVec3 {
    DVec3::from_array(d) * FLIP
}

/// An engine point or direction back in level (Unity) coordinates: `F` is
/// its own inverse.
pub fn to_level(v: DVec3) -> DVec3 {
    v * FLIP
}

/// Unity's rotation for Euler angles in degrees: Z first, then X, then Y,
/// i.e. `Ry·Rx·Rz` with the standard matrices, in Unity's own frame.
pub fn unity_rotation(rotation_deg: [f64; 3]) -> DMat3 {
    let [rx, ry, rz] = rotation_deg.map(f64::to_radians);
    DMat3::from_rotation_y(ry) * DMat3::from_rotation_x(rx) * DMat3::from_rotation_z(rz)
}

/// [`unity_rotation`] expressed in the engine frame: `F·R·F`.
pub fn rotation(rotation_deg: [f64; 3]) -> DMat3 {
    let f = DMat3::from_diagonal(FLIP);
    f * unity_rotation(rotation_deg) * f
}

/// Object-to-world transform, engine frame, for a Unity `Transform`:
/// `F·(T·R·S)·F`.
pub fn world_from_object(position: [f64; 3], rotation_deg: [f64; 3], scale: [f64; 3]) -> DAffine3 {
    // F·S·F = S, so the linear part is (F·R·F)·S.
    let linear = rotation(rotation_deg) * DMat3::from_diagonal(DVec3::from_array(scale));
    DAffine3::from_mat3_translation(linear, point(position))
}

/// Unity Euler angles (degrees) of a Unity-frame rotation: the inverse of
/// [`unity_rotation`], choosing Z = 0 at the poles (X = ±90°).
pub fn unity_euler_deg(r: DMat3) -> [f64; 3] {
    // Element (i, j) of R is r.col(j)[i].
    let m = |i: usize, j: usize| r.col(j)[i];
    let sin_x = (-m(1, 2)).clamp(-1.0, 1.0);
    let x = sin_x.asin();
    let (y, z) = if sin_x.abs() < 1.0 - 1e-12 {
        (m(0, 2).atan2(m(2, 2)), m(1, 0).atan2(m(1, 1)))
    } else if sin_x < 0.0 {
        // Rx(−90°): row 0 is (cos(y + z), −sin(y + z), 0).
        ((-m(0, 1)).atan2(m(0, 0)), 0.0)
    } else {
        // Rx(+90°): row 0 is (cos(y − z), sin(y − z), 0).
        (m(0, 1).atan2(m(0, 0)), 0.0)
    };
    // Adding 0 turns −0 into 0, which level text shows plainly.
    [x, y, z].map(|a| a.to_degrees() + 0.0)
}

/// An engine object-to-world transform as a Unity position, Euler
/// rotation (degrees) and scale: the inverse of [`world_from_object`] for
/// any transform without shear (a mirroring one gets a negative X scale).
pub fn decompose(x: DAffine3) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let f = DMat3::from_diagonal(FLIP);
    let linear = f * x.matrix3 * f;
    let mut scale = DVec3::new(
        linear.x_axis.length(),
        linear.y_axis.length(),
        linear.z_axis.length(),
    );
    if linear.determinant() < 0.0 {
        scale.x = -scale.x;
    }
    let safe = |s: f64| if s == 0.0 { 1.0 } else { s };
    let rotation = DMat3::from_cols(
        linear.x_axis / safe(scale.x),
        linear.y_axis / safe(scale.y),
        linear.z_axis / safe(scale.z),
    );
    let position = to_level(x.translation).to_array().map(|v| v + 0.0);
    (position, unity_euler_deg(rotation), scale.to_array())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).length() < 1e-12
    }

    #[test]
    fn position_negates_z() {
        assert_eq!(point([1.0, 2.0, 3.0]), DVec3::new(1.0, 2.0, -3.0));
        let x = world_from_object([1.0, 2.0, 3.0], [0.0; 3], [1.0; 3]);
        assert_eq!(x.transform_point3(DVec3::ZERO), DVec3::new(1.0, 2.0, -3.0));
    }

    #[test]
    fn yaw_90_turns_forward_into_right() {
        // Unity: forward (0,0,1) -> right (1,0,0).
        let r = unity_rotation([0.0, 90.0, 0.0]);
        assert!(close(r * DVec3::Z, DVec3::X));
        // Engine: Unity forward is (0,0,-1); Unity right stays (1,0,0).
        let x = world_from_object([0.0; 3], [0.0, 90.0, 0.0], [1.0; 3]);
        assert!(close(x.transform_vector3(DVec3::NEG_Z), DVec3::X));
    }

    #[test]
    fn euler_order_is_z_then_x_then_y() {
        // Rz(90) takes X to Y, Rx(90) takes Y to Z, Ry(90) takes Z to X.
        // Z-X-Y applied to X: X -> Y -> Z -> X. Any other order differs.
        let r = unity_rotation([90.0, 90.0, 90.0]);
        assert!(close(r * DVec3::X, DVec3::X));
        // Rz(90) then Rx(90): X -> Y -> Z. (X first would leave X alone.)
        let r = unity_rotation([90.0, 0.0, 90.0]);
        assert!(close(r * DVec3::X, DVec3::Z));
        // Rx(90) then Ry(90): Y -> Z -> X. (Y first would give Z.)
        let r = unity_rotation([90.0, 90.0, 0.0]);
        assert!(close(r * DVec3::Y, DVec3::X));
        // Engine frame of the last one: Unity Y -> Unity X, both unflipped.
        let x = world_from_object([0.0; 3], [90.0, 90.0, 0.0], [1.0; 3]);
        assert!(close(x.transform_vector3(DVec3::Y), DVec3::X));
    }

    #[test]
    fn scale_applies_before_rotation() {
        // Scale X by 2, then yaw 90: Unity (1,0,0) -> (2,0,0) -> (0,0,-2).
        let x = world_from_object([0.0; 3], [0.0, 90.0, 0.0], [2.0, 1.0, 1.0]);
        // Engine (1,0,0) is Unity (1,0,0); Unity (0,0,-2) is engine (0,0,2).
        assert!(close(
            x.transform_vector3(DVec3::X),
            DVec3::new(0.0, 0.0, 2.0)
        ));
    }

    #[test]
    fn decompose_inverts_world_from_object() {
        for (p, r, s) in [
            ([1.0, 2.0, 3.0], [10.0, 20.0, 30.0], [1.0, 2.0, 3.0]),
            ([0.0; 3], [-90.0, 37.0, 0.0], [0.5, 0.5, 0.5]),
            ([-4.0, 0.0, 9.0], [45.0, 180.0, -60.0], [-2.0, 1.0, 1.0]),
        ] {
            let x = world_from_object(p, r, s);
            let (p2, r2, s2) = decompose(x);
            let y = world_from_object(p2, r2, s2);
            assert!(x.abs_diff_eq(y, 1e-12), "{x:?} vs {y:?}");
            assert_eq!(p2, p);
        }
    }

    #[test]
    fn half_turn_is_the_same_in_both_frames() {
        let r = rotation([0.0, 180.0, 0.0]);
        assert!((r - DMat3::from_rotation_y(std::f64::consts::PI)).abs_diff_eq(DMat3::ZERO, 1e-12));
    }
}
