//! Inputs that made the old builder (obvhs PLOC) quadratic and its trees as
//! deep as the input is long: many instances in a row, on a grid or all in
//! one place, and a convex polygon fanned into long thin triangles that
//! share a vertex. Each must build with both levels' depths together within
//! the traversal stack, every primitive in exactly one leaf.

use std::path::PathBuf;

use accel::layout::{Node, STACK_SIZE};
use accel::{BuildQuality, MAX_MESH_DEPTH, Merge, MeshBvh, SceneAccel};
use glam::{DVec3, Vec3};
use scene::{Level, Mesh};

fn models() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../levels/models")
}

/// A level of unit cubes at `positions` (level coordinates).
fn cubes(positions: impl Iterator<Item = [f64; 3]>) -> Level {
    let mut text = String::from("% Light: 0 50 0 1 1 1\n");
    for [x, y, z] in positions {
        text.push_str(&format!("cube {x} {y} {z} 0 0 0 1 1 1\n"));
    }
    Level::parse(&text, "cubes", &models()).unwrap_or_else(|e| panic!("{e}"))
}

/// Leaf ranges of the tree at `root`, and its depth counted as the builder
/// counts it (nodes on the longest path).
fn leaves(nodes: &[Node], root: u32) -> (Vec<(u32, u32)>, u32) {
    let mut out = Vec::new();
    let mut deepest = 0;
    let mut stack = vec![(root, 1)];
    while let Some((i, depth)) = stack.pop() {
        let n = nodes[i as usize];
        if n.count == 0 {
            stack.push((n.first, depth + 1));
            stack.push((n.first + 1, depth + 1));
        } else {
            out.push((n.first, n.count));
            deepest = u32::max(deepest, depth);
        }
    }
    (out, deepest)
}

/// Builds, re-origins as the renderer does, and checks the top level: one
/// instance per leaf, each of `expected` exactly once, depth as reported and
/// within the stack together with the bottom level. Unmerged: these are
/// top levels of many instances (merged, the cubes would be one tree).
fn check_level(level: &Level, expected: impl Iterator<Item = u32>) -> SceneAccel {
    let mut accel = SceneAccel::build_with(level, BuildQuality::default(), Merge::None);
    accel.set_origin(DVec3::new(1.5, 2.0, -3.0));
    let flat = &accel.flat;
    let (tlas_leaves, depth) = leaves(&flat.tlas_nodes, 0);
    assert_eq!(depth, flat.tlas_depth);
    assert!(
        flat.tlas_depth + flat.blas_depth <= STACK_SIZE,
        "top {} + bottom {} > {STACK_SIZE}",
        flat.tlas_depth,
        flat.blas_depth
    );
    assert!(flat.check_depth(STACK_SIZE).is_ok());
    assert!(tlas_leaves.iter().all(|&(_, count)| count == 1));
    let mut instances: Vec<u32> = tlas_leaves.iter().map(|&(first, _)| first).collect();
    instances.sort_unstable();
    assert_eq!(instances, expected.collect::<Vec<_>>());
    accel
}

const N: usize = 100_000;

#[test]
fn a_hundred_thousand_instances_in_a_row_build_within_the_stack() {
    let level = cubes((0..N).map(|i| [3.0 * i as f64, 0.0, 0.0]));
    check_level(&level, 0..N as u32);
}

#[test]
fn a_hundred_thousand_instances_on_a_grid_build_within_the_stack() {
    let side = 317;
    let level = cubes((0..N).map(|i| [3.0 * (i % side) as f64, 0.0, 3.0 * (i / side) as f64]));
    check_level(&level, 0..N as u32);
}

#[test]
fn coincident_instances_leave_only_the_first_in_the_top_level() {
    for n in [65, 1000, N] {
        let level = cubes(std::iter::repeat_n([0.0, 0.0, 0.0], n));
        check_level(&level, 0..1);
    }
}

#[test]
fn nearly_coincident_instances_split_evenly() {
    // Boxes a rounding error apart: the centres barely spread, the SAH sees
    // no gain anywhere and the split must still halve the node.
    let level = cubes((0..N).map(|i| [i as f64 * 1e-9, 0.0, 0.0]));
    let accel = check_level(&level, 0..N as u32);
    let balanced = (N as f64).log2().ceil() as u32 + 1;
    assert!(
        accel.flat.tlas_depth <= balanced + 4,
        "depth {}",
        accel.flat.tlas_depth
    );
}

#[test]
fn set_origin_refits_the_top_level_without_rebuilding_it() {
    let level = cubes((0..1000).map(|i| {
        [
            (i % 10) as f64 * 2.5,
            (i / 100) as f64,
            (i / 10 % 10) as f64,
        ]
    }));
    let mut accel = SceneAccel::build_with(&level, BuildQuality::default(), Merge::None);
    let shape = |nodes: &[Node]| nodes.iter().map(|n| (n.first, n.count)).collect::<Vec<_>>();
    let before = shape(&accel.flat.tlas_nodes);
    let offset = DVec3::new(1000.25, -3.0, 7.5);
    accel.set_origin(offset);
    assert!(shape(&accel.flat.tlas_nodes) == before, "the tree changed");
    // Each leaf box holds its instance's cube, relative to the new origin.
    for n in accel.flat.tlas_nodes.iter().filter(|n| n.count == 1) {
        let centre = accel.world_from_object(n.first as usize).translation - offset;
        for axis in 0..3 {
            assert!(
                n.min[axis] as f64 <= centre[axis] - 1.0
                    && centre[axis] + 1.0 <= n.max[axis] as f64
            );
        }
    }
}

/// A convex polygon of `corners` on the unit circle, fanned from corner 0:
/// long thin triangles that all share one vertex.
fn fan(corners: usize) -> Mesh {
    let positions: Vec<Vec3> = (0..corners)
        .map(|k| {
            let a = std::f32::consts::TAU * k as f32 / corners as f32;
            Vec3::new(a.cos(), a.sin(), 0.0)
        })
        .collect();
    Mesh {
        normals: vec![Vec3::Z; corners],
        triangles: (1..corners as u32 - 1).map(|k| [0, k, k + 1]).collect(),
        positions,
    }
}

fn check_mesh(mesh: &Mesh, quality: BuildQuality) {
    let bvh = MeshBvh::build(mesh, quality);
    let (mesh_leaves, depth) = leaves(&bvh.nodes, 0);
    assert_eq!(depth, bvh.depth);
    assert!(
        bvh.depth <= MAX_MESH_DEPTH,
        "{quality:?}: depth {}",
        bvh.depth
    );
    let mut slots: Vec<u32> = mesh_leaves.iter().flat_map(|&(f, c)| f..f + c).collect();
    slots.sort_unstable();
    assert_eq!(slots, (0..mesh.triangles.len() as u32).collect::<Vec<_>>());
    assert!(mesh_leaves.iter().all(|&(_, c)| c <= 8));
}

#[test]
fn a_fifty_thousand_corner_polygon_builds_within_the_mesh_depth() {
    let mesh = fan(50_000);
    for q in BuildQuality::ALL {
        check_mesh(&mesh, q);
    }
}

#[test]
fn a_mesh_of_one_triangle_repeated_builds_within_the_mesh_depth() {
    let mesh = Mesh {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        normals: vec![Vec3::Z; 3],
        triangles: vec![[0, 1, 2]; N],
    };
    check_mesh(&mesh, BuildQuality::default());
}
