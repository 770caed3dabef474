//! raygate in the browser: the same world, tracers and renderers as the
//! native window, compiled for `wasm32-unknown-unknown` and drawn on a
//! canvas through WebGPU.

pub mod files;
