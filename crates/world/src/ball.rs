//! Thrown balls: small spheres launched from the eye, integrated under
//! gravity in fixed steps, each step's displacement carried through
//! portals by `trace::travel` (position, velocity and size map with the
//! link, as a camera's forward and scale do). The world keeps the balls
//! and their instances; this is their motion.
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

use crate::physics::{GRAVITY, Surroundings};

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

impl Ball {
    /// A ball thrown from `eye` along `dir` (level coordinates) at
    /// [`THROW_SPEED`] and carried [`LAUNCH_DISTANCE`] ahead, and where
    /// that leaves it; its `instance` is for the caller to set.
    pub(crate) fn thrown(
        place: Surroundings,
        eye: DVec3,
        dir: DVec3,
        max_hops: u32,
    ) -> (Ball, DVec3) {
        let dir = dir.try_normalize().unwrap_or(DVec3::Z);
        let (lo, hi) = place.level.bounds();
        let mut ball = Ball {
            instance: 0,
            velocity: dir * THROW_SPEED,
            scale: 1.0,
            resting: false,
            ignoring: NO_INSTANCE,
            floor_limit: unity::to_level(lo).y - (hi - lo).length(),
        };
        let launch = dir * LAUNCH_DISTANCE;
        let (position, _) = ball.travel(place, eye, launch, max_hops, NO_INSTANCE);
        (ball, position)
    }

    /// One [`STEP_SECONDS`] step of a ball in flight from `start` (level
    /// coordinates): where it ends; it comes to rest if it touched a
    /// surface.
    pub(crate) fn step(&mut self, place: Surroundings, start: DVec3, max_hops: u32) -> DVec3 {
        let gravity = DVec3::new(0.0, -GRAVITY, 0.0);
        let displacement =
            self.velocity * STEP_SECONDS + gravity * (0.5 * STEP_SECONDS * STEP_SECONDS);
        self.velocity += gravity * STEP_SECONDS;
        let own = self.instance as u32;
        let (position, touched) = self.travel(place, start, displacement, max_hops, own);
        if touched {
            self.resting = true;
            self.velocity = DVec3::ZERO;
        }
        position
    }

    /// Whether a ball at `position` has fallen out of the level for good.
    pub(crate) fn fallen_out(&self, position: DVec3) -> bool {
        position.y < self.floor_limit
    }

    /// The placement of this ball's sphere at `position`.
    pub(crate) fn placement(&self, position: DVec3) -> Placement {
        Placement {
            position: position.to_array(),
            rotation_deg: [0.0; 3],
            scale: [BALL_RADIUS * self.scale; 3],
        }
    }

    /// The sphere instance of a ball of mesh `mesh` placed at `placement`.
    pub(crate) fn instance_of(mesh: usize, placement: Placement) -> Instance {
        Instance {
            mesh,
            world_from_object: placement.world_from_object(),
            placement,
            albedo: glam::Vec3::new(0.9, 0.9, 0.2),
            is_portal: false,
            tint: 0.0,
            mirror: 0.0,
            name: None,
            line: 0,
        }
    }

    /// One travel step from `start` by `displacement` (level
    /// coordinates); the velocity, scale and exit portal follow the
    /// portals crossed. Returns where it ends and whether it touched a
    /// surface. `own` is the ball's sphere (at the step's start), skipped
    /// unless an exit portal the ball is still inside must be.
    fn travel(
        &mut self,
        place: Surroundings,
        start: DVec3,
        displacement: DVec3,
        max_hops: u32,
        own: u32,
    ) -> (DVec3, bool) {
        let frame = place.tolerance_frame(max_hops);
        let origin = place.origin();
        let speed = self.velocity.length();
        let heading = self
            .velocity
            .try_normalize()
            .or_else(|| displacement.try_normalize())
            .unwrap_or(DVec3::NEG_Y);
        let pose = Pose {
            scale: self.scale as f32,
            ignoring: if self.ignoring != NO_INSTANCE {
                self.ignoring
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
        let landed = travel(place.flat(), &frame, pose, probe, &rules);
        let moved = if landed.contacts > 0 {
            landed
        } else {
            travel(place.flat(), &frame, pose, engine_step, &rules)
        };
        let after = moved.pose;
        if moved.crossed > 0 {
            let ratio = f64::from(after.scale) / self.scale;
            self.velocity = unity::to_level(after.forward.as_dvec3()) * speed * ratio;
            self.scale = f64::from(after.scale);
        }
        self.ignoring = if after.ignoring == own {
            NO_INSTANCE
        } else {
            after.ignoring
        };
        let position = unity::to_level(after.position.as_dvec3() + origin);
        (position, moved.contacts > 0)
    }
}
