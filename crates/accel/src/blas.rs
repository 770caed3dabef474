//! Bottom level: one BVH per distinct mesh, in object space.

use std::time::Duration;

use glam::{Vec3, Vec3A};
use obvhs::{BvhBuildParams, bvh2::builder::build_bvh2_from_tris, triangle::Triangle as ObvhsTri};
use scene::Mesh;

use crate::layout::{Node, Triangle, TriangleNormals};

/// obvhs build presets, fastest to slowest (issue: "BVH build quality").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BuildQuality {
    Fastest,
    VeryFast,
    Fast,
    #[default]
    Medium,
    Slow,
    VerySlow,
}

impl BuildQuality {
    pub const ALL: [BuildQuality; 6] = [
        BuildQuality::Fastest,
        BuildQuality::VeryFast,
        BuildQuality::Fast,
        BuildQuality::Medium,
        BuildQuality::Slow,
        BuildQuality::VerySlow,
    ];

    pub fn params(self) -> BvhBuildParams {
        match self {
            BuildQuality::Fastest => BvhBuildParams::fastest_build(),
            BuildQuality::VeryFast => BvhBuildParams::very_fast_build(),
            BuildQuality::Fast => BvhBuildParams::fast_build(),
            BuildQuality::Medium => BvhBuildParams::medium_build(),
            BuildQuality::Slow => BvhBuildParams::slow_build(),
            BuildQuality::VerySlow => BvhBuildParams::very_slow_build(),
        }
    }
}

/// A mesh's BVH, flattened with node and triangle indices local to the mesh
/// (the scene adds its offsets when it concatenates meshes).
#[derive(Clone, Debug, Default)]
pub struct MeshBvh {
    pub nodes: Vec<Node>,
    pub triangles: Vec<Triangle>,
    pub normals: Vec<TriangleNormals>,
    /// Object-space bounds; `None` for a mesh without triangles.
    pub bounds: Option<(Vec3, Vec3)>,
    /// Longest root-to-leaf path, counting both ends (obvhs `depth(0)`).
    pub depth: u32,
}

impl MeshBvh {
    pub fn build(mesh: &Mesh, quality: BuildQuality) -> MeshBvh {
        if mesh.triangles.is_empty() {
            return MeshBvh::default();
        }
        let tris: Vec<ObvhsTri> = mesh
            .triangles
            .iter()
            .map(|t| ObvhsTri {
                v0: Vec3A::from(mesh.positions[t[0] as usize]),
                v1: Vec3A::from(mesh.positions[t[1] as usize]),
                v2: Vec3A::from(mesh.positions[t[2] as usize]),
            })
            .collect();
        let bvh = build_bvh2_from_tris(&tris, quality.params(), &mut Duration::default());

        // Reorder triangles per primitive_indices so leaves index them
        // directly (spatial pre-splits may list a triangle more than once).
        let w0 = |v: Vec3| [v.x, v.y, v.z, 0.0];
        let (triangles, normals) = bvh
            .primitive_indices
            .iter()
            .map(|&p| {
                let [a, b, c] = mesh.triangles[p as usize].map(|i| i as usize);
                let (pos, nrm) = (&mesh.positions, &mesh.normals);
                (
                    Triangle {
                        v0: w0(pos[a]),
                        v1: w0(pos[b]),
                        v2: w0(pos[c]),
                    },
                    TriangleNormals {
                        n0: w0(nrm[a]),
                        n1: w0(nrm[b]),
                        n2: w0(nrm[c]),
                    },
                )
            })
            .unzip();
        let nodes: Vec<Node> = bvh
            .nodes
            .iter()
            .map(|n| {
                Node::padded(
                    n.aabb.min.into(),
                    n.aabb.max.into(),
                    n.first_index,
                    n.prim_count,
                )
            })
            .collect();
        let root = nodes[0];
        MeshBvh {
            bounds: Some((root.min.into(), root.max.into())),
            depth: bvh.depth(0) as u32,
            nodes,
            triangles,
            normals,
        }
    }
}
