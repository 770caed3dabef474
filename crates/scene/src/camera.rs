//! The rules every camera obeys, wherever it comes from: a level's
//! `% Camera:` line, the command line, or a pose carried through portals.
//! One home, so the level parser and the CLI refuse the same values with
//! the same words.

use glam::DVec3;

/// The default vertical field of view, degrees.
pub const DEFAULT_FOV_DEG: f64 = 60.0;

/// What a field of view must be, as an error message's "expected ...".
pub const FOV_RULE: &str = "a field of view in degrees strictly between 0 and 180";

/// What a target must be, as an error message's "expected ...".
pub const TARGET_RULE: &str = "a camera target different from its eye";

/// What an up vector must be, as an error message's "expected ...".
pub const UP_RULE: &str = "a finite, non-zero up vector not parallel to the view direction";

/// Whether `fov_deg` is a usable vertical field of view (finite, in (0, 180)).
pub fn fov_ok(fov_deg: f64) -> bool {
    fov_deg.is_finite() && fov_deg > 0.0 && fov_deg < 180.0
}

/// Whether a camera at `eye` can look at `target`: both finite and apart.
/// The direction is computed, not just compared, so points so close that
/// `target - eye` rounds to zero are refused too.
pub fn look_ok(eye: DVec3, target: DVec3) -> bool {
    eye.is_finite() && target.is_finite() && (target - eye).try_normalize().is_some()
}

/// Whether `up` gives an image orientation for a view along `target - eye`.
pub fn up_ok(eye: DVec3, target: DVec3, up: DVec3) -> bool {
    let (Some(f), Some(u)) = ((target - eye).try_normalize(), up.try_normalize()) else {
        return false;
    };
    f.cross(u).length_squared() > 1e-12
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fov_bounds_are_exclusive_and_finite() {
        for bad in [0.0, 180.0, -5.0, 200.0, f64::NAN, f64::INFINITY] {
            assert!(!fov_ok(bad), "{bad}");
        }
        for good in [1e-3, 60.0, 179.9] {
            assert!(fov_ok(good), "{good}");
        }
    }

    #[test]
    fn look_and_up_refuse_degenerate_views() {
        let eye = DVec3::new(0.0, 0.0, 6.0);
        assert!(!look_ok(eye, eye));
        assert!(!look_ok(eye, DVec3::NAN));
        assert!(look_ok(eye, DVec3::ZERO));
        assert!(!up_ok(eye, DVec3::ZERO, DVec3::Z));
        assert!(!up_ok(eye, DVec3::ZERO, DVec3::ZERO));
        assert!(up_ok(eye, DVec3::ZERO, DVec3::Y));
    }
}
