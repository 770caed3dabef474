//! The kernel: its module, its bindings and its compute pipelines, one
//! per feature set and workgroup shape, and the dispatch that runs one.

use std::collections::HashMap;

use super::buffers::GpuScene;
use super::frame::FrameBuffers;
use super::options::KernelOptions;
use super::output::{Accumulator, Output};
use super::readback::scoped;
use crate::bindings::{BINDINGS, Slot};
use crate::context::GpuContext;
use crate::error::GpuError;
use crate::shader;
use crate::texels::TexelArray;

/// The kernel's bind group layout: one entry per row of [`BINDINGS`].
fn bind_group_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let entries: Vec<_> = BINDINGS.iter().map(|b| b.layout_entry()).collect();
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("raygate kernel bindings"),
        entries: &entries,
    })
}

/// Everything the kernel binds.
pub(super) struct Bindings<'a> {
    pub(super) scene: &'a GpuScene,
    pub(super) frame: &'a FrameBuffers,
    pub(super) output: &'a Output,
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
            Slot::Frame => texels(&self.frame.frame_texels),
            Slot::Nodes => texels(&s.nodes),
            Slot::Triangles => texels(&s.triangles),
            Slot::Normals => texels(&s.normals),
            Slot::Instances => texels(&s.instances),
            Slot::Links => texels(&s.links),
            Slot::LightPaths => texels(&s.light_paths),
            Slot::Stats => self.frame.stats.as_entire_binding(),
            Slot::PassRange => self.frame.pass_range.as_entire_binding(),
            Slot::Accum => self.accumulator.buffer.as_entire_binding(),
            Slot::Visibility => wgpu::BindingResource::TextureView(self.visibility),
        }
    }
}

/// The bind group: one entry per row of [`BINDINGS`].
fn make_bind_group(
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
fn shader_error(e: GpuError) -> GpuError {
    match e {
        GpuError::Wgpu { message, .. } => GpuError::Shader(message),
        other => other,
    }
}

/// The compiled kernel, the pipelines built from it and what they bind.
pub(super) struct Kernel {
    module: wgpu::ShaderModule,
    bind_layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    /// Pipelines by the feature set they were built with; `options` is the
    /// current one. Switching back needs no recompilation.
    pipelines: HashMap<KernelOptions, wgpu::ComputePipeline>,
    options: KernelOptions,
    /// Invocations per workgroup along x and y (`WORKGROUP_X`/`_Y`).
    workgroup: (u32, u32),
    bind_group: wgpu::BindGroup,
}

impl Kernel {
    /// Compiles `source` (WGSL with the kernel's entry point, bindings and
    /// overrides).
    pub(super) fn compile(ctx: &GpuContext, source: &str) -> Result<wgpu::ShaderModule, GpuError> {
        scoped(ctx, "compiling the WGSL kernel", || {
            ctx.device
                .create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some("raygate kernel"),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                })
        })
        .map_err(shader_error)
    }

    /// The layouts and bind group for `module`, whose current feature set
    /// is `options`; no pipeline is built until [`Kernel::ensure`].
    pub(super) fn new(
        device: &wgpu::Device,
        module: wgpu::ShaderModule,
        options: KernelOptions,
        bindings: &Bindings,
    ) -> Kernel {
        let bind_layout = bind_group_layout(device);
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("raygate kernel layout"),
            bind_group_layouts: &[Some(&bind_layout)],
            immediate_size: 0,
        });
        let bind_group = make_bind_group(device, &bind_layout, bindings);
        Kernel {
            module,
            bind_layout,
            pipeline_layout,
            pipelines: HashMap::new(),
            options,
            workgroup: shader::WORKGROUP_SIZE,
            bind_group,
        }
    }

    /// The feature set of the pipeline in use.
    pub(super) fn options(&self) -> KernelOptions {
        self.options
    }

    /// How many distinct pipelines have been compiled so far.
    pub(super) fn pipelines_built(&self) -> usize {
        self.pipelines.len()
    }

    /// Invocations per workgroup along x and y.
    pub(super) fn workgroup(&self) -> (u32, u32) {
        self.workgroup
    }

    /// Changes the workgroup shape, if it fits the device, and rebuilds the
    /// current pipeline for it.
    pub(super) fn set_workgroup(
        &mut self,
        ctx: &GpuContext,
        x: u32,
        y: u32,
    ) -> Result<(), GpuError> {
        let limits = ctx.device.limits();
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
        self.ensure(ctx, self.options)
    }

    /// Makes the current pipeline cover `needed` (compiling one if no
    /// cached pipeline does).
    pub(super) fn ensure(
        &mut self,
        ctx: &GpuContext,
        needed: KernelOptions,
    ) -> Result<(), GpuError> {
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
            let pipeline = self.build(ctx, options)?;
            self.pipelines.insert(options, pipeline);
        }
        self.options = options;
        Ok(())
    }

    fn build(
        &self,
        ctx: &GpuContext,
        options: KernelOptions,
    ) -> Result<wgpu::ComputePipeline, GpuError> {
        let (wx, wy) = self.workgroup;
        let mut constants = options.constants().to_vec();
        constants.extend([("WORKGROUP_X", wx as f64), ("WORKGROUP_Y", wy as f64)]);
        scoped(ctx, "building the compute pipeline", || {
            ctx.device
                .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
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
        .map_err(shader_error)
    }

    /// Binds `bindings` anew (after one of them was recreated).
    pub(super) fn rebind(&mut self, device: &wgpu::Device, bindings: &Bindings) {
        self.bind_group = make_bind_group(device, &self.bind_layout, bindings);
    }

    /// Dispatches the current pipeline over `width` columns and `rows` rows.
    pub(super) fn dispatch(&self, pass: &mut wgpu::ComputePass, width: u32, rows: u32) {
        pass.set_pipeline(&self.pipelines[&self.options]);
        pass.set_bind_group(0, &self.bind_group, &[]);
        let (wx, wy) = self.workgroup;
        pass.dispatch_workgroups(width.div_ceil(wx), rows.div_ceil(wy), 1);
    }
}
