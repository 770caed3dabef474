//! The kernel's bindings and its compute pipelines, one per feature set
//! and workgroup shape.

use super::output::{Accumulator, Output};
use super::readback::scoped;
use super::{GpuScene, KernelOptions, OUTPUT_FORMAT, Renderer};
use crate::error::GpuError;
use crate::shader;

fn storage_entry(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// The kernel's bind group layout (the bindings of wgsl/layout.wgsl and
/// wgsl/main.wgsl).
pub(super) fn bind_group_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let mut entries = vec![storage_entry(0, true)];
    entries.extend((1..=6).map(|b| storage_entry(b, true)));
    entries.push(wgpu::BindGroupLayoutEntry {
        binding: 7,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::StorageTexture {
            access: wgpu::StorageTextureAccess::WriteOnly,
            format: OUTPUT_FORMAT,
            view_dimension: wgpu::TextureViewDimension::D2,
        },
        count: None,
    });
    entries.push(storage_entry(8, false));
    entries.push(storage_entry(9, true));
    entries.push(storage_entry(10, false));
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("raygate kernel bindings"),
        entries: &entries,
    })
}

/// Everything the kernel binds.
pub(super) struct Bindings<'a> {
    pub(super) scene: &'a GpuScene,
    pub(super) frame: &'a wgpu::Buffer,
    pub(super) stats: &'a wgpu::Buffer,
    pub(super) output: &'a Output,
    pub(super) pass: &'a wgpu::Buffer,
    pub(super) accumulator: &'a Accumulator,
}

pub(super) fn make_bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    b: &Bindings,
) -> wgpu::BindGroup {
    let arrays = [
        &b.scene.tlas_nodes,
        &b.scene.blas_nodes,
        &b.scene.triangles,
        &b.scene.normals,
        &b.scene.instances,
        &b.scene.links,
    ];
    let mut entries = vec![wgpu::BindGroupEntry {
        binding: 0,
        resource: b.frame.as_entire_binding(),
    }];
    for (i, a) in arrays.iter().enumerate() {
        entries.push(wgpu::BindGroupEntry {
            binding: i as u32 + 1,
            resource: a.buffer.as_entire_binding(),
        });
    }
    entries.extend([
        wgpu::BindGroupEntry {
            binding: 7,
            resource: wgpu::BindingResource::TextureView(&b.output.view),
        },
        wgpu::BindGroupEntry {
            binding: 8,
            resource: b.stats.as_entire_binding(),
        },
        wgpu::BindGroupEntry {
            binding: 9,
            resource: b.pass.as_entire_binding(),
        },
        wgpu::BindGroupEntry {
            binding: 10,
            resource: b.accumulator.buffer.as_entire_binding(),
        },
    ]);
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("raygate kernel bindings"),
        layout,
        entries: &entries,
    })
}

/// A caught error while compiling the kernel, as [`GpuError::Shader`].
pub(super) fn shader_error(e: GpuError) -> GpuError {
    match e {
        GpuError::Wgpu { message, .. } => GpuError::Shader(message),
        other => other,
    }
}

impl Renderer {
    /// Changes the workgroup shape (the default is
    /// [`shader::WORKGROUP_SIZE`]); the pipelines are rebuilt for it.
    pub fn set_workgroup(&mut self, x: u32, y: u32) -> Result<(), GpuError> {
        let limits = self.ctx.device.limits();
        let fits = x >= 1
            && y >= 1
            && x <= limits.max_compute_workgroup_size_x
            && y <= limits.max_compute_workgroup_size_y
            && x * y <= limits.max_compute_invocations_per_workgroup;
        if !fits {
            return Err(GpuError::Wgpu {
                during: "choosing the workgroup shape",
                message: format!("{x}x{y} exceeds the device's compute workgroup limits"),
            });
        }
        self.workgroup = (x, y);
        self.pipelines.clear();
        let options = self.options;
        self.ensure_pipeline(options)
    }

    /// Makes the current pipeline cover `needed` (compiling one if no
    /// cached pipeline does).
    pub(super) fn ensure_pipeline(&mut self, needed: KernelOptions) -> Result<(), GpuError> {
        let options = self.options.union(needed);
        if !self.pipelines.contains_key(&options) {
            if !self.pipelines.is_empty() {
                log::info!(
                    "building the kernel for {options:?} (was {:?})",
                    self.options
                );
            }
            let (wx, wy) = self.workgroup;
            let mut constants = options.constants().to_vec();
            constants.extend([("WORKGROUP_X", wx as f64), ("WORKGROUP_Y", wy as f64)]);
            let device = &self.ctx.device;
            let pipeline = scoped(&self.ctx, "building the compute pipeline", || {
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some("raygate kernel"),
                    layout: Some(&self.pipeline_layout),
                    module: &self.module,
                    entry_point: Some(shader::ENTRY_POINT),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &constants,
                        zero_initialize_workgroup_memory: true,
                    },
                    cache: None,
                })
            })
            .map_err(shader_error)?;
            self.pipelines.insert(options, pipeline);
        }
        self.options = options;
        Ok(())
    }

    pub(super) fn rebind(&mut self) {
        self.bind_group = make_bind_group(
            &self.ctx.device,
            &self.bind_layout,
            &Bindings {
                scene: &self.scene,
                frame: &self.frame_buffer,
                stats: &self.stats,
                output: &self.output,
                pass: &self.pass_buffer,
                accumulator: &self.accumulator,
            },
        );
    }
}
