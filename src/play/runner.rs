//! Replays a parsed script, one command per frame: motion and printing
//! happen before the frame is rendered, a screenshot after it is
//! presented, so it shows the pose the earlier commands left.

use std::collections::VecDeque;
use std::path::PathBuf;

use scene::CameraSpec;
use world::{Camera, World};

use super::controller::turn;
use super::motion::{Carried, travel_camera};
use super::script::Command;
use crate::query::{LevelPose, pose_json};

/// What the frame loop must do after a scripted step.
#[derive(Debug, PartialEq)]
pub enum After {
    /// Render and present as usual.
    Render,
    /// Render, present, then save the frame here.
    Screenshot(PathBuf),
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
            Command::Pose => println!("{}", pose_json(&level_pose(camera, carried))),
            Command::Screenshot(path) => return Ok(After::Screenshot(path)),
            Command::Save(path) => {
                world.set_camera(camera_spec(camera));
                world.save(&path)?;
            }
            Command::Quit => return Ok(After::Quit),
        }
        Ok(After::Render)
    }
}

/// The camera's pose in level coordinates, with the traveller's scale.
fn level_pose(camera: &Camera, carried: &Carried) -> LevelPose {
    let (_, up) = camera.basis();
    LevelPose {
        eye: scene::unity::to_level(camera.eye),
        forward: scene::unity::to_level(camera.forward),
        up: scene::unity::to_level(up),
        scale: carried.scale,
        crossed: carried.crossed,
    }
}

/// The camera as a level's `% Camera:` (engine coordinates, as `CameraSpec` holds).
fn camera_spec(camera: &Camera) -> CameraSpec {
    let (_, up) = camera.basis();
    CameraSpec {
        eye: camera.eye,
        target: camera.eye + camera.forward,
        fov_deg: camera.fov_deg,
        up,
    }
}
