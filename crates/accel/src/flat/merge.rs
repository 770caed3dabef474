//! Static instances merged into shared bottom levels when a level is built.
//!
//! A ray walking the top level enters every instance box it crosses and
//! starts over in each one's own tree, transformed into its space. So at
//! build, static instances whose boxes touch are merged: each group becomes
//! one bottom level in world space ([`graft`](crate::graft): each member's
//! own tree, placed, under a top over the members), placed by one instance
//! record, its *lead*'s. Each merged triangle names the member it came from
//! ([`Triangle::owner`](crate::layout::Triangle::owner)), whose record
//! shades it and which a ray query reports; the other members keep their
//! records but no top-level leaf.
//!
//! What may merge (model only what a scene requires: only what is linked,
//! reflects or moves needs an instance):
//! - not portals, linked or not: links name the instance a ray enters;
//! - not mirrors: a reflected ray skips the mirror by instance;
//! - not meshes over [`MERGE_MAX_MESH_TRIANGLES`]: copying a large mesh per
//!   instance costs memory, and its own tree is already most of the walk;
//! - not an exact copy of an earlier instance: the top level skips those;
//! - only with instances whose boxes touch or overlap, directly or through
//!   others ([`clusters`]): the top level already parts boxes that are
//!   apart, and a tree over distant instances would be one box spanning
//!   all of them, entered by every ray between (merged by colour alone, the
//!   large level's distant rooms of one wall colour made its frames slower,
//!   not faster).
//!
//! Edits that could change what merges (moving or adding anything but a
//! portal, a mirror reflectance set, an instance removed) first undo every
//! merge (`SceneAccel::unmerge`): the records go back to their own trees,
//! the merged trees are cut off the ends of the bottom-level arrays, and
//! the top level is rebuilt, so the edited scene is exactly a build without
//! merging. Moving a linked portal, adding a portal, links and the origin
//! leave the merges as they are; a new mesh (the portal gun's models) is
//! put before the merged trees, which are merged again after it. Either
//! way the scene is exactly a build of the edited level.

use std::collections::{BTreeMap, HashSet};

use glam::{DAffine3, DVec3, Vec3, Vec3A};

use super::arrays::FlatScene;
use crate::blas::{BuildQuality, MeshBvh};
use crate::graft;
use crate::tlas;
use crate::transform::placement_key;

/// Meshes with more triangles keep their own bottom level under each
/// instance.
pub const MERGE_MAX_MESH_TRIANGLES: usize = 4096;

/// At most this many triangles are copied into merged bottom levels; the
/// instances past it keep their own.
pub const MERGE_MAX_TRIANGLES: usize = 1 << 20;

/// Whether a build merges static instances (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Merge {
    #[default]
    Static,
    /// Every instance keeps its own bottom level: what an edited scene
    /// has, and the baseline the merge is measured against.
    None,
}

/// One merged bottom level.
#[derive(Clone, Debug)]
pub(crate) struct MergeGroup {
    /// The member whose record places the merged tree.
    pub lead: usize,
    pub members: Vec<usize>,
    /// World point the merged triangles are stored relative to (f64, so a
    /// level far from the origin keeps small f32 coordinates).
    pub anchor: DVec3,
    /// The merged tree's bounds, relative to `anchor`.
    pub bounds: (Vec3, Vec3),
}

/// The merges of a build and what undoing them restores.
#[derive(Clone, Debug, Default)]
pub(crate) struct Merges {
    pub groups: Vec<MergeGroup>,
    /// Bottom-level node and triangle counts and depth before the merged
    /// trees were appended.
    unmerged: (usize, usize, u32),
    /// The quality the merged trees were built with.
    quality: BuildQuality,
}

impl Merges {
    /// The group `instance` leads.
    pub fn led_by(&self, instance: usize) -> Option<&MergeGroup> {
        self.groups.iter().find(|g| g.lead == instance)
    }

    /// Whether `instance` is in a merged tree.
    pub fn contain(&self, instance: usize) -> bool {
        self.groups.iter().any(|g| g.members.contains(&instance))
    }

    /// Per instance of `count`: whether it is merged under another's
    /// record (and so has no top-level leaf).
    pub fn hidden(&self, count: usize) -> Vec<bool> {
        let mut hidden = vec![false; count];
        for g in &self.groups {
            for &m in &g.members[1..] {
                hidden[m] = true;
            }
        }
        hidden
    }
}

/// What merging reads of a built scene: every mesh's own tree and each
/// instance's mesh and placement.
pub(crate) struct MergeInputs<'a> {
    pub meshes: &'a [MeshBvh],
    /// Per mesh: where its own tree starts in the bottom-level nodes.
    pub mesh_node_offset: &'a [u32],
    pub instance_mesh: &'a [usize],
    pub world_from_object: &'a [DAffine3],
    /// The world point the flat arrays are relative to.
    pub origin: DVec3,
}

impl MergeInputs<'_> {
    /// Instance `i`'s own tree's world bounds relative to the origin.
    fn own_bounds(&self, i: usize) -> Option<(Vec3A, Vec3A)> {
        let (min, max) = self.meshes[self.instance_mesh[i]].bounds?;
        let mut relative = self.world_from_object[i];
        relative.translation -= self.origin;
        Some(tlas::world_bounds(
            &relative,
            min.as_dvec3(),
            max.as_dvec3(),
        ))
    }
}

/// Each merge step changes the records of the groups' leads; what it
/// returns are those leads, whose transforms the caller writes anew (a
/// lead's record is placed at its group's anchor while merged). The caller
/// rebuilds the top level.
impl Merges {
    /// Merges the instances of `level` that may merge (module docs), in
    /// groups of at least two, appending their trees to `flat`. Expects no
    /// merges yet (a build).
    pub fn merge_static(
        &mut self,
        level: &scene::Level,
        quality: BuildQuality,
        inputs: &MergeInputs,
        flat: &mut FlatScene,
    ) -> Vec<usize> {
        self.quality = quality;
        let mut placements = HashSet::new();
        let mut candidates = Vec::new();
        let mut budget = MERGE_MAX_TRIANGLES;
        for (i, inst) in level.instances.iter().enumerate() {
            let placement = placement_key(inputs.instance_mesh[i], &inputs.world_from_object[i]);
            let first_copy = placements.insert(placement);
            let triangles = inputs.meshes[inst.mesh].triangles.len();
            let fits = (1..=MERGE_MAX_MESH_TRIANGLES).contains(&triangles) && triangles <= budget;
            if first_copy && fits && !inst.is_portal && inst.mirror == 0.0 {
                budget -= triangles;
                candidates.push(i);
            }
        }
        self.note_unmerged_sizes(flat);
        let boxes: Vec<_> = candidates
            .iter()
            .map(|&i| {
                inputs
                    .own_bounds(i)
                    .expect("merge candidates have triangles")
            })
            .collect();
        let mut leads = Vec::new();
        for cluster in clusters(&boxes).into_iter().filter(|c| c.len() >= 2) {
            let members = cluster.iter().map(|&k| candidates[k]).collect();
            leads.extend(self.merge_group(members, inputs, flat));
        }
        leads
    }

    /// Records the bottom-level sizes the merged trees are appended after,
    /// which [`Merges::take`] cuts back to.
    fn note_unmerged_sizes(&mut self, flat: &FlatScene) {
        self.unmerged = (flat.blas_nodes.len(), flat.triangles.len(), flat.blas_depth);
    }

    /// Builds one group's world-space tree, appends it to `flat` and
    /// points the lead's record at it; the lead, unless the group has no
    /// triangles.
    fn merge_group(
        &mut self,
        members: Vec<usize>,
        inputs: &MergeInputs,
        flat: &mut FlatScene,
    ) -> Option<usize> {
        let translations = members
            .iter()
            .map(|&i| inputs.world_from_object[i].translation);
        let (lo, hi) = translations.fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), t| (lo.min(t), hi.max(t)),
        );
        let anchor = (lo + hi) * 0.5;
        let mut parts = Vec::with_capacity(members.len());
        for &i in &members {
            let bvh = &inputs.meshes[inputs.instance_mesh[i]];
            let w = inputs.world_from_object[i];
            // Shifted first, so the anchor-relative offset is exact for a
            // member at the anchor and small for the rest.
            let placement = DAffine3 {
                matrix3: w.matrix3,
                translation: w.translation - anchor,
            };
            // What the tracers do to an object normal (the transpose of
            // object_from_world's linear part), applied once here.
            let normal_matrix = w.matrix3.inverse().transpose();
            let mut part = graft::placed(bvh, &placement, &normal_matrix);
            for t in &mut part.triangles {
                *t = t.with_owner(i as u32);
            }
            parts.push(part);
        }
        let bvh = graft::graft(&parts, self.quality)?;
        let root = flat.append_mesh(&bvh);
        let lead = members[0];
        self.groups.push(MergeGroup {
            lead,
            members,
            anchor,
            bounds: bvh.bounds.expect("merged meshes have triangles"),
        });
        flat.instances[lead].blas_root = root;
        Some(lead)
    }

    /// Undoes every merge (module docs) in `flat`, the top level aside:
    /// the leads' records point at their own trees again and the merged
    /// trees are cut off. Returns the groups' members, which
    /// [`Merges::merge_again`] takes, and the leads.
    pub fn take(
        &mut self,
        inputs: &MergeInputs,
        flat: &mut FlatScene,
    ) -> (Vec<Vec<usize>>, Vec<usize>) {
        let groups = std::mem::take(&mut self.groups);
        if groups.is_empty() {
            return (Vec::new(), Vec::new());
        }
        let leads: Vec<usize> = groups.iter().map(|g| g.lead).collect();
        for &lead in &leads {
            flat.instances[lead].blas_root = inputs.mesh_node_offset[inputs.instance_mesh[lead]];
        }
        let (nodes, triangles, depth) = self.unmerged;
        flat.blas_nodes.truncate(nodes);
        flat.triangles.truncate(triangles);
        flat.normals.truncate(triangles);
        flat.blas_depth = depth;
        (groups.into_iter().map(|g| g.members).collect(), leads)
    }

    /// Merges again the groups [`Merges::take`] returned, after the bottom
    /// levels grew, with the quality of the build.
    pub fn merge_again(
        &mut self,
        groups: Vec<Vec<usize>>,
        inputs: &MergeInputs,
        flat: &mut FlatScene,
    ) -> Vec<usize> {
        self.note_unmerged_sizes(flat);
        groups
            .into_iter()
            .filter_map(|members| self.merge_group(members, inputs, flat))
            .collect()
    }

    /// How many merged trees there are and how many instances they hold.
    pub fn trees(&self) -> (usize, usize) {
        let members = self.groups.iter().map(|g| g.members.len()).sum();
        (self.groups.len(), members)
    }

    /// How many instances are merged under another's record.
    pub fn merged_instances(&self) -> usize {
        self.groups.iter().map(|g| g.members.len() - 1).sum()
    }
}

/// How many earlier boxes, at most, each box is compared with in
/// [`clusters`]: bounds the work where very many boxes overlap (a box
/// missed then only leaves two clusters unmerged, never a wrong one).
const CLUSTER_WINDOW: usize = 64;

/// The indices of `boxes` in groups whose boxes touch or overlap, directly
/// or through others, each group and the groups in ascending order. A sweep
/// along x: a box is compared with the boxes before it in order of their
/// minimum x that still reach it, the nearest [`CLUSTER_WINDOW`] of them.
fn clusters(boxes: &[(Vec3A, Vec3A)]) -> Vec<Vec<usize>> {
    let mut order: Vec<usize> = (0..boxes.len()).collect();
    order.sort_by(|&a, &b| boxes[a].0.x.total_cmp(&boxes[b].0.x).then(a.cmp(&b)));
    let mut parent: Vec<usize> = (0..boxes.len()).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let touch = |a: usize, b: usize| {
        let ((amin, amax), (bmin, bmax)) = (boxes[a], boxes[b]);
        amin.cmple(bmax).all() && bmin.cmple(amax).all()
    };
    for (k, &b) in order.iter().enumerate() {
        let earlier = order[k.saturating_sub(CLUSTER_WINDOW)..k].iter().rev();
        for &a in earlier {
            if touch(a, b) {
                let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
                parent[ra.max(rb)] = ra.min(rb);
            }
        }
    }
    let mut groups: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for i in 0..boxes.len() {
        let r = root(&mut parent, i);
        groups.entry(r).or_default().push(i);
    }
    groups.into_values().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box(x: f32, z: f32) -> (Vec3A, Vec3A) {
        (Vec3A::new(x, 0.0, z), Vec3A::new(x + 1.0, 1.0, z + 1.0))
    }

    #[test]
    fn clusters_join_touching_boxes_through_others_and_part_distant_ones() {
        // 0 touches 1 at x = 1, 1 overlaps 2; 3 is apart in z though its x
        // range overlaps 0's; 4 is apart in x.
        let boxes = [
            unit_box(0.0, 0.0),
            unit_box(1.0, 0.0),
            unit_box(1.5, 0.5),
            unit_box(0.5, 5.0),
            unit_box(9.0, 0.0),
        ];
        assert_eq!(clusters(&boxes), vec![vec![0, 1, 2], vec![3], vec![4]]);
    }
}
