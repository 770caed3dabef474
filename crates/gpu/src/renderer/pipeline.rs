//! The kernel's bindings and its compute pipelines, one per feature set
//! and workgroup shape.

use super::output::{Accumulator, Output};
use super::readback::scoped;
use super::{GpuScene, KernelOptions, Renderer};
use crate::bindings::{BINDINGS, Slot};
use crate::error::GpuError;
use crate::shader;
use crate::texels::TexelArray;

/// The kernel's bind group layout: one entry per row of [`BINDINGS`].
pub(super) fn bind_group_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let entries: Vec<_> = BINDINGS.iter().map(|b| b.layout_entry()).collect();
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("raygate kernel bindings"),
        entries: &entries,
    })
}

/// Everything the kernel binds.
pub(super) struct Bindings<'a> {
    pub(super) scene: &'a GpuScene,
    pub(super) frame: &'a TexelArray,
    pub(super) stats: &'a wgpu::Buffer,
    pub(super) output: &'a Output,
    pub(super) pass: &'a wgpu::Buffer,
    pub(super) accumulator: &'a Accumulator,
    pub(super) visibility: &'a wgpu::TextureView,
}

impl<'a> Bindings<'a> {
    /// The resource bound at `slot`.
    fn resource(&self, slot: Slot) -> wgpu::BindingResource<'a> {
        let s = self.scene;
        let texels = |array: &'a TexelArray| wgpu::BindingResource::TextureView(array.view());
        match slot {
            Slot::Output => wgpu::BindingResource::TextureView(&self.output.view),
            Slot::Frame => texels(self.frame),
            Slot::Nodes => texels(&s.nodes),
            Slot::Triangles => texels(&s.triangles),
            Slot::Normals => texels(&s.normals),
            Slot::Instances => texels(&s.instances),
            Slot::Links => texels(&s.links),
            Slot::LightPaths => texels(&s.light_paths),
            Slot::Stats => self.stats.as_entire_binding(),
            Slot::PassRange => self.pass.as_entire_binding(),
            Slot::Accum => self.accumulator.buffer.as_entire_binding(),
            Slot::Visibility => wgpu::BindingResource::TextureView(self.visibility),
        }
    }
}

/// The bind group: one entry per row of [`BINDINGS`].
pub(super) fn make_bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    b: &Bindings,
) -> wgpu::BindGroup {
    let entries: Vec<_> = BINDINGS
        .iter()
        .map(|binding| wgpu::BindGroupEntry {
            binding: binding.number,
            resource: b.resource(binding.slot),
        })
        .collect();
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
        // The visibility buffer is bound or not: HYBRID follows `needed`.
        let options = KernelOptions {
            hybrid: needed.hybrid,
            ..self.options.union(needed)
        };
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
                frame: &self.frame_texels,
                stats: &self.stats,
                output: &self.output,
                pass: &self.pass_buffer,
                accumulator: &self.accumulator,
                visibility: self.visibility.bound(),
            },
        );
    }
}
