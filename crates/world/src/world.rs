//! The world: a level and its acceleration data, and the frame call that
//! replaces the build → re-origin → frame → depth check sequence.

use std::path::Path;

use accel::layout::{Frame, STACK_SIZE};
use accel::{BuildQuality, Dirty, FlatScene, Merge, SceneAccel};
use glam::DVec3;
use scene::{CameraSpec, Level, LevelError};
use trace::RenderSettings;

use crate::ball::{BALL_MODEL, Ball};
use crate::physics::Surroundings;
use crate::{Camera, WorldError};

/// A level as it is now plus its acceleration data, always in step: every
/// edit updates both and records which flat arrays it changed.
#[derive(Clone, Debug)]
pub struct World {
    pub(crate) level: Level,
    pub(crate) accel: SceneAccel,
    /// How far the eye may move from the flat arrays' origin before a
    /// frame re-origins at it; 0 re-origins at every new eye.
    reorigin_distance: f64,
    pub(crate) dirty: Dirty,
    /// Thrown balls (`ball`), each an instance of the level.
    pub(crate) balls: Vec<Ball>,
}

impl World {
    /// Builds every mesh's bottom level once and the top level.
    pub fn new(level: Level) -> World {
        World::with_quality(level, BuildQuality::default())
    }

    pub fn with_quality(level: Level, quality: BuildQuality) -> World {
        World::with_merge(level, quality, Merge::Static)
    }

    /// [`World::with_quality`], merging static instances or not
    /// ([`accel::Merge`]); the first edit of an instance undoes merges.
    pub fn with_merge(level: Level, quality: BuildQuality, merge: Merge) -> World {
        let accel = SceneAccel::build_with(&level, quality, merge);
        let mut world = World {
            level,
            accel,
            reorigin_distance: 0.0,
            dirty: Dirty::NONE,
            balls: Vec::new(),
        };
        world.apply_rims();
        world
    }

    pub fn load(path: &Path) -> Result<World, LevelError> {
        Ok(World::new(Level::load(path)?))
    }

    /// The level as it is now.
    pub fn level(&self) -> &Level {
        &self.level
    }

    pub fn accel(&self) -> &SceneAccel {
        &self.accel
    }

    /// The arrays both tracers read.
    pub fn flat(&self) -> &FlatScene {
        &self.accel.flat
    }

    /// The level's start camera (`% Camera:` or the default).
    pub fn camera(&self) -> Camera {
        Camera::from_spec(&self.level.start_camera())
    }

    /// Sets the camera a saved level starts at.
    pub fn set_camera(&mut self, spec: CameraSpec) {
        self.level.camera = Some(spec);
    }

    /// Sets the camera a saved level starts at to `camera`. The level's
    /// own `% Camera:` is kept when it gives exactly this camera: the
    /// target written is `eye + forward`, which reads back as a forward a
    /// rounding away, so a level saved, loaded and saved again would
    /// otherwise change the camera's last digits each time.
    pub fn set_camera_pose(&mut self, camera: &Camera) {
        let current = self.level.start_camera();
        let spec = match Camera::from_spec(&current) == *camera {
            true => current,
            false => camera.spec(),
        };
        self.level.camera = Some(spec);
    }

    /// The world point stored as (0, 0, 0) in the flat arrays.
    pub fn origin(&self) -> DVec3 {
        self.accel.origin()
    }

    /// Re-expresses the flat arrays relative to `origin`.
    pub fn set_origin(&mut self, origin: DVec3) {
        if origin != self.accel.origin() {
            self.accel.set_origin(origin);
            self.dirty = Dirty::ALL;
        }
    }

    /// A frame re-origins only when the eye is further than `distance`
    /// from the origin (a window moving every frame); the default, 0,
    /// re-origins at every new eye (a still render's best precision).
    pub fn set_reorigin_distance(&mut self, distance: f64) {
        self.reorigin_distance = distance.max(0.0);
    }

    /// The frame for `camera`, re-origining at its eye first when it has
    /// moved far enough (camera-relative coordinates keep f32 precision
    /// far from the level origin). Fails only on a BVH deeper than the
    /// traversal stack, which the builder rules out.
    pub fn frame(
        &mut self,
        camera: &Camera,
        settings: &RenderSettings,
    ) -> Result<Frame, WorldError> {
        if (camera.eye - self.origin()).length() > self.reorigin_distance {
            self.set_origin(camera.eye);
        }
        self.flat()
            .check_depth(STACK_SIZE)
            .map_err(WorldError::TooDeep)?;
        Ok(crate::frame(
            &self.level,
            camera,
            settings,
            self.accel.origin(),
        ))
    }

    /// The level and its acceleration data as walking bodies and balls
    /// travel through them.
    pub fn surroundings(&self) -> Surroundings<'_> {
        Surroundings {
            level: &self.level,
            accel: &self.accel,
        }
    }

    /// A frame whose only use is the tracer's tolerances and `max_hops`,
    /// for queries and travel ([`Surroundings::tolerance_frame`]).
    pub(crate) fn tolerance_frame(&self, max_hops: u32) -> Frame {
        self.surroundings().tolerance_frame(max_hops)
    }

    /// The flat arrays changed since the last call (edits and changes of
    /// origin): what a GPU copy must rewrite (`gpu::Renderer::update`).
    pub fn take_dirty(&mut self) -> Dirty {
        std::mem::take(&mut self.dirty)
    }

    /// The balls thrown so far, in throw order.
    pub fn balls(&self) -> &[Ball] {
        &self.balls
    }

    /// Throws a ball from `eye` along `dir` (level coordinates) at
    /// [`crate::THROW_SPEED`]; returns its instance. Needs
    /// [`World::arm_gun`].
    pub fn throw_ball(
        &mut self,
        eye: DVec3,
        dir: DVec3,
        max_hops: u32,
    ) -> Result<usize, WorldError> {
        let mesh = self
            .level
            .mesh_names
            .iter()
            .position(|n| n == BALL_MODEL)
            .ok_or_else(|| WorldError::Model {
                name: BALL_MODEL.into(),
                message: "not loaded (World::arm_gun)".into(),
            })?;
        let (mut ball, position) = Ball::thrown(self.surroundings(), eye, dir, max_hops);
        let sphere = Ball::instance_of(mesh, ball.placement(position));
        ball.instance = self.add_instance(sphere)?;
        self.balls.push(ball);
        Ok(ball.instance)
    }

    /// Advances every ball in flight by one [`crate::STEP_SECONDS`] step;
    /// a ball that falls out of the level is removed.
    pub fn step_balls(&mut self, max_hops: u32) {
        let mut gone = Vec::new();
        for b in 0..self.balls.len() {
            let mut ball = self.balls[b];
            if ball.resting {
                continue;
            }
            let start = DVec3::from_array(self.level.instances[ball.instance].placement.position);
            let position = ball.step(self.surroundings(), start, max_hops);
            let placed = self.move_instance(ball.instance, ball.placement(position));
            if placed.is_err() || ball.fallen_out(position) {
                gone.push(ball.instance);
            }
            self.balls[b] = ball;
        }
        // Highest first, so the indices still to remove stay valid.
        for instance in gone.into_iter().rev() {
            let _ = self.remove_instance(instance);
        }
    }
}
