//! The render pipelines of both raster methods, from one shader module.

use wgpu::{CompareFunction as Cmp, StencilOperation as Op};

/// The high-range colour of every view (the tracer keeps f32 until the
/// final clamp; half floats keep the 8-bit result exact).
pub const COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// What `render` returns: the kernel's output format.
pub use gpu::OUTPUT_FORMAT;
/// Reversed float depth for the render-texture method.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The stencil method's depth-stencil: float depth needs this format's
/// optional feature (24-bit fixed depth loses reversed depth's precision).
pub const DEPTH_STENCIL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32FloatStencil8;

/// How one pipeline tests and writes depth and stencil.
#[derive(Clone, Copy)]
pub(crate) struct Depth {
    pub format: wgpu::TextureFormat,
    pub compare: Cmp,
    pub write: bool,
    /// Stencil test `Equal` against the reference, and what a pass does.
    pub stencil: Option<Op>,
}

#[derive(Clone, Copy)]
pub(crate) enum Blend {
    Replace,
    Multiply,
    Add,
    NoColour,
}

pub(crate) struct Spec {
    pub samples: u32,
    pub label: &'static str,
    pub vertex: &'static str,
    pub fragment: &'static str,
    pub depth: Option<Depth>,
    pub blend: Blend,
    pub format: wgpu::TextureFormat,
}

pub(crate) fn build(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    s: Spec,
) -> wgpu::RenderPipeline {
    let depth_stencil = s.depth.map(|d| wgpu::DepthStencilState {
        format: d.format,
        depth_write_enabled: Some(d.write),
        depth_compare: Some(d.compare),
        stencil: d
            .stencil
            .map_or_else(wgpu::StencilState::default, stencil_equal),
        bias: wgpu::DepthBiasState::default(),
    });
    let (blend, write_mask) = colour_writes(s.blend);
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(s.label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(s.vertex),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil,
        multisample: wgpu::MultisampleState {
            count: s.samples,
            ..Default::default()
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(s.fragment),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: s.format,
                blend,
                write_mask,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// The stencil test `Equal` against the reference on both faces, doing
/// `pass_op` where it passes.
fn stencil_equal(pass_op: Op) -> wgpu::StencilState {
    let face = wgpu::StencilFaceState {
        compare: Cmp::Equal,
        fail_op: Op::Keep,
        depth_fail_op: Op::Keep,
        pass_op,
    };
    wgpu::StencilState {
        front: face,
        back: face,
        read_mask: 0xff,
        write_mask: 0xff,
    }
}

/// How `blend` combines a fragment with the target, and which channels it
/// writes.
fn colour_writes(blend: Blend) -> (Option<wgpu::BlendState>, wgpu::ColorWrites) {
    match blend {
        Blend::Replace => (None, wgpu::ColorWrites::ALL),
        Blend::Multiply => (
            Some(wgpu::BlendState {
                color: wgpu::BlendComponent {
                    src_factor: wgpu::BlendFactor::Zero,
                    dst_factor: wgpu::BlendFactor::Src,
                    operation: wgpu::BlendOperation::Add,
                },
                alpha: wgpu::BlendComponent {
                    src_factor: wgpu::BlendFactor::Zero,
                    dst_factor: wgpu::BlendFactor::One,
                    operation: wgpu::BlendOperation::Add,
                },
            }),
            wgpu::ColorWrites::COLOR,
        ),
        Blend::Add => (
            Some(wgpu::BlendState {
                color: wgpu::BlendComponent {
                    src_factor: wgpu::BlendFactor::One,
                    dst_factor: wgpu::BlendFactor::One,
                    operation: wgpu::BlendOperation::Add,
                },
                alpha: wgpu::BlendComponent::REPLACE,
            }),
            wgpu::ColorWrites::COLOR,
        ),
        Blend::NoColour => (None, wgpu::ColorWrites::empty()),
    }
}

/// Both methods' pipelines at one sample count (the stencil method's only
/// where the device has its depth-stencil format).
pub struct Pipelines {
    pub samples: u32,
    pub texture: TexturePipelines,
    pub stencil: Option<StencilPipelines>,
}

/// What every pipeline of one sample count is built from.
pub(crate) struct Builder<'a> {
    pub device: &'a wgpu::Device,
    pub module: &'a wgpu::ShaderModule,
    pub layout: &'a wgpu::PipelineLayout,
    pub samples: u32,
}

impl Builder<'_> {
    fn build(&self, spec: Spec) -> wgpu::RenderPipeline {
        build(self.device, self.module, self.layout, spec)
    }

    /// A pipeline that draws the scene's meshes into the colour target.
    fn mesh(
        &self,
        label: &'static str,
        fragment: &'static str,
        depth: Depth,
        blend: Blend,
    ) -> wgpu::RenderPipeline {
        self.build(Spec {
            samples: self.samples,
            label,
            vertex: "vs_mesh",
            fragment,
            depth: Some(depth),
            blend,
            format: COLOUR_FORMAT,
        })
    }
}

impl Pipelines {
    pub fn new(b: &Builder<'_>) -> Pipelines {
        let stencil = b
            .device
            .features()
            .contains(wgpu::Features::DEPTH32FLOAT_STENCIL8);
        Pipelines {
            samples: b.samples,
            texture: TexturePipelines::new(b),
            stencil: stencil.then(|| StencilPipelines::new(b)),
        }
    }
}

/// The render-texture method's pipelines.
pub struct TexturePipelines {
    pub surface: wgpu::RenderPipeline,
    pub terminal: wgpu::RenderPipeline,
    pub portal: wgpu::RenderPipeline,
}

/// The stencil method's pipelines (see `stencil.rs` for their order).
pub struct StencilPipelines {
    pub surface: wgpu::RenderPipeline,
    pub terminal: wgpu::RenderPipeline,
    pub rim: wgpu::RenderPipeline,
    pub mark: wgpu::RenderPipeline,
    pub fog: wgpu::RenderPipeline,
    pub scale_keep: wgpu::RenderPipeline,
    pub scale_close: wgpu::RenderPipeline,
    pub add_close: wgpu::RenderPipeline,
}

impl TexturePipelines {
    pub fn new(b: &Builder<'_>) -> Self {
        let depth = Depth {
            format: DEPTH_FORMAT,
            compare: Cmp::Greater,
            write: true,
            stencil: None,
        };
        TexturePipelines {
            surface: b.mesh("texture surface", "fs_surface", depth, Blend::Replace),
            terminal: b.mesh("texture terminal", "fs_terminal", depth, Blend::Replace),
            portal: b.mesh("texture portal", "fs_portal_texture", depth, Blend::Replace),
        }
    }
}

impl StencilPipelines {
    pub fn new(b: &Builder<'_>) -> Self {
        let d = |compare, write, op| Depth {
            format: DEPTH_STENCIL_FORMAT,
            compare,
            write,
            stencil: Some(op),
        };
        let drawn = d(Cmp::Greater, true, Op::Keep);
        StencilPipelines {
            surface: b.mesh("stencil surface", "fs_surface", drawn, Blend::Replace),
            terminal: b.mesh("stencil terminal", "fs_terminal", drawn, Blend::Replace),
            rim: b.mesh("stencil rim", "fs_rim", drawn, Blend::Replace),
            mark: b.mesh(
                "stencil mark",
                "fs_mark",
                d(Cmp::Greater, false, Op::IncrementClamp),
                Blend::NoColour,
            ),
            fog: b.build(Spec {
                samples: b.samples,
                label: "stencil fog",
                vertex: "vs_screen",
                fragment: "fs_fog",
                depth: Some(d(Cmp::Always, true, Op::Keep)),
                blend: Blend::Replace,
                format: COLOUR_FORMAT,
            }),
            scale_keep: b.mesh(
                "stencil scale",
                "fs_portal_scale",
                d(Cmp::Always, true, Op::Keep),
                Blend::Multiply,
            ),
            scale_close: b.mesh(
                "stencil scale and close",
                "fs_portal_scale",
                d(Cmp::Always, true, Op::DecrementClamp),
                Blend::Multiply,
            ),
            add_close: b.mesh(
                "stencil fog and close",
                "fs_portal_add",
                d(Cmp::Always, true, Op::DecrementClamp),
                Blend::Add,
            ),
        }
    }
}

/// The 8-bit resolve of the high-range image.
pub fn resolve(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
) -> wgpu::RenderPipeline {
    build(
        device,
        module,
        layout,
        Spec {
            samples: 1,
            label: "raster resolve",
            vertex: "vs_screen",
            fragment: "fs_resolve",
            depth: None,
            blend: Blend::Replace,
            format: OUTPUT_FORMAT,
        },
    )
}
