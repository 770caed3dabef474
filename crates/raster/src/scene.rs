//! The scene's bind group: the frame and the scene arrays the raster
//! shader reads, as layout.wgsl binds them.

use accel::FlatScene;
use gpu::bindings::binding_of;
use gpu::texels::TexelArray;
use wgpu::util::DeviceExt;

use crate::RasterError;
use crate::layouts::{Layouts, SCENE_SLOTS};

/// A storage buffer of `bytes`, at least `min` long (bindings may not be
/// empty).
pub(crate) fn storage(
    device: &wgpu::Device,
    label: &str,
    bytes: &[u8],
    min: usize,
) -> wgpu::Buffer {
    let mut contents = bytes.to_vec();
    contents.resize(contents.len().max(min), 0);
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: &contents,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
    })
}

/// The scene's arrays as layout.wgsl binds them: frame, triangles,
/// normals, instances, links (the last four textures of their bytes,
/// `gpu::texels`).
pub(crate) fn scene_bind_group(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    layouts: &Layouts,
    frame: &wgpu::Buffer,
    scene: &FlatScene,
) -> Result<wgpu::BindGroup, RasterError> {
    let texels = |name, bytes: &[u8]| TexelArray::upload(device, queue, name, bytes);
    let triangles = texels("raster triangles", bytemuck::cast_slice(&scene.triangles))?;
    let normals = texels("raster normals", bytemuck::cast_slice(&scene.normals))?;
    let instances = texels("raster instances", bytemuck::cast_slice(&scene.instances))?;
    let links = texels("raster links", bytemuck::cast_slice(&scene.links))?;
    let view = wgpu::BindingResource::TextureView;
    let resources = [
        frame.as_entire_binding(),
        view(triangles.view()),
        view(normals.view()),
        view(instances.view()),
        view(links.view()),
    ];
    let entries: Vec<_> = SCENE_SLOTS
        .into_iter()
        .zip(resources)
        .map(|(slot, resource)| wgpu::BindGroupEntry {
            binding: binding_of(slot).number,
            resource,
        })
        .collect();
    Ok(device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("raster scene"),
        layout: &layouts.scene,
        entries: &entries,
    }))
}
