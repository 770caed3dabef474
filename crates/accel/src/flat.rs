//! The whole scene flattened: what the GPU uploads and the CPU tracer reads.

use std::time::{Duration, Instant};

use glam::{DAffine3, DMat3, DVec3};
use scene::Level;

use crate::blas::{BuildQuality, MeshBvh};
use crate::layout::{Instance, Link, NO_LINK, Node, Triangle, TriangleNormals};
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
    /// Checks that traversal stacks of `stack_size` entries can walk every
    /// tree, one stack per level (the CPU tracer's fixed-size stacks; the
    /// kernel shares one stack between the levels and checks the sum).
    pub fn check_depth(&self, stack_size: u32) -> Result<(), String> {
        let deepest = self.tlas_depth.max(self.blas_depth);
        if deepest > stack_size {
            return Err(format!(
                "a BVH is {deepest} levels deep (top level {}, deepest mesh {}) but the traversal stack holds {stack_size}; \
                 use a faster-to-trace build quality or split the mesh",
                self.tlas_depth, self.blas_depth
            ));
        }
        Ok(())
    }
}

#[derive(Clone, Copy, Debug, Default)]
pub struct BuildTimes {
    pub blas: Duration,
    pub tlas: Duration,
}

/// A level's acceleration data plus what it takes to update it: moving an
/// instance rebuilds only the top level, relinking touches only links.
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
        let mut mesh_node_offset = Vec::with_capacity(meshes.len());
        for mesh in &meshes {
            let node_offset = flat.blas_nodes.len() as u32;
            let tri_offset = flat.triangles.len() as u32;
            mesh_node_offset.push(node_offset);
            flat.blas_nodes.extend(mesh.nodes.iter().map(|n| Node {
                first: n.first
                    + if n.count == 0 {
                        node_offset
                    } else {
                        tri_offset
                    },
                ..*n
            }));
            flat.triangles.extend_from_slice(&mesh.triangles);
            flat.normals.extend_from_slice(&mesh.normals);
            flat.blas_depth = flat.blas_depth.max(mesh.depth);
        }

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
            flat,
            times: BuildTimes {
                blas: blas_time,
                tlas: Duration::ZERO,
            },
        };
        accel.flat.instances = level
            .instances
            .iter()
            .enumerate()
            .map(|(i, inst)| Instance {
                albedo: inst.albedo.into(),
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
    /// f32 out), rebuilding the instances, links and top level.
    pub fn set_origin(&mut self, origin: DVec3) {
        self.origin = origin;
        for i in 0..self.world_from_object.len() {
            self.write_transforms(i);
        }
        self.update_links();
        self.rebuild_tlas();
    }

    pub fn world_from_object(&self, instance: usize) -> DAffine3 {
        self.world_from_object[instance]
    }

    /// Moves one instance: its record, the links that touch it and the top
    /// level change; bottom levels stay.
    pub fn move_instance(&mut self, instance: usize, world_from_object: DAffine3) {
        self.world_from_object[instance] = world_from_object;
        self.write_transforms(instance);
        self.update_links();
        self.rebuild_tlas();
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

    fn rebuild_tlas(&mut self) {
        let start = Instant::now();
        let bounds: Vec<_> = (0..self.world_from_object.len())
            .filter_map(|i| {
                let (min, max) = self.meshes[self.instance_mesh[i]].bounds?;
                let (lo, hi) =
                    tlas::world_bounds(&self.relative(i), min.as_dvec3(), max.as_dvec3());
                Some((i as u32, lo, hi))
            })
            .collect();
        let (nodes, depth) = tlas::build(&bounds);
        self.flat.tlas_nodes = nodes;
        self.flat.tlas_depth = depth;
        self.times.tlas = start.elapsed();
    }
}
