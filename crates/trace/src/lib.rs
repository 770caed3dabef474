//! The CPU reference tracer. It reads exactly the [`accel::FlatScene`] arrays
//! the GPU uploads and implements the WGSL kernel's semantics formula for
//! formula, so it is the oracle
//! the GPU is tested against and the engine's ray-query API: [`query`] (where
//! a ray goes) and [`travel`] (where a body moved by one step ends up) follow
//! the tracer's own hop loop, [`portal::follow`].
//!
//! Where each module's WGSL twin lives: [`camera`] ↔ `camera.wgsl`,
//! [`intersect`] ↔ `intersect.wgsl`, [`traverse`] and [`packet`] ↔
//! `traverse.wgsl` (packets, and the render's use of them in `coherent`,
//! have none: the kernel traces one ray per invocation), [`shade`] and
//! [`rim`] ↔ `shade.wgsl`, [`light`], [`sample`] and [`bounce`] ↔
//! `light.wgsl`, [`portal`] (the hop loop) and [`path`] (the shading along
//! it) ↔ `portal.wgsl` and `hop.wgsl`, [`render`] ↔ `main.wgsl`. [`query`],
//! [`travel`], [`diff`] and [`limits`] are the host's alone.
//!
//! Layering, lowest first: [`sample`], [`bounce`] and [`shade`] are pure
//! helpers over a sample and a hit; [`portal`] walks the hops over them;
//! [`light`] traces shadow rays through that loop; [`path`] shades a
//! path with both; `coherent` traces ahead what [`path`] will ask for,
//! and [`render`] drives the two.

pub mod bounce;
pub mod camera;
mod coherent;
pub mod diff;
pub mod intersect;
pub mod light;
pub mod limits;
pub mod packet;
pub mod path;
pub mod portal;
pub mod query;
pub mod render;
pub mod rim;
pub mod sample;
pub mod shade;
pub mod travel;
pub mod traverse;
mod vec;

pub use camera::{RenderSettings, primary_ray};
pub use light::{LightPaths, SampleId};
pub use path::{trace_path, trace_sample};
pub use portal::PathStats;
pub use render::{RenderStats, render};
pub use traverse::{Hit, NO_INSTANCE, Ray, closest_hit};
