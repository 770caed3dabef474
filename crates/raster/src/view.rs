//! The raster camera: the tracer's pinhole (`trace::camera::primary_ray`,
//! the convention on [`accel::layout::Frame`]) as a projection, so pixel
//! (x, y)'s centre rasterises exactly the point the tracer's ray through it
//! hits. A portal's virtual camera is the parent's composed with the link's
//! inverse, optionally with an oblique near plane (Lengyel 2005) at the exit
//! portal's plane.

use accel::layout::Frame;
use glam::{DAffine3, DMat4, DVec3, DVec4, Vec4Swizzles};

/// A camera: `view_from_world` maps a world point to `(a, b, s, 1)` where
/// the tracer's ray `forward + a/s · right + b/s · up` passes through it, so
/// `a/s` and `b/s` are the pixel's `u` and `v`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub view_from_world: DMat4,
    pub eye: DVec3,
}

impl Camera {
    /// The frame's primary camera.
    pub fn from_frame(frame: &Frame) -> Camera {
        let eye = DVec3::from(frame.eye.map(f64::from));
        let row = |axis: [f32; 3]| {
            let a = DVec3::from(axis.map(f64::from));
            let scaled = a / a.length_squared();
            scaled.extend(-scaled.dot(eye))
        };
        let rows = [
            row(frame.right),
            row(frame.up),
            row(frame.forward),
            DVec4::W,
        ];
        Camera {
            view_from_world: DMat4::from_cols_array_2d(&rows.map(|r| r.to_array())).transpose(),
            eye,
        }
    }

    /// The camera that sees, through a portal whose link maps entry to exit
    /// by `exit_from_entry`, what the tracer's continued rays see.
    pub fn through(&self, exit_from_entry: &DAffine3) -> Camera {
        Camera {
            view_from_world: self.view_from_world * DMat4::from(exit_from_entry.inverse()),
            eye: exit_from_entry.transform_point3(self.eye),
        }
    }
}

/// The clip matrix of `camera`. Depth is reversed (near 1, far 0): with
/// `plane` None it is `near / s` (an infinite far plane); with a world
/// plane `(n, d)` whose visible side is `n · p + d >= 0` and which leaves
/// the eye on the other side, the near plane is that plane (Lengyel's
/// oblique near plane: depth `1 - k · plane / s`, `k` small enough that no
/// visible point goes past the far plane, and still decreasing along every
/// ray).
pub fn clip_from_world(camera: &Camera, near: f64, plane: Option<DVec4>) -> DMat4 {
    let z_row = match plane {
        None => DVec4::new(0.0, 0.0, 0.0, near),
        Some(world_plane) => {
            let c = camera.view_from_world.inverse().transpose() * world_plane;
            let k = 1.0 / (c.x.abs() + c.y.abs() + c.z.abs()).max(f64::MIN_POSITIVE);
            DVec4::Z - c * k
        }
    };
    let projection = DMat4::from_cols_array_2d(&[
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        z_row.to_array(),
        [0.0, 0.0, 1.0, 0.0],
    ])
    .transpose();
    projection * camera.view_from_world
}

/// `plane` oriented so that `eye` lies on its negative side; `None` where
/// the eye is (almost) on it, as no oblique plane can then clip.
pub fn facing_away(plane: DVec4, eye: DVec3, scale: f64) -> Option<DVec4> {
    let side = plane.xyz().dot(eye) + plane.w;
    if side.abs() <= 1e-9 * scale.max(1.0) {
        return None;
    }
    Some(if side > 0.0 { -plane } else { plane })
}

/// A screen rectangle in normalised device coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    pub min: [f64; 2],
    pub max: [f64; 2],
}

impl Rect {
    pub const FULL: Rect = Rect {
        min: [-1.0, -1.0],
        max: [1.0, 1.0],
    };

    fn intersect(&self, o: &Rect) -> Option<Rect> {
        let r = Rect {
            min: [self.min[0].max(o.min[0]), self.min[1].max(o.min[1])],
            max: [self.max[0].min(o.max[0]), self.max[1].min(o.max[1])],
        };
        (r.min[0] < r.max[0] && r.min[1] < r.max[1]).then_some(r)
    }

    /// The pixels `(x, y, width, height)` the rectangle touches, a pixel of
    /// margin on each side, within a `width`×`height` target.
    pub fn scissor(&self, width: u32, height: u32) -> (u32, u32, u32, u32) {
        let (w, h) = (width as f64, height as f64);
        let px = |n: f64| ((n + 1.0) * 0.5 * w).clamp(0.0, w);
        let py = |n: f64| ((1.0 - n) * 0.5 * h).clamp(0.0, h);
        let x0 = (px(self.min[0]).floor() - 1.0).max(0.0) as u32;
        let x1 = (px(self.max[0]).ceil() + 1.0).min(w) as u32;
        let y0 = (py(self.max[1]).floor() - 1.0).max(0.0) as u32;
        let y1 = (py(self.min[1]).ceil() + 1.0).min(h) as u32;
        (x0, y0, x1.saturating_sub(x0), y1.saturating_sub(y0))
    }
}

/// Where the box `[min, max]` can appear inside `within` on a view with
/// clip matrix `clip` and clip plane `plane`: `None` when it lies wholly
/// outside one side of the frustum, behind the camera, behind the plane or
/// outside `within` (conservative: a box straddling the eye's plane keeps
/// all of `within`).
pub fn screen_rect(
    clip: &DMat4,
    plane: Option<DVec4>,
    min: DVec3,
    max: DVec3,
    within: &Rect,
) -> Option<Rect> {
    let corners: Vec<DVec3> = (0..8)
        .map(|i| {
            DVec3::new(
                if i & 1 == 0 { min.x } else { max.x },
                if i & 2 == 0 { min.y } else { max.y },
                if i & 4 == 0 { min.z } else { max.z },
            )
        })
        .collect();
    if let Some(p) = plane
        && corners.iter().all(|c| p.xyz().dot(*c) + p.w < 0.0)
    {
        return None;
    }
    let clipped: Vec<DVec4> = corners.iter().map(|c| *clip * c.extend(1.0)).collect();
    let outside = |f: &dyn Fn(&DVec4) -> bool| clipped.iter().all(f);
    if outside(&|c| c.w <= 0.0)
        || outside(&|c| c.x > c.w)
        || outside(&|c| c.x < -c.w)
        || outside(&|c| c.y > c.w)
        || outside(&|c| c.y < -c.w)
    {
        return None;
    }
    if clipped.iter().any(|c| c.w <= 0.0) {
        return Some(*within);
    }
    let ndc: Vec<[f64; 2]> = clipped.iter().map(|c| [c.x / c.w, c.y / c.w]).collect();
    let fold =
        |f: fn(f64, f64) -> f64, k: usize, start: f64| ndc.iter().map(|p| p[k]).fold(start, f);
    let rect = Rect {
        min: [
            fold(f64::min, 0, f64::INFINITY),
            fold(f64::min, 1, f64::INFINITY),
        ],
        max: [
            fold(f64::max, 0, f64::NEG_INFINITY),
            fold(f64::max, 1, f64::NEG_INFINITY),
        ],
    };
    rect.intersect(within)
}
