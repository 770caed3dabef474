//! The player's view: the camera, what it carries through portals, the
//! controller that moves it (fly or walk) and the input gathered for the
//! next frame's move.

use world::{Camera, World};

use crate::controller::{Controller, Fly, Input};
use crate::motion::{Carried, level_pose};
use crate::pose::LevelPose;

pub struct Pilot {
    pub camera: Camera,
    /// Scale and exit portal carried between travel steps.
    pub carried: Carried,
    controller: Controller,
    pub input: Input,
}

impl Pilot {
    /// Flying from `camera` at `speed` world units a second.
    pub fn new(camera: Camera, speed: f64) -> Pilot {
        Pilot {
            camera,
            carried: Carried::default(),
            controller: Controller::Fly(Fly { speed }),
            input: Input::default(),
        }
    }

    /// Another level: seen from `camera`, nothing carried from the last.
    pub fn enter(&mut self, camera: Camera) {
        self.camera = camera;
        self.carried = Carried::default();
    }

    /// Moves the camera by the input of the last `dt` seconds, before the
    /// frame is built, so the frame shows the mapped pose.
    pub fn step(&mut self, world: &World, dt: f64, max_hops: u32) {
        self.controller.step(
            world,
            &mut self.camera,
            &mut self.carried,
            &mut self.input,
            dt,
            max_hops,
        );
    }

    /// F: fly becomes walk and back.
    pub fn toggle_walk(&mut self) {
        self.controller.toggle(&mut self.camera);
    }

    /// G: gravity on or off, while walking.
    pub fn toggle_gravity(&mut self) {
        if let Controller::Walk(walk) = &mut self.controller {
            walk.gravity = !walk.gravity;
        }
    }

    /// `fly`, `walk` or `walk, no gravity`.
    pub fn mode(&self) -> &'static str {
        self.controller.describe()
    }

    /// The camera's pose in level coordinates (`frame`), with its scale.
    pub fn pose(&self, frame: scene::LevelFrame) -> LevelPose {
        level_pose(&self.camera, &self.carried, frame)
    }
}
