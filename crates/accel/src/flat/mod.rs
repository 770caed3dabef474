//! The whole scene flattened: what the GPU uploads and the CPU tracer reads.

use std::time::Duration;

use web_time::Instant;

use glam::{DAffine3, DMat3, DVec3};
use scene::Level;

use crate::blas::{BuildQuality, MeshBvh};
use crate::layout::{Instance, NO_LINK};
use crate::tlas;

mod arrays;
mod edits;
mod merge;

pub use arrays::FlatScene;
pub use merge::{MERGE_MAX_MESH_TRIANGLES, MERGE_MAX_TRIANGLES, Merge};
use merge::{MergeInputs, Merges};

#[derive(Clone, Copy, Debug, Default)]
pub struct BuildTimes {
    pub blas: Duration,
    pub tlas: Duration,
    /// Top-level rebuilds since the first build (edits that could not
    /// refit, insert or remove a leaf in place).
    pub tlas_rebuilds: u32,
}

/// A level's acceleration data plus what it takes to update it: moving an
/// instance rebuilds only the top level, a new origin only refits its boxes,
/// relinking touches only links.
#[derive(Clone, Debug)]
pub struct SceneAccel {
    meshes: Vec<MeshBvh>,
    /// Per mesh: where its nodes and triangles start in the flat arrays.
    mesh_node_offset: Vec<u32>,
    /// Instance placement in f64, relative to nothing: `origin` is
    /// subtracted only when rounding to f32.
    world_from_object: Vec<DAffine3>,
    instance_mesh: Vec<usize>,
    /// Portal pairs `(a, b, rotation)`; each is traversable both ways.
    pairs: Vec<(usize, usize, DMat3)>,
    tints: Vec<f32>,
    /// World point that maps to the flat arrays' origin (camera-relative
    /// rendering keeps f32 coordinates small far from the level origin).
    origin: DVec3,
    tlas_index: tlas::RefitIndex,
    merges: Merges,
    pub flat: FlatScene,
    pub times: BuildTimes,
}

impl SceneAccel {
    /// Builds `level`'s acceleration data, its static instances merged.
    pub fn build(level: &Level, quality: BuildQuality) -> SceneAccel {
        Self::build_with(level, quality, Merge::Static)
    }

    pub fn build_with(level: &Level, quality: BuildQuality, merge: Merge) -> SceneAccel {
        let start = Instant::now();
        let meshes: Vec<MeshBvh> = level
            .meshes
            .iter()
            .map(|m| MeshBvh::build(m, quality))
            .collect();
        let blas_time = start.elapsed();

        let mut flat = FlatScene::default();
        let mesh_node_offset = meshes.iter().map(|m| flat.append_mesh(m)).collect();

        let mut accel = SceneAccel {
            meshes,
            mesh_node_offset,
            world_from_object: level
                .instances
                .iter()
                .map(|i| i.world_from_object)
                .collect(),
            instance_mesh: level.instances.iter().map(|i| i.mesh).collect(),
            pairs: level.links.iter().map(|l| (l.a, l.b, l.rotation)).collect(),
            tints: level.instances.iter().map(|i| i.tint).collect(),
            origin: DVec3::ZERO,
            tlas_index: tlas::RefitIndex::default(),
            merges: Merges::default(),
            flat,
            times: BuildTimes {
                blas: blas_time,
                tlas: Duration::ZERO,
                tlas_rebuilds: 0,
            },
        };
        accel.flat.instances = level
            .instances
            .iter()
            .enumerate()
            .map(|(i, inst)| Instance {
                albedo: inst.albedo.into(),
                mirror: inst.mirror,
                blas_root: accel.mesh_node_offset[inst.mesh],
                link: NO_LINK,
                ..accel.instance_record(i)
            })
            .collect();
        if merge == Merge::Static {
            let start = Instant::now();
            accel.merge_static(level, quality);
            accel.times.blas += start.elapsed();
        }
        accel.update_links();
        accel.rebuild_tlas();
        accel
    }

    /// The world point stored as (0, 0, 0) in the flat arrays.
    pub fn origin(&self) -> DVec3 {
        self.origin
    }

    /// Re-expresses every world coordinate relative to `origin` (f64 in,
    /// f32 out): the instances, the links and the top level's boxes. The
    /// top level keeps its tree (a translation changes no SAH cost), so this
    /// is linear in the instance count.
    pub fn set_origin(&mut self, origin: DVec3) {
        self.origin = origin;
        for i in 0..self.world_from_object.len() {
            self.write_transforms(i);
        }
        self.update_links();
        let mut nodes = std::mem::take(&mut self.flat.tlas_nodes);
        let exact = tlas::refit(&mut nodes, |i| {
            self.instance_world_bounds(i as usize)
                .expect("a top-level leaf's instance has a mesh with triangles")
        });
        let cost = Some(self.tlas_index.built_cost());
        self.tlas_index = tlas::RefitIndex::new(&nodes, exact, self.world_from_object.len(), cost);
        self.flat.tlas_nodes = nodes;
    }

    pub fn world_from_object(&self, instance: usize) -> DAffine3 {
        self.world_from_object[instance]
    }

    /// How many merged trees there are and how many instances they hold.
    pub fn merged_trees(&self) -> (usize, usize) {
        self.merges.trees()
    }

    /// How many instances are merged under another's record.
    pub fn merged_instances(&self) -> usize {
        self.merges.merged_instances()
    }
}

/// The merge step ([`merge`]) over this scene's parts: each writes the
/// transforms of the leads whose records it changed.
impl SceneAccel {
    /// The merges, what they read and the arrays they change, borrowed apart.
    fn merge_parts(&mut self) -> (&mut Merges, MergeInputs<'_>, &mut FlatScene) {
        let inputs = MergeInputs {
            meshes: &self.meshes,
            mesh_node_offset: &self.mesh_node_offset,
            instance_mesh: &self.instance_mesh,
            world_from_object: &self.world_from_object,
            origin: self.origin,
        };
        (&mut self.merges, inputs, &mut self.flat)
    }

    fn write_lead_transforms(&mut self, leads: Vec<usize>) {
        for lead in leads {
            self.write_transforms(lead);
        }
    }

    /// Merges the static instances of `level` (`merge`'s module docs); the
    /// caller rebuilds the top level.
    fn merge_static(&mut self, level: &Level, quality: BuildQuality) {
        let (merges, inputs, flat) = self.merge_parts();
        let leads = merges.merge_static(level, quality, &inputs, flat);
        self.write_lead_transforms(leads);
    }

    /// Undoes every merge and rebuilds the top level; a no-op without
    /// merges. Returns the groups' members.
    pub(crate) fn unmerge(&mut self) -> Vec<Vec<usize>> {
        let members = self.take_merges();
        if !members.is_empty() {
            self.rebuild_tlas();
        }
        members
    }

    /// [`SceneAccel::unmerge`] without the top-level rebuild, for a caller
    /// that merges again at once ([`SceneAccel::merge_again`] rebuilds it).
    pub(crate) fn take_merges(&mut self) -> Vec<Vec<usize>> {
        let (merges, inputs, flat) = self.merge_parts();
        let (members, leads) = merges.take(&inputs, flat);
        self.write_lead_transforms(leads);
        members
    }

    /// Merges again the groups [`SceneAccel::take_merges`] returned, after
    /// the bottom levels grew; whether there were any (the top level is
    /// then rebuilt).
    pub(crate) fn merge_again(&mut self, groups: Vec<Vec<usize>>) -> bool {
        if groups.is_empty() {
            return false;
        }
        let (merges, inputs, flat) = self.merge_parts();
        let leads = merges.merge_again(groups, &inputs, flat);
        self.write_lead_transforms(leads);
        self.rebuild_tlas();
        true
    }
}
