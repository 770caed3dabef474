//! The views' records on the GPU: one `View` (raster.wgsl) per planned
//! view, each at a stride the device's storage offset alignment allows, so
//! a pass picks its view by dynamic offset.

use bytemuck::{Pod, Zeroable};

use crate::layouts::Layouts;
use crate::plan::View;

/// A view as the shader reads it (raster.wgsl's `View`).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct ViewRecord {
    clip_from_world: [f32; 16],
    eye: [f32; 3],
    _pad: f32,
}

/// Bytes of raster.wgsl's `View` (tests/shader.rs checks the twin).
pub const VIEW_BYTES: usize = size_of::<ViewRecord>();

/// The views' buffer and its bind group, grown to the next power of two
/// when a frame plans more views than it holds.
pub(crate) struct ViewBuffer {
    buffer: wgpu::Buffer,
    group: wgpu::BindGroup,
    capacity: usize,
    stride: u64,
}

impl ViewBuffer {
    /// Room for one view.
    pub fn new(device: &wgpu::Device, layouts: &Layouts) -> ViewBuffer {
        let align = u64::from(device.limits().min_storage_buffer_offset_alignment);
        let stride = (VIEW_BYTES as u64).div_ceil(align) * align;
        Self::with_capacity(device, layouts, stride, 1)
    }

    fn with_capacity(
        device: &wgpu::Device,
        layouts: &Layouts,
        stride: u64,
        capacity: usize,
    ) -> ViewBuffer {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("raster views"),
            size: stride * capacity as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("raster views"),
            layout: &layouts.view,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(VIEW_BYTES as u64),
                }),
            }],
        });
        ViewBuffer {
            buffer,
            group,
            capacity,
            stride,
        }
    }

    /// The bind group, to be bound at view `i`'s offset `i * stride`.
    pub fn group(&self) -> &wgpu::BindGroup {
        &self.group
    }

    pub fn stride(&self) -> u64 {
        self.stride
    }

    /// Writes `views` from the start, growing the buffer first if needed.
    pub fn write(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        views: &[View],
    ) {
        if views.len() > self.capacity {
            let capacity = views.len().next_power_of_two();
            *self = Self::with_capacity(device, layouts, self.stride, capacity);
        }
        let stride = self.stride as usize;
        let mut bytes = vec![0u8; stride * views.len()];
        for (i, v) in views.iter().enumerate() {
            let record = ViewRecord {
                clip_from_world: v.clip_from_world.as_mat4().to_cols_array(),
                eye: v.camera.eye.as_vec3().to_array(),
                _pad: 0.0,
            };
            bytes[i * stride..i * stride + VIEW_BYTES].copy_from_slice(bytemuck::bytes_of(&record));
        }
        queue.write_buffer(&self.buffer, 0, &bytes);
    }
}
