//! The play HUD's mapping toggle: `World::swap_doorway_and_window` turns
//! every doorway link into a window link and back, keeps links with their
//! own rotation, and leaves the world as a fresh build of the swapped level.

mod common;

use common::{assert_fresh, image, level};
use scene::LinkMapping;
use world::World;

#[test]
fn doorway_and_window_swap_and_swap_back() {
    let mut world = World::new(level("scene0-colour.txt"));
    let camera = world.camera();
    let before = image(&mut world, &camera);
    let mappings = |w: &World| {
        w.level()
            .links
            .iter()
            .map(|l| l.mapping)
            .collect::<Vec<_>>()
    };
    assert_eq!(mappings(&world), [LinkMapping::Doorway]);

    assert_eq!(world.swap_doorway_and_window().unwrap(), 1);
    assert_eq!(mappings(&world), [LinkMapping::Window]);
    assert!(
        world.take_dirty().links,
        "the link arrays must be rewritten"
    );
    // The window mapping shows another view through the spheres (the
    // pyramid leaves the right-hand portal, tests/cpu_semantics.rs).
    let swapped = image(&mut world, &camera);
    assert_ne!(
        swapped, before,
        "the swap must change what the portals show"
    );

    assert_eq!(world.swap_doorway_and_window().unwrap(), 1);
    assert_eq!(mappings(&world), [LinkMapping::Doorway]);
    assert_eq!(
        image(&mut world, &camera),
        before,
        "swapping back restores the image"
    );
}

#[test]
fn a_swapped_world_is_a_fresh_build_of_the_swapped_level() {
    let mut world = World::new(level("scene0-colour.txt"));
    world.swap_doorway_and_window().unwrap();
    assert_fresh(&world);
}

#[test]
fn links_with_their_own_rotation_stay() {
    let mut world = World::new(level("scene0-colour.txt"));
    let (a, b) = {
        let l = &world.level().links[0];
        (l.a, l.b)
    };
    let turn = LinkMapping::Euler([0.0, 90.0, 0.0]);
    world.link(a, b, turn).unwrap();
    assert_eq!(world.swap_doorway_and_window().unwrap(), 0);
    assert_eq!(world.level().links[0].mapping, turn);
}
