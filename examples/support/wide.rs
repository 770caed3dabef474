//! The wide trees of the wide-node probe, for the naive kernel's
//! `bvh4.wgsl` and `cwbvh.wgsl` walks: the BVH2 collapsed into a BVH4
//! (four child boxes per node, stored by axis, 112 bytes a node), and
//! obvhs' compressed wide BVH8 over the same triangles (80 bytes a node).
//! `RAYGATE_NAIVE_WIDE=4` or `8` switches the naive kernel to them, so they
//! are timed against the BVH2 walk on the same rays, adapter and triangles.

use super::naive::Node;
use bytemuck::{Pod, Zeroable};
use glam::Vec3A;
use obvhs::cwbvh::node::CwBvhNode;

/// A BVH4 node: child `i`'s box is `(lo_x[i], lo_y[i], lo_z[i])` to
/// `(hi_x[i], ...)`. `child[i]` is a link: `count << LEAF_SHIFT | first`
/// for a leaf of `count` triangles from `first`, the node's index for an
/// inner node (count 0). A leaf link is what the walk pushes, so leaves
/// and nodes share one loop as in the BVH2 walk.
/// Unused slots have `child[i] == EMPTY_SLOT` (the slab test would take
/// an inverted box for a whole one).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub struct Node4 {
    lo_x: [f32; 4],
    hi_x: [f32; 4],
    lo_y: [f32; 4],
    hi_y: [f32; 4],
    lo_z: [f32; 4],
    hi_z: [f32; 4],
    child: [u32; 4],
}

const EMPTY_SLOT: u32 = u32::MAX;
/// Leaf counts (obvhs builds at most 8 a leaf) sit above 2^27 triangles;
/// `bvh4.wgsl` reads it from the composer.
pub const LEAF_SHIFT: u32 = 27;

impl Node4 {
    const EMPTY: Node4 = Node4 {
        lo_x: [f32::MAX; 4],
        hi_x: [f32::MIN; 4],
        lo_y: [f32::MAX; 4],
        hi_y: [f32::MIN; 4],
        lo_z: [f32::MAX; 4],
        hi_z: [f32::MIN; 4],
        child: [EMPTY_SLOT; 4],
    };
}

fn area(n: &Node) -> f32 {
    let d = [0, 1, 2].map(|k| (n.max[k] - n.min[k]).max(0.0));
    d[0] * d[1] + d[1] * d[2] + d[2] * d[0]
}

/// The BVH2 (obvhs' small layout, root at 0, children of an inner node at
/// `first_index` and `first_index + 1`) collapsed into a BVH4, root at 0:
/// each node takes its two children and opens the largest inner one until
/// it holds four.
pub fn collapse(nodes: &[Node]) -> Vec<Node4> {
    let mut out = vec![Node4::EMPTY];
    if nodes[0].prim_count > 0 {
        set_child(&mut out[0], 0, &nodes[0], nodes[0].first_index);
        return out;
    }
    let mut pending = vec![(0usize, 0usize)]; // (BVH2 inner node, BVH4 slot)
    while let Some((source, target)) = pending.pop() {
        let first = nodes[source].first_index as usize;
        let mut children = vec![first, first + 1];
        while children.len() < 4 {
            let open = children
                .iter()
                .enumerate()
                .filter(|(_, c)| nodes[**c].prim_count == 0)
                .max_by(|a, b| area(&nodes[*a.1]).total_cmp(&area(&nodes[*b.1])));
            let Some((k, &c)) = open else { break };
            let f = nodes[c].first_index as usize;
            children.splice(k..=k, [f, f + 1]);
        }
        for (slot, &c) in children.iter().enumerate() {
            let n = &nodes[c];
            let link = if n.prim_count > 0 {
                n.first_index
            } else {
                out.push(Node4::EMPTY);
                pending.push((c, out.len() - 1));
                (out.len() - 1) as u32
            };
            set_child(&mut out[target], slot, n, link);
        }
    }
    out
}

fn set_child(parent: &mut Node4, slot: usize, n: &Node, link: u32) {
    parent.lo_x[slot] = n.min[0];
    parent.lo_y[slot] = n.min[1];
    parent.lo_z[slot] = n.min[2];
    parent.hi_x[slot] = n.max[0];
    parent.hi_y[slot] = n.max[1];
    parent.hi_z[slot] = n.max[2];
    assert!(n.prim_count < 1 << (32 - LEAF_SHIFT) && link < 1 << LEAF_SHIFT);
    parent.child[slot] = n.prim_count << LEAF_SHIFT | link;
}

/// obvhs' compressed wide BVH8 (its medium preset) over `ordered`, and
/// the triangles in the order its leaves name them.
pub fn cwbvh(ordered: &[[[f32; 4]; 3]]) -> (Vec<CwBvhNode>, Vec<[[f32; 4]; 3]>) {
    let tris: Vec<obvhs::triangle::Triangle> = ordered
        .iter()
        .map(|t| obvhs::triangle::Triangle {
            v0: Vec3A::from_slice(&t[0][..3]),
            v1: Vec3A::from_slice(&t[1][..3]),
            v2: Vec3A::from_slice(&t[2][..3]),
        })
        .collect();
    let bvh = obvhs::cwbvh::builder::build_cwbvh_from_tris(
        &tris,
        obvhs::BvhBuildParams::medium_build(),
        &mut Default::default(),
    );
    let triangles = bvh
        .primitive_indices
        .iter()
        .map(|&i| ordered[i as usize])
        .collect();
    (bvh.nodes, triangles)
}
