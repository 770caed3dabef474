//! `raygate play LEVEL`: the ray tracer live in a window, and what every
//! front end (the command line, the browser) shares with it.
//!
//! Each frame the tracer `render` would pick (the kernel on a GPU, the CPU
//! tracer on a CPU adapter; `--gpu`/`--cpu` force one: [`frames`]) writes
//! the window's output texture, a fullscreen triangle copies it onto the
//! surface (upscaling when fewer
//! pixels were traced: `--scale`, or dynamic resolution holding
//! `--target-ms`), and the HUD is drawn over the surface image only, so
//! screenshots never carry it. Fly or walk (F) through portals: motion is
//! travel steps through portals before the frame is built, so the frame
//! that crosses already shows the mapped view. The level file is watched
//! and reloaded when saved, keeping the camera. While nothing changes the
//! ray-traced image refines, a sample a frame, up to `--max-samples`
//! ([`progressive`]). Keys: [`keys::KEYS`].
//! `--frames N` exits after N presented frames; `--screenshot` saves the
//! last one.
//!
//! The app that winit drives (`app`) holds the world and composes the
//! parts that own the rest of the window's state (the pilot's camera and
//! input, the gun, the HUD's controls, the renderer switch, the frames,
//! the statistics, the test hooks, the GPU side), calling down into them;
//! none of them knows the app.

mod app;
mod blit;
mod controller;
mod cpu_frames;
pub mod dynres;
mod events;
mod frames;
mod gfx;
mod gun;
mod hooks;
mod hops;
pub mod host;
mod hud;
mod keys;
mod launch;
mod level;
mod motion;
mod opening;
mod options;
pub mod output;
mod pilot;
pub mod pose;
pub mod precheck;
mod present;
pub mod progressive;
#[cfg(not(target_arch = "wasm32"))]
mod reload;
mod runner;
#[cfg(not(target_arch = "wasm32"))]
mod screenshot;
pub mod script;
mod stats;
mod switch;
pub mod tracer;
pub mod warnings;

#[cfg(not(target_arch = "wasm32"))]
pub use host::FileHost;
pub use host::{Host, News, Offered};
#[cfg(not(target_arch = "wasm32"))]
pub use launch::run;
#[cfg(target_arch = "wasm32")]
pub use launch::run_in_browser;
pub use options::{PlayOptions, Resolution};
pub use switch::RASTER_REMEDY;
