//! After every kind of edit the world's flat scene equals a fresh build of
//! the edited level, array for array (a move may refit the top level
//! instead: then it must trace the same image), and the dirty set names exactly the
//! arrays the edit changed.

mod common;

use accel::{BuildQuality, Dirty, Merge, SceneAccel};
use common::{assert_fresh, assert_fresh_but_refit, image, level};
use scene::{Instance, LinkMapping, Placement};
use world::{World, WorldError};

const INSTANCES_TLAS: Dirty = Dirty {
    instances: true,
    links: false,
    tlas: true,
};
const RELINKED: Dirty = Dirty {
    instances: true,
    links: true,
    tlas: false,
};

/// scene0-colour's instances: 2 is the blue sphere, 14 and 15 the portals.
const SPHERE: usize = 2;
const LEFT_PORTAL: usize = 14;
const RIGHT_PORTAL: usize = 15;

fn scene0() -> World {
    World::new(level("scene0-colour.txt"))
}

fn moved(p: Placement) -> Placement {
    Placement {
        position: [
            p.position[0] + 1.25,
            p.position[1] + 0.5,
            p.position[2] - 0.75,
        ],
        rotation_deg: [10.0, 35.0, -5.0],
        scale: [p.scale[0] * 1.5, p.scale[1] * 0.75, p.scale[2]],
    }
}

#[test]
fn moving_an_instance_matches_a_fresh_build_and_dirties_instances_and_the_top_level() {
    let mut world = scene0();
    let before = image(&mut world.clone(), &world.camera());
    let p = world.level().instances[SPHERE].placement;
    world.move_instance(SPHERE, moved(p)).unwrap();
    assert_eq!(world.take_dirty(), INSTANCES_TLAS);
    assert_fresh_but_refit(&world);
    let after = image(&mut world.clone(), &world.camera());
    assert_ne!(before, after, "the sphere is in view: moving it must show");
}

#[test]
fn moving_a_portal_rewrites_its_links_too() {
    let mut world = scene0();
    let p = world.level().instances[RIGHT_PORTAL].placement;
    world.move_instance(RIGHT_PORTAL, moved(p)).unwrap();
    assert_eq!(world.take_dirty(), Dirty::ALL);
    assert_fresh_but_refit(&world);
}

#[test]
fn adding_an_instance_keeps_the_bottom_levels() {
    let mut world = scene0();
    // Those of an unmerged build: the first edit undoes the merges.
    let unmerged = SceneAccel::build_with(world.level(), BuildQuality::default(), Merge::None);
    let blas = unmerged.flat.blas_nodes;
    let mut copy = world.level().instances[SPHERE].clone();
    copy.placement.position = [-8.0, -1.0, 3.0];
    copy.name = Some("second".into());
    let index = world.add_instance(copy).unwrap();
    assert_eq!(index, 16);
    assert_eq!(world.take_dirty(), INSTANCES_TLAS);
    assert_eq!(world.flat().blas_nodes, blas);
    // The new leaf is inserted into the top level rather than rebuilt.
    assert_fresh_but_refit(&world);
}

#[test]
fn removing_an_instance_renumbers_the_links() {
    let mut world = scene0();
    world.remove_instance(SPHERE).unwrap();
    assert_eq!(world.take_dirty(), Dirty::ALL);
    let links = &world.level().links;
    assert_eq!(
        (links[0].a, links[0].b),
        (LEFT_PORTAL - 1, RIGHT_PORTAL - 1)
    );
    assert_fresh_but_refit(&world);
}

#[test]
fn removing_a_portal_drops_its_link() {
    let mut world = scene0();
    world.remove_instance(LEFT_PORTAL).unwrap();
    world.take_dirty();
    assert!(world.level().links.is_empty());
    assert!(world.flat().links.is_empty());
    assert_fresh_but_refit(&world);
}

#[test]
fn relinking_as_window_or_any_rotation_touches_only_links_and_instances() {
    for mapping in [
        LinkMapping::Window,
        LinkMapping::Euler([0.0, 90.0, 30.0]),
        LinkMapping::Doorway,
    ] {
        let mut world = scene0();
        world.link(RIGHT_PORTAL, LEFT_PORTAL, mapping).unwrap();
        assert_eq!(world.take_dirty(), RELINKED, "{mapping:?}");
        assert_eq!(world.level().links.len(), 1, "the old link is replaced");
        assert_fresh(&world);
    }
}

#[test]
fn placing_and_unlinking_portals() {
    let mut world = scene0();
    world.unlink(LEFT_PORTAL).unwrap();
    assert_eq!(world.take_dirty(), RELINKED);
    assert_fresh(&world);
    let quad = world.level().instances[3].mesh;
    let portal = Instance {
        mesh: quad,
        world_from_object: glam::DAffine3::IDENTITY,
        placement: Placement {
            position: [2.9, 0.0, 6.0],
            rotation_deg: [0.0; 3],
            scale: [1.0, 1.0, 0.5],
        },
        albedo: glam::Vec3::ONE,
        is_portal: true,
        tint: 0.25,
        mirror: 0.0,
        name: Some("gun".into()),
        line: 0,
    };
    let index = world
        .place_portal(portal, RIGHT_PORTAL, LinkMapping::Doorway)
        .unwrap();
    assert_eq!(world.take_dirty(), Dirty::ALL);
    let link = &world.level().links[0];
    assert_eq!((link.a, link.b), (index, RIGHT_PORTAL));
    assert_fresh_but_refit(&world);
}

#[test]
fn refused_edits_change_nothing() {
    let mut world = scene0();
    let flat = world.flat().clone();
    let zero = Placement {
        scale: [1.0, 0.0, 1.0],
        ..world.level().instances[SPHERE].placement
    };
    assert!(matches!(
        world.move_instance(SPHERE, zero),
        Err(WorldError::BadPlacement { .. })
    ));
    let far = Placement {
        position: [1e31, 0.0, 0.0],
        ..world.level().instances[SPHERE].placement
    };
    assert!(
        matches!(
            world.move_instance(SPHERE, far),
            Err(WorldError::BadPlacement { .. })
        ),
        "a position beyond the coordinate bound"
    );
    assert_eq!(
        world.link(SPHERE, LEFT_PORTAL, LinkMapping::Doorway),
        Err(WorldError::NotAPortal(SPHERE))
    );
    assert_eq!(
        world.link(LEFT_PORTAL, LEFT_PORTAL, LinkMapping::Window),
        Err(WorldError::SelfLink(LEFT_PORTAL))
    );
    assert!(matches!(
        world.remove_instance(99),
        Err(WorldError::NoInstance { index: 99, .. })
    ));
    let mut named = world.level().instances[SPHERE].clone();
    named.name = Some("12".into());
    assert_eq!(
        world.add_instance(named),
        Err(WorldError::BadName("12".into()))
    );
    let huge = world.level().instances[SPHERE].clone();
    assert!(
        world
            .place_portal(
                Instance {
                    placement: Placement {
                        scale: [1e-30; 3],
                        ..huge.placement
                    },
                    ..huge
                },
                RIGHT_PORTAL,
                LinkMapping::Doorway,
            )
            .is_err()
    );
    assert_eq!(world.take_dirty(), Dirty::NONE);
    common::assert_same_flat(world.flat(), &flat);
    assert_eq!(world.level().instances.len(), 16);
}

#[test]
fn a_frame_reorigins_only_for_a_new_eye_and_says_so() {
    let mut world = scene0();
    let camera = world.camera();
    image(&mut world, &camera);
    assert_eq!(world.take_dirty(), Dirty::ALL);
    assert_eq!(world.origin(), camera.eye);
    image(&mut world, &camera);
    assert_eq!(world.take_dirty(), Dirty::NONE);
    world.set_reorigin_distance(1.0);
    let mut near = camera;
    near.eye.x += 0.5;
    image(&mut world, &near);
    assert_eq!(world.take_dirty(), Dirty::NONE, "within the distance");
    near.eye.x += 1.0;
    image(&mut world, &near);
    assert_eq!(world.take_dirty(), Dirty::ALL);
}
