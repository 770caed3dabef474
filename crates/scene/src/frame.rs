//! Which coordinates a level speaks. The engine is right-handed, +Y up. A
//! text level speaks Unity's frame (left-handed, +Y up: the engine's with
//! Z negated, see [`crate::unity`]); a glTF level speaks glTF's, which is
//! the engine's own. Every interface that shows or takes a point of a
//! level (`--eye`, `--target`, `ray`, `walk`, the play pose, a script's
//! `set`, the JSON they print) converts through the level's frame, so a
//! glTF level is addressed in the coordinates its file and Blender show.

use glam::DVec3;

use crate::unity;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LevelFrame {
    /// The text format's: Unity's left-handed frame.
    #[default]
    Unity,
    /// glTF's: right-handed, +Y up, metres (the engine's).
    Gltf,
}

impl LevelFrame {
    /// A point in level coordinates, in engine coordinates.
    pub fn point(self, p: [f64; 3]) -> DVec3 {
        match self {
            LevelFrame::Unity => unity::point(p),
            LevelFrame::Gltf => DVec3::from_array(p),
        }
    }

    /// A direction in level coordinates, in engine coordinates.
    pub fn direction(self, d: [f64; 3]) -> DVec3 {
        match self {
            LevelFrame::Unity => unity::direction(d),
            LevelFrame::Gltf => DVec3::from_array(d),
        }
    }

    /// An engine point or direction in level coordinates (each frame's
    /// map is its own inverse).
    pub fn to_level(self, v: DVec3) -> DVec3 {
        match self {
            LevelFrame::Unity => unity::to_level(v),
            LevelFrame::Gltf => v,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unity_negates_z_and_gltf_is_the_engine_frame() {
        let p = [1.0, 2.0, 3.0];
        assert_eq!(LevelFrame::Unity.point(p), DVec3::new(1.0, 2.0, -3.0));
        assert_eq!(LevelFrame::Unity.direction(p), DVec3::new(1.0, 2.0, -3.0));
        assert_eq!(LevelFrame::Gltf.point(p), DVec3::new(1.0, 2.0, 3.0));
        assert_eq!(LevelFrame::Gltf.direction(p), DVec3::new(1.0, 2.0, 3.0));
        for frame in [LevelFrame::Unity, LevelFrame::Gltf] {
            assert_eq!(frame.to_level(frame.point(p)), DVec3::from_array(p));
        }
    }
}
