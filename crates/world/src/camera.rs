//! A pinhole camera's pose. The camera rules (field of view, target, up)
//! live in `scene::camera`; this is the pose the frame builder reads.

use glam::DVec3;
use scene::CameraSpec;

/// A pinhole camera in world (engine) coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub eye: DVec3,
    /// Unit view direction.
    pub forward: DVec3,
    /// Up reference: the image's up is this made orthogonal to `forward`.
    /// +Y except for cameras carried through portals.
    pub up: DVec3,
    /// Vertical field of view, degrees.
    pub fov_deg: f64,
}

impl Camera {
    pub fn look_at(eye: DVec3, target: DVec3, fov_deg: f64) -> Camera {
        let forward = (target - eye).try_normalize().unwrap_or(DVec3::NEG_Z);
        Camera {
            eye,
            forward,
            up: DVec3::Y,
            fov_deg,
        }
    }

    /// This camera as seen through an affine map (a portal's `M`): the view
    /// through the portal equals the direct view of the mapped camera.
    pub fn transformed(&self, m: &glam::DAffine3) -> Camera {
        Camera {
            eye: m.transform_point3(self.eye),
            forward: m.transform_vector3(self.forward).normalize(),
            up: m.transform_vector3(self.basis().1).normalize(),
            fov_deg: self.fov_deg,
        }
    }

    /// A level's camera, its up reference included.
    pub fn from_spec(spec: &CameraSpec) -> Camera {
        Camera {
            up: spec.up,
            ..Camera::look_at(spec.eye, spec.target, spec.fov_deg)
        }
    }

    /// This camera as a level's `% Camera:` (engine coordinates): the
    /// target one unit ahead, the up reference where it gives the view an
    /// orientation, else the image's up.
    pub fn spec(&self) -> CameraSpec {
        let target = self.eye + self.forward;
        let up = match scene::camera::up_ok(self.eye, target, self.up) {
            true => self.up,
            false => self.basis().1,
        };
        CameraSpec {
            eye: self.eye,
            target,
            fov_deg: self.fov_deg,
            up,
        }
    }

    /// Right and up unit vectors; a camera looking along its up reference
    /// (straight up or down) keeps a defined basis by borrowing -Z.
    pub fn basis(&self) -> (DVec3, DVec3) {
        let reference = if self.forward.cross(self.up).length_squared() < 1e-12 {
            if self.forward.cross(DVec3::NEG_Z).length_squared() < 1e-12 {
                DVec3::X
            } else {
                DVec3::NEG_Z
            }
        } else {
            self.up
        };
        let right = self.forward.cross(reference).normalize();
        (right, right.cross(self.forward))
    }
}
