//! A top-down binned-SAH BVH2 builder whose depth is bounded for any input.
//!
//! Why not obvhs' PLOC builder: each PLOC pass merges only neighbours that
//! pick each other, and where the merge costs tie (coincident boxes, evenly
//! spaced rows) or the boxes overlap heavily (a fan of long thin triangles
//! sharing a vertex) a pass merges only a few pairs. The passes then number
//! O(n): the build is O(n²) and the tree O(n) deep.
//!
//! Here every node must fit in the levels its depth leaves: a SAH split is
//! taken only if both children, finished by median splits, still fit;
//! otherwise the node is split at its median by count, which halves it.
//! Primitives whose centres coincide can only be told apart by index, so
//! they get median splits too. The depth therefore never exceeds the budget
//! (or the median depth of the whole input, if that is larger), and each
//! level costs O(n), so a build is O(n · depth).

use glam::{Vec3, Vec3A};

use crate::bounds::Bounds;
use crate::sah::{self, Bin, Split, bin_of, bin_scale};

/// How a tree is built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BuildParams {
    /// SAH bins per axis; 0 splits every node at its median.
    pub bins: usize,
    /// Most primitives one leaf may hold.
    pub max_leaf: u32,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TreeNode {
    pub bounds: Bounds,
    /// An inner node (`count == 0`): its first child; the second follows.
    /// A leaf: its first slot in [`Tree::order`].
    pub first: u32,
    pub count: u32,
}

/// A BVH2 whose root is node 0 and whose children always come after their
/// parent (so a reverse sweep refits it bottom-up).
#[derive(Clone, Debug)]
pub struct Tree {
    pub nodes: Vec<TreeNode>,
    /// Primitive index of each leaf slot.
    pub order: Vec<u32>,
    /// Longest root-to-leaf path, counting both ends.
    pub depth: u32,
}

/// Depth of a tree over `n` primitives split at the median every time.
pub fn median_depth(n: usize, max_leaf: u32) -> u32 {
    let leaf = max_leaf.max(1) as usize;
    let (mut n, mut depth) = (n, 1);
    while n > leaf {
        n = n.div_ceil(2);
        depth += 1;
    }
    depth
}

/// Builds a tree over `boxes` at most `max_depth` deep (or the median depth
/// of all of them, if that is deeper). `boxes` must not be empty.
pub fn build(boxes: &[Bounds], params: BuildParams, max_depth: u32) -> Tree {
    assert!(!boxes.is_empty(), "a tree needs at least one primitive");
    u32::try_from(boxes.len()).expect("primitive indices fit in u32");
    let max_depth = max_depth.max(median_depth(boxes.len(), params.max_leaf));
    let prims: Vec<Prim> = boxes
        .iter()
        .enumerate()
        .map(|(i, b)| Prim {
            min: b.min.into(),
            index: i as u32,
            max: b.max.into(),
            _pad: 0,
        })
        .collect();
    let (bounds, centres) = range_bounds(&prims);
    let mut builder = Builder {
        params,
        prims,
        nodes: vec![PLACEHOLDER],
        depth: 0,
        bins: vec![Bin::EMPTY; 3 * params.bins],
        right_areas: vec![0.0; params.bins],
    };
    let mut tasks = vec![Task {
        node: 0,
        start: 0,
        end: boxes.len(),
        level: 1,
        bounds,
        centres,
    }];
    while let Some(task) = tasks.pop() {
        builder.node(task, max_depth, &mut tasks);
    }
    Tree {
        nodes: builder.nodes,
        order: builder.prims.iter().map(|p| p.index).collect(),
        depth: builder.depth,
    }
}

const PLACEHOLDER: TreeNode = TreeNode {
    bounds: Bounds::EMPTY,
    first: 0,
    count: 0,
};

/// A primitive's box and index, moved as one record so that the passes
/// over a node read memory in order.
#[derive(Clone, Copy)]
struct Prim {
    min: Vec3,
    index: u32,
    max: Vec3,
    _pad: u32,
}

impl Prim {
    fn bounds(&self) -> Bounds {
        Bounds::new(self.min.into(), self.max.into())
    }

    fn centre(&self) -> Vec3A {
        self.bounds().centre()
    }
}

/// The primitives' bounds and the bounds of their centres.
fn range_bounds(prims: &[Prim]) -> (Bounds, Bounds) {
    prims
        .iter()
        .fold((Bounds::EMPTY, Bounds::EMPTY), |(b, c), p| {
            (b.union(p.bounds()), c.grow(p.centre()))
        })
}

/// A node still to build: `prims[start..end]` are its primitives, `level`
/// counts the nodes from the root down to it.
struct Task {
    node: usize,
    start: usize,
    end: usize,
    level: u32,
    bounds: Bounds,
    centres: Bounds,
}

struct Builder {
    params: BuildParams,
    prims: Vec<Prim>,
    nodes: Vec<TreeNode>,
    depth: u32,
    bins: Vec<Bin>,
    right_areas: Vec<f32>,
}

impl Builder {
    fn node(&mut self, task: Task, max_depth: u32, tasks: &mut Vec<Task>) {
        let (start, end, bounds, centres) = (task.start, task.end, task.bounds, task.centres);
        let n = end - start;
        // Levels left below this node for its children's subtrees.
        let room = max_depth - task.level;
        let fits_leaf = n <= self.params.max_leaf as usize;
        let sah = if n > 1 && room > 0 {
            self.sah_split(start, end, bounds, centres)
        } else {
            None
        };
        let leaf =
            n == 1 || room == 0 || (fits_leaf && sah.as_ref().is_none_or(|s| n as f32 <= s.cost));
        if leaf {
            self.nodes[task.node] = TreeNode {
                bounds,
                first: start as u32,
                count: n as u32,
            };
            self.depth = self.depth.max(task.level);
            return;
        }
        let sah =
            sah.filter(|s| median_depth(s.left.max(n - s.left), self.params.max_leaf) <= room);
        let (mid, left, right) = match sah.map(|s| self.partition(start, end, &s, centres)) {
            // A side left empty would become a leaf of no primitives, which
            // reads as an inner node; the binning pass rules that out.
            Some(split) if split.0 > start && split.0 < end => split,
            _ => self.median_split(start, end, centres),
        };
        let first = self.nodes.len();
        self.nodes.extend([PLACEHOLDER; 2]);
        self.nodes[task.node] = TreeNode {
            bounds,
            first: first as u32,
            count: 0,
        };
        let level = task.level + 1;
        // Left last, so it is built first and its subtree stays contiguous.
        for (node, start, end, (bounds, centres)) in
            [(first + 1, mid, end, right), (first, start, mid, left)]
        {
            tasks.push(Task {
                node,
                start,
                end,
                level,
                bounds,
                centres,
            });
        }
    }

    /// The cheapest binned SAH split over all three axes (each primitive
    /// binned on every axis in one pass), if the centres spread at all.
    /// Binning only the widest axis builds faster but misses the better
    /// planes of the other two often enough to cost traversal steps.
    fn sah_split(
        &mut self,
        start: usize,
        end: usize,
        bounds: Bounds,
        centres: Bounds,
    ) -> Option<Split> {
        let bins = self.params.bins;
        if bins < 2 {
            return None;
        }
        let scales = [0, 1, 2].map(|axis| bin_scale(centres, axis, bins));
        if scales.iter().all(Option::is_none) {
            return None;
        }
        self.bins.fill(Bin::EMPTY);
        let (per_axis, min) = (self.bins.len() / 3, centres.min);
        for p in &self.prims[start..end] {
            let (b, c) = (p.bounds(), p.centre());
            for (axis, scale) in scales.iter().enumerate() {
                if let Some(scale) = *scale {
                    let bin =
                        &mut self.bins[axis * per_axis + bin_of(c[axis], min[axis], scale, bins)];
                    bin.bounds = bin.bounds.union(b);
                    bin.count += 1;
                }
            }
        }
        let n = end - start;
        let mut best: Option<Split> = None;
        for (axis, axis_bins) in self.bins.chunks_exact(per_axis).enumerate() {
            if scales[axis].is_none() {
                continue;
            }
            let plane = sah::best_plane(axis_bins, &mut self.right_areas, n, bounds.half_area());
            if let Some(plane) = plane.map(|p| Split { axis, ..p }) {
                // Ties keep the earlier axis.
                if best.is_none_or(|b| plane.cost < b.cost) {
                    best = Some(plane);
                }
            }
        }
        best
    }

    /// Moves the primitives of `split`'s left side to the front; returns
    /// where the right side starts and both sides' bounds.
    fn partition(
        &mut self,
        start: usize,
        end: usize,
        split: &Split,
        centres: Bounds,
    ) -> (usize, (Bounds, Bounds), (Bounds, Bounds)) {
        let bins = self.params.bins;
        let axis = split.axis;
        let scale = bin_scale(centres, axis, bins).expect("the split axis has bins");
        let (mut left, mut right) = (
            (Bounds::EMPTY, Bounds::EMPTY),
            (Bounds::EMPTY, Bounds::EMPTY),
        );
        let (mut i, mut j) = (start, end);
        while i < j {
            let p = self.prims[i];
            let c = p.centre();
            let side = if bin_of(c[axis], centres.min[axis], scale, bins) <= split.bin {
                i += 1;
                &mut left
            } else {
                j -= 1;
                self.prims.swap(i, j);
                &mut right
            };
            *side = (side.0.union(p.bounds()), side.1.grow(c));
        }
        debug_assert_eq!(i - start, split.left);
        (i, left, right)
    }

    /// Splits at the median centre along the widest centre axis; by index
    /// where the centres coincide.
    fn median_split(
        &mut self,
        start: usize,
        end: usize,
        centres: Bounds,
    ) -> (usize, (Bounds, Bounds), (Bounds, Bounds)) {
        let axis = widest_axis(centres);
        let mid = start + (end - start) / 2;
        self.prims[start..end].select_nth_unstable_by(mid - start, |a, b| {
            a.centre()[axis].total_cmp(&b.centre()[axis])
        });
        (
            mid,
            range_bounds(&self.prims[start..mid]),
            range_bounds(&self.prims[mid..end]),
        )
    }
}

fn widest_axis(centres: Bounds) -> usize {
    let extent = centres.extent();
    (0..3)
        .max_by(|&a, &b| extent[a].total_cmp(&extent[b]))
        .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two rows of small boxes, 5 apart in y, whose centres spread 10
    /// along x: the widest centre axis is x, but only a split in y
    /// separates the rows.
    #[test]
    fn the_split_axis_is_the_cheapest_not_the_widest() {
        let boxes: Vec<Bounds> = (0..64)
            .map(|i| {
                let c = Vec3A::new((i / 2) as f32 * 10.0 / 31.0, (i % 2) as f32 * 5.0, 0.0);
                Bounds::new(c - 0.1, c + 0.1)
            })
            .collect();
        let params = BuildParams {
            bins: 16,
            max_leaf: 8,
        };
        let tree = build(&boxes, params, 32);
        let root = tree.nodes[0];
        assert_eq!(root.count, 0, "the root splits");
        let (a, b) = (
            tree.nodes[root.first as usize],
            tree.nodes[root.first as usize + 1],
        );
        let apart = a.bounds.max.y < b.bounds.min.y || b.bounds.max.y < a.bounds.min.y;
        assert!(apart, "the root's children overlap in y: {a:?} {b:?}");
    }
}
