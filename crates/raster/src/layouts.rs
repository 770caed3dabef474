//! The bind group layouts every raster pipeline shares: the kernel's scene
//! arrays (bound as layout.wgsl binds them), the per-view records and the
//! sampled portal texture.

use gpu::bindings::{Slot, binding_of};

/// The kernel bindings (`gpu::bindings::BINDINGS`) the raster shader
/// reads, as layout.wgsl declares them.
pub const SCENE_SLOTS: [Slot; 5] = [
    Slot::Frame,
    Slot::Triangles,
    Slot::Normals,
    Slot::Instances,
    Slot::Links,
];

pub struct Layouts {
    pub scene: wgpu::BindGroupLayout,
    pub view: wgpu::BindGroupLayout,
    pub texture: wgpu::BindGroupLayout,
    pub pipeline: wgpu::PipelineLayout,
}

fn storage(binding: u32, dynamic: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only: true },
            has_dynamic_offset: dynamic,
            min_binding_size: None,
        },
        count: None,
    }
}

impl Layouts {
    pub fn new(device: &wgpu::Device) -> Layouts {
        // layout.wgsl's bindings: frame, triangles, normals, instances,
        // links, as the kernel's binding table declares them (but the frame).
        let scene = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("raster scene"),
            entries: &SCENE_SLOTS.map(|slot| {
                let binding = binding_of(slot);
                match slot {
                    // The frame is storage here (see raster.wgsl).
                    Slot::Frame => storage(binding.number, false),
                    _ => wgpu::BindGroupLayoutEntry {
                        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                        ..binding.layout_entry()
                    },
                }
            }),
        });
        let view = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("raster view"),
            entries: &[storage(0, true)],
        });
        let texture = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("raster texture"),
            entries: &[gpu::plain::fragment_texture(0)],
        });
        let pipeline = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("raster"),
            bind_group_layouts: &[Some(&scene), Some(&view), Some(&texture)],
            immediate_size: 0,
        });
        Layouts {
            scene,
            view,
            texture,
            pipeline,
        }
    }
}
