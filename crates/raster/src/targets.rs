//! What depends on the image size: the high-range colour target, depth,
//! the 8-bit output and its readback buffer, and the render-texture slots.

use crate::Method;
use crate::pipelines::{COLOUR_FORMAT, DEPTH_FORMAT, DEPTH_STENCIL_FORMAT, OUTPUT_FORMAT};
use crate::plan::View;

/// A colour target with its view and the bind group that samples it.
pub(crate) struct Target {
    _texture: wgpu::Texture,
    pub view: wgpu::TextureView,
    pub group: wgpu::BindGroup,
}

/// What depends on the image size.
pub(crate) struct Targets {
    pub width: u32,
    pub height: u32,
    pub colour: Target,
    pub depth: wgpu::TextureView,
    pub depth_stencil: Option<wgpu::TextureView>,
    pub output: wgpu::Texture,
    pub output_view: wgpu::TextureView,
    pub readback: wgpu::Buffer,
    pub padded_row: u32,
    /// Render-texture slots: `pool[level - 1][slot]`.
    pub pool: Vec<Vec<Target>>,
}

impl Targets {
    pub fn new(
        device: &wgpu::Device,
        texture_layout: &wgpu::BindGroupLayout,
        width: u32,
        height: u32,
    ) -> Targets {
        let output = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("raster output"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: OUTPUT_FORMAT,
            // Sampled by a window's blit, copied for readback.
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let padded_row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        Targets {
            width,
            height,
            colour: colour_target(device, texture_layout, width, height),
            depth: depth_view(device, DEPTH_FORMAT, width, height),
            depth_stencil: None,
            output_view: output.create_view(&Default::default()),
            output,
            readback: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("raster readback"),
                size: u64::from(padded_row) * u64::from(height),
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            padded_row,
            pool: Vec::new(),
        }
    }

    /// Makes what `method` draws into on top of the shared targets: the
    /// stencil method's depth-stencil, the render-texture slots `views` use.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        texture_layout: &wgpu::BindGroupLayout,
        method: Method,
        views: &[View],
    ) {
        match method {
            Method::Stencil => {
                if self.depth_stencil.is_none() {
                    self.depth_stencil = Some(depth_view(
                        device,
                        DEPTH_STENCIL_FORMAT,
                        self.width,
                        self.height,
                    ));
                }
            }
            Method::Texture => {
                for v in views.iter().skip(1) {
                    let level = v.level as usize - 1;
                    if self.pool.len() <= level {
                        self.pool.resize_with(level + 1, Vec::new);
                    }
                    while self.pool[level].len() <= v.slot {
                        self.pool[level].push(colour_target(
                            device,
                            texture_layout,
                            self.width,
                            self.height,
                        ));
                    }
                }
            }
        }
    }

    /// The bytes of the render targets a frame with `views` uses: colour
    /// (half floats), depth (with stencil for that method), the output, and
    /// one colour texture per render-texture slot.
    pub fn bytes(&self, views: &[View], method: Method) -> u64 {
        let pixels = u64::from(self.width) * u64::from(self.height);
        let (depth, slots) = match method {
            Method::Texture => {
                let slots: std::collections::HashSet<_> =
                    views.iter().skip(1).map(|v| (v.level, v.slot)).collect();
                (4, slots.len() as u64)
            }
            Method::Stencil => (5, 0),
        };
        pixels * (8 + depth + 4 + slots * 8)
    }
}

pub(crate) fn colour_target(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    w: u32,
    h: u32,
) -> Target {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("raster colour"),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: COLOUR_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("raster colour"),
        layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::TextureView(&view),
        }],
    });
    Target {
        _texture: texture,
        view,
        group,
    }
}

fn depth_view(
    device: &wgpu::Device,
    format: wgpu::TextureFormat,
    w: u32,
    h: u32,
) -> wgpu::TextureView {
    device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("raster depth"),
            size: wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
        .create_view(&Default::default())
}
