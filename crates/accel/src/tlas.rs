//! Top level: a BVH over the instances' world-space bounds. One instance per
//! leaf, so a leaf's `first` is the instance index itself.

use glam::{DAffine3, DVec3, Vec3A};

use crate::bounds::Bounds;
use crate::build::{self, BuildParams};
use crate::layout::Node;

/// One instance per leaf: the kernel enters a top-level leaf's single
/// instance.
const PARAMS: BuildParams = BuildParams {
    bins: 16,
    max_leaf: 1,
};

/// A node no ray enters: the root of a level with nothing to hit. A point
/// box at the largest float (an inverted box would not do: the slab test
/// swaps the planes and every ray would enter it).
pub(crate) const EMPTY_ROOT: Node = Node {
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

/// Builds the top level over `(instance index, world bounds)` pairs, at
/// most `max_depth` deep, and returns its nodes and depth.
pub fn build(bounds: &[(u32, Vec3A, Vec3A)], max_depth: u32) -> (Vec<Node>, u32, Vec<Bounds>) {
    if bounds.is_empty() {
        return (vec![EMPTY_ROOT], 1, Vec::new());
    }
    let boxes: Vec<Bounds> = bounds
        .iter()
        .map(|&(_, min, max)| Bounds::new(min, max))
        .collect();
    let tree = build::build(&boxes, PARAMS, max_depth);
    let nodes = tree
        .nodes
        .iter()
        .map(|n| {
            let first = if n.count == 0 {
                n.first
            } else {
                bounds[tree.order[n.first as usize] as usize].0
            };
            let b = n.bounds;
            Node::padded(b.min.into(), b.max.into(), first, n.count)
        })
        .collect();
    let exact = tree.nodes.iter().map(|n| n.bounds).collect();
    (nodes, tree.depth, exact)
}

/// Recomputes every box of a top level from its instances' world bounds
/// (`bounds_of(instance)`), keeping the tree: what a change of origin
/// needs, since translating every box changes no SAH cost. Returns the
/// exact (unpadded) boxes.
pub fn refit(nodes: &mut [Node], bounds_of: impl Fn(u32) -> (Vec3A, Vec3A)) -> Vec<Bounds> {
    if nodes == [EMPTY_ROOT] {
        return Vec::new();
    }
    // Children come after their parents in a preorder (a built tree's
    // array order too, but not an edited one's): its reverse sees them first.
    let mut preorder = Vec::with_capacity(nodes.len());
    let mut stack = vec![0usize];
    while let Some(i) = stack.pop() {
        preorder.push(i);
        if nodes[i].count == 0 {
            stack.push(nodes[i].first as usize);
            stack.push(nodes[i].first as usize + 1);
        }
    }
    let mut exact = vec![Bounds::EMPTY; nodes.len()];
    for &i in preorder.iter().rev() {
        let n = nodes[i];
        exact[i] = if n.count == 0 {
            exact[n.first as usize].union(exact[n.first as usize + 1])
        } else {
            let (min, max) = bounds_of(n.first);
            Bounds::new(min, max)
        };
        let b = exact[i];
        nodes[i] = Node::padded(b.min.into(), b.max.into(), n.first, n.count);
    }
    exact
}

/// A refit may make the tree's SAH cost at most this much worse than at its
/// last build before the tree is rebuilt: a moved instance keeps its leaf,
/// so many moves can leave boxes that overlap far more than a new tree's.
const REFIT_COST_LIMIT: f32 = 1.25;

/// What refitting one instance's leaf needs: each node's exact box and
/// parent, each instance's leaf, and the tree's cost when it was built.
#[derive(Clone, Debug, Default)]
pub struct RefitIndex {
    pub(crate) exact: Vec<Bounds>,
    pub(crate) parent: Vec<u32>,
    pub(crate) leaf_of: Vec<u32>,
    built_cost: f32,
}

pub(crate) const NO_LEAF: u32 = u32::MAX;

impl RefitIndex {
    /// The index of a tree just built (or refit as a whole) whose exact
    /// boxes are `exact`; `keep_cost` keeps the cost of the last build as
    /// the reference (a change of origin changes no cost).
    pub fn new(
        nodes: &[Node],
        exact: Vec<Bounds>,
        instances: usize,
        keep_cost: Option<f32>,
    ) -> Self {
        let mut parent = vec![NO_LEAF; nodes.len()];
        let mut leaf_of = vec![NO_LEAF; instances];
        if !exact.is_empty() {
            for (i, n) in nodes.iter().enumerate() {
                if n.count == 0 {
                    parent[n.first as usize] = i as u32;
                    parent[n.first as usize + 1] = i as u32;
                } else {
                    leaf_of[n.first as usize] = i as u32;
                }
            }
        }
        let mut index = RefitIndex {
            exact,
            parent,
            leaf_of,
            built_cost: 0.0,
        };
        index.built_cost = keep_cost.unwrap_or_else(|| index.cost());
        index
    }

    pub fn built_cost(&self) -> f32 {
        self.built_cost
    }

    /// The tree's SAH cost up to a constant: the sum of its boxes' areas
    /// (a random ray enters a box in proportion to its area). Not divided
    /// by the root's area, so a move that grows the root counts too.
    fn cost(&self) -> f32 {
        self.exact.iter().map(|b| b.half_area()).sum()
    }

    /// Gives `instance`'s leaf the box `[min, max]` and refits the boxes
    /// above it. False when the instance has no leaf or the refit tree
    /// costs too much more than a new one: the caller must then rebuild.
    pub fn refit_one(
        &mut self,
        nodes: &mut [Node],
        instance: usize,
        min: Vec3A,
        max: Vec3A,
    ) -> bool {
        let Some(&leaf) = self.leaf_of.get(instance).filter(|&&l| l != NO_LEAF) else {
            return false;
        };
        self.exact[leaf as usize] = Bounds::new(min, max);
        self.refit_from(nodes, leaf as usize);
        self.cheap_enough()
    }

    /// Whether the tree, as edited, may stay: its cost is within
    /// [`REFIT_COST_LIMIT`] of its last build's.
    pub(crate) fn cheap_enough(&self) -> bool {
        self.cost() <= REFIT_COST_LIMIT * self.built_cost
    }
}
