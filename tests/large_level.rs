//! `levels/large.txt`: the committed file is what its generator
//! (`examples/gen_large_level/main.rs`) writes, and it is the level the seed
//! asks for: at least 20 rooms and 40 portals of every kind, all linked,
//! over a million triangles once instanced, within the loaders' triangle
//! cap and the traversal stacks, and the CPU tracer renders it.

use std::collections::HashSet;

use accel::layout::STACK_SIZE;
use scene::{Level, LinkMapping};
use trace::RenderSettings;

#[allow(dead_code)]
#[path = "../examples/gen_large_level/main.rs"]
mod gen_large_level;

fn load() -> Level {
    let (file, _) = gen_large_level::paths();
    Level::load(&file).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn committed_file_is_the_generators_output() {
    let (file, models) = gen_large_level::paths();
    let committed = std::fs::read_to_string(&file).expect("levels/large.txt");
    let generated = gen_large_level::generate(&models);
    assert!(
        committed == generated,
        "levels/large.txt differs from its generator's output: run \
         `cargo run --release --example gen_large_level` and commit the result"
    );
}

fn instances_of<'a>(level: &'a Level, model: &str) -> impl Iterator<Item = usize> + 'a {
    let mesh = level.mesh_names.iter().position(|m| m == model);
    (0..level.instances.len()).filter(move |&i| Some(level.instances[i].mesh) == mesh)
}

#[test]
fn twenty_rooms_forty_linked_portals_of_every_kind() {
    let level = load();
    // Each room has exactly one floor.
    let rooms = instances_of(&level, "planeup").count();
    assert!(rooms >= 20, "{rooms} rooms");
    let portals: Vec<usize> = (0..level.instances.len())
        .filter(|&i| level.instances[i].is_portal)
        .collect();
    println!(
        "{rooms} rooms, {} portals, {} links",
        portals.len(),
        level.links.len()
    );
    assert!(portals.len() >= 40, "{} portals", portals.len());
    let linked: HashSet<usize> = level.links.iter().flat_map(|l| [l.a, l.b]).collect();
    for &p in &portals {
        assert!(
            linked.contains(&p),
            "portal on line {} is not linked",
            level.instances[p].line
        );
    }
    let portal_model = |p: usize| level.mesh_names[level.instances[p].mesh].as_str();
    for model in ["planeforward", "portalsphere", "stanford-bunny"] {
        assert!(
            portals.iter().any(|&p| portal_model(p) == model),
            "no {model} portal"
        );
    }
    let has = |f: &dyn Fn(&scene::PortalLink) -> bool| level.links.iter().any(f);
    assert!(has(&|l| l.mapping == LinkMapping::Doorway));
    assert!(has(&|l| l.mapping == LinkMapping::Window));
    assert!(has(&|l| matches!(l.mapping, LinkMapping::Euler(_))));
    let scale = |i: usize| level.instances[i].placement.scale;
    assert!(has(&|l| scale(l.a) != scale(l.b)), "no scaled link");
}

#[test]
fn over_a_million_triangles_within_the_caps_and_the_stack() {
    let level = load();
    let instanced: usize = level
        .instances
        .iter()
        .map(|i| level.meshes[i.mesh].triangles.len())
        .sum();
    assert!(
        instanced > 1_000_000,
        "{instanced} triangles after instancing"
    );
    let distinct: usize = level.meshes.iter().map(|m| m.triangles.len()).sum();
    assert!(
        distinct <= scene::limits::MAX_TRIANGLES,
        "{distinct} distinct triangles"
    );
    let world = world::World::new(level);
    let flat = world.flat();
    println!(
        "{instanced} triangles instanced, {distinct} distinct; BVH depth {} + {}",
        flat.tlas_depth, flat.blas_depth
    );
    assert!(
        flat.fits_stack(STACK_SIZE),
        "top level {} + deepest mesh {} > {STACK_SIZE}",
        flat.tlas_depth,
        flat.blas_depth
    );
}

#[test]
fn the_cpu_tracer_renders_the_start_view() {
    let mut world = world::World::new(load());
    let settings = RenderSettings {
        width: 64,
        height: 36,
        ..RenderSettings::default()
    };
    let frame = world
        .frame(&world.camera(), &settings)
        .unwrap_or_else(|e| panic!("{e}"));
    let (image, stats) = trace::render(world.flat(), &frame);
    // The start view looks through the east door and at the north window.
    assert!(stats.portal_pixels > 0, "no portal in the start view");
    let colours: HashSet<[u8; 4]> = image.pixels().map(|p| p.0).collect();
    assert!(
        colours.len() > 20,
        "{} colours: a blank image",
        colours.len()
    );
}
