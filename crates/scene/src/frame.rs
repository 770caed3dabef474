//! Which coordinates a level speaks. The engine is right-handed, +Y up. A
//! text level speaks Unity's frame (left-handed, +Y up: the engine's with
//! Z negated, see [`crate::unity`]); a glTF level speaks glTF's, which is
//! the engine's own. Every interface that shows or takes a point of a
//! level (`--eye`, `--target`, `ray`, `walk`, the play pose, a script's
//! `set`, the JSON they print) converts through the level's frame, so a
//! glTF level is addressed in the coordinates its file and Blender show.

use glam::{DMat3, DVec3};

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

    /// A placement given in this frame (position, Euler degrees applied Z,
    /// then X, then Y about this frame's axes, scale) as the Unity
    /// placement an instance stores.
    pub fn to_unity_placement(self, placement: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
        let [position, rotation_deg, scale] = placement;
        match self {
            LevelFrame::Unity => placement,
            LevelFrame::Gltf => {
                let p = unity::to_level(DVec3::from_array(position)).to_array();
                [p, self.to_unity_euler(rotation_deg), scale]
            }
        }
    }

    /// Euler degrees given in this frame (Z, then X, then Y about this
    /// frame's axes: a placement's rotation, a link's `rx,ry,rz` mapping)
    /// as the text format's Unity angles of the same rotation.
    pub fn to_unity_euler(self, deg: [f64; 3]) -> [f64; 3] {
        match self {
            LevelFrame::Unity => deg,
            LevelFrame::Gltf => mirrored_euler(deg),
        }
    }

    /// The inverse of [`LevelFrame::to_unity_euler`].
    pub fn from_unity_euler(self, deg: [f64; 3]) -> [f64; 3] {
        // Mirroring is its own inverse.
        self.to_unity_euler(deg)
    }
}

/// The Euler angles of `F·R·F` for the rotation `R` of `deg`: the same
/// turn seen in the other frame.
fn mirrored_euler(deg: [f64; 3]) -> [f64; 3] {
    let f = DMat3::from_diagonal(DVec3::new(1.0, 1.0, -1.0));
    unity::unity_euler_deg(f * unity::unity_rotation(deg) * f)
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

    #[test]
    fn a_gltf_placement_places_in_gltf_axes() {
        let placement = [[1.0, 2.0, 3.0], [0.0, 90.0, 0.0], [2.0, 1.0, 1.0]];
        let [p, r, s] = LevelFrame::Gltf.to_unity_placement(placement);
        let x = unity::world_from_object(p, r, s);
        assert_eq!(x.translation, DVec3::new(1.0, 2.0, 3.0));
        // A quarter turn about glTF's +Y takes +X to −Z; scale 2 first.
        let image = x.transform_vector3(DVec3::X);
        assert!(
            (image - DVec3::new(0.0, 0.0, -2.0)).length() < 1e-12,
            "{image:?}"
        );
        assert_eq!(LevelFrame::Unity.to_unity_placement(placement), placement);
    }

    #[test]
    fn euler_angles_map_to_the_same_rotation_both_ways() {
        let g = [10.0, 120.0, -35.0];
        let u = LevelFrame::Gltf.to_unity_euler(g);
        // The text format's rotation of u, in the engine, is g's rotation
        // taken in the engine (glTF) frame directly.
        let engine = unity::rotation(u);
        assert!((engine - unity::unity_rotation(g)).abs_diff_eq(DMat3::ZERO, 1e-12));
        let back = LevelFrame::Gltf.from_unity_euler(u);
        assert!(
            back.iter().zip(g).all(|(a, b)| (a - b).abs() < 1e-9),
            "{back:?}"
        );
    }
}
