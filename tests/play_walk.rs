//! `raygate play`'s walk mode (`world::walk`) without a window: walls stop
//! the body a radius short, a ledge drops it under gravity to the floor
//! below, ground higher than a step blocks it, the corridor's doorway pair
//! carries it to the far end, and walking the corridor's length brings it
//! back where it started.

use std::path::Path;

use glam::DVec3;
use scene::Level;
use world::walk::{EYE_HEIGHT, GRAVITY, WalkInput, WalkRules, Walker, step};
use world::{Camera, World};

/// Seconds per step: a 30 fps frame.
const DT: f64 = 1.0 / 30.0;

fn models() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/levels/models"))
}

fn corridor() -> World {
    World::load(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/levels/corridor.txt"
    )))
    .expect("corridor")
}

fn world_from(text: &str) -> World {
    World::new(Level::parse(text, "test.txt", models()).expect("level"))
}

/// The eye in level coordinates.
fn eye(w: &Walker) -> DVec3 {
    scene::unity::to_level(w.camera.eye)
}

fn forward(w: &Walker) -> DVec3 {
    scene::unity::to_level(w.camera.forward)
}

/// `steps` steps of `input` under the default rules.
fn walk(world: &World, mut body: Walker, input: WalkInput, steps: usize) -> (Walker, u32) {
    let rules = WalkRules::default();
    let mut crossed = 0;
    for _ in 0..steps {
        body = step(world.surroundings(), &body, input, DT, &rules);
        crossed += body.crossed;
    }
    (body, crossed)
}

fn ahead(distance: f64) -> WalkInput {
    WalkInput {
        forward: distance,
        ..WalkInput::default()
    }
}

/// The corridor's start camera moved to level `x` (a lane beside the cube).
fn corridor_walker(world: &World, x: f64) -> Walker {
    let mut camera = world.camera();
    camera.eye.x = x;
    Walker::new(camera)
}

#[test]
fn the_corridor_start_stands_on_its_floor() {
    let world = corridor();
    let (body, _) = walk(
        &world,
        corridor_walker(&world, 0.6),
        WalkInput::default(),
        3,
    );
    assert!(body.grounded, "{body:?}");
    // The floor is at y = -1, the eye stays EYE_HEIGHT above it.
    assert!(
        (eye(&body).y - (-1.0 + EYE_HEIGHT)).abs() < 1e-4,
        "{body:?}"
    );
}

#[test]
fn walking_into_a_wall_stops_at_the_radius() {
    let world = corridor();
    let start = corridor_walker(&world, 0.0);
    let right = WalkInput {
        right: 0.1,
        ..WalkInput::default()
    };
    // 3 units to the right against the wall at x = 1.
    let (body, _) = walk(&world, start, right, 30);
    let radius = f64::from(WalkRules::default().radius);
    let e = eye(&body);
    assert!((e.x - (1.0 - radius)).abs() < 1e-4, "stopped at {e}");
    assert!((e.z - 1.5).abs() < 1e-4 && (e.y - 0.0).abs() < 1e-4, "{e}");
}

#[test]
fn ground_higher_than_a_step_blocks_the_walk() {
    // The corridor's cube (top 0.5 above the floor) sits on the centre line
    // at z = 5: the walk along x = 0 stops before it.
    let world = corridor();
    let (body, crossed) = walk(&world, corridor_walker(&world, 0.0), ahead(0.1), 60);
    let e = eye(&body);
    assert_eq!(crossed, 0);
    assert!(e.z > 4.5 && e.z < 5.0, "stopped at {e}");
    assert!((e.y - 0.0).abs() < 1e-4, "{e}");
}

#[test]
fn walking_off_a_ledge_falls_to_the_floor_below() {
    let world = world_from(
        "% ModelCount: 2\n% Camera: 0 1 0 0 1 1\n\
         planeup 0 0 0 0 0 0 1 1 1\nplaneup 0 -3 0 0 0 0 5 1 5\n",
    );
    let rules = WalkRules::default();
    let mut body = Walker::new(world.camera());
    let mut airborne = Vec::new();
    // 3 units ahead: off the ledge at z = 1, still over the lower floor.
    for _ in 0..60 {
        body = step(world.surroundings(), &body, ahead(0.05), DT, &rules);
        if !body.grounded {
            airborne.push(eye(&body).y);
        }
    }
    // Off the ledge at z = 1 under gravity: after k steps in the air the
    // eye has dropped g (k dt)^2 / 2 until it lands EYE_HEIGHT above y = -3.
    assert!(airborne.len() > 5, "it never fell: {body:?}");
    for (k, y) in airborne.iter().enumerate() {
        let t = (k + 1) as f64 * DT;
        let expected = (1.0 - 0.5 * GRAVITY * t * t).max(-3.0 + EYE_HEIGHT);
        assert!(
            (y - expected).abs() < 1e-3,
            "step {k}: y {y}, expected {expected}"
        );
    }
    assert!(body.grounded, "{body:?}");
    assert!(
        (eye(&body).y - (-3.0 + EYE_HEIGHT)).abs() < 1e-4,
        "{body:?}"
    );
}

#[test]
fn walking_through_the_corridor_doorway_comes_out_at_the_far_end() {
    let world = corridor();
    // 9 units from z = 1.5: through the north portal at z = 10, out of the
    // south one at z = 0, facing on along +z.
    let (body, crossed) = walk(&world, corridor_walker(&world, 0.6), ahead(0.25), 36);
    let e = eye(&body);
    assert_eq!(crossed, 1, "{body:?}");
    assert!((e - DVec3::new(0.6, 0.0, 0.5)).length() < 1e-3, "{e}");
    assert!((forward(&body) - DVec3::Z).length() < 1e-6, "{body:?}");
    assert!(body.grounded && (body.scale - 1.0).abs() < 1e-6, "{body:?}");
}

#[test]
fn walking_the_corridors_length_comes_back_to_the_start() {
    let world = corridor();
    let start = corridor_walker(&world, 0.6);
    let (body, crossed) = walk(&world, start, ahead(0.25), 40);
    assert_eq!(crossed, 1);
    let (a, b) = (eye(&body), eye(&start));
    assert!((a - b).length() < 1e-3, "{a} against the start {b}");
    assert!((forward(&body) - forward(&start)).length() < 1e-6);
}

#[test]
fn without_gravity_the_body_walks_off_a_ledge_level() {
    let world = world_from(
        "% ModelCount: 2\n% Camera: 0 1 0 0 1 1\n\
         planeup 0 0 0 0 0 0 1 1 1\nplaneup 0 -3 0 0 0 0 5 1 5\n",
    );
    let rules = WalkRules {
        gravity: false,
        ..WalkRules::default()
    };
    let mut body = Walker::new(world.camera());
    for _ in 0..60 {
        body = step(world.surroundings(), &body, ahead(0.05), DT, &rules);
    }
    let e = eye(&body);
    assert!((e - DVec3::new(0.0, 1.0, 3.0)).length() < 1e-4, "{e}");
}

/// A body looking down still walks along the floor, not into it.
#[test]
fn looking_down_does_not_walk_into_the_floor() {
    let world = corridor();
    let mut camera: Camera = corridor_walker(&world, 0.6).camera;
    world::walk::turn_on_floor(&mut camera, 0.0, -1.2, 1.55);
    let (body, _) = walk(&world, Walker::new(camera), ahead(0.1), 10);
    let e = eye(&body);
    assert!((e - DVec3::new(0.6, 0.0, 2.5)).length() < 1e-3, "{e}");
}

#[test]
fn falling_into_a_floor_portal_comes_out_of_its_exit_and_lands_below_it() {
    // A portal lying on the floor under the eye, linked to one 5 above
    // another floor: the body falls through, out of the exit heading down
    // (a doorway turns it about the portals' up) and lands on that floor.
    let world = world_from(
        "% ModelCount: 4\n% Link: hole sky doorway\n% Camera: 0 1 0 0 1 1\n\
         planeup 0 0 0 0 0 0 3 1 3\n\
         planeup 0 0.01 0 0 0 0 0.5 1 0.5 portal=true name=hole\n\
         planeup 10 5 0 0 0 0 0.5 1 0.5 portal=true name=sky\n\
         planeup 10 0 0 0 0 0 3 1 3\n",
    );
    let (body, crossed) = walk(
        &world,
        Walker::new(world.camera()),
        WalkInput::default(),
        90,
    );
    assert_eq!(crossed, 1, "{body:?}");
    assert!(body.grounded, "{body:?}");
    let e = eye(&body);
    assert!(
        (e - DVec3::new(10.0, EYE_HEIGHT, 0.0)).length() < 1e-3,
        "{e}"
    );
    assert!((forward(&body) - DVec3::NEG_Z).length() < 1e-6, "{body:?}");
}
