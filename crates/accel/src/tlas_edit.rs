//! Adding and removing one instance's leaf in a built top level, instead of
//! rebuilding it: a new leaf is paired with the node whose box it enlarges
//! least (a branch-and-bound descent on the tree's box-area cost), a
//! removed leaf's sibling takes its parent's place, and the boxes above are
//! refit. Children stay in adjacent pairs after the root; a freed pair is
//! filled with the last one, so the array stays `2·leaves − 1` long. A
//! caller rebuilds when these return false (the tree would pass its depth
//! budget or cost too much more than a fresh build).

use glam::Vec3A;

use crate::bounds::Bounds;
use crate::layout::Node;
use crate::tlas::{EMPTY_ROOT, NO_LEAF, RefitIndex};

impl RefitIndex {
    /// Adds a leaf for `instance` (the next instance index) with box
    /// `[min, max]`; `None` (to rebuild) where the tree is empty, would
    /// pass `max_depth` or costs too much. Else the tree's new depth.
    pub fn insert(
        &mut self,
        nodes: &mut Vec<Node>,
        instance: usize,
        (min, max): (Vec3A, Vec3A),
        max_depth: u32,
    ) -> Option<u32> {
        debug_assert_eq!(instance, self.leaf_of.len());
        if nodes[..] == [EMPTY_ROOT] || self.exact.is_empty() {
            return None;
        }
        let leaf_box = Bounds::new(min, max);
        let sibling = self.best_sibling(nodes, leaf_box);
        let pair = nodes.len();
        // The sibling's node moves to the pair's first slot; its slot
        // becomes the pair's parent.
        let moved = nodes[sibling];
        nodes.push(moved);
        nodes.push(Node::padded(min.into(), max.into(), instance as u32, 1));
        self.exact.push(self.exact[sibling]);
        self.exact.push(leaf_box);
        self.parent.push(sibling as u32);
        self.parent.push(sibling as u32);
        self.adopt(nodes, pair);
        self.leaf_of.push(pair as u32 + 1);
        nodes[sibling] = Node {
            first: pair as u32,
            count: 0,
            ..nodes[sibling]
        };
        self.refit_from(nodes, sibling);
        let depth = depth(nodes);
        (depth <= max_depth && self.cheap_enough()).then_some(depth)
    }

    /// Removes `instance`'s leaf (if it has one) and renumbers the leaves
    /// of the instances after it down by one; `None` (to rebuild) where
    /// the tree would be empty or costs too much. Else the new depth.
    pub fn remove(&mut self, nodes: &mut Vec<Node>, instance: usize) -> Option<u32> {
        let leaf = *self.leaf_of.get(instance)?;
        if leaf == 0 {
            return None;
        }
        if leaf != NO_LEAF {
            self.unlink_leaf(nodes, leaf as usize);
        }
        self.leaf_of.remove(instance);
        for n in nodes.iter_mut() {
            if n.count > 0 && n.first as usize > instance {
                n.first -= 1;
            }
        }
        self.cheap_enough().then(|| depth(nodes))
    }

    /// Takes leaf `leaf` out: its sibling replaces their parent, the last
    /// pair fills the freed one, and the boxes above are refit.
    fn unlink_leaf(&mut self, nodes: &mut Vec<Node>, leaf: usize) {
        let mut parent = self.parent[leaf] as usize;
        let freed = nodes[parent].first as usize;
        let sibling = if freed == leaf { leaf + 1 } else { leaf - 1 };
        nodes[parent] = nodes[sibling];
        self.exact[parent] = self.exact[sibling];
        self.adopt(nodes, parent);
        let last = nodes.len() - 2;
        if freed != last {
            for k in 0..2 {
                nodes[freed + k] = nodes[last + k];
                self.exact[freed + k] = self.exact[last + k];
                self.parent[freed + k] = self.parent[last + k];
                self.adopt(nodes, freed + k);
            }
            let above = self.parent[freed] as usize;
            nodes[above].first = freed as u32;
            // The parent itself may have been in the pair that moved.
            if parent >= last {
                parent = freed + (parent - last);
            }
        }
        nodes.truncate(last);
        self.exact.truncate(last);
        self.parent.truncate(last);
        if parent != 0 {
            self.refit_from(nodes, self.parent[parent] as usize);
        }
    }

    /// Points the children (or the leaf's instance) of node `i` back at it.
    fn adopt(&mut self, nodes: &[Node], i: usize) {
        let n = nodes[i];
        if n.count == 0 {
            self.parent[n.first as usize] = i as u32;
            self.parent[n.first as usize + 1] = i as u32;
        } else {
            self.leaf_of[n.first as usize] = i as u32;
        }
    }

    /// Recomputes inner boxes from node `i` up to the root.
    pub(crate) fn refit_from(&mut self, nodes: &mut [Node], mut i: usize) {
        loop {
            let n = nodes[i];
            if n.count == 0 {
                let first = n.first as usize;
                self.exact[i] = self.exact[first].union(self.exact[first + 1]);
            }
            let b = self.exact[i];
            nodes[i] = Node::padded(b.min.into(), b.max.into(), n.first, n.count);
            if i == 0 {
                return;
            }
            i = self.parent[i] as usize;
        }
    }

    /// The node to pair a new leaf with: least total growth of box area
    /// (the new parent's area plus every ancestor's growth), found by a
    /// descent that drops subtrees whose bound cannot beat the best.
    fn best_sibling(&self, nodes: &[Node], leaf: Bounds) -> usize {
        let leaf_area = leaf.half_area();
        let mut best = (0, f32::INFINITY);
        // (node, growth of its ancestors' areas if the leaf goes below it)
        let mut stack = vec![(0usize, 0.0f32)];
        while let Some((i, inherited)) = stack.pop() {
            let joined = self.exact[i].union(leaf).half_area();
            let cost = joined + inherited;
            if cost < best.1 {
                best = (i, cost);
            }
            let n = nodes[i];
            let below = inherited + joined - self.exact[i].half_area();
            if n.count == 0 && leaf_area + below < best.1 {
                stack.push((n.first as usize, below));
                stack.push((n.first as usize + 1, below));
            }
        }
        best.0
    }
}

/// Longest root-to-leaf path, counting both ends.
fn depth(nodes: &[Node]) -> u32 {
    let mut deepest = 0;
    let mut stack = vec![(0usize, 1u32)];
    while let Some((i, d)) = stack.pop() {
        deepest = deepest.max(d);
        let n = nodes[i];
        if n.count == 0 {
            stack.push((n.first as usize, d + 1));
            stack.push((n.first as usize + 1, d + 1));
        }
    }
    deepest
}

impl RefitIndex {
    /// Records that the next instance has no leaf.
    pub fn push_no_leaf(&mut self) {
        self.leaf_of.push(NO_LEAF);
    }
}
