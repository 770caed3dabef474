//! Where the light and camera go when a level file does not say.
//!
//! Both are chosen from the level's world bounds so that moving a whole
//! level moves them with it. Spots are tried in a fixed order and the first
//! one clear of every triangle by [`CLEARANCE`] of the bounds diagonal wins
//! (the bounds centre is not enough: in scene0 it lies on the divider's end
//! cap). `levels/README.md` states the rule.

use glam::{DVec3, Vec3};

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
/// Required distance to geometry, as a fraction of the bounds diagonal.
pub const CLEARANCE: f64 = 0.02;
pub const DEFAULT_FOV_DEG: f64 = 60.0;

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

    /// White light at [`LIGHT_HEIGHT`] of the bounds, at the first clear spot.
    pub fn default_light(&self) -> PointLight {
        PointLight {
            position: self.open_spot(LIGHT_HEIGHT),
            colour: Vec3::ONE,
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
        let eye = self.open_spot(CAMERA_HEIGHT);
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
        }
    }

    /// First spot at `height` clear by [`CLEARANCE`]; failing that, the
    /// clearest one (the earliest on ties).
    fn open_spot(&self, height: f64) -> DVec3 {
        let (lo, hi) = self.bounds();
        let size = hi - lo;
        let need = CLEARANCE * size.length();
        let mut best = (f64::NEG_INFINITY, lo + size * 0.5);
        for (fx, fz) in SPOTS {
            let p = lo + size * DVec3::new(fx, height, fz);
            let clear = self.clearance(p);
            if clear >= need {
                return p;
            }
            if clear > best.0 {
                best = (clear, p);
            }
        }
        best.1
    }

    fn world_triangles(&self) -> impl Iterator<Item = [DVec3; 3]> + '_ {
        self.instances.iter().flat_map(move |inst| {
            let mesh = &self.meshes[inst.mesh];
            let x = inst.world_from_object;
            mesh.triangles
                .iter()
                .map(move |t| t.map(|i| x.transform_point3(mesh.positions[i as usize].as_dvec3())))
        })
    }
}

/// Closest point to `p` on triangle `abc` (Ericson, Real-Time Collision
/// Detection, 5.1.5).
fn closest_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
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
}
