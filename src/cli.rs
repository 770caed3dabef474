//! Command-line interface.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use glam::DVec3;

#[derive(Parser, Debug)]
#[command(name = "raygate", version, about = "Real-time ray-traced portals")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render a level to a PNG (GPU by default, `--cpu` for the reference).
    Render(RenderArgs),
    /// Open a window on a level: WASD + mouse to move, Esc to quit.
    Play(PlayArgs),
    /// Print the path of one ray through portals as JSON (level coordinates).
    Ray(RayArgs),
    /// Move a body by one step through portals and print its pose as JSON.
    Walk(WalkArgs),
    /// List GPU adapters, the one raygate picks, its limits and features.
    Info {
        /// vulkan, gl, metal or dx12 (default: WGPU_BACKEND, else all).
        #[arg(long)]
        backend: Option<String>,
    },
}

/// A vector `x,y,z`. Values starting with a minus sign also work as
/// `--eye=-3.5,0,2` (or `--eye -3.5,0,2`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vector(pub DVec3);

impl std::str::FromStr for Vector {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let parts: Vec<&str> = s.split(',').map(str::trim).collect();
        let [x, y, z] = parts[..] else {
            return Err(format!(
                "expected x,y,z (three comma-separated numbers), found {s:?}"
            ));
        };
        let num = |p: &str| -> Result<f64, String> {
            match p.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(format!("expected a finite number in {s:?}, found {p:?}")),
            }
        };
        Ok(Vector(DVec3::new(num(x)?, num(y)?, num(z)?)))
    }
}

/// Camera and quality flags shared by `render` and `play`.
#[derive(Args, Debug, Clone)]
pub struct ViewArgs {
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Camera position in the level's own coordinates, e.g. `--eye=-3.5,0,2`.
    #[arg(long, allow_hyphen_values = true)]
    pub eye: Option<Vector>,
    /// Point to look at, level coordinates, e.g. `--target=-3.5,-1,8`.
    #[arg(long, allow_hyphen_values = true)]
    pub target: Option<Vector>,
    /// Vertical field of view in degrees.
    #[arg(long)]
    pub fov: Option<f64>,
    /// Portals a ray may pass through before it gets the terminal colour.
    #[arg(long)]
    pub max_hops: Option<u32>,
    /// Samples per pixel (a stratified set).
    #[arg(long)]
    pub samples: Option<u32>,
    /// Trace at this fraction of the size, then upscale (bilinear).
    #[arg(long)]
    pub scale: Option<f32>,
}

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Level file (e.g. levels/scene0.txt).
    pub level: PathBuf,
    /// Output PNG.
    #[arg(short, long, default_value = "out.png")]
    pub output: PathBuf,
    #[command(flatten)]
    pub view: ViewArgs,
    /// Use the CPU reference tracer.
    #[arg(long, conflicts_with = "gpu")]
    pub cpu: bool,
    /// Require the GPU: fail instead of falling back to the CPU.
    #[arg(long)]
    pub gpu: bool,
    /// vulkan, gl, metal or dx12 (default: WGPU_BACKEND, else the best).
    #[arg(long)]
    pub backend: Option<String>,
    /// Speed/accuracy preset; explicit flags override it.
    #[arg(long, value_enum, default_value_t = Quality::Balanced)]
    pub quality: Quality,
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
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Render this many frames, then exit.
    #[arg(long)]
    pub frames: Option<u32>,
    /// Save the last presented frame as a PNG.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    #[arg(long)]
    pub backend: Option<String>,
    #[arg(long, default_value_t = 16)]
    pub max_hops: u32,
}

#[derive(Args, Debug)]
pub struct RayArgs {
    /// Level file (e.g. levels/scene0.txt).
    pub level: PathBuf,
    /// Ray origin, level coordinates, e.g. `--eye=-3.5,0,2`.
    #[arg(long, allow_hyphen_values = true)]
    pub eye: Vector,
    /// Ray direction, level coordinates, finite and non-zero, e.g. `--dir=0,0,-1`.
    #[arg(long, allow_hyphen_values = true)]
    pub dir: Vector,
    /// Portals the ray may pass through.
    #[arg(long)]
    pub max_hops: Option<u32>,
}

#[derive(Args, Debug)]
pub struct WalkArgs {
    /// Level file (e.g. levels/scene0.txt).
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
    #[arg(long)]
    pub max_hops: Option<u32>,
    /// The body's radius in level units: walls stop its centre this far away.
    #[arg(long)]
    pub radius: Option<f64>,
}
