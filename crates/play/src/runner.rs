//! Replays a parsed script, one command per frame: motion and printing
//! happen before the frame is rendered, a screenshot after it is
//! presented, so it shows the pose the earlier commands left.

use std::collections::VecDeque;
use std::path::PathBuf;

use scene::{LinkMapping, Placement};
use world::{Camera, World};

use super::controller::turn;
use super::motion::{Carried, level_pose, travel_camera};
use super::script::Command;
use crate::pose::pose_json;

/// What the frame loop must do after a scripted step.
#[derive(Debug, PartialEq)]
pub enum After {
    /// Render and present as usual.
    Render,
    /// Render, present, then save the frame here.
    Screenshot(PathBuf),
    /// Render and present, and report this pose (a script's `pose`).
    Pose(serde_json::Value),
    /// Switch to this renderer, then render and present.
    Switch(raster::RendererKind),
    /// The script is over: exit without rendering.
    Quit,
}

pub struct Runner {
    commands: VecDeque<Command>,
    /// Frames still to wait.
    waiting: u32,
}

impl Runner {
    pub fn new(commands: Vec<Command>) -> Runner {
        Runner {
            commands: commands.into(),
            waiting: 0,
        }
    }

    /// Runs this frame's command on the camera and world.
    pub fn step(
        &mut self,
        world: &mut World,
        camera: &mut Camera,
        carried: &mut Carried,
        gun: &mut super::gun::Gun,
        max_hops: u32,
    ) -> anyhow::Result<After> {
        if self.waiting > 0 {
            self.waiting -= 1;
            return Ok(After::Render);
        }
        let Some(command) = self.commands.pop_front() else {
            return Ok(After::Quit);
        };
        match command {
            Command::Turn { yaw, pitch } => turn(camera, yaw.to_radians(), pitch.to_radians()),
            Command::Move { forward, right, up } => {
                let (right_axis, up_axis) = camera.basis();
                let displacement = camera.forward * forward + right_axis * right + up_axis * up;
                *camera = travel_camera(world, camera, carried, displacement, max_hops);
            }
            Command::Wait(n) => self.waiting = n.saturating_sub(1),
            Command::Pose => {
                let pose = level_pose(camera, carried, world.level().frame);
                return Ok(After::Pose(pose_json(&pose)));
            }
            Command::Screenshot(path) => return Ok(After::Screenshot(path)),
            Command::Save(path) => {
                world.set_camera_pose(camera);
                world.save_level(&path)?;
                eprintln!("raygate play: saved → {}", path.display());
            }
            Command::Set { name, placement } => {
                let index = instance(world, &name)?;
                let placement = stored_placement(world.level().frame, placement);
                world
                    .move_instance(index, placement)
                    .map_err(|e| anyhow::anyhow!("set {name}: {e}"))?;
            }
            Command::Link { a, b, mapping } => {
                let (ia, ib) = (instance(world, &a)?, instance(world, &b)?);
                let mapping = match mapping {
                    LinkMapping::Euler(deg) => {
                        LinkMapping::Euler(world.level().frame.to_unity_euler(deg))
                    }
                    other => other,
                };
                world
                    .link(ia, ib, mapping)
                    .map_err(|e| anyhow::anyhow!("link {a} {b}: {e}"))?;
            }
            Command::Place(colour) => gun.place(world, camera, colour, max_hops),
            Command::Throw => gun.throw(world, camera, max_hops),
            Command::Renderer(kind) => return Ok(After::Switch(kind)),
            Command::Quit => return Ok(After::Quit),
        }
        Ok(After::Render)
    }
}

/// The instance a script names: by its `name=`, else by its index (names
/// are never all digits).
fn instance(world: &World, name: &str) -> anyhow::Result<usize> {
    let instances = &world.level().instances;
    if let Some(i) = instances
        .iter()
        .position(|x| x.name.as_deref() == Some(name))
    {
        return Ok(i);
    }
    match name.parse::<usize>() {
        Ok(i) if i < instances.len() => Ok(i),
        _ => anyhow::bail!(
            "script: no instance {name:?}: expected an instance's name= or an index below {}",
            instances.len()
        ),
    }
}

/// A script's placement (level coordinates) as the Unity placement an
/// instance stores.
fn stored_placement(frame: scene::LevelFrame, p: Placement) -> Placement {
    let [position, rotation_deg, scale] =
        frame.to_unity_placement([p.position, p.rotation_deg, p.scale]);
    Placement {
        position,
        rotation_deg,
        scale,
    }
}
