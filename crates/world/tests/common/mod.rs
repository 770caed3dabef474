//! Levels and comparisons shared by the world tests.
#![allow(dead_code)]

use std::path::PathBuf;

use accel::{BuildQuality, FlatScene, Merge, SceneAccel};
use image::RgbaImage;
use scene::Level;
use trace::RenderSettings;
use world::{Camera, World};

pub fn levels() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../levels")
}

pub fn level(name: &str) -> Level {
    Level::load(&levels().join(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// Level text whose models come from `levels/models`.
pub fn parse(text: &str) -> Level {
    Level::parse(text, "saved", &levels().join("models")).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

pub fn settings() -> RenderSettings {
    RenderSettings {
        width: 96,
        height: 54,
        ..RenderSettings::default()
    }
}

/// The CPU tracer's image of `level`'s start view, from a fresh world.
pub fn image_of(level: &Level) -> RgbaImage {
    let mut world = World::new(level.clone());
    let camera = world.camera();
    image(&mut world, &camera)
}

pub fn image(world: &mut World, camera: &Camera) -> RgbaImage {
    let frame = world.frame(camera, &settings()).unwrap();
    trace::render(world.flat(), &frame).0
}

/// A fresh build of the world's level as the world holds it: merged while
/// only links or the origin changed, unmerged once an instance or mesh
/// edit has undone the merges.
fn fresh_build(world: &World) -> SceneAccel {
    let merge = match world.accel().merged_instances() {
        0 => Merge::None,
        _ => Merge::Static,
    };
    SceneAccel::build_with(world.level(), BuildQuality::default(), merge)
}

/// Asserts the world's flat arrays equal a fresh build of its level (the
/// builder is deterministic, so equal means bit for bit).
pub fn assert_fresh(world: &World) {
    let fresh = fresh_build(world);
    assert_eq!(world.origin(), fresh.origin(), "compare at the same origin");
    assert_same_flat(world.flat(), &fresh.flat);
}

/// What a moved instance leaves: the flat arrays of a fresh build but
/// for the top level, which may have been refit along the moved leaf
/// instead of rebuilt; it must trace to the same image.
pub fn assert_fresh_but_refit(world: &World) {
    let fresh = fresh_build(world);
    assert_eq!(world.origin(), fresh.origin(), "compare at the same origin");
    let mut refit = world.flat().clone();
    refit.tlas_nodes = fresh.flat.tlas_nodes.clone();
    refit.tlas_depth = fresh.flat.tlas_depth;
    assert_same_flat(&refit, &fresh.flat);
    assert_eq!(
        image(&mut world.clone(), &world.camera()),
        image_of(world.level())
    );
}

pub fn assert_same_flat(a: &FlatScene, b: &FlatScene) {
    assert_eq!(a.instances, b.instances, "instances");
    assert_eq!(a.links, b.links, "links");
    assert_eq!(a.tlas_nodes, b.tlas_nodes, "top level");
    assert_eq!(a.tlas_depth, b.tlas_depth, "top level depth");
    assert_eq!(a.blas_nodes, b.blas_nodes, "bottom levels");
    assert_eq!(a.triangles, b.triangles, "triangles");
    assert_eq!(a.normals, b.normals, "normals");
}
