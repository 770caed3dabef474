//! What the raster renderers draw, read off the tracers' flattened arrays
//! ([`FlatScene`]): per instance the range of triangles its mesh owns, its
//! world box, and the plane of a flat portal. The vertex shader reads the
//! same `triangles` and `instances` buffers the kernel traverses, so there is
//! one mesh-to-triangles conversion for every renderer.

use accel::FlatScene;
use accel::layout::{NO_LINK, Node};
use accel::rows_to_affine;
use glam::{DAffine3, DVec3, DVec4};

/// One instance as the raster renderers draw it.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawInstance {
    pub instance: u32,
    /// Triangles `first..end` in the flat triangle array.
    pub first: u32,
    pub end: u32,
    /// Whether the instance is a portal (has a link).
    pub portal: bool,
    /// Whether the portal has a rim (`Instance::rim_width`), which the
    /// stencil method draws as a surface before marking the rest.
    pub rim: bool,
    /// World box (relative to the flat arrays' origin).
    pub min: DVec3,
    pub max: DVec3,
    /// The world plane `(n, d)`, `n · p + d = 0`, when every vertex lies on
    /// it (a flat portal's exit plane for the oblique near plane).
    pub plane: Option<DVec4>,
}

/// The instances the tracers can hit: those the top level names. Instances
/// it leaves out (empty meshes, exact copies of an earlier instance) are
/// not drawn either, so both renderers see the same surfaces.
pub fn draw_list(scene: &FlatScene) -> Vec<DrawInstance> {
    let mut named: Vec<u32> = scene
        .tlas_nodes
        .iter()
        .filter(|n| n.count > 0)
        .map(|n| n.first)
        .filter(|&i| (i as usize) < scene.instances.len())
        .collect();
    named.sort_unstable();
    named.dedup();
    named
        .into_iter()
        .filter_map(|i| describe(scene, i))
        .collect()
}

/// The triangle range a bottom level covers: the union of its leaves,
/// which are contiguous because each mesh's triangles are.
fn triangle_range(nodes: &[Node], root: u32) -> Option<(u32, u32)> {
    let mut stack = vec![root];
    let (mut first, mut end) = (u32::MAX, 0u32);
    let mut visited = 0usize;
    while let Some(i) = stack.pop() {
        visited += 1;
        let node = nodes.get(i as usize)?;
        if visited > nodes.len() {
            return None;
        }
        if node.count > 0 {
            first = first.min(node.first);
            end = end.max(node.first + node.count);
        } else {
            stack.push(node.first);
            stack.push(node.first + 1);
        }
    }
    (first < end).then_some((first, end))
}

fn describe(scene: &FlatScene, instance: u32) -> Option<DrawInstance> {
    let inst = &scene.instances[instance as usize];
    let (first, end) = triangle_range(&scene.blas_nodes, inst.blas_root)?;
    let world = rows_to_affine(&inst.world_from_object);
    let points: Vec<DVec3> = scene.triangles[first as usize..end as usize]
        .iter()
        .flat_map(|t| [t.v0, t.v1, t.v2])
        .map(|v| world.transform_point3(DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64)))
        .collect();
    let min = points.iter().copied().fold(DVec3::INFINITY, DVec3::min);
    let max = points.iter().copied().fold(DVec3::NEG_INFINITY, DVec3::max);
    Some(DrawInstance {
        instance,
        first,
        end,
        portal: inst.link != NO_LINK,
        rim: inst.link != NO_LINK && inst.rim_width > 0.0,
        min,
        max,
        plane: flat_plane(&points, (max - min).max_element()),
    })
}

/// The plane every point lies on (within a part in 10^5 of the extent),
/// from the largest triangle's normal; `None` for curved meshes.
fn flat_plane(points: &[DVec3], extent: f64) -> Option<DVec4> {
    let normal = points
        .chunks_exact(3)
        .map(|t| (t[1] - t[0]).cross(t[2] - t[0]))
        .max_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))?
        .normalize_or_zero();
    if normal == DVec3::ZERO {
        return None;
    }
    let d = -normal.dot(points[0]);
    let tolerance = 1e-5 * extent.max(f64::MIN_POSITIVE);
    points
        .iter()
        .all(|p| (normal.dot(*p) + d).abs() <= tolerance)
        .then(|| normal.extend(d))
}

/// A link's `exit_from_entry` in f64.
pub fn link_matrix(scene: &FlatScene, instance: u32) -> Option<(DAffine3, u32)> {
    let link = scene.instances[instance as usize].link;
    let link = scene.links.get(link as usize)?;
    Some((rows_to_affine(&link.exit_from_entry), link.exit_instance))
}
