//! Bottom level: one BVH per distinct mesh, in object space.

use glam::{Vec3, Vec3A};
use scene::Mesh;

use crate::bounds::Bounds;
use crate::build::{self, BuildParams};
use crate::layout::{Node, STACK_SIZE, Triangle, TriangleNormals};

/// Deepest a mesh's tree may be: the other half of the traversal stack is
/// the top level's.
pub const MAX_MESH_DEPTH: u32 = STACK_SIZE / 2;

/// Build presets, fastest to build to fastest to trace (issue: "BVH build
/// quality"): more SAH bins place the splits more finely.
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

    pub fn params(self) -> BuildParams {
        let bins = match self {
            // Median splits only.
            BuildQuality::Fastest => 0,
            BuildQuality::VeryFast => 4,
            BuildQuality::Fast => 8,
            BuildQuality::Medium => 16,
            BuildQuality::Slow => 32,
            BuildQuality::VerySlow => 64,
        };
        BuildParams { bins, max_leaf: 8 }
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
    /// Longest root-to-leaf path, counting both ends; at most
    /// [`MAX_MESH_DEPTH`].
    pub depth: u32,
}

impl MeshBvh {
    pub fn build(mesh: &Mesh, quality: BuildQuality) -> MeshBvh {
        if mesh.triangles.is_empty() {
            return MeshBvh::default();
        }
        let boxes: Vec<Bounds> = mesh
            .triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| Vec3A::from(mesh.positions[i as usize]));
                Bounds::new(a.min(b).min(c), a.max(b).max(c))
            })
            .collect();
        let tree = build::build(&boxes, quality.params(), MAX_MESH_DEPTH);

        // Reorder triangles as the leaves list them so that leaves index
        // them directly.
        let w0 = |v: Vec3| [v.x, v.y, v.z, 0.0];
        let (triangles, normals) = tree
            .order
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
        let nodes: Vec<Node> = tree
            .nodes
            .iter()
            .map(|n| Node::padded(n.bounds.min.into(), n.bounds.max.into(), n.first, n.count))
            .collect();
        let root = nodes[0];
        MeshBvh {
            bounds: Some((root.min.into(), root.max.into())),
            depth: tree.depth,
            nodes,
            triangles,
            normals,
        }
    }
}
