//! The flattened arrays themselves: what the GPU uploads and the CPU
//! tracer reads, and how a mesh's bottom level is appended to them.

use crate::blas::MeshBvh;
use crate::layout::{Instance, Link, Node, Triangle, TriangleNormals};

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
    /// [`crate::SceneAccel::build`] keeps with [`crate::layout::STACK_SIZE`].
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
    pub(super) fn append_mesh(&mut self, mesh: &MeshBvh) -> u32 {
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
