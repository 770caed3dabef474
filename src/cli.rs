//! Command-line interface.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::validate::{self, Vector};

#[derive(Parser, Debug)]
#[command(name = "raygate", version, about = "Real-time ray-traced portals")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render a level to a PNG (the GPU kernel on a GPU, the CPU tracer on a
    /// CPU adapter or none; `--cpu`/`--gpu` choose).
    Render(RenderArgs),
    /// Open a window on a level: WASD + mouse to move, Esc to quit.
    Play(PlayArgs),
    /// Print the path of one ray through portals and off mirrors as JSON
    /// (level coordinates).
    Ray(RayArgs),
    /// Move a body by one step through portals and print its pose as JSON.
    Walk(WalkArgs),
    /// Check a level (and a play script) for everything a render or a
    /// script run would refuse, without rendering or a GPU: exit 0 and a
    /// one-line summary when all is well, 1 with every problem otherwise.
    Check(CheckArgs),
    /// Convert a level between the text format and glTF (`.glb`, `.gltf`),
    /// either way; the extensions choose.
    Convert(ConvertArgs),
    /// List GPU adapters, the one raygate picks, its limits and features.
    Info {
        /// vulkan, gl, metal or dx12 (default: WGPU_BACKEND, else all).
        #[arg(long)]
        backend: Option<String>,
    },
}

/// `play --script`'s help: every command the parser takes.
fn script_help() -> String {
    format!(
        "Replay commands from FILE, one per frame, instead of the keyboard and mouse; exits at its end. Commands: {}",
        play::script::usages()
    )
}

/// The image and window size when no `--width`/`--height` is given.
pub const DEFAULT_SIZE: (u32, u32) = (1280, 720);

/// Camera and quality flags of `render` (`play` takes its size and hop
/// limit through the same parsers). Every value is checked as it is parsed
/// (`crate::validate`), as a level's are.
#[derive(Args, Debug, Clone)]
pub struct ViewArgs {
    /// Image width, pixels.
    #[arg(long, default_value_t = DEFAULT_SIZE.0, value_parser = validate::side, allow_negative_numbers = true)]
    pub width: u32,
    /// Image height, pixels.
    #[arg(long, default_value_t = DEFAULT_SIZE.1, value_parser = validate::side, allow_negative_numbers = true)]
    pub height: u32,
    /// Camera position in the level's own coordinates, e.g. `--eye=-3.5,0,2`.
    #[arg(long, allow_hyphen_values = true)]
    pub eye: Option<Vector>,
    /// Point to look at, level coordinates, e.g. `--target=-3.5,-1,8`.
    #[arg(long, allow_hyphen_values = true)]
    pub target: Option<Vector>,
    /// The image's up reference, level coordinates, e.g. `--up=0,1,0`
    /// (default: the level camera's, +Y unless `% Camera:` gives one);
    /// refused when parallel to the view.
    #[arg(long, allow_hyphen_values = true)]
    pub up: Option<Vector>,
    /// Vertical field of view in degrees, strictly between 0 and 180.
    #[arg(long, value_parser = validate::fov, allow_hyphen_values = true)]
    pub fov: Option<f64>,
    /// Portals a ray may pass through before it gets the terminal colour.
    #[arg(long, value_parser = validate::max_hops, allow_negative_numbers = true)]
    pub max_hops: Option<u32>,
    /// Samples per pixel (a stratified set).
    #[arg(long, value_parser = validate::samples, allow_negative_numbers = true)]
    pub samples: Option<u32>,
    /// Trace at this fraction of the size, then upscale (bilinear).
    #[arg(long, value_parser = validate::scale, allow_negative_numbers = true)]
    pub scale: Option<f32>,
}

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Level file (e.g. levels/scene0.txt, or glTF: a .glb or .gltf).
    pub level: PathBuf,
    /// Output image; PNG, the only format written.
    #[arg(short, long, default_value = "out.png")]
    pub output: PathBuf,
    #[command(flatten)]
    pub view: ViewArgs,
    /// Use the CPU reference tracer (the default on a CPU adapter such as
    /// lavapipe, or with no adapter).
    #[arg(long, conflicts_with = "gpu")]
    pub cpu: bool,
    /// Use the GPU kernel, even on a CPU adapter (the default on a GPU);
    /// no adapter is an error, not a fallback.
    #[arg(long)]
    pub gpu: bool,
    /// vulkan, gl, metal or dx12 (default: WGPU_BACKEND, else the best).
    #[arg(long)]
    pub backend: Option<String>,
    /// Speed/accuracy preset; explicit flags override it.
    #[arg(long, value_enum, default_value_t = Quality::Balanced)]
    pub quality: Quality,
    /// rt (ray traced), raster-texture (render-texture portals),
    /// raster-stencil (stencil portals) or hybrid (the camera view
    /// rasterised, past portals and mirrors traced); `--max-hops` is the
    /// depth of all.
    #[arg(long, value_parser = validate::renderer, default_value = "rt")]
    pub renderer: raster::RendererKind,
    /// Raster renderers: no oblique near plane at exit portals, so what
    /// stands behind an exit portal shows through it.
    #[arg(long)]
    pub no_oblique: bool,
}

/// Presets picked from the measured Pareto front (BENCHMARKS.md).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quality {
    Fast,
    Balanced,
    Exact,
}

#[derive(Args, Debug)]
pub struct PlayArgs {
    pub level: PathBuf,
    /// Window width, pixels.
    #[arg(long, default_value_t = DEFAULT_SIZE.0, value_parser = validate::side, allow_negative_numbers = true)]
    pub width: u32,
    /// Window height, pixels.
    #[arg(long, default_value_t = DEFAULT_SIZE.1, value_parser = validate::side, allow_negative_numbers = true)]
    pub height: u32,
    /// Render this many frames (1 or more), then exit.
    #[arg(long, value_parser = validate::frames, allow_negative_numbers = true)]
    pub frames: Option<u32>,
    /// Save the last presented frame as a PNG.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    #[arg(long)]
    pub backend: Option<String>,
    /// Portals a ray may pass through before it gets the terminal colour.
    #[arg(long, default_value_t = 16, value_parser = validate::max_hops, allow_negative_numbers = true)]
    pub max_hops: u32,
    /// Replay commands from FILE, one per frame, instead of the keyboard and
    /// mouse; exits at its end (the commands: `play::script::COMMANDS`).
    #[arg(long, help = script_help())]
    pub script: Option<PathBuf>,
    /// Trace at this fraction of the window's size, then upscale (bilinear),
    /// as `render --scale`; a fixed scale turns dynamic resolution off.
    #[arg(long, value_parser = validate::scale, allow_negative_numbers = true)]
    pub scale: Option<f32>,
    /// Frame time dynamic resolution holds, ms (default 33; not with
    /// --scale). Without it, --script and --screenshot runs trace at full
    /// scale, so their images do not depend on the machine's speed.
    #[arg(long, value_parser = validate::target_ms, allow_negative_numbers = true, conflicts_with = "scale")]
    pub target_ms: Option<f64>,
    /// The renderer the window starts with (R switches live): rt,
    /// raster-texture, raster-stencil or hybrid, as `render --renderer`.
    #[arg(long, value_parser = validate::renderer, default_value = "rt")]
    pub renderer: raster::RendererKind,
    /// While nothing moves, the ray-traced image adds a sample a frame up
    /// to this many per pixel, then stops tracing: the image of `render
    /// --samples N` at that pose. Default 256; 1 (no refinement) with
    /// --script or --screenshot, whose images compare with `render`'s.
    #[arg(long, value_parser = validate::samples, allow_negative_numbers = true)]
    pub max_samples: Option<u32>,
    /// Trace on the CPU reference tracer, uploading its frames to the
    /// window (the default on a CPU adapter such as lavapipe), as `render
    /// --cpu`.
    #[arg(long, conflicts_with = "gpu")]
    pub cpu: bool,
    /// Trace with the GPU kernel, even on a CPU adapter (the default on a
    /// GPU), as `render --gpu`.
    #[arg(long)]
    pub gpu: bool,
}

#[derive(Args, Debug)]
pub struct ConvertArgs {
    /// Level to read (.txt, .glb or .gltf).
    pub input: PathBuf,
    /// Level to write (.txt, .glb or .gltf); a text level's models go to
    /// the `models/` folder beside it.
    #[arg(short, long)]
    pub output: PathBuf,
}

#[derive(Args, Debug)]
pub struct RayArgs {
    /// Level file (e.g. levels/scene0.txt, or glTF: a .glb or .gltf).
    pub level: PathBuf,
    /// Ray origin, level coordinates, e.g. `--eye=-3.5,0,2`.
    #[arg(long, allow_hyphen_values = true, required_unless_present = "pixel")]
    pub eye: Option<Vector>,
    /// Ray direction, level coordinates, non-zero, e.g. `--dir=0,0,-1`.
    #[arg(long, allow_hyphen_values = true, value_parser = validate::direction,
          required_unless_present = "pixel")]
    pub dir: Option<Vector>,
    /// Instead of `--eye`/`--dir`: the ray of pixel X,Y (from the top left)
    /// of `render`'s image of the level camera's view, e.g. `--pixel 640,360`.
    #[arg(long, value_parser = validate::pixel, conflicts_with_all = ["eye", "dir"])]
    pub pixel: Option<(u32, u32)>,
    /// With `--pixel`: the image's width, as `render --width` [default: 1280].
    #[arg(long, value_parser = validate::side, allow_negative_numbers = true, requires = "pixel")]
    pub width: Option<u32>,
    /// With `--pixel`: the image's height, as `render --height` [default: 720].
    #[arg(long, value_parser = validate::side, allow_negative_numbers = true, requires = "pixel")]
    pub height: Option<u32>,
    /// Portals and mirrors the ray may pass through (each is one hop).
    #[arg(long, value_parser = validate::max_hops, allow_negative_numbers = true)]
    pub max_hops: Option<u32>,
}

#[derive(Args, Debug)]
pub struct WalkArgs {
    /// Level file (e.g. levels/scene0.txt, or glTF: a .glb or .gltf).
    pub level: PathBuf,
    /// Start position, level coordinates, e.g. `--eye=0,0,6`.
    #[arg(long, allow_hyphen_values = true)]
    pub eye: Vector,
    /// Point the body looks at, level coordinates, e.g. `--target=-3.5,-1,8`.
    #[arg(long, allow_hyphen_values = true)]
    pub target: Vector,
    /// Displacement of this one step, level coordinates, e.g. `--move=0,0,4`.
    #[arg(long = "move", allow_hyphen_values = true)]
    pub displacement: Vector,
    /// Portals the step may pass through.
    #[arg(long, value_parser = validate::max_hops, allow_negative_numbers = true)]
    pub max_hops: Option<u32>,
    /// The body's radius in level units: walls stop its centre this far away.
    #[arg(long, value_parser = validate::radius, allow_negative_numbers = true)]
    pub radius: Option<f32>,
}

#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Level file (e.g. levels/scene0.txt).
    pub level: PathBuf,
    /// A `play --script` file, checked against the world it will have.
    #[arg(long)]
    pub script: Option<PathBuf>,
}

#[cfg(test)]
#[path = "cli_docs_tests.rs"]
mod docs_tests;
