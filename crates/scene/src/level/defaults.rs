//! Where the light and camera go when a level file does not say.
//!
//! Both are chosen from the level's world bounds so that moving a whole
//! level moves them with it. Spots are tried in a fixed order and the first
//! one clear of every triangle by [`CLEARANCE`] of the bounds diagonal and
//! enclosed by no mesh wins (the bounds centre is not enough: in scene0 it
//! lies on the divider's end cap; in a level of one closed model every spot
//! inside the bounds is inside the model, so spots outside the bounds come
//! last). `levels/README.md` states the rule.

use glam::{DVec3, Vec3};

use super::geometry::{closest_on_triangle, encloses, world_box};
use super::{CameraSpec, Level, PointLight};

/// Horizontal spots, as fractions of the bounds along world X and Z.
const SPOTS: [(f64, f64); 9] = [
    (0.5, 0.5),
    (0.5, 0.25),
    (0.5, 0.75),
    (0.25, 0.5),
    (0.75, 0.5),
    (0.25, 0.25),
    (0.75, 0.25),
    (0.25, 0.75),
    (0.75, 0.75),
];
/// Fraction of the bounds height for the default light.
pub const LIGHT_HEIGHT: f64 = 0.8;
/// Fraction of the bounds height for the default camera.
pub const CAMERA_HEIGHT: f64 = 0.5;
/// Further heights tried, after the first one, at every spot.
const OTHER_HEIGHTS: [f64; 3] = [0.5, 0.2, 0.8];
/// Directions from the bounds centre, one bounds diagonal out, tried when
/// no spot inside the bounds is free: the light looks down from above
/// first; the camera first stands behind (engine +Z), so that it looks
/// down engine -Z (Unity forward) at the centre.
const LIGHT_OUTSIDE: [DVec3; 5] = [DVec3::Y, DVec3::Z, DVec3::X, DVec3::NEG_X, DVec3::NEG_Z];
const CAMERA_OUTSIDE: [DVec3; 5] = [DVec3::Z, DVec3::X, DVec3::NEG_X, DVec3::NEG_Z, DVec3::Y];
/// Required distance to geometry, as a fraction of the bounds diagonal.
pub const CLEARANCE: f64 = 0.02;
pub use crate::camera::DEFAULT_FOV_DEG;

impl Level {
    /// World AABB of every instance's transformed vertices; a zero box for a
    /// level without vertices.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let mut points = self.world_triangles().flatten();
        let Some(first) = points.next() else {
            return (DVec3::ZERO, DVec3::ZERO);
        };
        points.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p)))
    }

    /// Distance from `p` to the nearest triangle of any instance
    /// (infinite for a level without triangles).
    pub fn clearance(&self, p: DVec3) -> f64 {
        self.world_triangles()
            .map(|[a, b, c]| (closest_on_triangle(p, a, b, c) - p).length())
            .fold(f64::INFINITY, f64::min)
    }

    /// White light at [`LIGHT_HEIGHT`] of the bounds, at the first free spot.
    pub fn default_light(&self) -> PointLight {
        PointLight {
            position: self.open_spot(LIGHT_HEIGHT, &LIGHT_OUTSIDE),
            colour: Vec3::ONE,
            radius: 0.0,
        }
    }

    /// The level's `% Camera:`, else [`Level::default_camera`].
    pub fn start_camera(&self) -> CameraSpec {
        self.camera.unwrap_or_else(|| self.default_camera())
    }

    /// Eye at [`CAMERA_HEIGHT`] of the bounds at the first clear spot,
    /// looking level at the bounds centre; from the centre itself it looks
    /// down engine -Z (Unity forward).
    pub fn default_camera(&self) -> CameraSpec {
        let (lo, hi) = self.bounds();
        let eye = self.open_spot(CAMERA_HEIGHT, &CAMERA_OUTSIDE);
        let centre = DVec3::new((lo.x + hi.x) / 2.0, eye.y, (lo.z + hi.z) / 2.0);
        let toward = centre - eye;
        let target = if toward.length() > 1e-9 * (hi - lo).length().max(1.0) {
            centre
        } else {
            eye + DVec3::NEG_Z
        };
        CameraSpec {
            eye,
            target,
            fov_deg: DEFAULT_FOV_DEG,
            up: DVec3::Y,
        }
    }

    /// The first free spot: clear of every triangle by [`CLEARANCE`] of the
    /// bounds diagonal and enclosed by no mesh. Tried in order: the
    /// [`SPOTS`] at `height`, then at [`OTHER_HEIGHTS`], then one diagonal
    /// out from the bounds centre along each of `outside` (always free,
    /// being outside the bounds). A level without extent gets the first
    /// spot.
    fn open_spot(&self, height: f64, outside: &[DVec3]) -> DVec3 {
        let (lo, hi) = self.bounds();
        let size = hi - lo;
        let diagonal = size.length();
        let need = CLEARANCE * diagonal;
        let first = lo + size * DVec3::new(SPOTS[0].0, height, SPOTS[0].1);
        let heights =
            std::iter::once(height).chain(OTHER_HEIGHTS.into_iter().filter(|&h| h != height));
        let inside = heights.flat_map(|h| SPOTS.map(|(fx, fz)| lo + size * DVec3::new(fx, h, fz)));
        let centre = lo + size * 0.5;
        let beyond = outside.iter().map(|&d| centre + d * diagonal);
        inside
            .chain(beyond)
            .find(|&p| self.clearance(p) >= need && !self.enclosed(p))
            .unwrap_or(first)
    }

    /// Whether some instance's mesh encloses `p`. Only instances whose
    /// world box holds `p` can, which spares the rays for most of them.
    fn enclosed(&self, p: DVec3) -> bool {
        (0..self.instances.len()).any(|i| {
            let inst = &self.instances[i];
            let (lo, hi) = world_box(&self.meshes[inst.mesh], inst.world_from_object);
            p.cmpge(lo).all() && p.cmple(hi).all() && encloses(self.instance_triangles(i), p)
        })
    }

    fn world_triangles(&self) -> impl Iterator<Item = [DVec3; 3]> + '_ {
        (0..self.instances.len()).flat_map(move |i| self.instance_triangles(i))
    }

    /// Instance `i`'s triangles in world space.
    fn instance_triangles(&self, i: usize) -> impl Iterator<Item = [DVec3; 3]> + Clone + '_ {
        let inst = &self.instances[i];
        let mesh = &self.meshes[inst.mesh];
        let x = inst.world_from_object;
        mesh.triangles
            .iter()
            .map(move |t| t.map(|i| x.transform_point3(mesh.positions[i as usize].as_dvec3())))
    }
}
