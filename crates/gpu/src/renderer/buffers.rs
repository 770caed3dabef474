//! The scene's arrays on the GPU (textures of their bytes, `crate::texels`):
//! limits checked before allocation, one upload, and in-place rewrites when
//! instances move or portals relink.

use accel::layout::{
    Frame, Instance, LightPath, LightPathsHeader, Link, MAX_LIGHT_PATHS, Node, Triangle,
    TriangleNormals,
};
use accel::{FlatScene, LightLinks, LightPaths};
use bytemuck::{Pod, Zeroable};

use super::KernelOptions;
use crate::context::GpuContext;
use crate::error::GpuError;
use crate::shader;
use crate::texels::{TexelArray, check_texels};

pub(super) fn padded_bytes<T: Pod + Zeroable>(items: &[T], pad: T) -> Vec<u8> {
    if items.is_empty() {
        bytemuck::bytes_of(&pad).to_vec()
    } else {
        bytemuck::cast_slice(items).to_vec()
    }
}

/// A TLAS root that is never descended into: a leaf naming instance
/// `u32::MAX`, which the kernel skips (its `skip` starts at `NO_INSTANCE`,
/// and with no instances there are no portals to change it). Stands in for
/// an empty top level.
pub(super) const EMPTY_TLAS_ROOT: Node = Node {
    min: [0.0; 3],
    first: u32::MAX,
    max: [0.0; 3],
    count: 1,
};

/// The top-level node bytes to upload. A single inner root with no
/// children (how an empty level may be flattened) would make the kernel
/// read past the array, so it becomes [`EMPTY_TLAS_ROOT`].
pub(super) fn tlas_bytes(nodes: &[Node]) -> Vec<u8> {
    if nodes.is_empty() || (nodes.len() == 1 && nodes[0].count == 0) {
        bytemuck::bytes_of(&EMPTY_TLAS_ROOT).to_vec()
    } else {
        bytemuck::cast_slice(nodes).to_vec()
    }
}

/// Node slots the top level gets at the front of the node array for a top
/// level of `len` nodes: room to grow by half again, so that instances
/// moving every frame rarely shift the bottom levels.
pub(super) fn tlas_capacity(len: usize) -> u32 {
    let len = len.max(1) as u32;
    len.saturating_add(len / 2)
}

/// Both levels in one node array, as the kernel reads them: the top level
/// (see [`tlas_bytes`]) padded to `tlas_capacity` slots, then the bottom
/// levels with their inner nodes' child indices moved past it (leaves keep
/// their triangle indices).
pub(super) fn node_bytes(scene: &FlatScene, tlas_capacity: u32) -> Vec<u8> {
    let mut bytes = tlas_bytes(&scene.tlas_nodes);
    bytes.resize(tlas_capacity as usize * size_of::<Node>(), 0);
    let rebased: Vec<Node> = scene
        .blas_nodes
        .iter()
        .map(|n| Node {
            first: if n.count == 0 {
                n.first + tlas_capacity
            } else {
                n.first
            },
            ..*n
        })
        .collect();
    bytes.extend_from_slice(&padded_bytes(&rebased, Node::zeroed()));
    bytes
}

/// The scene's arrays, each with its name: the name of the binding (a
/// texel array, see [`crate::bindings::BINDINGS`]) that holds it.
pub(super) fn scene_arrays(scene: &FlatScene) -> [(&'static str, Vec<u8>); 5] {
    let tlas_capacity = tlas_capacity(scene.tlas_nodes.len());
    [
        (
            "triangles",
            padded_bytes(&scene.triangles, Triangle::zeroed()),
        ),
        ("nodes", node_bytes(scene, tlas_capacity)),
        (
            "normals",
            padded_bytes(&scene.normals, TriangleNormals::zeroed()),
        ),
        ("instances", instance_bytes(scene, tlas_capacity)),
        ("links", padded_bytes(&scene.links, Link::zeroed())),
    ]
}

/// The instances with their bottom-level roots as indices into the node
/// array of [`node_bytes`].
pub(super) fn instance_bytes(scene: &FlatScene, tlas_capacity: u32) -> Vec<u8> {
    let rebased: Vec<Instance> = scene
        .instances
        .iter()
        .map(|i| Instance {
            blas_root: i.blas_root + tlas_capacity,
            ..*i
        })
        .collect();
    padded_bytes(&rebased, Instance::zeroed())
}

pub(super) fn check_depth(scene: &FlatScene) -> Result<(), GpuError> {
    if !scene.fits_stack(shader::STACK_SIZE) {
        return Err(GpuError::BvhTooDeep {
            tlas_depth: scene.tlas_depth,
            blas_depth: scene.blas_depth,
            stack_size: shader::STACK_SIZE,
        });
    }
    Ok(())
}

/// Whether `scene` fits a device with `limits`: every array's texture rows
/// against `max_texture_dimension_2d` (see [`crate::texels`]), and the
/// BVH depths (top plus bottom: the kernel shares one stack) against
/// `STACK_SIZE`. Nothing is allocated.
pub fn check_scene(limits: &wgpu::Limits, scene: &FlatScene) -> Result<(), GpuError> {
    check_depth(scene)?;
    for (name, bytes) in scene_arrays(scene) {
        check_texels(limits, name, bytes.len() as u64)?;
    }
    Ok(())
}

/// Whether a `width`×`height` output fits a device with `limits`.
pub fn check_size(limits: &wgpu::Limits, width: u32, height: u32) -> Result<(), GpuError> {
    let max = limits.max_texture_dimension_2d;
    if width == 0 || height == 0 || width > max || height > max {
        return Err(GpuError::BadImageSize { width, height, max });
    }
    Ok(())
}

/// The scene's arrays on the GPU.
#[derive(Debug)]
pub struct GpuScene {
    /// Both levels (see [`node_bytes`]).
    pub(super) nodes: TexelArray,
    /// Node slots reserved for the top level at the front of `nodes`.
    pub(super) tlas_capacity: u32,
    pub(super) triangles: TexelArray,
    pub(super) normals: TexelArray,
    pub(super) instances: TexelArray,
    pub(super) links: TexelArray,
    /// The frame's light paths: a [`LightPathsHeader`], then room for
    /// [`MAX_LIGHT_PATHS`] of them (written by [`GpuScene::write_light_paths`]).
    pub(super) light_paths: TexelArray,
    /// What light paths are enumerated over (kept with the links).
    pub(super) light_links: LightLinks,
    /// Features the current links need.
    pub(super) needs: KernelOptions,
}

/// Bytes of the light-path buffer: the header and every path it can hold.
const LIGHT_PATH_BYTES: usize =
    size_of::<LightPathsHeader>() + MAX_LIGHT_PATHS * size_of::<LightPath>();

impl GpuScene {
    /// Checks `scene` against the device limits, then uploads it.
    pub fn upload(ctx: &GpuContext, scene: &FlatScene) -> Result<GpuScene, GpuError> {
        check_scene(&ctx.device.limits(), scene)?;
        let [tris, nodes, normals, instances, links] = scene_arrays(scene);
        let texels = |(name, bytes): (&'static str, Vec<u8>)| {
            TexelArray::upload(&ctx.device, &ctx.queue, name, &bytes)
        };
        let (tris, nodes) = (texels(tris)?, texels(nodes)?);
        let (normals, instances) = (texels(normals)?, texels(instances)?);
        let links = texels(links)?;
        let light_paths = texels(("light paths", vec![0; LIGHT_PATH_BYTES]))?;
        Ok(GpuScene {
            nodes,
            tlas_capacity: tlas_capacity(scene.tlas_nodes.len()),
            triangles: tris,
            normals,
            instances,
            links,
            light_paths,
            light_links: LightLinks::of(scene),
            needs: KernelOptions::for_scene(scene, 0.0),
        })
    }

    /// Enumerates `frame`'s light paths over the current links and writes
    /// them with their count (a few kilobytes, once per frame).
    pub(super) fn write_light_paths(&self, ctx: &GpuContext, frame: &Frame) {
        let paths = LightPaths::enumerate(&self.light_links, frame).paths;
        let header = LightPathsHeader {
            count: paths.len() as u32,
            _pad: [0; 3],
        };
        let texels = &self.light_paths;
        texels.write_at(&ctx.queue, 0, bytemuck::bytes_of(&header));
        if !paths.is_empty() {
            let first = (size_of::<LightPathsHeader>() as u64) / crate::bindings::TEXEL_BYTES;
            texels.write_at(&ctx.queue, first, bytemuck::cast_slice(&paths));
        }
    }

    /// Total bytes of scene data on the GPU.
    pub fn bytes(&self) -> u64 {
        [
            &self.nodes,
            &self.triangles,
            &self.normals,
            &self.instances,
            &self.links,
            &self.light_paths,
        ]
        .iter()
        .map(|a| a.capacity())
        .sum()
    }
}
