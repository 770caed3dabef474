//! Edits of a built scene: instances moved, added and removed, portals
//! relinked, mirrors and tints set. Each rewrites only what it changes and
//! keeps the top level by refitting or a local insert where that keeps it
//! good enough (`tlas`, `tlas_edit`), else rebuilds it.

use std::collections::HashSet;
use web_time::Instant;

use glam::{DAffine3, DMat3, Vec3A};

use super::SceneAccel;
use crate::blas::{BuildQuality, MeshBvh};
use crate::layout::{Instance, Link, NO_LINK, STACK_SIZE};
use crate::tlas;
use crate::transform::{affine_to_rows, placement_key};

impl SceneAccel {
    /// Moves one instance: its record, the links that touch it and the top
    /// level change; bottom levels stay. The top level is refit along the
    /// instance's leaf where that keeps it good enough, else rebuilt.
    pub fn move_instance(&mut self, instance: usize, world_from_object: DAffine3) {
        // A linked portal never merges: moving it leaves the merges as a
        // build of the moved scene would make them.
        let linked = self
            .pairs
            .iter()
            .any(|&(a, b, _)| a == instance || b == instance);
        if !linked || self.merges.contain(instance) {
            self.unmerge();
        }
        let old = self.placement(instance);
        self.world_from_object[instance] = world_from_object;
        self.write_transforms(instance);
        self.update_links();
        if !self.refit_moved(instance, old) {
            self.rebuild_tlas();
        }
    }

    /// Refits the top level after `instance` moved from placement `old`;
    /// false where it must be rebuilt instead: another instance shares the
    /// old or the new placement (which exact copies the top level skips
    /// changes), or the refit tree costs too much.
    fn refit_moved(&mut self, instance: usize, old: (usize, [u64; 12])) -> bool {
        let start = Instant::now();
        let new = self.placement(instance);
        let shared = (0..self.world_from_object.len())
            .filter(|&j| j != instance)
            .any(|j| {
                let p = self.placement(j);
                p == old || p == new
            });
        let Some((lo, hi)) = self.instance_world_bounds(instance).filter(|_| !shared) else {
            return false;
        };
        let refit = self
            .tlas_index
            .refit_one(&mut self.flat.tlas_nodes, instance, lo, hi);
        self.times.tlas = start.elapsed();
        refit
    }

    /// Builds `mesh`'s bottom level and appends it to the flat arrays;
    /// returns its mesh index. The top level is rebuilt only if the deeper
    /// bottom level leaves it less of the stack. Bottom-level arrays grow,
    /// so a GPU copy made before must be made anew ([`crate::Dirty`] has no
    /// flag for them: they change only here).
    pub fn add_mesh(&mut self, mesh: &scene::Mesh, quality: BuildQuality) -> usize {
        // The merged trees follow every mesh's own, as in a build: taken off
        // and merged again after the new mesh (a mesh no instance uses yet
        // changes no merge).
        let merged = self.take_merges();
        let bvh = MeshBvh::build(mesh, quality);
        let deeper = bvh.depth > self.flat.blas_depth;
        let offset = self.flat.append_mesh(&bvh);
        self.mesh_node_offset.push(offset);
        self.meshes.push(bvh);
        if !self.merge_again(merged) && deeper && !self.flat.fits_stack(STACK_SIZE) {
            self.rebuild_tlas();
        }
        self.meshes.len() - 1
    }

    /// Places a new instance of mesh `mesh` (already built) last: its
    /// record and the top level change; bottom levels stay. Returns its
    /// index. A portal never merges, so adding one (a portal gun's first
    /// shot) keeps the merges; anything else undoes them.
    pub fn add_instance(
        &mut self,
        mesh: usize,
        world_from_object: DAffine3,
        albedo: glam::Vec3,
        tint: f32,
        is_portal: bool,
    ) -> usize {
        assert!(mesh < self.meshes.len(), "mesh {mesh} is not built");
        if !is_portal {
            self.unmerge();
        }
        let instance = self.world_from_object.len();
        self.world_from_object.push(world_from_object);
        self.instance_mesh.push(mesh);
        self.tints.push(tint);
        self.flat.instances.push(Instance {
            albedo: albedo.into(),
            blas_root: self.mesh_node_offset[mesh],
            link: NO_LINK,
            ..self.instance_record(instance)
        });
        if !self.insert_leaf(instance) {
            self.rebuild_tlas();
        }
        instance
    }

    /// Gives a just-added instance its top-level leaf without a rebuild;
    /// false where the tree must be rebuilt instead.
    fn insert_leaf(&mut self, instance: usize) -> bool {
        let start = Instant::now();
        let bounds = self.instance_world_bounds(instance);
        let inserted = match bounds {
            // An exact copy of an earlier instance, or a mesh without
            // triangles: no leaf, as a rebuild would give it.
            _ if self.shares_placement(instance) => Some(self.flat.tlas_depth),
            None => Some(self.flat.tlas_depth),
            Some(b) => {
                let budget = STACK_SIZE.saturating_sub(self.flat.blas_depth);
                self.tlas_index
                    .insert(&mut self.flat.tlas_nodes, instance, b, budget)
            }
        };
        if bounds.is_none() || self.shares_placement(instance) {
            self.tlas_index.push_no_leaf();
        }
        self.times.tlas = start.elapsed();
        match inserted {
            Some(depth) => {
                self.flat.tlas_depth = depth;
                true
            }
            None => false,
        }
    }

    /// Whether another instance has `instance`'s mesh and transform.
    fn shares_placement(&self, instance: usize) -> bool {
        let p = self.placement(instance);
        (0..self.world_from_object.len()).any(|j| j != instance && self.placement(j) == p)
    }

    /// Removes an instance that no pair names; later instances move down
    /// by one, in the pairs too. The records, links and top level change.
    pub fn remove_instance(&mut self, instance: usize) {
        assert!(
            self.pairs
                .iter()
                .all(|&(a, b, _)| a != instance && b != instance),
            "instance {instance} is still linked"
        );
        self.unmerge();
        // A copy that the top level skipped needs a leaf once its original
        // is gone: only a rebuild gives it one.
        let copied = self.shares_placement(instance);
        self.world_from_object.remove(instance);
        self.instance_mesh.remove(instance);
        self.tints.remove(instance);
        self.flat.instances.remove(instance);
        let shift = |i: usize| if i > instance { i - 1 } else { i };
        for pair in &mut self.pairs {
            *pair = (shift(pair.0), shift(pair.1), pair.2);
        }
        self.update_links();
        let start = Instant::now();
        let removed = match copied {
            true => None,
            false => self.tlas_index.remove(&mut self.flat.tlas_nodes, instance),
        };
        self.times.tlas = start.elapsed();
        match removed {
            Some(depth) => self.flat.tlas_depth = depth,
            None => self.rebuild_tlas(),
        }
    }

    /// Sets an instance's mirror reflectance (`Instance::mirror`).
    /// Gives portal `instance` a rim of `colour` (RGB) and `width` level
    /// units, or none (`width` 0); see [`Instance::rim_width`].
    pub fn set_rim(&mut self, instance: usize, colour: glam::Vec3, width: f32) {
        let inst = &mut self.flat.instances[instance];
        inst.rim_colour = crate::layout::pack_rgb8(colour.to_array());
        inst.rim_width = width;
    }

    pub fn set_mirror(&mut self, instance: usize, mirror: f32) {
        if self.flat.instances[instance].mirror != mirror {
            self.unmerge();
        }
        self.flat.instances[instance].mirror = mirror;
    }

    /// Sets an instance's portal tint (what its links carry).
    pub fn set_tint(&mut self, instance: usize, tint: f32) {
        self.tints[instance] = tint;
        self.update_links();
    }

    /// Replaces the portal pairs; only the link array and instances' link
    /// indices change.
    pub fn relink(&mut self, pairs: Vec<(usize, usize, DMat3)>) {
        self.pairs = pairs;
        self.update_links();
    }

    /// `M = X_exit · R · X_entry⁻¹` in f64, relative to the origin.
    fn exit_from_entry(&self, entry: usize, exit: usize, rotation: DMat3) -> DAffine3 {
        let x = |i: usize| self.relative(i);
        x(exit) * DAffine3::from_mat3(rotation) * x(entry).inverse()
    }

    fn relative(&self, instance: usize) -> DAffine3 {
        let mut m = self.world_from_object[instance];
        m.translation -= self.origin;
        m
    }

    /// Where instance `instance`'s record places its tree, relative to the
    /// origin: its own placement, or for the lead of a merged tree the
    /// tree's anchor.
    fn traced_relative(&self, instance: usize) -> DAffine3 {
        match self.merges.led_by(instance) {
            Some(group) => DAffine3::from_translation(group.anchor - self.origin),
            None => self.relative(instance),
        }
    }

    pub(super) fn instance_record(&self, instance: usize) -> Instance {
        let m = self.traced_relative(instance);
        Instance {
            world_from_object: affine_to_rows(&m),
            object_from_world: affine_to_rows(&m.inverse()),
            ..Instance::default()
        }
    }

    pub(super) fn write_transforms(&mut self, instance: usize) {
        let rec = self.instance_record(instance);
        let dst = &mut self.flat.instances[instance];
        dst.world_from_object = rec.world_from_object;
        dst.object_from_world = rec.object_from_world;
    }

    pub(super) fn update_links(&mut self) {
        for inst in &mut self.flat.instances {
            inst.link = NO_LINK;
        }
        let mut links = Vec::with_capacity(self.pairs.len() * 2);
        for &(a, b, rotation) in &self.pairs {
            for (entry, exit, r) in [(a, b, rotation), (b, a, rotation.inverse())] {
                self.flat.instances[entry].link = links.len() as u32;
                links.push(Link {
                    exit_from_entry: affine_to_rows(&self.exit_from_entry(entry, exit, r)),
                    exit_instance: exit as u32,
                    tint: self.tints[entry],
                    _pad: [0; 2],
                });
            }
        }
        self.flat.links = links;
    }

    /// What makes two instances the same surface ([`placement_key`]).
    pub(super) fn placement(&self, instance: usize) -> (usize, [u64; 12]) {
        placement_key(
            self.instance_mesh[instance],
            &self.world_from_object[instance],
        )
    }

    /// World bounds relative to the origin; `None` for an empty mesh.
    pub(super) fn instance_world_bounds(&self, instance: usize) -> Option<(Vec3A, Vec3A)> {
        let (min, max) = match self.merges.led_by(instance) {
            Some(group) => group.bounds,
            None => self.meshes[self.instance_mesh[instance]].bounds?,
        };
        Some(tlas::world_bounds(
            &self.traced_relative(instance),
            min.as_dvec3(),
            max.as_dvec3(),
        ))
    }

    /// Rebuilds the top level over every instance with triangles except
    /// exact copies (same mesh, same transform) of an earlier one: their
    /// surfaces coincide, so rays hit the earlier one anyway, and a ray
    /// would otherwise test every copy behind the first hit. Members of a
    /// merged tree other than its lead have no leaf either.
    pub(super) fn rebuild_tlas(&mut self) {
        let start = Instant::now();
        let mut placements = HashSet::with_capacity(self.world_from_object.len());
        let hidden = self.merges.hidden(self.world_from_object.len());
        let bounds: Vec<_> = (0..self.world_from_object.len())
            // Copies of a hidden member stay leafless too: its triangles
            // are in the merged tree.
            .filter(|&i| placements.insert(self.placement(i)) && !hidden[i])
            .filter_map(|i| {
                let (lo, hi) = self.instance_world_bounds(i)?;
                Some((i as u32, lo, hi))
            })
            .collect();
        // The kernel's one stack holds the top level and a bottom level.
        let budget = STACK_SIZE.saturating_sub(self.flat.blas_depth);
        let (nodes, depth, exact) = tlas::build(&bounds, budget);
        self.tlas_index = tlas::RefitIndex::new(&nodes, exact, self.world_from_object.len(), None);
        self.flat.tlas_nodes = nodes;
        self.flat.tlas_depth = depth;
        self.times.tlas = start.elapsed();
        self.times.tlas_rebuilds += 1;
    }
}
