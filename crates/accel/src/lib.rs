//! Acceleration data: a bottom-level BVH per distinct mesh and a top-level
//! BVH over the instances (the seed's DXR BLAS/TLAS split), built top-down
//! with a binned SAH whose depth is bounded (`build`), and flattened into
//! the [`layout`] arrays that both tracers read.

mod blas;
mod bounds;
mod build;
mod dirty;
mod flat;
mod graft;
pub mod layout;
mod light_paths;
mod sah;
mod tlas;
mod tlas_edit;
mod transform;

pub use blas::{BuildQuality, MAX_MESH_DEPTH, MeshBvh};
pub use dirty::Dirty;
pub use flat::{
    BuildTimes, FlatScene, MERGE_MAX_MESH_TRIANGLES, MERGE_MAX_TRIANGLES, Merge, SceneAccel,
};
pub use light_paths::{LightLinks, LightPaths};
pub use transform::{affine_to_rows, rows_to_affine};
