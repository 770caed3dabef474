//! Travel through portals under the ray rules: a step is one segment;
//! a crossing maps the rest of it by the link's `M`, so a step's end is
//! `M · (eye + move)` (composed once per crossing), computed here in f64 from
//! the level itself, independently of the flat scene the traveller reads.

use std::path::Path;

use accel::{BuildQuality, SceneAccel};
use glam::{DAffine3, DVec3, Vec3};
use scene::{Level, unity};
use trace::RenderSettings;
use trace::query::{LevelCoords, query};
use trace::travel::{Moved, Pose, TravelRules, travel};
use world::Camera;

fn models() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("levels/models")
}

fn load(name: &str) -> Level {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("levels")
        .join(name);
    Level::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn parse(text: &str) -> Level {
    Level::parse(text, "travel-test", &models()).unwrap_or_else(|e| panic!("{e}"))
}

/// A level flattened around the origin, with the tracer's tolerances.
struct World {
    level: Level,
    accel: SceneAccel,
    frame: accel::layout::Frame,
    coords: LevelCoords,
}

fn world(level: Level) -> World {
    let accel = SceneAccel::build(&level, BuildQuality::default());
    let camera = Camera::look_at(DVec3::ZERO, DVec3::NEG_Z, 60.0);
    let frame = world::frame(&level, &camera, &RenderSettings::default(), accel.origin());
    let coords = LevelCoords {
        origin: accel.origin(),
        frame: scene::LevelFrame::Unity,
    };
    World {
        level,
        accel,
        frame,
        coords,
    }
}

impl World {
    /// One step from `eye` looking along `forward`, level coordinates.
    fn step(&self, pose: Pose, displacement: [f64; 3], radius: f32) -> Moved {
        let rules = TravelRules {
            radius,
            ..TravelRules::default()
        };
        let d = self
            .coords
            .direction_to_flat(DVec3::from_array(displacement));
        travel(&self.accel.flat, &self.frame, pose, d, &rules)
    }

    fn pose(&self, eye: [f64; 3], forward: [f64; 3]) -> Pose {
        Pose::new(
            self.coords.point_to_flat(DVec3::from_array(eye)),
            self.coords.direction_to_flat(DVec3::from_array(forward)),
            Vec3::Y,
        )
    }

    fn eye(&self, moved: &Moved) -> DVec3 {
        self.coords.point_to_level(moved.pose.position)
    }

    fn forward(&self, moved: &Moved) -> DVec3 {
        self.coords.direction_to_level(moved.pose.forward)
    }

    /// `M` for entering portal `entry` (a name, or an index as in `% Link:`),
    /// engine coordinates, f64.
    fn link_map(&self, entry: &str) -> DAffine3 {
        let index = |name: &str| {
            if let Ok(i) = name.parse() {
                return i;
            }
            self.level
                .instances
                .iter()
                .position(|i| i.name.as_deref() == Some(name))
                .unwrap_or_else(|| panic!("no instance {name}"))
        };
        let e = index(entry);
        let x = |i: usize| self.level.instances[i].world_from_object;
        for link in &self.level.links {
            if link.a == e {
                return x(link.b) * DAffine3::from_mat3(link.rotation) * x(link.a).inverse();
            }
            if link.b == e {
                return x(link.a)
                    * DAffine3::from_mat3(link.rotation.inverse())
                    * x(link.b).inverse();
            }
        }
        panic!("{entry} is not linked");
    }
}

/// A level point mapped by engine-space `m`, back in level coordinates.
fn mapped(m: &DAffine3, p: [f64; 3]) -> DVec3 {
    unity::to_level(m.transform_point3(unity::point(p)))
}

fn mapped_dir(m: &DAffine3, d: [f64; 3]) -> DVec3 {
    unity::to_level(m.transform_vector3(unity::direction(d))).normalize()
}

fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
    (a - b).abs().max_element() <= tol
}

/// Two pairs of flat portals in open space: `a1 → b1` throws a body moving
/// +z back along -z, straight into `a2 → b2`. A floor far below keeps the
/// level from being portals only.
const TWO_PAIRS: &str = "
% Link: a1 b1 doorway
% Link: a2 b2 doorway
planeforward 0 0 5 0 0 0 1 1 1 portal=true name=a1
planeforward 20 0 5 0 0 0 1 1 1 portal=true name=b1
planeforward 20 0 0 0 0 0 1 1 1 portal=true name=a2
planeforward 40 0 0 0 0 0 1 1 1 portal=true name=b2
planeup 0 -50 0 0 0 0 100 1 100
";

#[test]
fn the_issue_example_enters_the_right_sphere_and_leaves_the_left() {
    let w = world(load("scene0.txt"));
    let moved = w.step(
        w.pose([0.0, 0.0, 6.0], [0.0, 0.0, 1.0]),
        [0.0, 0.0, 4.0],
        0.2,
    );
    assert_eq!(moved.crossed, 1);
    let m = w.link_map("15");
    let expected = mapped(&m, [0.0, 0.0, 10.0]);
    assert!(
        close(expected, DVec3::new(-7.27, 0.0, 6.98), 1e-9),
        "{expected}"
    );
    assert!(close(w.eye(&moved), expected, 1e-4), "{}", w.eye(&moved));
    assert!(
        close(w.forward(&moved), DVec3::NEG_Z, 1e-6),
        "{}",
        w.forward(&moved)
    );
    assert!((moved.pose.scale - 1.0).abs() < 1e-5);
}

/// The same step in small pieces: the left sphere's far side stays ignored
/// while the body is inside it (without that, the second piece would enter
/// the left sphere from inside and send the body back).
#[test]
fn a_sphere_exit_is_ignored_until_the_body_has_left_it() {
    let scene0 = load("scene0.txt");
    let w = world(scene0);
    let mut pose = w.pose([0.0, 0.0, 6.0], [0.0, 0.0, 1.0]);
    let mut crossed = 0;
    for _ in 0..16 {
        let d = w.coords.direction_to_level(pose.forward) * 0.25;
        let moved = w.step(pose, d.to_array(), 0.2);
        crossed += moved.crossed;
        pose = moved.pose;
    }
    let end = w.coords.point_to_level(pose.position);
    assert_eq!(crossed, 1);
    assert!(close(end, DVec3::new(-7.27, 0.0, 6.98), 1e-4), "{end}");
}

#[test]
fn a_fast_step_crosses_two_portals() {
    let w = world(parse(TWO_PAIRS));
    let moved = w.step(
        w.pose([0.0, 0.0, 4.0], [0.0, 0.0, 1.0]),
        [0.0, 0.0, 7.0],
        0.2,
    );
    assert_eq!(moved.crossed, 2);
    let m = w.link_map("a2") * w.link_map("a1");
    let expected = mapped(&m, [0.0, 0.0, 11.0]);
    assert!(
        close(expected, DVec3::new(40.0, 0.0, 1.0), 1e-9),
        "{expected}"
    );
    assert!(close(w.eye(&moved), expected, 1e-4), "{}", w.eye(&moved));
    let forward = mapped_dir(&m, [0.0, 0.0, 1.0]);
    assert!(
        close(w.forward(&moved), forward, 1e-6),
        "{}",
        w.forward(&moved)
    );
}

/// Steps parallel to a quad portal's normal, just inside and just outside its
/// edge (x = 1): each crosses exactly when the ray query of the same segment
/// enters the portal, and the two sides of the edge differ.
#[test]
fn grazing_a_quad_edge_crosses_exactly_when_the_ray_does() {
    let w = world(parse(TWO_PAIRS));
    let mut seen = [false; 2];
    for k in -20..=20 {
        let x = 1.0 + f64::from(k) * 1e-5;
        let eye = [x, 0.3, 4.0];
        let moved = w.step(w.pose(eye, [0.0, 0.0, 1.0]), [0.0, 0.0, 2.0], 0.2);
        let path = query(
            &w.accel.flat,
            &w.frame,
            w.coords,
            DVec3::from_array(eye),
            DVec3::Z,
            16,
        );
        let ray_enters = path.segments[0]
            .hit
            .is_some_and(|h| h.portal && path.segments[0].t.unwrap() < 2.0);
        assert_eq!(moved.crossed == 1, ray_enters, "x = {x}");
        seen[usize::from(ray_enters)] = true;
    }
    assert_eq!(seen, [true, true], "the sweep straddles the edge");
}

#[test]
fn a_scaling_link_scales_the_body_and_its_speed() {
    let w = world(parse(
        "
% Link: a b doorway
planeforward 0 0 5 0 0 0 1 1 1 portal=true name=a
planeforward 20 0 5 0 0 0 2 2 2 portal=true name=b
planeup 0 -50 0 0 0 0 100 1 100
",
    ));
    let moved = w.step(
        w.pose([0.0, 0.0, 4.0], [0.0, 0.0, 1.0]),
        [0.0, 0.0, 3.0],
        0.2,
    );
    assert_eq!(moved.crossed, 1);
    let m = w.link_map("a");
    let expected = mapped(&m, [0.0, 0.0, 7.0]);
    assert!(
        close(expected, DVec3::new(20.0, 0.0, 1.0), 1e-9),
        "{expected}"
    );
    assert!(close(w.eye(&moved), expected, 1e-4), "{}", w.eye(&moved));
    assert!(
        (moved.pose.scale - 2.0).abs() < 1e-5,
        "{}",
        moved.pose.scale
    );
    assert!(close(w.forward(&moved), DVec3::NEG_Z, 1e-6));
}

/// A wall `x ∈ [-3, 3]` at z = 5 with a portal on it at `portal_z`.
fn wall_with_portal(portal_z: f64) -> World {
    world(parse(&format!(
        "
% Link: a b doorway
planeforward 0 0 5 0 0 0 3 3 1 name=wall
planeforward 0 0 {portal_z} 0 0 0 1 1 1 portal=true name=a
planeforward 20 0 5 0 0 0 1 1 1 portal=true name=b
planeup 0 -50 0 0 0 0 100 1 100
"
    )))
}

#[test]
fn a_portal_on_a_wall_carves_it() {
    // Coplanar with the wall, and a little behind it (within the radius).
    for portal_z in [5.0, 5.05] {
        let w = wall_with_portal(portal_z);
        let moved = w.step(
            w.pose([0.0, 0.0, 4.0], [0.0, 0.0, 1.0]),
            [0.0, 0.0, 3.0],
            0.2,
        );
        assert_eq!(moved.crossed, 1, "portal at z = {portal_z}");
        assert_eq!(moved.contacts, 0, "portal at z = {portal_z}");
    }
    // With no radius the wall in front of the sunken portal stops the body.
    let w = wall_with_portal(5.05);
    let moved = w.step(
        w.pose([0.0, 0.0, 4.0], [0.0, 0.0, 1.0]),
        [0.0, 0.0, 3.0],
        0.0,
    );
    assert_eq!((moved.crossed, moved.contacts), (0, 1));
}

#[test]
fn a_wall_stops_the_body_a_radius_short_and_it_slides() {
    let w = wall_with_portal(5.0);
    // Head-on beside the portal: stops 0.2 before the wall.
    let moved = w.step(
        w.pose([2.0, 0.0, 4.0], [0.0, 0.0, 1.0]),
        [0.0, 0.0, 3.0],
        0.2,
    );
    assert_eq!((moved.crossed, moved.contacts), (0, 1));
    assert!(
        close(w.eye(&moved), DVec3::new(2.0, 0.0, 4.8), 1e-5),
        "{}",
        w.eye(&moved)
    );
    // At a slant: the rest of the step slides along the wall.
    let moved = w.step(
        w.pose([2.0, 0.0, 4.0], [0.0, 0.0, 1.0]),
        [1.0, 0.0, 3.0],
        0.2,
    );
    assert_eq!((moved.crossed, moved.contacts), (0, 1));
    assert!(
        close(w.eye(&moved), DVec3::new(3.0, 0.0, 4.8), 1e-5),
        "{}",
        w.eye(&moved)
    );
}

/// The corridor's two ends are one doorway: walking its length (one step,
/// or many small ones) brings the body back to where it started.
#[test]
fn walking_the_corridor_length_returns_to_the_start() {
    let w = world(load("corridor.txt"));
    let start = w.pose([0.0, 0.0, 1.5], [0.0, 0.0, 1.0]);
    let once = w.step(start, [0.0, 0.0, 10.0], 0.2);
    assert_eq!(once.crossed, 1);
    assert!(
        close(w.eye(&once), DVec3::new(0.0, 0.0, 1.5), 1e-4),
        "{}",
        w.eye(&once)
    );
    assert!(close(w.forward(&once), DVec3::Z, 1e-6));
    let mut pose = start;
    let mut crossed = 0;
    for _ in 0..40 {
        let moved = w.step(pose, [0.0, 0.0, 0.25], 0.2);
        crossed += moved.crossed;
        pose = moved.pose;
    }
    assert_eq!(crossed, 1);
    let end = w.coords.point_to_level(pose.position);
    assert!(close(end, DVec3::new(0.0, 0.0, 1.5), 1e-4), "{end}");
}

/// A link that rolls (a quarter turn about the portal's normal) turns the
/// body's up with it: forward and up are both `M`'s linear part applied.
#[test]
fn a_rolling_link_turns_the_body_up() {
    let w = world(parse(
        "
% Link: a b 0,180,90
planeforward 0 0 5 0 0 0 1 1 1 portal=true name=a
planeforward 20 0 5 0 0 0 1 1 1 portal=true name=b
planeup 0 -50 0 0 0 0 100 1 100
",
    ));
    let moved = w.step(
        w.pose([0.0, 0.0, 4.0], [0.0, 0.0, 1.0]),
        [0.0, 0.0, 3.0],
        0.2,
    );
    assert_eq!(moved.crossed, 1);
    let m = w.link_map("a");
    assert!(
        close(w.eye(&moved), mapped(&m, [0.0, 0.0, 7.0]), 1e-4),
        "{}",
        w.eye(&moved)
    );
    let up = w.coords.direction_to_level(moved.pose.up);
    let expected_up = mapped_dir(&m, [0.0, 1.0, 0.0]);
    assert!(expected_up.y.abs() < 1e-9, "the link rolls: {expected_up}");
    assert!(close(up, expected_up, 1e-6), "{up} against {expected_up}");
}

/// Past the hop limit a portal stops the body as a wall does.
#[test]
fn the_hop_limit_stops_the_body_at_the_next_portal() {
    let w = world(load("corridor.txt"));
    let start = w.pose([0.0, 0.0, 1.5], [0.0, 0.0, 1.0]);
    let rules = TravelRules {
        radius: 0.2,
        max_hops: 1,
    };
    let d = w.coords.direction_to_flat(DVec3::new(0.0, 0.0, 25.0));
    let moved = travel(&w.accel.flat, &w.frame, start, d, &rules);
    assert_eq!((moved.crossed, moved.contacts), (1, 1));
    // Through the north end once, then stopped 0.2 short of it again.
    assert!(
        close(w.eye(&moved), DVec3::new(0.0, 0.0, 9.8), 1e-4),
        "{}",
        w.eye(&moved)
    );
}
