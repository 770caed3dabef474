//! Controllers turn input into camera motion through portals: the fly
//! camera (a turn, then one travel step, [`super::motion`]) and the walking
//! body (`world::walk`: on the floor across the camera's up, under
//! gravity, standing on what is below it).

use std::collections::HashSet;

use glam::DVec3;
use winit::keyboard::KeyCode;
use world::walk::{WalkInput, WalkRules, Walker};
use world::{Camera, World};

use super::motion::{Carried, travel_camera};

/// Keys held and mouse movement gathered from window events.
#[derive(Default)]
pub struct Input {
    pub held: HashSet<KeyCode>,
    pub looking: bool,
    pub captured: bool,
    pub cursor: Option<(f64, f64)>,
    /// Mouse movement not yet applied, pixels.
    pub look: (f64, f64),
}

impl Input {
    /// 1 while `pos` is held, -1 while `neg` is, 0 for both or neither.
    fn axis(&self, pos: KeyCode, neg: KeyCode) -> f64 {
        (self.held.contains(&pos) as i32 - self.held.contains(&neg) as i32) as f64
    }

    /// [`FAST`] while Shift is held, else 1.
    fn speed_factor(&self) -> f64 {
        let keys = &self.held;
        let fast = keys.contains(&KeyCode::ShiftLeft) || keys.contains(&KeyCode::ShiftRight);
        if fast { FAST } else { 1.0 }
    }
}

/// Radians of turn per pixel of mouse movement.
const LOOK_SENSITIVITY: f64 = 0.003;
/// Pitch stays short of straight up or down, where yaw is undefined.
const MAX_PITCH: f64 = 1.55;
/// Shift's speed factor.
const FAST: f64 = 3.0;

/// Walking speed, level units per second at scale 1.
pub const WALK_SPEED: f64 = 2.5;

pub enum Controller {
    Fly(Fly),
    Walk(Walk),
}

impl Controller {
    /// Moves `camera` by this frame's input (and, walking, gravity); an
    /// untouched fly camera stays bit for bit.
    pub fn step(
        &mut self,
        world: &World,
        camera: &mut Camera,
        carried: &mut Carried,
        input: &mut Input,
        dt: f64,
        max_hops: u32,
    ) {
        match self {
            Controller::Fly(fly) => {
                let Some(displacement) = fly.step(camera, input, dt) else {
                    return;
                };
                if displacement != DVec3::ZERO {
                    let step = displacement * carried.scale;
                    *camera = travel_camera(world, camera, carried, step, max_hops);
                }
            }
            Controller::Walk(walk) => walk.step(world, camera, carried, input, dt, max_hops),
        }
    }

    /// Fly becomes walk and back; the fly speed is kept for the way back.
    /// The walk's floor is the level's horizontal plane as the camera is
    /// turned: +Y with the camera's roll kept (+Y with its component along
    /// the camera's right removed), so an unrolled camera walks on y =
    /// const and one rolled by a rotated link on the rolled floor.
    pub fn toggle(&mut self, camera: &mut Camera) {
        *self = match self {
            Controller::Fly(fly) => {
                let (right, image_up) = camera.basis();
                camera.up = (DVec3::Y - right * DVec3::Y.dot(right))
                    .try_normalize()
                    .unwrap_or(image_up);
                Controller::Walk(Walk {
                    fly_speed: fly.speed,
                    vertical_speed: 0.0,
                    gravity: true,
                })
            }
            Controller::Walk(walk) => Controller::Fly(Fly {
                speed: walk.fly_speed,
            }),
        };
    }

    /// `fly`, `walk` or `walk, no gravity`.
    pub fn describe(&self) -> &'static str {
        match self {
            Controller::Fly(_) => "fly",
            Controller::Walk(w) if w.gravity => "walk",
            Controller::Walk(_) => "walk, no gravity",
        }
    }
}

/// WASD walks on the floor, Space jumps, the mouse looks about the floor's up.
pub struct Walk {
    fly_speed: f64,
    /// Speed along the up, carried between frames.
    vertical_speed: f64,
    pub gravity: bool,
}

impl Walk {
    fn step(
        &mut self,
        world: &World,
        camera: &mut Camera,
        carried: &mut Carried,
        input: &mut Input,
        dt: f64,
        max_hops: u32,
    ) {
        let distance = WALK_SPEED * dt * input.speed_factor();
        let intent = WalkInput {
            forward: input.axis(KeyCode::KeyW, KeyCode::KeyS) * distance,
            right: input.axis(KeyCode::KeyD, KeyCode::KeyA) * distance,
            jump: input.held.contains(&KeyCode::Space),
        };
        let (dx, dy) = std::mem::take(&mut input.look);
        let mut body = Walker {
            scale: carried.scale,
            ignoring: carried.ignoring,
            vertical_speed: self.vertical_speed,
            ..Walker::new(*camera)
        };
        if dx != 0.0 || dy != 0.0 {
            world::walk::turn_on_floor(
                &mut body.camera,
                dx * LOOK_SENSITIVITY,
                -dy * LOOK_SENSITIVITY,
                MAX_PITCH,
            );
        }
        let rules = WalkRules {
            max_hops,
            gravity: self.gravity,
            ..WalkRules::default()
        };
        let body = world::walk::step(world.surroundings(), &body, intent, dt, &rules);
        *camera = body.camera;
        carried.scale = body.scale;
        carried.ignoring = body.ignoring;
        carried.crossed = body.crossed;
        self.vertical_speed = body.vertical_speed;
    }
}

/// WASD moves on the horizontal plane, Space/C rise and sink, the mouse looks.
pub struct Fly {
    /// World units per second.
    pub speed: f64,
}

impl Fly {
    fn step(&mut self, camera: &mut Camera, input: &mut Input, dt: f64) -> Option<DVec3> {
        let forward_amount = input.axis(KeyCode::KeyW, KeyCode::KeyS);
        let right_amount = input.axis(KeyCode::KeyD, KeyCode::KeyA);
        let up_amount = input.axis(KeyCode::Space, KeyCode::KeyC);
        let (dx, dy) = std::mem::take(&mut input.look);
        let moving = forward_amount != 0.0 || right_amount != 0.0 || up_amount != 0.0;
        if !moving && dx == 0.0 && dy == 0.0 {
            return None;
        }
        if dx != 0.0 || dy != 0.0 {
            turn(camera, dx * LOOK_SENSITIVITY, -dy * LOOK_SENSITIVITY);
        }
        let step = self.speed * dt * input.speed_factor();
        let (right, _) = camera.basis();
        let flat_forward = DVec3::new(camera.forward.x, 0.0, camera.forward.z)
            .try_normalize()
            .unwrap_or(camera.forward);
        Some((flat_forward * forward_amount + right * right_amount + DVec3::Y * up_amount) * step)
    }
}

/// Turns `camera` by `yaw` (positive: to the right on screen) and `pitch`
/// (positive: up), radians, about world +Y; pitch is clamped short of the poles.
pub fn turn(camera: &mut Camera, yaw: f64, pitch: f64) {
    let f = camera.forward;
    let yaw = f.x.atan2(-f.z) + yaw;
    let pitch = (f.y.clamp(-1.0, 1.0).asin() + pitch).clamp(-MAX_PITCH, MAX_PITCH);
    camera.forward = DVec3::new(
        yaw.sin() * pitch.cos(),
        pitch.sin(),
        -yaw.cos() * pitch.cos(),
    );
}
