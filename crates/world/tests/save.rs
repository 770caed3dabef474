//! `save` round trip: every level in `levels/` saved and loaded again is
//! the same world (bit-equal numbers) and renders the same image.

mod common;

use common::{image_of, level, parse};
use scene::{Level, LinkMapping, Placement};
use world::World;

const LEVELS: [&str; 6] = [
    "scene0.txt",
    "scene0-colour.txt",
    "corridor.txt",
    "bunny-igea.txt",
    "bunny-closeup.txt",
    "bunny-portal.txt",
];

/// Compares what a level says, meshes by model name (a reload numbers
/// them in first-use order).
fn assert_same_level(a: &Level, b: &Level) {
    assert_eq!(a.name, b.name);
    assert_eq!(a.instances.len(), b.instances.len());
    for (i, (x, y)) in a.instances.iter().zip(&b.instances).enumerate() {
        assert_eq!(a.mesh_names[x.mesh], b.mesh_names[y.mesh], "instance {i}");
        assert_eq!(x.placement, y.placement, "instance {i}");
        assert_eq!(x.world_from_object, y.world_from_object, "instance {i}");
        assert_eq!(x.albedo, y.albedo, "instance {i}");
        assert_eq!(x.is_portal, y.is_portal, "instance {i}");
        assert_eq!(x.tint, y.tint, "instance {i}");
        assert_eq!(x.name, y.name, "instance {i}");
    }
    assert_eq!(a.links.len(), b.links.len());
    for (x, y) in a.links.iter().zip(&b.links) {
        assert_eq!((x.a, x.b, x.mapping), (y.a, y.b, y.mapping));
        assert_eq!(x.rotation, y.rotation);
    }
    assert_eq!(a.lights, b.lights);
    assert_eq!(a.ambient, b.ambient);
    assert_eq!(a.fog, b.fog);
    assert_eq!(a.terminal, b.terminal);
    assert_eq!(a.start_camera(), b.start_camera());
}

#[test]
fn every_level_saved_loads_to_the_same_world() {
    for name in LEVELS {
        let world = World::new(level(name));
        let text = world.to_level_text();
        let again = parse(&text);
        assert_same_level(world.level(), &again);
        assert_eq!(
            image_of(world.level()),
            image_of(&again),
            "{name}: the same image, pixel for pixel"
        );
        assert_eq!(
            World::new(again).to_level_text(),
            text,
            "{name}: a fixed point"
        );
    }
}

#[test]
fn an_edited_world_saved_loads_to_the_edited_world() {
    let mut world = World::new(level("scene0-colour.txt"));
    world
        .move_instance(
            2,
            Placement {
                position: [-5.0, 0.1, 6.3],
                rotation_deg: [12.5, 0.1, 7.0],
                scale: [0.7, 1.3, 0.9],
            },
        )
        .unwrap();
    world
        .link(15, 14, LinkMapping::Euler([0.0, 170.0, 0.3]))
        .unwrap();
    let mut extra = world.level().instances[1].clone();
    extra.placement.position = [-8.5, -1.5, 2.0];
    extra.albedo = glam::Vec3::new(0.3, 0.7, 0.123);
    world.add_instance(extra).unwrap();
    world.remove_instance(0).unwrap();
    let mut spec = world.level().start_camera();
    spec.eye.x += 0.25;
    spec.up = glam::DVec3::new(0.3, 1.0, -0.2);
    world.set_camera(spec);
    let again = parse(&world.to_level_text());
    assert_same_level(world.level(), &again);
    assert_eq!(image_of(world.level()), image_of(&again));
}

#[test]
fn an_unlinked_portal_is_saved_as_a_surface() {
    let mut world = World::new(level("scene0.txt"));
    world.unlink(14).unwrap();
    let again = parse(&world.to_level_text());
    assert!(again.links.is_empty());
    assert!(!again.instances[14].is_portal && !again.instances[15].is_portal);
    assert_eq!(image_of(world.level()), image_of(&again));
}

#[test]
fn save_writes_a_file_and_reports_where_it_cannot() {
    let world = World::new(level("corridor.txt"));
    let dir = std::env::temp_dir().join(format!("world-save-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("corridor.txt");
    world.save(&path).unwrap();
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        world.to_level_text()
    );
    let err = world.save(&dir.join("missing/x.txt")).unwrap_err();
    assert!(err.to_string().contains("missing"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
