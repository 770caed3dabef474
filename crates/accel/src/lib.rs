//! Acceleration data: a bottom-level BVH per distinct mesh and a top-level
//! BVH over the instances (the seed's DXR BLAS/TLAS split), built with obvhs
//! and flattened into the [`layout`] arrays that both tracers read.

mod blas;
mod flat;
pub mod layout;
mod tlas;
mod transform;

pub use blas::{BuildQuality, MeshBvh};
pub use flat::{BuildTimes, FlatScene, SceneAccel};
pub use transform::{affine_to_rows, rows_to_affine};
