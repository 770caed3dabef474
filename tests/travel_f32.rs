//! What can travel in f32: a link that scales past the travel bound is
//! refused at load, a step whose end the bound does not allow stops where
//! it began, and a step too long to square in f32 still travels.

use std::path::Path;

use accel::{BuildQuality, SceneAccel};
use glam::{DVec3, Vec3};
use scene::Level;
use trace::RenderSettings;
use trace::query::LevelCoords;
use trace::travel::{Moved, Pose, TravelRules, travel, travels};
use world::Camera;

fn parse(text: &str) -> Result<Level, scene::level::LevelError> {
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("levels/models");
    Level::parse(text, "travel-f32", &models)
}

/// Portal `a` at z = 5 (scale 1) linked to `b` of scale `b_scale` at x = 20.
fn scaled_pair(b_scale: &str) -> String {
    format!(
        "% Link: a b doorway
planeforward 0 0 5 0 0 0 1 1 1 portal=true name=a
planeforward 20 0 5 0 0 0 {b_scale} {b_scale} {b_scale} portal=true name=b
planeup 0 -50 0 0 0 0 100 1 100
"
    )
}

/// One step of a body of `scale` at level point `eye` moving +z by `dz`.
fn step(level: &Level, eye: [f64; 3], scale: f32, dz: f64) -> Moved {
    let accel = SceneAccel::build(level, BuildQuality::default());
    let camera = Camera::look_at(DVec3::ZERO, DVec3::NEG_Z, 60.0);
    let frame = world::frame(level, &camera, &RenderSettings::default(), accel.origin());
    let coords = LevelCoords {
        origin: accel.origin(),
        frame: level.frame,
    };
    let start = Pose {
        scale,
        ..Pose::new(
            coords.point_to_flat(DVec3::from_array(eye)),
            coords.direction_to_flat(DVec3::Z),
            Vec3::Y,
        )
    };
    let d = coords.direction_to_flat(DVec3::new(0.0, 0.0, dz));
    travel(&accel.flat, &frame, start, d, &TravelRules::default())
}

#[test]
fn a_link_scaling_past_the_travel_bound_is_refused_at_load() {
    // 1e-7 and its inverse are well within the coordinate bound, but a body
    // crossing twice would square to 0 in f32 (the pose became NaN).
    let err = parse(&scaled_pair("1e-7"))
        .expect_err("refused")
        .to_string();
    assert!(err.contains("factor of at most 1e6"), "{err}");
    parse(&scaled_pair("1e-5")).expect("a factor of 1e5 travels");
}

#[test]
fn a_step_whose_end_leaves_the_travel_bound_stops_where_it_began() {
    let level = parse(&scaled_pair("1e-4")).unwrap();
    // Scale 1e-3 through a 1e-4 link would be 1e-7: beyond the bound.
    let moved = step(&level, [0.0, 0.0, 4.0], 1e-3, 3.0);
    assert_eq!(moved.crossed, 0, "{moved:?}");
    assert!(moved.contacts > 0, "stopped as at a wall: {moved:?}");
    assert_eq!(moved.pose.scale, 1e-3);
    assert!(travels(&moved.pose));
    // At scale 1 the same step crosses and stays within the bound.
    let moved = step(&level, [0.0, 0.0, 4.0], 1.0, 3.0);
    assert_eq!(moved.crossed, 1, "{moved:?}");
    assert!(travels(&moved.pose), "{moved:?}");
}

#[test]
fn a_step_too_long_to_square_in_f32_still_travels() {
    let level = parse(&scaled_pair("1")).unwrap();
    // 1e25 squared overflows f32: the step used to return the start pose.
    let moved = step(&level, [0.0, 0.0, 4.0], 1.0, 1e25);
    assert_eq!(moved.crossed, 1, "{moved:?}");
    assert!(travels(&moved.pose), "{moved:?}");
    assert!(moved.pose.position.length() > 1e24, "{moved:?}");
}
