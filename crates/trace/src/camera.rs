//! Pinhole camera and the per-frame parameters (`accel::layout::Frame`).

use accel::layout::{Frame, Light, MAX_LIGHTS, MAX_SAMPLES_PER_PIXEL};
use glam::{DVec3, Vec3};
use scene::{CameraSpec, Level};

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

    pub fn from_spec(spec: &CameraSpec) -> Camera {
        Camera::look_at(spec.eye, spec.target, spec.fov_deg)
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

/// Image size and the accuracy knobs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    pub max_hops: u32,
    /// Samples per pixel (stratified, see [`sample_offset`]), 1 to
    /// [`MAX_SAMPLES_PER_PIXEL`].
    pub samples_per_pixel: u32,
    pub t_min_relative: f32,
    pub t_min_absolute: f32,
    pub edge_tolerance: f32,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            width: 1280,
            height: 720,
            max_hops: 16,
            samples_per_pixel: 1,
            // ~80 ulps of the exit point's largest coordinate.
            t_min_relative: 1e-5,
            t_min_absolute: 0.0,
            edge_tolerance: 1e-5,
        }
    }
}

/// The frame both tracers render. World coordinates are taken relative to
/// `origin` (the flat scene's origin), in f64, before rounding to f32.
/// The sample count is clamped into 1..=[`MAX_SAMPLES_PER_PIXEL`] and the
/// hop limit to [`crate::limits::MAX_HOPS`], so both tracers get the same
/// bounded frame; callers that take them from a user reject values outside
/// those ranges first.
pub fn frame(level: &Level, camera: &Camera, settings: &RenderSettings, origin: DVec3) -> Frame {
    let f32x3 = |v: DVec3| v.as_vec3().to_array();
    let (right, up) = camera.basis();
    let half_height = (camera.fov_deg.to_radians() * 0.5).tan();
    let aspect = settings.width as f64 / settings.height.max(1) as f64;
    let mut lights = [Light::default(); MAX_LIGHTS];
    for (dst, src) in lights.iter_mut().zip(&level.lights) {
        dst.position = f32x3(src.position - origin);
        dst.colour = src.colour.to_array();
    }
    Frame {
        eye: f32x3(camera.eye - origin),
        max_hops: crate::limits::bounded_hops(settings.max_hops),
        forward: f32x3(camera.forward),
        width: settings.width,
        right: f32x3(right * half_height * aspect),
        height: settings.height,
        up: f32x3(up * half_height),
        light_count: level.lights.len().min(MAX_LIGHTS) as u32,
        fog_colour: level.fog.colour.to_array(),
        fog_per_hop: level.fog.per_hop,
        terminal_colour: level.terminal.to_array(),
        ambient: level.ambient,
        t_min_relative: settings.t_min_relative,
        t_min_absolute: settings.t_min_absolute,
        samples_per_pixel: settings.samples_per_pixel.clamp(1, MAX_SAMPLES_PER_PIXEL),
        edge_tolerance: settings.edge_tolerance,
        lights,
    }
}

/// Where sample `k` of `n` lies inside its pixel, each coordinate in
/// [0, 1): the Hammersley set shifted by half a cell documented on
/// [`accel::layout::Frame`] (`sample_offset` in wgsl/camera.wgsl is its
/// twin, operation for operation). Both stay exact for `k < 2^24`.
pub fn sample_offset(k: u32, n: u32) -> (f32, f32) {
    let n = n as f32;
    let sx = (k as f32 + 0.5) / n;
    let radical_inverse = (k.reverse_bits() >> 8) as f32 * (1.0 / 16_777_216.0);
    let mut sy = radical_inverse + 0.5 / n;
    if sy >= 1.0 {
        sy -= 1.0;
    }
    (sx, sy)
}

/// The primary ray through sample `k` of pixel (x, y); see
/// [`accel::layout::Frame`] for the convention.
pub fn primary_ray(frame: &Frame, x: u32, y: u32, k: u32) -> crate::Ray {
    let (sx, sy) = sample_offset(k, frame.samples_per_pixel);
    let u = 2.0 * (x as f32 + sx) / frame.width as f32 - 1.0;
    let v = 1.0 - 2.0 * (y as f32 + sy) / frame.height as f32;
    let dir = Vec3::from(frame.forward) + Vec3::from(frame.right) * u + Vec3::from(frame.up) * v;
    crate::Ray {
        origin: Vec3::from(frame.eye),
        dir: dir.normalize(),
        t_min: 0.0,
        t_max: f32::MAX,
    }
}
