//! The flattened arrays are self-consistent and updates touch only what
//! they must.

use std::path::PathBuf;

use accel::layout::{NO_LINK, Node};
use accel::{BuildQuality, FlatScene, Merge, SceneAccel, rows_to_affine};
use glam::{DAffine3, DVec3, Vec3};
use scene::Level;

fn level(name: &str) -> Level {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../levels")
        .join(name);
    Level::load(&path).unwrap()
}

fn contains(outer: &Node, inner: &Node) -> bool {
    (0..3).all(|i| outer.min[i] <= inner.min[i] && outer.max[i] >= inner.max[i])
}

/// Walks a tree checking child and leaf ranges and box nesting; returns
/// the primitives its leaves cover.
fn check_tree(nodes: &[Node], root: u32, prims: usize) -> Vec<u32> {
    let mut covered = Vec::new();
    let mut stack = vec![root];
    while let Some(i) = stack.pop() {
        let n = &nodes[i as usize];
        if n.count == 0 {
            for c in [n.first, n.first + 1] {
                assert!((c as usize) < nodes.len(), "child {c} out of range");
                assert!(
                    contains(n, &nodes[c as usize]),
                    "child box escapes its parent"
                );
                stack.push(c);
            }
        } else {
            assert!(
                (n.first + n.count) as usize <= prims,
                "leaf range out of bounds"
            );
            covered.extend(n.first..n.first + n.count);
        }
    }
    covered
}

fn check_scene(flat: &FlatScene) {
    let tris = flat.triangles.len();
    assert_eq!(flat.normals.len(), tris);
    // Members merged under another instance's record have no leaf.
    let mut hidden = Vec::new();
    for (i, inst) in flat.instances.iter().enumerate() {
        let covered = check_tree(&flat.blas_nodes, inst.blas_root, tris);
        let owners = covered
            .iter()
            .filter_map(|&t| flat.triangles[t as usize].owner());
        hidden.extend(owners.filter(|&o| o != i as u32));
        let root = &flat.blas_nodes[inst.blas_root as usize];
        for &t in &covered {
            let tri = &flat.triangles[t as usize];
            for v in [tri.v0, tri.v1, tri.v2] {
                assert!(
                    (0..3).all(|i| root.min[i] <= v[i] && v[i] <= root.max[i]),
                    "vertex outside its BLAS root"
                );
            }
        }
        // The object-from-world rows invert the world-from-object rows.
        let m = rows_to_affine(&inst.world_from_object) * rows_to_affine(&inst.object_from_world);
        assert!(
            m.matrix3.abs_diff_eq(glam::DMat3::IDENTITY, 1e-5) && m.translation.length() < 1e-4
        );
    }
    let mut leaves = check_tree(&flat.tlas_nodes, 0, flat.instances.len());
    leaves.sort();
    assert_eq!(
        leaves,
        (0..flat.instances.len() as u32)
            .filter(|i| !hidden.contains(i))
            .collect::<Vec<_>>(),
        "every instance but the merged ones in one TLAS leaf"
    );
}

#[test]
fn scene0_flattens_consistently() {
    let level = level("scene0.txt");
    let accel = SceneAccel::build(&level, BuildQuality::default());
    let flat = &accel.flat;
    check_scene(flat);
    assert_eq!(flat.instances.len(), 16);
    // Two portals, each with a link to the other.
    let portals: Vec<usize> = (0..16)
        .filter(|&i| flat.instances[i].link != NO_LINK)
        .collect();
    assert_eq!(portals.len(), 2);
    for &p in &portals {
        let link = &flat.links[flat.instances[p].link as usize];
        assert!(
            portals.contains(&(link.exit_instance as usize)) && link.exit_instance as usize != p
        );
    }
    assert!(flat.check_depth(64).is_ok());
    assert!(flat.check_depth(1).unwrap_err().contains("levels deep"));
    // The kernel's one stack holds both levels: a stack as deep as the
    // deeper tree alone is not enough.
    let deeper = flat.tlas_depth.max(flat.blas_depth);
    assert!(flat.tlas_depth > 0 && flat.blas_depth > 0);
    assert!(flat.check_depth(deeper).is_err());
    assert!(flat.check_depth(flat.tlas_depth + flat.blas_depth).is_ok());
}

#[test]
fn real_meshes_flatten_consistently_at_every_quality() {
    let level = level("bunny-igea.txt");
    for q in [
        BuildQuality::Fastest,
        BuildQuality::Medium,
        BuildQuality::VerySlow,
    ] {
        let accel = SceneAccel::build(&level, q);
        check_scene(&accel.flat);
        assert!(
            accel.flat.check_depth(64).is_ok(),
            "{q:?}: depth {}",
            accel.flat.blas_depth
        );
    }
}

#[test]
fn link_maps_entry_points_onto_the_exit_portal() {
    let level = level("scene0.txt");
    let accel = SceneAccel::build(&level, BuildQuality::default());
    let flat = &accel.flat;
    let a = (0..16)
        .find(|&i| flat.instances[i].link != NO_LINK)
        .unwrap();
    let link = &flat.links[flat.instances[a].link as usize];
    let m = rows_to_affine(&link.exit_from_entry);
    let xa = level.instances[a].world_from_object;
    let xb = level.instances[link.exit_instance as usize].world_from_object;
    // A point on A's surface lands on B's surface; doorway: front to front.
    let p_local = DVec3::new(0.0, 0.0, 1.0);
    let mapped = m.transform_point3(xa.transform_point3(p_local));
    let expected = xb.transform_point3(DVec3::new(0.0, 0.0, -1.0));
    assert!(
        (mapped - expected).length() < 1e-5,
        "{mapped} vs {expected}"
    );
    // The way back is the inverse.
    let back = &flat.links[flat.instances[link.exit_instance as usize].link as usize];
    let round_trip = rows_to_affine(&back.exit_from_entry) * m;
    assert!(round_trip.matrix3.abs_diff_eq(glam::DMat3::IDENTITY, 1e-6));
}

#[test]
fn moving_an_instance_rebuilds_only_the_top_level() {
    // Unmerged: a merged build undoes its merges first (tests/merge.rs).
    let level = level("scene0.txt");
    let mut accel = SceneAccel::build_with(&level, BuildQuality::default(), Merge::None);
    let before = accel.flat.clone();
    let cube = 1;
    let moved =
        DAffine3::from_translation(DVec3::new(0.0, 1.0, 0.0)) * accel.world_from_object(cube);
    accel.move_instance(cube, moved);
    assert_eq!(accel.flat.blas_nodes, before.blas_nodes);
    assert_eq!(accel.flat.triangles, before.triangles);
    assert_eq!(accel.flat.normals, before.normals);
    assert_ne!(accel.flat.tlas_nodes, before.tlas_nodes);
    assert_ne!(accel.flat.instances[cube], before.instances[cube]);
    for i in (0..16).filter(|&i| i != cube) {
        assert_eq!(accel.flat.instances[i], before.instances[i]);
    }
    check_scene(&accel.flat);
    // Moving a portal changes the links that touch it.
    let portal = 15;
    let moved =
        DAffine3::from_translation(DVec3::new(0.0, 0.5, 0.0)) * accel.world_from_object(portal);
    accel.move_instance(portal, moved);
    assert_ne!(accel.flat.links, before.links);
}

#[test]
fn origin_shift_keeps_the_scene_relative() {
    let level = level("scene0.txt");
    let mut accel = SceneAccel::build(&level, BuildQuality::default());
    let p = Vec3::from(accel.flat.tlas_nodes[0].min);
    accel.set_origin(DVec3::new(-3.5, 0.0, -4.0));
    let q = Vec3::from(accel.flat.tlas_nodes[0].min);
    assert!((p - q - Vec3::new(-3.5, 0.0, -4.0)).length() < 1e-4);
    check_scene(&accel.flat);
}
