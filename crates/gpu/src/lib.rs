//! raygate's GPU path: the flattened scene ([`accel::FlatScene`]) uploaded
//! once into textures and storage buffers, traced per pixel by the WGSL kernel in
//! `wgsl/` (one compute invocation per pixel), read back as an image or left
//! in a storage texture for the window to present.
//!
//! - [`shader`]: the composed kernel source and its naga validation.
//! - [`adapter`]: which tracer an adapter calls for, by enumeration only.
//! - [`context`]: adapter choice (`--backend`, `WGPU_BACKEND`) and device
//!   creation, among the adapters [`requirements`] accepts; `report`:
//!   `raygate info`'s adapter report.
//! - [`bindings`]: the one table of the kernel's bindings.
//! - [`texels`]: scene arrays as textures of their own bytes.
//! - [`probes`]: platform probes that cannot serve kept off stderr.
//! - [`readback`]: the map/poll/unpad readback every renderer shares.
//! - [`renderer`]: buffers, pipeline, dispatch, readback and timing.

pub mod adapter;

pub mod bindings;
pub mod context;
mod error;
mod oneshot;
pub mod plain;
pub mod probes;
pub mod readback;
pub mod renderer;
#[cfg(not(target_arch = "wasm32"))]
mod report;
pub mod requirements;
pub mod scope;
pub mod shader;
pub mod texels;

pub use context::{GpuContext, requested_backends};
pub use error::{GpuError, NO_ADAPTER_HELP};
pub use renderer::{
    KernelOptions, OUTPUT_FORMAT, PassRange, PassTiming, RenderOutput, Renderer, StatsSnapshot,
};
#[cfg(not(target_arch = "wasm32"))]
pub use report::describe_adapters;

/// Re-exported so callers (the window) use the same wgpu as this crate.
pub use wgpu;
