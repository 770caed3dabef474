//! One tree over several placed meshes that keeps each mesh's own tree:
//! a top over the meshes' boxes with every mesh's tree grafted in at its
//! leaf, in the space the meshes were placed in.
//!
//! Why not one build over all the placed triangles: a binned SAH splits by
//! triangle centres, and the large triangles of walls and floors overlap
//! wherever they meet. Rebuilt together, a room's planes came out as a few
//! leaves of eight triangles spanning the room, each ray testing all of
//! them, where each plane's own tree had held its two triangles in a thin
//! slab. Grafting keeps the walk of the two levels node for node and drops
//! only the per-instance transform.

use glam::{DAffine3, DMat3, DVec3, Vec3A};

use crate::blas::{BuildQuality, MAX_MESH_DEPTH, MeshBvh};
use crate::bounds::Bounds;
use crate::build::{self, BuildParams};
use crate::layout::{Node, Triangle, TriangleNormals};

/// `bvh` with its triangles placed by `placed` and its normals by
/// `normal_matrix`, its boxes refitted to them.
pub fn placed(bvh: &MeshBvh, placed: &DAffine3, normal_matrix: &DMat3) -> MeshBvh {
    let point = |v: [f32; 4]| {
        let p = placed.transform_point3(DVec3::new(v[0].into(), v[1].into(), v[2].into()));
        [p.x as f32, p.y as f32, p.z as f32, 0.0]
    };
    let normal = |n: [f32; 4]| {
        let n = *normal_matrix * DVec3::new(n[0].into(), n[1].into(), n[2].into());
        [n.x as f32, n.y as f32, n.z as f32, 0.0]
    };
    let triangles: Vec<Triangle> = bvh
        .triangles
        .iter()
        .map(|t| Triangle {
            v0: point(t.v0),
            v1: point(t.v1),
            v2: point(t.v2),
        })
        .collect();
    let normals = bvh
        .normals
        .iter()
        .map(|n| TriangleNormals {
            n0: normal(n.n0),
            n1: normal(n.n1),
            n2: normal(n.n2),
        })
        .collect();
    // Children come after their parents, so a reverse sweep sees both
    // children's exact boxes before their parent's.
    let mut exact = vec![Bounds::EMPTY; bvh.nodes.len()];
    for i in (0..bvh.nodes.len()).rev() {
        let n = &bvh.nodes[i];
        exact[i] = if n.count == 0 {
            exact[n.first as usize].union(exact[n.first as usize + 1])
        } else {
            let leaf = &triangles[n.first as usize..(n.first + n.count) as usize];
            leaf.iter().fold(Bounds::EMPTY, |b, t| {
                [t.v0, t.v1, t.v2]
                    .iter()
                    .fold(b, |b, v| b.grow(Vec3A::new(v[0], v[1], v[2])))
            })
        };
    }
    let nodes = bvh
        .nodes
        .iter()
        .zip(&exact)
        .map(|(n, b)| Node::padded(b.min.into(), b.max.into(), n.first, n.count))
        .collect();
    let root = exact[0];
    MeshBvh {
        nodes,
        triangles,
        normals,
        bounds: Some((root.min.into(), root.max.into())),
        depth: bvh.depth,
    }
}

/// One tree over `parts` (each with triangles), their triangles in the
/// order of `parts`; `None` where the grafted tree would be deeper than
/// [`MAX_MESH_DEPTH`].
pub fn graft(parts: &[MeshBvh], quality: BuildQuality) -> Option<MeshBvh> {
    let boxes: Vec<Bounds> = parts
        .iter()
        .map(|p| {
            let (lo, hi) = p.bounds.expect("grafted parts have triangles");
            Bounds::new(lo.into(), hi.into())
        })
        .collect();
    let deepest = parts.iter().map(|p| p.depth).max()?;
    let params = BuildParams {
        max_leaf: 1,
        ..quality.params()
    };
    let top = build::build(&boxes, params, (MAX_MESH_DEPTH + 1).saturating_sub(deepest));
    let depth = top.depth - 1 + deepest;
    if depth > MAX_MESH_DEPTH {
        return None;
    }
    let mut triangle_base = Vec::with_capacity(parts.len());
    let mut total = 0u32;
    for p in parts {
        triangle_base.push(total);
        total += p.triangles.len() as u32;
    }
    let mut nodes: Vec<Node> = top
        .nodes
        .iter()
        .map(|n| Node::padded(n.bounds.min.into(), n.bounds.max.into(), n.first, n.count))
        .collect();
    for slot in 0..top.nodes.len() {
        let leaf = top.nodes[slot];
        if leaf.count == 0 {
            continue;
        }
        let part = top.order[leaf.first as usize] as usize;
        let tree = &parts[part];
        // The part's root takes the top leaf's slot; its other nodes follow
        // the tree so far, one place down (the root is nobody's child).
        let base = nodes.len() as u32 - 1;
        let moved = |n: &Node| shifted(n, base, triangle_base[part]);
        nodes[slot] = shifted(&tree.nodes[0], base, triangle_base[part]);
        nodes.extend(tree.nodes[1..].iter().map(moved));
    }
    let root = nodes[0];
    Some(MeshBvh {
        bounds: Some((root.min.into(), root.max.into())),
        depth,
        nodes,
        triangles: parts.iter().flat_map(|p| p.triangles.clone()).collect(),
        normals: parts.iter().flat_map(|p| p.normals.clone()).collect(),
    })
}

/// `node` with its child index moved by `nodes` or its first triangle by
/// `triangles`.
fn shifted(node: &Node, nodes: u32, triangles: u32) -> Node {
    let by = if node.count == 0 { nodes } else { triangles };
    Node {
        first: node.first + by,
        ..*node
    }
}
