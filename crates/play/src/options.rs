//! What `raygate play` is asked to do: the options the command line (and
//! the tests) hand the window.

use std::path::PathBuf;

use super::script;

/// How many pixels `play` traces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Resolution {
    /// This fraction of each side (`--scale`; 1 for scripts and screenshots).
    Fixed(f64),
    /// As much as holds this frame time, ms (`--target-ms`).
    Dynamic(f64),
}

/// What `raygate play` was asked to do.
#[derive(Clone, Debug)]
pub struct PlayOptions {
    pub level: PathBuf,
    pub width: u32,
    pub height: u32,
    /// Exit after this many presented frames.
    pub frames: Option<u32>,
    /// Save the last presented frame here (PNG).
    pub screenshot: Option<PathBuf>,
    /// `vulkan`, `gl`, `metal` or `dx12`; else `WGPU_BACKEND`, else any.
    pub backend: Option<String>,
    pub max_hops: u32,
    /// Commands replayed one per frame instead of keyboard and mouse.
    pub script: Option<script::Script>,
    pub resolution: Resolution,
    /// The renderer the window starts with (R switches).
    pub renderer: raster::RendererKind,
    /// Samples a pixel the still ray-traced image refines to.
    pub max_samples: u32,
    /// `--cpu`, `--gpu`: the tracer, else the adapter's default.
    pub forced: (bool, bool),
    /// Whether the HUD shows from the start (F1 toggles it).
    pub hud: bool,
}
