//! The portal gun and thrown balls in `levels/gun-room.txt`: a room with
//! its left wall at x = -6 (facing +x), right wall at x = 6, floor y = 0,
//! ceiling y = 4, front and back walls at z = ±4, and a 1 × 1 × 1 pedestal
//! centred at (0, 0.5, 2). Level coordinates throughout.

mod common;

use glam::DVec3;
use scene::{Instance, LinkMapping, Placement};
use world::{
    BALL_RADIUS, DEFAULT_PORTAL_SIZE, GRAVITY, PortalColour, Refusal, STEP_SECONDS, SURFACE_OFFSET,
    World,
};

const ONE: PortalColour = PortalColour::One;
const TWO: PortalColour = PortalColour::Two;
const HOPS: u32 = 16;

fn room() -> World {
    let mut world = World::new(common::level("gun-room.txt"));
    world.arm_gun(&common::levels().join("models")).unwrap();
    world
}

fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
    (a - b).length() <= tol
}

fn assert_close(a: DVec3, b: DVec3, tol: f64) {
    assert!(close(a, b, tol), "{a} is not within {tol} of {b}");
}

/// A portal instance's centre and corners in level coordinates.
fn corners(world: &World, instance: usize) -> [DVec3; 4] {
    let x = world.level().instances[instance].world_from_object;
    [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]
        .map(|(u, v)| scene::unity::to_level(x.transform_point3(DVec3::new(u, v, 0.0))))
}

fn shoot(world: &mut World, colour: PortalColour, eye: DVec3, at: DVec3) -> world::Placed {
    world
        .shoot_portal(colour, eye, at - eye, HOPS)
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_portal_fits_where_shot_upright_on_a_wall_facing_out() {
    let mut world = room();
    let eye = DVec3::new(0.0, 1.5, 0.0);
    let placed = shoot(&mut world, ONE, eye, DVec3::new(-6.0, 2.0, 0.5));
    assert_close(placed.centre, DVec3::new(-6.0, 2.0, 0.5), 1e-4);
    assert_close(placed.normal, DVec3::X, 1e-9);
    assert_close(placed.up, DVec3::Y, 1e-9);
    assert!(placed.slid < 1e-4, "slid {}", placed.slid);
    assert!(!placed.linked);
    // The quad itself: 1 × 2, upright, just in front of the wall.
    let [a, b, c, d] = corners(&world, placed.instance);
    let x = -6.0 + SURFACE_OFFSET;
    let [w, h] = DEFAULT_PORTAL_SIZE;
    for p in [a, b, c, d] {
        assert!((p.x - x).abs() < 1e-9, "{p}");
    }
    assert!(((b - a).length() - w).abs() < 1e-9);
    assert!(((d - a).length() - h).abs() < 1e-9);
    assert_close(d - a, DVec3::Y * h, 1e-9);
    let inst = &world.level().instances[placed.instance];
    assert_eq!(inst.name.as_deref(), Some("portal1"));
    assert!(inst.is_portal);
}

#[test]
fn on_a_floor_the_portal_is_turned_to_the_shot() {
    let mut world = room();
    let eye = DVec3::new(0.0, 1.5, -1.0);
    let at = DVec3::new(-0.9, 0.0, 0.2);
    let placed = shoot(&mut world, TWO, eye, at);
    assert_close(placed.centre, at, 1e-4);
    assert_close(placed.normal, DVec3::Y, 1e-9);
    let along = DVec3::new(at.x - eye.x, 0.0, at.z - eye.z).normalize();
    // The shot's direction comes back from the f32 query.
    assert_close(placed.up, along, 1e-6);
    // The quad's up edge runs along the shot's floor direction.
    let [a, _, _, d] = corners(&world, placed.instance);
    assert_close((d - a).normalize(), along, 1e-6);
}

#[test]
fn a_shot_near_an_edge_slides_the_portal_inside_the_wall() {
    let mut world = room();
    let eye = DVec3::new(0.0, 1.5, 0.0);
    let at = DVec3::new(-6.0, 3.8, 3.7);
    let placed = shoot(&mut world, ONE, eye, at);
    // The wall spans y 0..4 and z -4..4; a 1 × 2 portal's centre may go
    // up to y = 4 - 1 and z = 4 - 0.5.
    let [w, h] = DEFAULT_PORTAL_SIZE;
    let expected = DVec3::new(-6.0, 4.0 - h / 2.0, 4.0 - w / 2.0);
    assert_close(placed.centre, expected, 1e-4);
    assert!((placed.slid - (at - expected).length()).abs() < 1e-4);
    for p in corners(&world, placed.instance) {
        assert!(
            p.y <= 4.0 + 1e-9 && p.z <= 4.0 + 1e-9,
            "{p} is off the wall"
        );
    }
}

#[test]
fn refusals_change_nothing() {
    let mut world = room();
    let count = world.level().instances.len();
    let eye = DVec3::new(0.0, 0.5, 0.0);
    // The pedestal's faces are 1 × 1.
    let too_small = world.shoot_portal(ONE, eye, DVec3::Z, HOPS);
    assert_eq!(
        too_small,
        Err(Refusal::TooSmall {
            size: DEFAULT_PORTAL_SIZE
        })
    );
    // Behind the back wall, looking away from the room.
    let outside = DVec3::new(0.0, 1.5, -10.0);
    assert_eq!(
        world.shoot_portal(ONE, outside, DVec3::NEG_Z, HOPS),
        Err(Refusal::Nothing)
    );
    assert_eq!(world.level().instances.len(), count);

    let eye = DVec3::new(0.0, 1.5, 0.0);
    shoot(&mut world, ONE, eye, DVec3::new(-6.0, 2.0, 0.0));
    let count = world.level().instances.len();
    // Half a width along the wall from portal 1: the two would overlap.
    let overlapping = world.shoot_portal(TWO, eye, DVec3::new(-6.0, 2.0, 0.6) - eye, HOPS);
    assert_eq!(overlapping, Err(Refusal::Overlaps));
    // Portal 1 has no partner yet: a shot at it ends on a portal.
    let on_portal = world.shoot_portal(TWO, eye, DVec3::new(-6.0, 2.0, 0.0) - eye, HOPS);
    assert_eq!(on_portal, Err(Refusal::Portal));
    assert_eq!(world.level().instances.len(), count);
    assert!(world.gun_portal(TWO).is_none());
    // Beside it, clear of it, portal 2 fits.
    shoot(&mut world, TWO, eye, DVec3::new(-6.0, 2.0, 1.5));
    for m in [Refusal::Nothing, Refusal::Overlaps, Refusal::Portal] {
        assert!(!m.to_string().is_empty());
    }
}

#[test]
fn a_second_shot_moves_the_portal_of_its_colour_and_the_pair_is_a_doorway() {
    let mut world = room();
    let eye = DVec3::new(0.0, 1.5, 0.0);
    let first = shoot(&mut world, ONE, eye, DVec3::new(-6.0, 2.0, 0.0));
    let count = world.level().instances.len();
    let again = shoot(&mut world, ONE, eye, DVec3::new(-6.0, 2.0, -2.0));
    assert_eq!(again.instance, first.instance);
    assert_eq!(world.level().instances.len(), count);
    assert_close(again.centre, DVec3::new(-6.0, 2.0, -2.0), 1e-4);
    assert!(world.level().links.is_empty());

    let two = shoot(&mut world, TWO, eye, DVec3::new(6.0, 2.0, 0.0));
    assert!(two.linked);
    let links = &world.level().links;
    assert_eq!(links.len(), 1);
    let pair = [links[0].a, links[0].b];
    assert!(pair.contains(&first.instance) && pair.contains(&two.instance));
    assert_eq!(links[0].mapping, LinkMapping::Doorway);
    // Moving a linked portal keeps the link.
    shoot(&mut world, TWO, eye, DVec3::new(6.0, 2.0, 1.0));
    assert_eq!(world.level().links.len(), 1);
}

#[test]
fn a_shot_through_a_portal_lands_on_the_far_side() {
    let mut world = room();
    let eye = DVec3::new(0.0, 2.8, 0.0);
    shoot(&mut world, ONE, eye, DVec3::new(-6.0, 2.0, 0.0));
    shoot(&mut world, TWO, eye, DVec3::new(6.0, 2.0, 0.0));
    // Into portal 2 (right wall) heading +x and down: the doorway sends it
    // out of portal 1 (left wall) heading +x, down at the same slope, so it
    // meets the floor 1.2 / slope beyond the left wall.
    let entry = DVec3::new(6.0 - SURFACE_OFFSET, 1.2, 0.0);
    let dir = entry - eye;
    let slope = -dir.y / dir.x;
    let placed = world.shoot_portal(ONE, eye, dir, HOPS).unwrap();
    let landing = DVec3::new(-6.0 + SURFACE_OFFSET + 1.2 / slope, 0.0, 0.0);
    assert_close(placed.centre, landing, 1e-3);
    assert_close(placed.normal, DVec3::Y, 1e-9);
    assert_close(placed.up, DVec3::X, 1e-6);
    // With no hops allowed the same shot ends on portal 2.
    let mut world2 = room();
    shoot(&mut world2, ONE, eye, DVec3::new(-6.0, 2.0, 0.0));
    shoot(&mut world2, TWO, eye, DVec3::new(6.0, 2.0, 0.0));
    assert_eq!(
        world2.shoot_portal(ONE, eye, dir, 0),
        Err(Refusal::HopLimit)
    );
}

#[test]
fn a_portal_size_key_sizes_the_portal() {
    let text = std::fs::read_to_string(common::levels().join("gun-room.txt")).unwrap();
    let level = common::parse(&format!("% PortalSize: 0.5 0.75\n{text}"));
    let mut world = World::new(level);
    world.arm_gun(&common::levels().join("models")).unwrap();
    let placed = shoot(
        &mut world,
        ONE,
        DVec3::new(0.0, 0.5, 0.0),
        DVec3::new(0.0, 0.5, 1.5),
    );
    // Now it fits on the pedestal's 1 × 1 face.
    assert_close(placed.normal, DVec3::NEG_Z, 1e-9);
    let [a, b, _, d] = corners(&world, placed.instance);
    assert!(((b - a).length() - 0.5).abs() < 1e-9);
    assert!(((d - a).length() - 0.75).abs() < 1e-9);
    assert!(world.to_level_text().contains("% PortalSize: 0.5 0.75"));
}

/// The free-flight position of a ball thrown from `p0` at `v0`, `t`
/// seconds later.
fn parabola(p0: DVec3, v0: DVec3, t: f64) -> DVec3 {
    p0 + v0 * t + DVec3::new(0.0, -0.5 * GRAVITY * t * t, 0.0)
}

fn ball_position(world: &World, index: usize) -> DVec3 {
    let ball = world.balls()[index];
    DVec3::from_array(world.level().instances[ball.instance].placement.position)
}

#[test]
fn a_ball_falls_under_gravity_and_rests_on_the_floor() {
    let mut world = room();
    let eye = DVec3::new(0.0, 1.5, -2.0);
    let dir = DVec3::new(0.0, -0.5, 1.0).normalize();
    world.throw_ball(eye, dir, HOPS).unwrap();
    let p0 = ball_position(&world, 0);
    assert_close(p0, eye + dir * world::LAUNCH_DISTANCE, 1e-5);
    let v0 = dir * world::THROW_SPEED;
    let mut steps = 0;
    while !world.balls()[0].resting {
        world.step_balls(HOPS);
        steps += 1;
        assert!(steps < 1000, "the ball never landed");
        if !world.balls()[0].resting {
            let t = steps as f64 * STEP_SECONDS;
            assert_close(ball_position(&world, 0), parabola(p0, v0, t), 1e-4);
        }
    }
    let rest = ball_position(&world, 0);
    assert!((rest.y - BALL_RADIUS).abs() < 1e-4, "rests at {rest}");
    // It landed in the step in which the parabola meets y = radius.
    let t = steps as f64 * STEP_SECONDS;
    assert!(parabola(p0, v0, t).y <= BALL_RADIUS);
    assert!(parabola(p0, v0, t - STEP_SECONDS).y > BALL_RADIUS);
    // At rest it stays.
    world.step_balls(HOPS);
    assert_eq!(ball_position(&world, 0), rest);
}

/// Throws a ball from `eye` along `dir` and steps it until it has
/// crossed a portal; returns the velocity free flight would have at that
/// step and the ball after it.
fn throw_through(world: &mut World, eye: DVec3, dir: DVec3) -> (DVec3, world::Ball, DVec3) {
    world.throw_ball(eye, dir, HOPS).unwrap();
    let mut steps = 0;
    loop {
        let before = ball_position(world, 0);
        world.step_balls(HOPS);
        steps += 1;
        let after = ball_position(world, 0);
        assert!(!world.balls()[0].resting, "the ball stopped at {after}");
        if (after - before).length() > 1.0 {
            let t = steps as f64 * STEP_SECONDS;
            let free = dir * world::THROW_SPEED + DVec3::new(0.0, -GRAVITY * t, 0.0);
            return (free, world.balls()[0], after);
        }
        assert!(steps < 200, "the ball never crossed");
    }
}

#[test]
fn a_ball_keeps_its_velocity_through_the_gun_portals() {
    let mut world = room();
    let eye = DVec3::new(0.0, 2.0, 0.0);
    shoot(&mut world, ONE, eye, DVec3::new(-6.0, 2.0, 0.0));
    shoot(&mut world, TWO, eye, DVec3::new(6.0, 2.0, 0.0));
    let dir = DVec3::new(1.0, 0.4, 0.0).normalize();
    let (free, ball, after) = throw_through(&mut world, eye, dir);
    // Right wall to left wall as a doorway: +x stays +x, y is kept.
    assert!(after.x < -5.0, "came out at {after}");
    assert_close(ball.velocity, free, 1e-3);
    assert!((ball.scale - 1.0).abs() < 1e-6);
}

#[test]
fn a_scaled_link_scales_the_ball_and_its_speed() {
    let mut world = room();
    let quad = world
        .model(world::PORTAL_MODEL, &common::levels().join("models"))
        .unwrap();
    let portal = |x: f64, ry: f64, s: f64| Instance {
        mesh: quad,
        world_from_object: Default::default(),
        placement: Placement {
            position: [x, 2.0, 0.0],
            rotation_deg: [0.0, ry, 0.0],
            scale: [s, 2.0 * s, s],
        },
        albedo: glam::Vec3::ONE,
        is_portal: true,
        tint: 0.0,
        mirror: 0.0,
        name: None,
        line: 0,
    };
    // Level +z forward turned by ry: -90 faces -x (right wall), 90 faces +x.
    let small = world.add_instance(portal(5.99, -90.0, 1.0)).unwrap();
    let big = world.add_instance(portal(-5.99, 90.0, 1.5)).unwrap();
    world.link(small, big, LinkMapping::Doorway).unwrap();
    let eye = DVec3::new(0.0, 2.0, 0.0);
    let dir = DVec3::new(1.0, 0.4, 0.0).normalize();
    let (free, ball, after) = throw_through(&mut world, eye, dir);
    assert!(after.x < -5.0, "came out at {after}");
    assert!((ball.scale - 1.5).abs() < 1e-4, "scale {}", ball.scale);
    let speed = ball.velocity.length();
    assert!(
        (speed - 1.5 * free.length()).abs() < 1e-2,
        "{speed} vs {}",
        free.length()
    );
    assert_close(ball.velocity.normalize(), free.normalize(), 1e-3);
    let radius = world.level().instances[ball.instance].placement.scale[0];
    assert!((radius - 1.5 * BALL_RADIUS).abs() < 1e-5);
}

#[test]
fn a_saved_gun_level_loads_to_the_same_world() {
    let mut world = room();
    let eye = DVec3::new(0.0, 1.5, 0.0);
    shoot(&mut world, ONE, eye, DVec3::new(-6.0, 2.0, 0.0));
    shoot(&mut world, TWO, eye, DVec3::new(6.0, 2.0, 1.0));
    world
        .throw_ball(eye, DVec3::new(0.2, -0.5, 1.0), HOPS)
        .unwrap();
    for _ in 0..5 {
        world.step_balls(HOPS);
    }
    let text = world.to_level_text();
    let mut loaded = World::new(common::parse(&text));
    // The gun finds its portals again by name and goes on with them.
    assert_eq!(loaded.gun_portal(ONE), world.gun_portal(ONE));
    assert_eq!(loaded.gun_portal(TWO), world.gun_portal(TWO));
    assert_eq!(loaded.level().links.len(), 1);
    let camera = world::Camera::look_at(
        scene::unity::point([0.0, 1.5, -3.5]),
        scene::unity::point([3.0, 1.5, 0.0]),
        70.0,
    );
    assert_eq!(
        common::image(&mut world, &camera),
        common::image(&mut loaded, &camera)
    );
}

/// The quad sits `SURFACE_OFFSET` in front of its wall: rays into its
/// inside hit it, not the wall, even at grazing angles (no z-fighting).
#[test]
fn rays_into_the_portal_hit_it_before_the_wall_even_grazing() {
    let mut world = room();
    let eye = DVec3::new(0.0, 2.0, 0.0);
    let placed = shoot(&mut world, ONE, eye, DVec3::new(-6.0, 2.0, 0.0));
    let frame = world.frame(&world.camera(), &common::settings()).unwrap();
    let coords = trace::query::LevelCoords {
        origin: world.origin(),
        frame: scene::LevelFrame::Unity,
    };
    let mut rays = 0;
    // Eyes along the room, from the far wall to 0.05 off the left wall
    // (about 1° from grazing), aimed at points inside the portal.
    for eye in [
        DVec3::new(5.5, 1.0, 0.0),
        DVec3::new(0.0, 3.5, 3.5),
        DVec3::new(-5.5, 2.0, 3.9),
        DVec3::new(-5.95, 2.5, -3.9),
    ] {
        for (u, v) in [(0.0, 0.0), (0.4, 0.9), (-0.4, -0.9), (0.3, -0.5)] {
            // On the quad itself, in front of the wall.
            let on_quad = placed.centre + placed.normal * SURFACE_OFFSET;
            let target = on_quad + placed.right * u + placed.up * v;
            let path = trace::query::query(world.flat(), &frame, coords, eye, target - eye, 0);
            let hit = path.segments[0].hit.expect("a hit");
            assert_eq!(
                hit.instance as usize, placed.instance,
                "from {eye} at {target}"
            );
            rays += 1;
        }
    }
    assert_eq!(rays, 16);
}

/// The crosshair's question, asked before the click: `aim_portal` answers
/// what `shoot_portal` would do from the same shot, and changes nothing.
#[test]
fn aiming_tells_what_a_shot_would_do_without_placing_it() {
    let mut world = room();
    let eye = DVec3::new(0.0, 1.5, 0.0);
    let shots = [
        (DVec3::new(-6.0, 2.0, 0.5), true),  // the left wall
        (DVec3::new(0.0, 1.0, 2.0), false),  // the pedestal: too small
        (DVec3::new(0.0, 100.0, 0.0), true), // the ceiling
        (DVec3::new(6.0, 2.0, 0.5), true),   // the right wall
    ];
    for (at, placeable) in shots {
        let before = world.level().instances.len();
        let aimed = world.aim_portal(ONE, eye, at - eye, HOPS);
        assert_eq!(
            world.level().instances.len(),
            before,
            "aiming placed something"
        );
        assert_eq!(aimed.is_ok(), placeable, "aim at {at}: {:?}", aimed.err());
        let shot = world.shoot_portal(ONE, eye, at - eye, HOPS);
        assert_eq!(shot.is_ok(), aimed.is_ok(), "aim and shot disagree at {at}");
        if let (Ok((aim, _)), Ok(placed)) = (aimed, shot) {
            assert_close(aim.centre, placed.centre, 1e-12);
        }
    }
    // Aiming at the gun's own portal is refused like the shot.
    let placed = world.gun_portal(ONE).expect("portal 1");
    let centre = corners(&world, placed).iter().sum::<DVec3>() / 4.0;
    assert!(matches!(
        world.aim_portal(TWO, eye, centre - eye, HOPS),
        Err(Refusal::Portal)
    ));
}
