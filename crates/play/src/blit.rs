//! The present pass: a fullscreen triangle copies the traced (or
//! rasterised) texture onto the surface, texel for texel at the same size,
//! upscaled bilinearly when fewer pixels were traced (play's `--scale` and
//! dynamic resolution), onto a non-sRGB surface where there is one, else
//! the shader decodes so the displayed bytes still equal the PNG's.

use gpu::wgpu;

/// The blit shader, the window's own (`blit.wgsl` beside this file).
const BLIT_WGSL: &str = include_str!("blit.wgsl");

/// A surface format whose stored bytes are the shader's output: non-sRGB
/// where offered (second value false), else an sRGB one the blit decodes
/// for (true).
pub fn pick_format(formats: &[wgpu::TextureFormat]) -> Option<(wgpu::TextureFormat, bool)> {
    let preferred = [
        wgpu::TextureFormat::Bgra8Unorm,
        wgpu::TextureFormat::Rgba8Unorm,
    ];
    if let Some(f) = preferred.iter().find(|f| formats.contains(f)) {
        return Some((*f, false));
    }
    if let Some(f) = formats.iter().find(|f| !f.is_srgb()) {
        return Some((*f, false));
    }
    formats.first().map(|f| (*f, true))
}

/// Which renderer made an output texture, with that renderer's count of
/// the output textures it has made: the blit rebinds only when it changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Generation {
    Kernel(u64),
    Cpu(u64),
    Raster(u64),
}

/// The texture the blit shows: a tracer's output or a raster renderer's.
pub struct Source<'a> {
    pub view: &'a wgpu::TextureView,
    pub generation: Generation,
    /// The texture's size, pixels.
    pub size: (u32, u32),
}

impl<'a> Source<'a> {
    pub fn kernel(renderer: &'a gpu::Renderer) -> Source<'a> {
        Source {
            view: renderer.output_view(),
            generation: Generation::Kernel(renderer.output_generation()),
            size: renderer.size(),
        }
    }

    pub fn raster(view: &'a wgpu::TextureView, generation: u64, size: (u32, u32)) -> Source<'a> {
        Source {
            view,
            generation: Generation::Raster(generation),
            size,
        }
    }
}

/// The blit pipeline and its binding of the renderer's output texture.
pub struct Blit {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    group: wgpu::BindGroup,
    /// The output texture `group` binds.
    generation: Generation,
    /// Texture size over target size (one `rgba32float` texel, two used):
    /// a texture, not a uniform, because Mesa's CPU drivers inline a small
    /// uniform into the shader and compile and keep a new variant for every
    /// value (dynamic resolution moves this one).
    ratio: wgpu::Texture,
    ratio_now: [f32; 2],
}

impl Blit {
    pub fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        srgb_target: bool,
        source: Source,
    ) -> Blit {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("blit"),
            source: wgpu::ShaderSource::Wgsl(BLIT_WGSL.into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("blit"),
            entries: &[
                gpu::plain::fragment_texture(0),
                gpu::plain::fragment_texture(1),
            ],
        });
        let ratio = gpu::plain::texture_2d(
            device,
            "blit ratio",
            (1, 1),
            wgpu::TextureFormat::Rgba32Float,
            wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            1,
        );
        let pipeline = pipeline(device, &module, &layout, format, srgb_target);
        let group = bind_group(device, &layout, source.view, &ratio);
        Blit {
            pipeline,
            layout,
            group,
            generation: source.generation,
            ratio,
            // Written before the first frame by `refresh`.
            ratio_now: [0.0, 0.0],
        }
    }

    /// Rebinds the output texture when the renderer has replaced it (a
    /// resize, a switch of renderer, or `force` for a new renderer) and
    /// writes the texture/target size ratio when it changed.
    pub fn refresh(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        source: Source,
        target: (u32, u32),
        force: bool,
    ) {
        if force || source.generation != self.generation {
            self.group = bind_group(device, &self.layout, source.view, &self.ratio);
            self.generation = source.generation;
        }
        let (w, h) = source.size;
        let ratio = [
            w as f32 / target.0.max(1) as f32,
            h as f32 / target.1.max(1) as f32,
        ];
        if ratio != self.ratio_now {
            let padded = [ratio[0], ratio[1], 0.0, 0.0];
            queue.write_texture(
                self.ratio.as_image_copy(),
                bytemuck::cast_slice(&padded),
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(16),
                    rows_per_image: Some(1),
                },
                wgpu::Extent3d {
                    width: 1,
                    height: 1,
                    depth_or_array_layers: 1,
                },
            );
            self.ratio_now = ratio;
        }
    }

    /// Records the copy of the output texture onto `target`.
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, target: &wgpu::TextureView) {
        let clear = wgpu::LoadOp::Clear(wgpu::Color::BLACK);
        let mut pass = gpu::plain::colour_pass(encoder, "blit", target, clear, None);
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        pass.draw(0..3, 0..1);
    }
}

fn pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::BindGroupLayout,
    format: wgpu::TextureFormat,
    srgb_target: bool,
) -> wgpu::RenderPipeline {
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("blit"),
        bind_group_layouts: &[Some(layout)],
        immediate_size: 0,
    });
    let constants = [("SRGB_TARGET", if srgb_target { 1.0 } else { 0.0 })];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("blit"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs"),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: &constants,
                ..Default::default()
            },
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

fn bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    view: &wgpu::TextureView,
    ratio: &wgpu::Texture,
) -> wgpu::BindGroup {
    let ratio = ratio.create_view(&Default::default());
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("blit"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(view),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(&ratio),
            },
        ],
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn blit_shader_validates() {
        gpu::shader::validate_source(super::BLIT_WGSL).unwrap_or_else(|e| panic!("{e}"));
    }
}
