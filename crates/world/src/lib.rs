//! The live world: the level as it is now (instances, portals, links,
//! lights, camera) and its acceleration data, kept in step with edits so
//! that only what changed is rebuilt and rewritten ([`accel::Dirty`]), the
//! camera pose and the per-frame parameters both tracers read, and saving
//! the world back as a level file.
//!
//! Layering: `scene` ← `accel` ← `trace` ← `world` ← the binary; `gpu`
//! reads only `accel`'s layout and takes the dirty set from here.

mod ball;
mod camera;
mod edit;
mod error;
mod frame;
mod gun;
mod physics;
mod save;
mod save_gltf;
pub mod walk;
mod world;

pub use ball::{BALL_MODEL, BALL_RADIUS, Ball, LAUNCH_DISTANCE, STEP_SECONDS, THROW_SPEED};
pub use camera::Camera;
pub use error::WorldError;
pub use frame::frame;
pub use gun::{
    DEFAULT_PORTAL_SIZE, PORTAL_MODEL, Placed, PortalColour, Refusal, SURFACE_OFFSET,
    unity_euler_deg,
};
pub use physics::{GRAVITY, Surroundings};
pub use save::level_text;
pub use world::World;
