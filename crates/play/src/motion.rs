//! Moves the camera by one travel step through portals (`trace::travel`,
//! as `raygate walk` does), so the frame rendered after a crossing already
//! shows the view from the mapped pose.

use glam::DVec3;
use trace::RenderSettings;
use trace::travel::{Pose, TravelRules, travel};
use world::{Camera, World};

use crate::pose::LevelPose;

/// What a traveller carries from one step to the next besides its camera.
#[derive(Clone, Copy, Debug)]
pub struct Carried {
    /// Size relative to the start (links that scale change it).
    pub scale: f64,
    /// The exit portal not yet left (`Pose::ignoring`): a camera that stops
    /// inside a sphere portal's exit must not fall back through it next frame.
    pub ignoring: u32,
    /// Portals crossed by the last step.
    pub crossed: u32,
}

impl Default for Carried {
    fn default() -> Carried {
        Carried {
            scale: 1.0,
            ignoring: trace::traverse::NO_INSTANCE,
            crossed: 0,
        }
    }
}

/// The camera after moving by `displacement` (world units); `carried`
/// is updated with the step's scale, exit portal and crossings.
pub fn travel_camera(
    world: &World,
    camera: &Camera,
    carried: &mut Carried,
    displacement: DVec3,
    max_hops: u32,
) -> Camera {
    let origin = world.origin();
    let rules = TravelRules {
        radius: trace::travel::DEFAULT_RADIUS,
        max_hops,
    };
    let settings = RenderSettings {
        max_hops,
        ..RenderSettings::default()
    };
    // Only the tracer's tolerances are read from the frame.
    let frame = world::frame(world.level(), camera, &settings, origin);
    let (_, up) = camera.basis();
    let start = Pose {
        ignoring: carried.ignoring,
        ..Pose::new(
            (camera.eye - origin).as_vec3(),
            camera.forward.as_vec3(),
            up.as_vec3(),
        )
    };
    let moved = travel(world.flat(), &frame, start, displacement.as_vec3(), &rules);
    let pose = moved.pose;
    carried.scale *= pose.scale as f64;
    carried.ignoring = pose.ignoring;
    carried.crossed = moved.crossed;
    Camera {
        eye: pose.position.as_dvec3() + origin,
        forward: pose.forward.as_dvec3().normalize(),
        up: pose.up.as_dvec3().normalize(),
        fov_deg: camera.fov_deg,
    }
}

/// The camera's pose in level coordinates, with the traveller's scale.
pub fn level_pose(camera: &Camera, carried: &Carried, frame: scene::LevelFrame) -> LevelPose {
    let (_, up) = camera.basis();
    LevelPose {
        eye: frame.to_level(camera.eye),
        forward: frame.to_level(camera.forward),
        up: frame.to_level(up),
        scale: carried.scale,
        crossed: carried.crossed,
    }
}
