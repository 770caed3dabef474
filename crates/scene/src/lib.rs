//! Levels and meshes: everything raygate knows about a scene before it is
//! flattened for tracing, and the one way raygate touches files
//! ([`files`]: regular files only, atomic writes), which every crate above
//! reaches.
//!
//! Coordinates: the engine is right-handed, Y up, and a camera with no
//! rotation looks down -Z. Level files are Unity exports (left-handed, Y up);
//! [`unity`] converts them on load by negating Z, so a level looks as it did
//! in Unity, not mirrored. glTF levels ([`gltf`]) are in the engine frame
//! already; [`LevelFrame`] says which frame a level speaks.

pub mod camera;
pub mod files;
mod frame;
pub mod gltf;
pub mod level;
pub mod limits;
pub mod mesh;
mod text;
pub mod unity;

pub use frame::LevelFrame;
pub use level::{
    CameraSpec, Fog, Instance, Level, LevelError, LinkMapping, Placement, PointLight, PortalLink,
};
pub use mesh::{Mesh, MeshError};
