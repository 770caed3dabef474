//! What the loader gathers from a glTF document before writing it as
//! level text: the scene's keys, its lights and camera, and each node that
//! places a mesh.

use glam::DAffine3;

use super::extras::NodeExtras;
use super::lights::{Camera, Light};
use crate::mesh::Mesh;

/// A node that places a mesh.
pub(super) struct Placed {
    pub(super) world: DAffine3,
    pub(super) slot: usize,
    /// The `albedo=` attribute of the node's material, if it sets one.
    pub(super) albedo: Option<String>,
    pub(super) name: Option<String>,
    /// `nodes[3] "Door"`: how errors and warnings name it.
    pub(super) who: String,
    pub(super) extras: NodeExtras,
}

/// Everything the level text is written from.
#[derive(Default)]
pub(super) struct Gathered {
    pub(super) name: Option<String>,
    pub(super) scene_path: String,
    pub(super) keys: Vec<(String, String)>,
    pub(super) placed: Vec<Placed>,
    /// Distinct meshes in order of first use, with their glTF names.
    pub(super) meshes: Vec<Option<Mesh>>,
    pub(super) mesh_names: Vec<String>,
    pub(super) lights: Vec<Light>,
    pub(super) camera: Option<Camera>,
}
