//! The whole scene flattened: what the GPU uploads and the CPU tracer reads.

use std::collections::HashSet;
use std::time::{Duration, Instant};

use glam::{DAffine3, DMat3, DVec3, Vec3A};
use scene::Level;

use crate::blas::{BuildQuality, MeshBvh};
use crate::layout::{Instance, Link, NO_LINK, Node, STACK_SIZE, Triangle, TriangleNormals};
use crate::tlas;
use crate::transform::affine_to_rows;

/// The flattened arrays, one per GPU storage buffer.
#[derive(Clone, Debug, Default)]
pub struct FlatScene {
    pub tlas_nodes: Vec<Node>,
    pub blas_nodes: Vec<Node>,
    pub triangles: Vec<Triangle>,
    pub normals: Vec<TriangleNormals>,
    pub instances: Vec<Instance>,
    pub links: Vec<Link>,
    /// Longest root-to-leaf path of the top level and of any bottom level:
    /// the traversal stacks must hold this many entries.
    pub tlas_depth: u32,
    pub blas_depth: u32,
}

impl FlatScene {
    /// Whether both tracers can walk every tree with traversal stacks of
    /// `stack_size` entries. The kernel shares one stack between the top
    /// level and the bottom level in progress, so the depths add (the CPU
    /// tracer, with a stack per level, needs less); this is the rule
    /// [`SceneAccel::build`] keeps with [`STACK_SIZE`].
    pub fn fits_stack(&self, stack_size: u32) -> bool {
        self.tlas_depth + self.blas_depth <= stack_size
    }

    /// [`FlatScene::fits_stack`] as an error message: a guard that only a
    /// builder bug can trip.
    pub fn check_depth(&self, stack_size: u32) -> Result<(), String> {
        if !self.fits_stack(stack_size) {
            return Err(format!(
                "the BVH is {} levels deep (top level {} plus deepest mesh {}) but the traversal stack holds {stack_size}; \
                 the BVH builder should have kept it within the stack: please report this with the level file",
                self.tlas_depth + self.blas_depth,
                self.tlas_depth,
                self.blas_depth
            ));
        }
        Ok(())
    }
}

impl FlatScene {
    /// Appends a mesh's bottom level, its indices offset to the flat
    /// arrays' ends; returns where its nodes start (its root).
    fn append_mesh(&mut self, mesh: &MeshBvh) -> u32 {
        let node_offset = self.blas_nodes.len() as u32;
        let tri_offset = self.triangles.len() as u32;
        self.blas_nodes.extend(mesh.nodes.iter().map(|n| Node {
            first: n.first
                + if n.count == 0 {
                    node_offset
                } else {
                    tri_offset
                },
            ..*n
        }));
        self.triangles.extend_from_slice(&mesh.triangles);
        self.normals.extend_from_slice(&mesh.normals);
        self.blas_depth = self.blas_depth.max(mesh.depth);
        node_offset
    }
}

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
    pub flat: FlatScene,
    pub times: BuildTimes,
}

impl SceneAccel {
    pub fn build(level: &Level, quality: BuildQuality) -> SceneAccel {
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

    /// Moves one instance: its record, the links that touch it and the top
    /// level change; bottom levels stay. The top level is refit along the
    /// instance's leaf where that keeps it good enough, else rebuilt.
    pub fn move_instance(&mut self, instance: usize, world_from_object: DAffine3) {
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
        let bvh = MeshBvh::build(mesh, quality);
        let deeper = bvh.depth > self.flat.blas_depth;
        let offset = self.flat.append_mesh(&bvh);
        self.mesh_node_offset.push(offset);
        self.meshes.push(bvh);
        if deeper && !self.flat.fits_stack(STACK_SIZE) {
            self.rebuild_tlas();
        }
        self.meshes.len() - 1
    }

    /// Places a new instance of mesh `mesh` (already built) last: its
    /// record and the top level change; bottom levels stay. Returns its
    /// index.
    pub fn add_instance(
        &mut self,
        mesh: usize,
        world_from_object: DAffine3,
        albedo: glam::Vec3,
        tint: f32,
    ) -> usize {
        assert!(mesh < self.meshes.len(), "mesh {mesh} is not built");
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
    pub fn set_mirror(&mut self, instance: usize, mirror: f32) {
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

    fn instance_record(&self, instance: usize) -> Instance {
        let m = self.relative(instance);
        Instance {
            world_from_object: affine_to_rows(&m),
            object_from_world: affine_to_rows(&m.inverse()),
            ..Instance::default()
        }
    }

    fn write_transforms(&mut self, instance: usize) {
        let rec = self.instance_record(instance);
        let dst = &mut self.flat.instances[instance];
        dst.world_from_object = rec.world_from_object;
        dst.object_from_world = rec.object_from_world;
    }

    fn update_links(&mut self) {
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

    /// What makes two instances the same surface: the mesh and the exact
    /// transform.
    fn placement(&self, instance: usize) -> (usize, [u64; 12]) {
        let m = self.world_from_object[instance];
        let cols = [
            m.matrix3.x_axis,
            m.matrix3.y_axis,
            m.matrix3.z_axis,
            m.translation,
        ];
        let mut bits = [0; 12];
        for (k, c) in cols.iter().enumerate() {
            bits[3 * k..3 * k + 3].copy_from_slice(&c.to_array().map(f64::to_bits));
        }
        (self.instance_mesh[instance], bits)
    }

    /// World bounds relative to the origin; `None` for an empty mesh.
    fn instance_world_bounds(&self, instance: usize) -> Option<(Vec3A, Vec3A)> {
        let (min, max) = self.meshes[self.instance_mesh[instance]].bounds?;
        Some(tlas::world_bounds(
            &self.relative(instance),
            min.as_dvec3(),
            max.as_dvec3(),
        ))
    }

    /// Rebuilds the top level over every instance with triangles except
    /// exact copies (same mesh, same transform) of an earlier one: their
    /// surfaces coincide, so rays hit the earlier one anyway, and a ray
    /// would otherwise test every copy behind the first hit.
    fn rebuild_tlas(&mut self) {
        let start = Instant::now();
        let mut placements = HashSet::with_capacity(self.world_from_object.len());
        let bounds: Vec<_> = (0..self.world_from_object.len())
            .filter(|&i| placements.insert(self.placement(i)))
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
