//! The portal gun and thrown balls in the window: a left click (with the
//! cursor captured; without, the left button looks around) places portal
//! 1, a right click portal 2, at the crosshair (the view's centre, seen
//! through portals as rays see it); T throws a ball. A refused shot prints
//! one line on stderr and leaves its message in [`Gun::message`] for the
//! HUD. Balls advance one fixed world step a frame, so scripts stay
//! deterministic.

use scene::unity;
use winit::event::MouseButton;
use world::{Camera, PortalColour, World};

/// What the gun last said, for the HUD's message slot.
#[derive(Clone, Debug, Default)]
pub struct Gun {
    pub message: Option<String>,
}

/// What a shot at the crosshair would do now, for the crosshair's colour.
#[derive(Clone, Debug, PartialEq)]
pub enum Aim {
    /// Portal 1 would be placed.
    Placeable,
    /// It would be refused, for this reason.
    Refused(String),
}

/// What a shot of portal 1 from the camera's centre would do, by the
/// gun's own rules without placing anything; `None` while the gun is off.
pub fn aim(world: &World, camera: &Camera, hops: u32) -> Option<Aim> {
    let (eye, dir) = level_ray(camera);
    match world.aim_portal(PortalColour::One, eye, dir, hops) {
        Ok(_) => Some(Aim::Placeable),
        Err(world::Refusal::NoModel) => None,
        Err(refusal) => Some(Aim::Refused(refusal.to_string())),
    }
}

/// The key that throws a ball.
pub const THROW_KEY: winit::keyboard::KeyCode = winit::keyboard::KeyCode::KeyT;

impl Gun {
    /// Shoots portal `colour` from the camera's centre.
    pub fn place(&mut self, world: &mut World, camera: &Camera, colour: PortalColour, hops: u32) {
        let (eye, dir) = level_ray(camera);
        let number = if colour == PortalColour::One { 1 } else { 2 };
        self.message = Some(match world.shoot_portal(colour, eye, dir, hops) {
            Ok(placed) if placed.linked => format!("portal {number} placed; the pair is linked"),
            Ok(_) => format!("portal {number} placed"),
            Err(refusal) => {
                let line = format!("portal {number} refused: {refusal}");
                eprintln!("raygate play: {line}");
                line
            }
        });
    }

    /// A mouse button pressed: left places portal 1, right portal 2.
    pub fn click(&mut self, button: MouseButton, world: &mut World, camera: &Camera, hops: u32) {
        let colour = match button {
            MouseButton::Left => PortalColour::One,
            MouseButton::Right => PortalColour::Two,
            _ => return,
        };
        self.place(world, camera, colour, hops);
    }

    /// Throws a ball along the view.
    pub fn throw(&mut self, world: &mut World, camera: &Camera, hops: u32) {
        let (eye, dir) = level_ray(camera);
        if let Err(e) = world.throw_ball(eye, dir, hops) {
            let line = format!("cannot throw: {e}");
            eprintln!("raygate play: {line}");
            self.message = Some(line);
        }
    }
}

/// Loads the gun's models from `models` (the level's `models/` folder natively), before any
/// GPU copy of the world exists. Without them the gun refuses every shot
/// with a message, and play goes on.
pub fn arm(world: &mut World, mut models: Box<dyn scene::level::ModelSource + '_>) {
    if let Err(e) = world.arm_gun_from(models.as_mut()) {
        eprintln!("raygate play: the portal gun is off: {e}");
    }
}

/// The camera centre's ray in level coordinates.
fn level_ray(camera: &Camera) -> (glam::DVec3, glam::DVec3) {
    (unity::to_level(camera.eye), unity::to_level(camera.forward))
}

#[cfg(test)]
mod tests {
    /// The window has one hop limit, the HUD's (`Controls::max_hops`,
    /// which starts at `--max-hops`): clicks, throws, balls, scripts and frames
    /// all follow it. A click and the balls used to read the command
    /// line's value, so after the HUD changed it a scripted `place` and a
    /// click shot through different numbers of portals. `--max-hops` is
    /// read once, where the window starts.
    #[test]
    fn the_window_reads_the_command_line_hop_limit_once() {
        let sources = [
            include_str!("lib.rs"),
            include_str!("app.rs"),
            include_str!("launch.rs"),
            include_str!("gun.rs"),
            include_str!("runner.rs"),
            include_str!("controller.rs"),
            include_str!("present.rs"),
            include_str!("events.rs"),
            include_str!("pilot.rs"),
            include_str!("hud/panel.rs"),
        ];
        let needle = ["opts", ".max_hops"].concat();
        let reads: usize = sources.iter().map(|s| s.matches(&needle).count()).sum();
        assert_eq!(reads, 1, "{needle} read {reads} times");
    }
}
