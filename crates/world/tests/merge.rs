//! Static instances merged into shared trees (`accel::Merge`) trace what
//! their own trees do: the same images within the parity tolerance, and
//! every hit on the instance its triangle came from. Only the edits that
//! could change what merges undo the merges.

mod common;

use accel::{BuildQuality, Merge};
use common::{assert_fresh, assert_fresh_but_refit, level, levels};
use trace::diff::{PARITY_FRACTION, PARITY_THRESHOLD, diff};
use trace::{NO_INSTANCE, RenderSettings, closest_hit, primary_ray};
use world::World;

/// scene0-colour's portals (edits.rs).
const RIGHT_PORTAL: usize = 15;

fn both(name: &str) -> (World, World) {
    let level = level(name);
    let merged = World::with_merge(level.clone(), BuildQuality::default(), Merge::Static);
    let own = World::with_merge(level, BuildQuality::default(), Merge::None);
    (merged, own)
}

#[test]
fn merged_trees_trace_the_images_and_hits_of_their_instances() {
    let settings = RenderSettings {
        width: 160,
        height: 90,
        ..RenderSettings::default()
    };
    // scene0-colour: every wall its own colour, so a merged triangle shaded
    // by its lead's record instead of its owner's shows.
    for name in ["scene0.txt", "scene0-colour.txt", "large.txt"] {
        let (mut merged, mut own) = both(name);
        assert_eq!(own.accel().merged_instances(), 0);
        assert!(merged.accel().merged_instances() > 0, "{name} merges");
        let camera = merged.camera();
        let frame = merged.frame(&camera, &settings).unwrap();
        let own_frame = own.frame(&camera, &settings).unwrap();
        let a = trace::render(merged.flat(), &frame).0;
        let b = trace::render(own.flat(), &own_frame).0;
        let d = diff(&a, &b, PARITY_THRESHOLD);
        assert!(d.within(PARITY_FRACTION), "{name}: {d:?}");

        // The same instance and distance ray for ray, but where the two
        // round differently at a seam between instances.
        let (mut rays, mut other_instance) = (0, 0);
        for y in 0..frame.height {
            for x in 0..frame.width {
                let ray = primary_ray(&frame, x, y, 0);
                let m = closest_hit(merged.flat(), &ray, NO_INSTANCE, frame.edge_tolerance);
                let o = closest_hit(own.flat(), &ray, NO_INSTANCE, own_frame.edge_tolerance);
                rays += 1;
                let (Some(m), Some(o)) = (m, o) else {
                    assert_eq!(m.is_none(), o.is_none(), "{name} ({x}, {y})");
                    continue;
                };
                let source = merged.flat().source_instance(m.instance, m.triangle);
                assert!((m.t - o.t).abs() <= 1e-4 * o.t, "{name} ({x}, {y})");
                other_instance += (source != o.instance) as u32;
            }
        }
        assert!(
            other_instance as f64 <= PARITY_FRACTION * rays as f64,
            "{name}: {other_instance} of {rays} rays hit another instance"
        );
    }
}

#[test]
fn moving_or_adding_a_portal_and_arming_the_gun_keep_the_merges() {
    let mut world = World::new(level("scene0-colour.txt"));
    let merged = world.accel().merged_instances();
    assert!(merged > 0);
    world.arm_gun(&levels().join("models")).unwrap();
    assert_eq!(world.accel().merged_instances(), merged, "gun models added");
    assert_fresh(&world);
    let mut p = world.level().instances[RIGHT_PORTAL].placement;
    p.position[1] += 0.25;
    world.move_instance(RIGHT_PORTAL, p).unwrap();
    assert_eq!(world.accel().merged_instances(), merged, "portal moved");
    assert_fresh_but_refit(&world);
    let mut portal = world.level().instances[RIGHT_PORTAL].clone();
    portal.placement.position[0] -= 1.5;
    portal.name = Some("third".into());
    world.add_instance(portal).unwrap();
    assert_eq!(world.accel().merged_instances(), merged, "portal added");
    assert_fresh_but_refit(&world);
}

#[test]
fn moving_a_merged_instance_or_adding_a_wall_undoes_the_merges() {
    let mut world = World::new(level("scene0-colour.txt"));
    let merged = world.accel().merged_instances();
    assert!(merged > 0);
    let mut wall = world.level().instances[5].clone();
    wall.placement.position[1] += 0.5;
    wall.name = Some("copy".into());
    world.add_instance(wall).unwrap();
    assert_eq!(world.accel().merged_instances(), 0, "wall added");
    assert_fresh_but_refit(&world);

    let mut world = World::new(level("scene0-colour.txt"));
    let mut p = world.level().instances[5].placement;
    p.position[0] += 0.5;
    world.move_instance(5, p).unwrap();
    assert_eq!(world.accel().merged_instances(), 0, "wall moved");
    assert_fresh_but_refit(&world);
}
