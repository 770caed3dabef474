//! Thrown balls: small spheres launched from the eye, integrated under
//! gravity in fixed steps, each step's displacement carried through
//! portals by `trace::travel` (position, velocity and size map with the
//! link, as a camera's forward and scale do).
//!
//! The landing rule: the first step in which a ball touches any surface
//! ends its flight: the step is probed one ball radius further than its
//! displacement, and where that probe meets a surface (travel stops the
//! ball its radius short of it and slides the rest of the step along it)
//! the ball rests where the probe left it, for good. A ball that falls further
//! below the level than the level is tall is removed.

use glam::DVec3;
use scene::{Instance, Placement, unity};
use trace::NO_INSTANCE;
use trace::travel::{Pose, TravelRules, travel};

use crate::World;
use crate::walk::GRAVITY;

/// The ball's model (radius 1, scaled to [`BALL_RADIUS`]).
pub const BALL_MODEL: &str = "sphere";
/// Level units.
pub const BALL_RADIUS: f64 = 0.1;
/// Launch speed along the view, level units per second.
pub const THROW_SPEED: f64 = 8.0;
/// One physics step, seconds: a world step is one frame of a script.
pub const STEP_SECONDS: f64 = 1.0 / 60.0;
/// A ball starts this far ahead of the eye (in one travel step, so a wall
/// or portal in between is honoured), clear of the camera.
pub const LAUNCH_DISTANCE: f64 = 0.3;

/// A ball in flight or at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ball {
    /// Its sphere instance.
    pub instance: usize,
    /// Level units per second, level coordinates; zero at rest.
    pub velocity: DVec3,
    /// Size relative to the throw (links that scale change it).
    pub scale: f64,
    pub resting: bool,
    /// The exit portal the ball has not left yet (`travel`'s rule).
    pub(crate) ignoring: u32,
    /// Below this level y the ball is removed.
    floor_limit: f64,
}

impl World {
    /// The balls thrown so far, in throw order.
    pub fn balls(&self) -> &[Ball] {
        &self.balls
    }

    /// Throws a ball from `eye` along `dir` (level coordinates) at
    /// [`THROW_SPEED`]; returns its instance. Needs [`World::arm_gun`].
    pub fn throw_ball(
        &mut self,
        eye: DVec3,
        dir: DVec3,
        max_hops: u32,
    ) -> Result<usize, crate::WorldError> {
        let mesh = self
            .level
            .mesh_names
            .iter()
            .position(|n| n == BALL_MODEL)
            .ok_or_else(|| crate::WorldError::Model {
                name: BALL_MODEL.into(),
                message: "not loaded (World::arm_gun)".into(),
            })?;
        let dir = dir.try_normalize().unwrap_or(DVec3::Z);
        let (lo, hi) = self.level.bounds();
        let mut ball = Ball {
            instance: 0,
            velocity: dir * THROW_SPEED,
            scale: 1.0,
            resting: false,
            ignoring: NO_INSTANCE,
            floor_limit: unity::to_level(lo).y - (hi - lo).length(),
        };
        let launch = dir * LAUNCH_DISTANCE;
        let (position, _) = self.travel_ball(&mut ball, eye, launch, max_hops, NO_INSTANCE);
        let placement = ball_placement(position, ball.scale);
        ball.instance = self.add_instance(Instance {
            mesh,
            world_from_object: placement.world_from_object(),
            placement,
            albedo: glam::Vec3::new(0.9, 0.9, 0.2),
            is_portal: false,
            tint: 0.0,
            mirror: 0.0,
            name: None,
            line: 0,
        })?;
        self.balls.push(ball);
        Ok(ball.instance)
    }

    /// Advances every ball in flight by one [`STEP_SECONDS`] step.
    pub fn step_balls(&mut self, max_hops: u32) {
        let mut gone = Vec::new();
        for b in 0..self.balls.len() {
            let mut ball = self.balls[b];
            if ball.resting {
                continue;
            }
            let start = DVec3::from_array(self.level.instances[ball.instance].placement.position);
            let gravity = DVec3::new(0.0, -GRAVITY, 0.0);
            let displacement =
                ball.velocity * STEP_SECONDS + gravity * (0.5 * STEP_SECONDS * STEP_SECONDS);
            ball.velocity += gravity * STEP_SECONDS;
            let own = ball.instance as u32;
            let (position, touched) =
                self.travel_ball(&mut ball, start, displacement, max_hops, own);
            if touched {
                ball.resting = true;
                ball.velocity = DVec3::ZERO;
            }
            let placed = self.move_instance(ball.instance, ball_placement(position, ball.scale));
            if placed.is_err() || position.y < ball.floor_limit {
                gone.push(ball.instance);
            }
            self.balls[b] = ball;
        }
        // Highest first, so the indices still to remove stay valid.
        for instance in gone.into_iter().rev() {
            let _ = self.remove_instance(instance);
        }
    }

    /// One travel step of `ball` from `start` by `displacement` (level
    /// coordinates); its velocity, scale and exit portal follow the
    /// portals crossed. Returns where it ends and whether it touched a
    /// surface. `own` is the ball's sphere (at the step's start), skipped
    /// unless an exit portal the ball is still inside must be.
    fn travel_ball(
        &self,
        ball: &mut Ball,
        start: DVec3,
        displacement: DVec3,
        max_hops: u32,
        own: u32,
    ) -> (DVec3, bool) {
        let frame = self.tolerance_frame(max_hops);
        let origin = self.origin();
        let speed = ball.velocity.length();
        let heading = ball
            .velocity
            .try_normalize()
            .or_else(|| displacement.try_normalize())
            .unwrap_or(DVec3::NEG_Y);
        let pose = Pose {
            scale: ball.scale as f32,
            ignoring: if ball.ignoring != NO_INSTANCE {
                ball.ignoring
            } else {
                own
            },
            ..Pose::new(
                (unity::point(start.to_array()) - origin).as_vec3(),
                unity::direction(heading.to_array()).as_vec3(),
                glam::Vec3::Y,
            )
        };
        let rules = TravelRules {
            radius: BALL_RADIUS as f32,
            max_hops,
        };
        let engine_step = unity::direction(displacement.to_array()).as_vec3();
        // Travel finds a surface only where the centre's path meets it; a
        // probe one radius longer finds the surface the ball itself
        // reaches this step, and stops it a radius short of it.
        let reach = rules.radius * pose.scale;
        let length = (engine_step.as_dvec3().length() as f32).max(f32::MIN_POSITIVE);
        let probe = engine_step * (1.0 + reach / length);
        let landed = travel(self.flat(), &frame, pose, probe, &rules);
        let moved = if landed.contacts > 0 {
            landed
        } else {
            travel(self.flat(), &frame, pose, engine_step, &rules)
        };
        let after = moved.pose;
        if moved.crossed > 0 {
            let ratio = f64::from(after.scale) / ball.scale;
            ball.velocity = unity::to_level(after.forward.as_dvec3()) * speed * ratio;
            ball.scale = f64::from(after.scale);
        }
        ball.ignoring = if after.ignoring == own {
            NO_INSTANCE
        } else {
            after.ignoring
        };
        let position = unity::to_level(after.position.as_dvec3() + origin);
        (position, moved.contacts > 0)
    }
}

fn ball_placement(position: DVec3, scale: f64) -> Placement {
    Placement {
        position: position.to_array(),
        rotation_deg: [0.0; 3],
        scale: [BALL_RADIUS * scale; 3],
    }
}
