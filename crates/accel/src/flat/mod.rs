//! The whole scene flattened: what the GPU uploads and the CPU tracer reads.

use std::time::Duration;

use web_time::Instant;

use glam::{DAffine3, DMat3, DVec3};
use scene::Level;

use crate::blas::{BuildQuality, MeshBvh};
use crate::layout::{Instance, Link, NO_LINK, Node, Triangle, TriangleNormals};
use crate::tlas;

mod edits;
mod merge;

pub use merge::{MERGE_MAX_MESH_TRIANGLES, MERGE_MAX_TRIANGLES, Merge};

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
    /// The instance whose record shades a hit on `triangle` of `instance`'s
    /// tree: `instance` itself unless the triangle is in a merged tree
    /// ([`Triangle::owner`]). What ray queries report as the hit instance.
    pub fn source_instance(&self, instance: u32, triangle: u32) -> u32 {
        self.triangles[triangle as usize]
            .owner()
            .unwrap_or(instance)
    }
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
    merges: merge::Merges,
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
            merges: merge::Merges::default(),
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
}
