//! Moving one instance refits the top level along its leaf while the tree
//! stays good, and rebuilds it otherwise; either way every box still holds
//! what is under it. (Unmerged builds throughout: a merged build undoes its
//! merges at the first edit and is then one of these; tests/merge.rs checks
//! that.)

use std::path::PathBuf;

use accel::layout::Node;
use accel::{BuildQuality, Merge, SceneAccel};
use glam::{DAffine3, DVec3, Vec3};
use scene::Level;

fn scene0() -> Level {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../levels/scene0.txt");
    Level::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn contains(n: &Node, p: Vec3) -> bool {
    (0..3).all(|k| n.min[k] <= p[k] && p[k] <= n.max[k])
}

/// Every inner box holds its children's, and every leaf's box holds its
/// instance's vertices (the level's origin is the flat arrays' origin).
fn assert_boxes_hold(accel: &SceneAccel, level: &Level, moved: usize, x: DAffine3) {
    let nodes = &accel.flat.tlas_nodes;
    for n in nodes.iter().filter(|n| n.count == 0) {
        for c in &nodes[n.first as usize..n.first as usize + 2] {
            assert!(contains(n, c.min.into()) && contains(n, c.max.into()));
        }
    }
    for n in nodes.iter().filter(|n| n.count == 1) {
        let i = n.first as usize;
        let inst = &level.instances[i];
        let x = if i == moved {
            x
        } else {
            inst.world_from_object
        };
        for v in &level.meshes[inst.mesh].positions {
            let p = x.transform_point3(v.as_dvec3()).as_vec3();
            assert!(contains(n, p), "instance {i}: {p} outside its leaf {n:?}");
        }
    }
}

fn shape(nodes: &[Node]) -> Vec<(u32, u32)> {
    nodes.iter().map(|n| (n.first, n.count)).collect()
}

#[test]
fn a_small_move_refits_the_leaf_and_keeps_the_tree() {
    let level = scene0();
    let mut accel = SceneAccel::build_with(&level, BuildQuality::default(), Merge::None);
    let before = accel.flat.tlas_nodes.clone();
    let cube = 1;
    let x = DAffine3::from_translation(DVec3::new(0.0, 0.05, 0.0)) * accel.world_from_object(cube);
    accel.move_instance(cube, x);
    assert_eq!(shape(&accel.flat.tlas_nodes), shape(&before));
    assert_ne!(accel.flat.tlas_nodes, before, "the cube's boxes moved");
    assert_boxes_hold(&accel, &level, cube, x);
}

/// Unit cubes on a 4 × 4 × 4 grid, 3 apart.
fn grid() -> Level {
    let mut text = String::new();
    for i in 0..64 {
        let (x, y, z) = (3 * (i % 4), 3 * ((i / 4) % 4), 3 * (i / 16));
        text.push_str(&format!("cube {x} {y} {z} 0 0 0 1 1 1\n"));
    }
    let models = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../levels/models");
    Level::parse(&text, "grid", &models).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_move_that_spoils_the_tree_rebuilds_it_as_a_fresh_build_would() {
    let mut level = grid();
    let mut accel = SceneAccel::build_with(&level, BuildQuality::default(), Merge::None);
    let cube = 0;
    // To the far corner: every box from its old leaf up would span the grid.
    let x =
        DAffine3::from_translation(DVec3::new(12.0, 12.0, -12.0)) * accel.world_from_object(cube);
    accel.move_instance(cube, x);
    level.instances[cube].world_from_object = x;
    let fresh = SceneAccel::build_with(&level, BuildQuality::default(), Merge::None);
    assert_eq!(accel.flat.tlas_nodes, fresh.flat.tlas_nodes);
    assert_eq!(accel.flat.instances, fresh.flat.instances);
}

#[test]
fn many_moves_keep_every_box_holding_its_instances() {
    let level = scene0();
    let mut accel = SceneAccel::build_with(&level, BuildQuality::default(), Merge::None);
    let sphere = 2;
    let home = accel.world_from_object(sphere);
    let mut x = home;
    for k in 0..40 {
        let step = DVec3::new((k as f64 * 0.7).sin(), 0.0, (k as f64 * 0.3).cos()) * 0.4;
        x = DAffine3::from_translation(step) * x;
        accel.move_instance(sphere, x);
        assert_boxes_hold(&accel, &level, sphere, x);
    }
}

#[test]
fn moving_onto_another_instance_rebuilds_so_the_copy_is_skipped() {
    let level = scene0();
    let mut accel = SceneAccel::build_with(&level, BuildQuality::default(), Merge::None);
    let leaves = |a: &SceneAccel| a.flat.tlas_nodes.iter().filter(|n| n.count == 1).count();
    assert_eq!(leaves(&accel), 16);
    // The two portal spheres share a mesh: give one the other's transform.
    accel.move_instance(15, accel.world_from_object(14));
    assert_eq!(leaves(&accel), 15, "an exact copy gets no leaf");
    accel.move_instance(15, level.instances[15].world_from_object);
    assert_eq!(leaves(&accel), 16, "moved off it, it gets its leaf back");
}
