//! What moving bodies (walkers, thrown balls) share: gravity, and the
//! scene they travel through, read as the level and its acceleration data
//! rather than as the whole [`crate::World`], so that motion sits below
//! the world that composes it.

use accel::layout::Frame;
use accel::{FlatScene, SceneAccel};
use glam::DVec3;
use scene::Level;
use trace::RenderSettings;

use crate::Camera;

/// Gravity for walking bodies and balls, level units per second squared
/// along level −Y (levels are in metres, as Unity's are).
pub const GRAVITY: f64 = 9.81;

/// The level and its acceleration data as a moving body sees them: what
/// it travels through and the tracer tolerances it travels with.
#[derive(Clone, Copy, Debug)]
pub struct Surroundings<'a> {
    pub level: &'a Level,
    pub accel: &'a SceneAccel,
}

impl Surroundings<'_> {
    /// The arrays travel and rays read.
    pub fn flat(&self) -> &FlatScene {
        &self.accel.flat
    }

    /// The world point stored as (0, 0, 0) in the flat arrays.
    pub fn origin(&self) -> DVec3 {
        self.accel.origin()
    }

    /// The frame for `camera` whose only use is the tracer's tolerances
    /// (`t_min_*`, `edge_tolerance`) and `max_hops`.
    pub fn frame(&self, camera: &Camera, max_hops: u32) -> Frame {
        let settings = RenderSettings {
            max_hops,
            ..RenderSettings::default()
        };
        crate::frame(self.level, camera, &settings, self.origin())
    }

    /// [`Surroundings::frame`] for a camera at the origin, for queries and
    /// travel that have no camera of their own.
    pub fn tolerance_frame(&self, max_hops: u32) -> Frame {
        let camera = Camera {
            eye: self.origin(),
            forward: DVec3::NEG_Z,
            up: DVec3::Y,
            fov_deg: scene::level::DEFAULT_FOV_DEG,
        };
        self.frame(&camera, max_hops)
    }
}
