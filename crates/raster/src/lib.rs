//! raygate's raster renderers: the level the tracers trace, drawn with wgpu
//! render pipelines from the same flattened arrays ([`accel::FlatScene`])
//! and shaded by the kernel's own WGSL shading functions, with portals drawn
//! the two ways games draw them:
//!
//! - [`Method::Texture`]: the seed's Unity method (and Narbacular Drop's):
//!   every visible portal's view through its link is rendered first into an
//!   offscreen texture, deepest first, and the portal samples it in screen
//!   space.
//! - [`Method::Stencil`]: Valve's Portal: a portal marks its pixels in the
//!   stencil, its view is drawn where the stencil matches (depth cleared
//!   there first), recursion by incrementing the stencil.
//!
//! Both go `max_hops` portals deep and show the terminal colour past that;
//! an oblique near plane at the exit portal's plane (Lengyel) keeps what
//! stands behind a flat exit portal out of its view, and
//! [`RasterOptions::oblique`] turns it off (the seed's "banana juice").
//!
//! - [`meshes`]: what is drawn, read off the flat arrays.
//! - [`view`]: the tracer's camera as a projection; virtual cameras.
//! - [`plan`]: the tree of views a frame draws.
//! - [`shader`], `pipelines`, `renderer`, `texture`, `stencil`: the GPU side;
//!   `pass` is what the renderer lends its methods' encoders.
//!
//! [`HybridRenderer`] (`hybrid`) rasterises only the camera view's first
//! hits and has the kernel trace everything after them.
// In a browser nothing may block, so the offscreen renders (submit, wait,
// read back) are native only; the browser draws to a window and reads
// back nothing, which leaves their helpers unused there.
#![cfg_attr(target_arch = "wasm32", allow(dead_code, unused_imports))]

mod device;
mod hybrid;
mod layouts;
pub mod meshes;
mod pass;
mod pipelines;
pub mod plan;
mod proxy;
mod readback;
mod renderer;
mod scene;
pub mod shader;
mod stencil;
mod targets;
mod texture;
mod timing;
pub mod view;
mod view_buffer;

pub use device::RasterDevice;
#[cfg(not(target_arch = "wasm32"))]
pub use device::open_device;
pub use hybrid::{HybridOutput, HybridRenderer, VisibilityPass};
pub use pipelines::{COLOUR_FORMAT, DEPTH_FORMAT, DEPTH_STENCIL_FORMAT, OUTPUT_FORMAT};
pub use renderer::{MAX_STENCIL_HOPS, RasterOutput, RasterRenderer, RasterStats, SAMPLE_COUNTS};
pub use targets::MAX_TARGET_BYTES;
pub use view_buffer::VIEW_BYTES;

/// The share of pixels a raster image may have more than
/// `trace::diff::PARITY_THRESHOLD` off the traced image of the same frame
/// (flat portals, one sample per pixel): silhouette and shared-edge pixels,
/// where rasterisation's coverage rule and the tracer's edge-tolerant hit
/// test pick different triangles.
pub const PARITY_FRACTION: f64 = 0.01;

/// How portals are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    Texture,
    Stencil,
}

/// Which renderer draws a frame: the ray tracer, a raster method or the
/// hybrid (rasterised first hits, traced beyond). The binary's
/// `--renderer` flag and the window's switch name these.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RendererKind {
    #[default]
    RayTraced,
    Raster(Method),
    Hybrid,
}

impl RendererKind {
    pub const ALL: [RendererKind; 4] = [
        RendererKind::RayTraced,
        RendererKind::Raster(Method::Texture),
        RendererKind::Raster(Method::Stencil),
        RendererKind::Hybrid,
    ];

    /// The name `--renderer` takes and the HUD shows.
    pub fn name(self) -> &'static str {
        match self {
            RendererKind::RayTraced => "rt",
            RendererKind::Raster(Method::Texture) => "raster-texture",
            RendererKind::Raster(Method::Stencil) => "raster-stencil",
            RendererKind::Hybrid => "hybrid",
        }
    }

    pub fn from_name(name: &str) -> Option<RendererKind> {
        RendererKind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// [`RendererKind::from_name`], or an error naming every renderer.
    pub fn parse(name: &str) -> Result<RendererKind, String> {
        RendererKind::from_name(name).ok_or_else(|| {
            let names: Vec<&str> = RendererKind::ALL.iter().map(|k| k.name()).collect();
            format!("expected one of {}, found {name:?}", names.join(", "))
        })
    }

    /// The next renderer in [`RendererKind::ALL`] (a window's switch key).
    pub fn next(self) -> RendererKind {
        let i = RendererKind::ALL
            .iter()
            .position(|k| *k == self)
            .unwrap_or(0);
        RendererKind::ALL[(i + 1) % RendererKind::ALL.len()]
    }
}

/// What a raster frame does besides the frame's own settings (`max_hops`,
/// fog, terminal colour come from the [`accel::layout::Frame`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RasterOptions {
    pub method: Method,
    /// The oblique near plane at flat exit portals; off shows what stands
    /// behind the exit portal (the seed's "banana juice").
    pub oblique: bool,
    /// Samples per pixel: 1, or 4 for MSAA (the tracer's `--samples 4`
    /// takes four too, at its own sample positions).
    pub samples: u32,
}

impl RasterOptions {
    pub fn new(method: Method) -> RasterOptions {
        RasterOptions {
            method,
            oblique: true,
            samples: 1,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum RasterError {
    #[error(
        "the raster portal views of this frame number more than {max} at --max-hops {max_hops}; \
         each costs a pass of the scene: lower --max-hops or use --renderer rt"
    )]
    TooManyViews { max: usize, max_hops: u32 },
    #[error(
        "the raster render targets of this {width}x{height} frame ({views} portal views) need {mib} MiB: \
         expected at most {max_mib} MiB; lower --max-hops or the size, or use --renderer rt"
    )]
    TargetMemory {
        width: u32,
        height: u32,
        views: usize,
        mib: u64,
        max_mib: u64,
    },
    #[error(
        "--renderer raster-stencil counts portal levels in an 8-bit stencil, so it goes at most {max} portals deep \
         (--max-hops {asked}): lower --max-hops or use --renderer raster-texture"
    )]
    TooDeep { asked: u32, max: u32 },
    #[error(
        "--renderer raster-stencil needs a float depth-stencil buffer (the adapter feature DEPTH32FLOAT_STENCIL8), \
         which {adapter} lacks: use --renderer raster-texture or rt"
    )]
    NoFloatStencil { adapter: String },
    #[error(
        "the raster renderers draw 1 or 4 samples per pixel (MSAA), not {asked}: use --samples 1 or 4, or --renderer rt"
    )]
    Samples { asked: u32 },
    #[error(
        "--renderer hybrid rasterises one first hit per pixel, at its centre, so it takes \
         --samples 1, not {asked}: use --samples 1 or --renderer rt"
    )]
    HybridSamples { asked: u32 },
    #[error("the raster renderer's GPU work failed while {during}: {message}")]
    Wgpu {
        during: &'static str,
        message: String,
    },
    #[error(transparent)]
    Gpu(#[from] gpu::GpuError),
}
