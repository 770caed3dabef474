//! Controllers turn input into camera motion: a turn applied to the camera
//! and a displacement the caller moves it by (through portals,
//! [`super::motion`]). Only the fly camera exists; a walk controller joins
//! [`Controller`] as another variant.

use std::collections::HashSet;

use glam::DVec3;
use winit::keyboard::KeyCode;
use world::Camera;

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

/// Radians of turn per pixel of mouse movement.
const LOOK_SENSITIVITY: f64 = 0.003;
/// Pitch stays short of straight up or down, where yaw is undefined.
const MAX_PITCH: f64 = 1.55;
/// Shift's speed factor.
const FAST: f64 = 3.0;

pub enum Controller {
    Fly(Fly),
}

impl Controller {
    /// Applies this frame's turn to `camera`; returns the displacement (world
    /// units), `None` when untouched so the start camera stays bit for bit.
    pub fn step(&mut self, camera: &mut Camera, input: &mut Input, dt: f64) -> Option<DVec3> {
        match self {
            Controller::Fly(fly) => fly.step(camera, input, dt),
        }
    }
}

/// WASD moves on the horizontal plane, Space/C rise and sink, the mouse looks.
pub struct Fly {
    /// World units per second.
    pub speed: f64,
}

impl Fly {
    fn step(&mut self, camera: &mut Camera, input: &mut Input, dt: f64) -> Option<DVec3> {
        let keys = &input.held;
        let axis = |pos: KeyCode, neg: KeyCode| {
            (keys.contains(&pos) as i32 - keys.contains(&neg) as i32) as f64
        };
        let forward_amount = axis(KeyCode::KeyW, KeyCode::KeyS);
        let right_amount = axis(KeyCode::KeyD, KeyCode::KeyA);
        let up_amount = axis(KeyCode::Space, KeyCode::KeyC);
        let (dx, dy) = std::mem::take(&mut input.look);
        let moving = forward_amount != 0.0 || right_amount != 0.0 || up_amount != 0.0;
        if !moving && dx == 0.0 && dy == 0.0 {
            return None;
        }
        if dx != 0.0 || dy != 0.0 {
            turn(camera, dx * LOOK_SENSITIVITY, -dy * LOOK_SENSITIVITY);
        }
        let fast = keys.contains(&KeyCode::ShiftLeft) || keys.contains(&KeyCode::ShiftRight);
        let step = self.speed * dt * if fast { FAST } else { 1.0 };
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
