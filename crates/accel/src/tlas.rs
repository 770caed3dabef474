//! Top level: a BVH over the instances' world-space bounds. One instance per
//! leaf, so a leaf's `first` is the instance index itself.

use std::time::Duration;

use glam::{DAffine3, DVec3, Vec3A};
use obvhs::{Boundable, BvhBuildParams, aabb::Aabb, bvh2::builder::build_bvh2};

use crate::layout::Node;

struct InstanceBounds {
    aabb: Aabb,
}

impl Boundable for InstanceBounds {
    fn aabb(&self) -> Aabb {
        self.aabb
    }
}

/// A node no ray enters: the root of a level with nothing to hit. A point
/// box at the largest float (an inverted box would not do: the slab test
/// swaps the planes and every ray would enter it).
const EMPTY_ROOT: Node = Node {
    min: [f32::MAX; 3],
    first: 0,
    max: [f32::MAX; 3],
    count: 0,
};

/// World bounds of an object-space box under `world_from_object`, rounded
/// outward so the f32 box still contains the f64 one.
pub fn world_bounds(world_from_object: &DAffine3, min: DVec3, max: DVec3) -> (Vec3A, Vec3A) {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for corner in 0..8 {
        let pick = |bit: usize, a: f64, b: f64| if corner & bit == 0 { a } else { b };
        let p = DVec3::new(
            pick(1, min.x, max.x),
            pick(2, min.y, max.y),
            pick(4, min.z, max.z),
        );
        let w = world_from_object.transform_point3(p);
        lo = lo.min(w);
        hi = hi.max(w);
    }
    let down = |v: f64| next_down(v as f32, v);
    let up = |v: f64| next_up(v as f32, v);
    (
        Vec3A::new(down(lo.x), down(lo.y), down(lo.z)),
        Vec3A::new(up(hi.x), up(hi.y), up(hi.z)),
    )
}

fn next_down(f: f32, exact: f64) -> f32 {
    if (f as f64) > exact { f.next_down() } else { f }
}

fn next_up(f: f32, exact: f64) -> f32 {
    if (f as f64) < exact { f.next_up() } else { f }
}

/// Builds the top level over `(instance index, world bounds)` pairs and
/// returns its nodes and depth.
pub fn build(bounds: &[(u32, Vec3A, Vec3A)]) -> (Vec<Node>, u32) {
    if bounds.is_empty() {
        return (vec![EMPTY_ROOT], 1);
    }
    let prims: Vec<InstanceBounds> = bounds
        .iter()
        .map(|&(_, min, max)| InstanceBounds {
            aabb: Aabb::new(min, max),
        })
        .collect();
    let params = BvhBuildParams {
        max_prims_per_leaf: 1,
        ..BvhBuildParams::medium_build()
    };
    let bvh = build_bvh2(&prims, params, &mut Duration::default());
    let nodes = bvh
        .nodes
        .iter()
        .map(|n| {
            let first = if n.prim_count == 0 {
                n.first_index
            } else {
                assert_eq!(n.prim_count, 1, "top-level leaves hold one instance");
                bounds[bvh.primitive_indices[n.first_index as usize] as usize].0
            };
            Node::padded(n.aabb.min.into(), n.aabb.max.into(), first, n.prim_count)
        })
        .collect();
    (nodes, bvh.depth(0) as u32)
}
