//! A traveller's pose as `walk` and the window's `pose` command print it.

use glam::DVec3;
use serde_json::{Value, json};

/// A traveller's pose in level coordinates, as `walk` and `play`'s `pose` print it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LevelPose {
    pub eye: DVec3,
    pub forward: DVec3,
    pub up: DVec3,
    pub scale: f64,
    /// Portals crossed by the last step.
    pub crossed: u32,
}

/// The `walk` JSON: `{"eye","forward","up","scale","crossed"}`.
pub fn pose_json(pose: &LevelPose) -> Value {
    json!({
        "eye": vector_json(pose.eye),
        "forward": vector_json(pose.forward),
        "up": vector_json(pose.up),
        "scale": pose.scale,
        "crossed": pose.crossed,
    })
}

/// `v` as a JSON array; a negative zero is written as 0 (adding +0 turns
/// -0 into +0 and changes nothing else).
pub fn vector_json(v: DVec3) -> Value {
    let v = v + DVec3::ZERO;
    json!([v.x, v.y, v.z])
}
