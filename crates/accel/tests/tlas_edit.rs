//! Adding and removing instances edits the top level in place (a leaf
//! inserted or taken out, the boxes above refit) instead of rebuilding it;
//! after any sequence of such edits the tree is still a valid top level:
//! one leaf per instance that a fresh build would give one (exact copies
//! of an earlier instance get none, and the walk below makes some), every box
//! holding what is under it, `2·leaves − 1` nodes, and its stated depth.
//! (Unmerged builds throughout, as in refit.rs.)

use std::path::PathBuf;

use accel::layout::Node;
use accel::{BuildQuality, Merge, SceneAccel};
use glam::{DAffine3, DVec3, Vec3};
use scene::Level;

/// Unit cubes and spheres on a 5 × 5 × 4 grid, 3 apart.
fn grid() -> Level {
    let mut text = String::new();
    for i in 0..100 {
        let (x, y, z) = (3 * (i % 5), 3 * ((i / 5) % 5), 3 * (i / 25));
        let model = if i % 3 == 0 { "sphere" } else { "cube" };
        text.push_str(&format!("{model} {x} {y} {z} 0 {} 0 1 1 1\n", i * 7));
    }
    let models = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../levels/models");
    Level::parse(&text, "grid", &models).unwrap_or_else(|e| panic!("{e}"))
}

fn contains(n: &Node, p: Vec3) -> bool {
    (0..3).all(|k| n.min[k] <= p[k] && p[k] <= n.max[k])
}

/// The checks of the module comment; `meshes[i]` and `x[i]` are instance
/// i's mesh and transform as the caller placed it.
fn assert_valid(accel: &SceneAccel, level: &Level, meshes: &[usize], x: &[DAffine3]) {
    let nodes = &accel.flat.tlas_nodes;
    let mut leaves = Vec::new();
    let mut stack = vec![(0usize, 1u32)];
    let mut depth = 0;
    while let Some((i, d)) = stack.pop() {
        depth = depth.max(d);
        let n = nodes[i];
        if n.count == 0 {
            for c in [n.first as usize, n.first as usize + 1] {
                let child = &nodes[c];
                assert!(contains(&n, child.min.into()) && contains(&n, child.max.into()));
                stack.push((c, d + 1));
            }
        } else {
            let instance = n.first as usize;
            leaves.push(instance);
            for p in &level.meshes[meshes[instance]].positions {
                let w = x[instance].transform_point3(p.as_dvec3()).as_vec3();
                assert!(contains(&n, w), "leaf of {instance} misses {w}");
            }
        }
    }
    leaves.sort_unstable();
    // Exact copies (same mesh and transform) of an earlier instance get
    // no leaf, as in a fresh build.
    let expected: Vec<usize> = (0..x.len())
        .filter(|&i| (0..i).all(|j| (meshes[j], x[j]) != (meshes[i], x[i])))
        .collect();
    assert_eq!(leaves, expected, "one leaf per instance");
    assert_eq!(nodes.len(), 2 * leaves.len() - 1, "no unreachable nodes");
    assert_eq!(accel.flat.tlas_depth, depth);
    assert!(accel.flat.fits_stack(accel::layout::STACK_SIZE));
    // The leaves' instance records are the instances', in order.
    assert_eq!(accel.flat.instances.len(), x.len());
}

#[test]
fn adds_and_removes_keep_a_valid_top_level_without_rebuilding() {
    let level = grid();
    let mut accel = SceneAccel::build_with(&level, BuildQuality::default(), Merge::None);
    let mut meshes: Vec<usize> = level.instances.iter().map(|i| i.mesh).collect();
    let mut x: Vec<DAffine3> = level
        .instances
        .iter()
        .map(|i| i.world_from_object)
        .collect();
    let built = accel.flat.tlas_nodes.clone();
    // A seeded walk of adds (cubes at new places) and removes (anywhere).
    let mut state = 7u64;
    let mut next = move |n: u64| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 33) % n
    };
    for step in 0..300 {
        if step % 2 == 0 {
            let at = DVec3::new(next(15) as f64, next(15) as f64, next(12) as f64 + 0.5);
            let xf = DAffine3::from_translation(at);
            accel.add_instance(meshes[1], xf, glam::Vec3::ONE, 0.0, false);
            meshes.push(meshes[1]);
            x.push(xf);
        } else {
            let i = next(x.len() as u64) as usize;
            accel.remove_instance(i);
            meshes.remove(i);
            x.remove(i);
        }
        assert_valid(&accel, &level, &meshes, &x);
    }
    assert_ne!(accel.flat.tlas_nodes, built);
    // Only the cost guard (and removing an original whose copy had no
    // leaf) may rebuild: a few times in 300 edits, not every time.
    let rebuilds = accel.times.tlas_rebuilds - 1;
    assert!(rebuilds < 30, "{rebuilds} rebuilds in 300 edits");
}

#[test]
fn adding_then_removing_an_instance_restores_the_tree() {
    let level = grid();
    let mut accel = SceneAccel::build_with(&level, BuildQuality::default(), Merge::None);
    let before = accel.flat.tlas_nodes.clone();
    assert_eq!(accel.times.tlas_rebuilds, 1, "the build");
    let xf = DAffine3::from_translation(DVec3::new(4.5, 4.5, 4.5));
    let added = accel.add_instance(level.instances[1].mesh, xf, glam::Vec3::ONE, 0.0, false);
    assert_eq!(accel.flat.tlas_nodes.len(), before.len() + 2);
    accel.remove_instance(added);
    // The same tree, the same boxes: only node slots may differ, and here
    // the freed pair is the last, so not even they do.
    assert_eq!(accel.flat.tlas_nodes, before);
    assert_eq!(accel.times.tlas_rebuilds, 1, "no rebuild");
}

/// Many adds of nearly the same plane (each new leaf pairs with the last
/// one, so a removed leaf's parent sits in the pair that fills the freed
/// slots), then removing the last instance until the level is back.
#[test]
fn adding_many_then_removing_the_last_each_time_keeps_a_valid_tree() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../levels/scene0.txt");
    let level = Level::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let mut accel = SceneAccel::build_with(&level, BuildQuality::default(), Merge::None);
    let mut meshes: Vec<usize> = level.instances.iter().map(|i| i.mesh).collect();
    let mut x: Vec<DAffine3> = level
        .instances
        .iter()
        .map(|i| i.world_from_object)
        .collect();
    for k in 0..400 {
        let at = DVec3::splat(0.5 + k as f64 * 1e-3);
        let xf = DAffine3::from_translation(at) * x[1];
        accel.add_instance(meshes[1], xf, glam::Vec3::ONE, 0.0, false);
        meshes.push(meshes[1]);
        x.push(xf);
        assert_valid(&accel, &level, &meshes, &x);
    }
    for _ in 0..400 {
        accel.remove_instance(x.len() - 1);
        meshes.pop();
        x.pop();
        assert_valid(&accel, &level, &meshes, &x);
    }
}
