//! What depends on the image size: the high-range colour target, depth,
//! the 8-bit output and its readback buffer, and the render-texture slots.

use crate::pipelines::{COLOUR_FORMAT, DEPTH_FORMAT, DEPTH_STENCIL_FORMAT, OUTPUT_FORMAT};
use crate::plan::View;
use crate::{Method, RasterOptions};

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
    /// The multisampled attachments (resolved into `colour` and the slots).
    pub msaa: Option<Msaa>,
    /// Render-texture slots: `pool[level - 1][slot]`.
    pub pool: Vec<Vec<Target>>,
}

impl Targets {
    /// A view's colour attachment into `target`, cleared to the fog colour
    /// (what a hop's view shows where it hits nothing). Under MSAA the view
    /// is drawn multisampled and resolved into `target`.
    pub fn fog_cleared<'a>(
        &'a self,
        target: &'a wgpu::TextureView,
        fog: [f32; 3],
    ) -> wgpu::RenderPassColorAttachment<'a> {
        let [r, g, b] = fog.map(f64::from);
        wgpu::RenderPassColorAttachment {
            view: self.msaa.as_ref().map_or(target, |m| &m.colour),
            depth_slice: None,
            resolve_target: self.msaa.as_ref().map(|_| target),
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a: 1.0 }),
                store: wgpu::StoreOp::Store,
            },
        }
    }

    pub fn new(
        device: &wgpu::Device,
        texture_layout: &wgpu::BindGroupLayout,
        width: u32,
        height: u32,
    ) -> Targets {
        // Sampled by a window's blit, copied for readback.
        let output = gpu::plain::texture_2d(
            device,
            "raster output",
            (width, height),
            OUTPUT_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
            1,
        );
        let padded_row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        Targets {
            width,
            height,
            colour: colour_target(device, texture_layout, width, height),
            depth: attachment(device, DEPTH_FORMAT, width, height, 1),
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
            msaa: None,
            pool: Vec::new(),
        }
    }

    /// Makes what a frame with `options` draws into on top of the shared
    /// targets: the multisampled attachments, the stencil method's
    /// depth-stencil, the render-texture slots `views` use.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        texture_layout: &wgpu::BindGroupLayout,
        options: RasterOptions,
        views: &[View],
    ) {
        let (w, h, samples) = (self.width, self.height, options.samples);
        if samples == 1 {
            self.msaa = None;
        } else if self.msaa.as_ref().is_none_or(|m| m.samples != samples) {
            self.msaa = Some(Msaa {
                samples,
                colour: attachment(device, COLOUR_FORMAT, w, h, samples),
                depth: attachment(device, DEPTH_FORMAT, w, h, samples),
                depth_stencil: None,
            });
        }
        match options.method {
            Method::Stencil => {
                let slot = match &mut self.msaa {
                    Some(m) => &mut m.depth_stencil,
                    None => &mut self.depth_stencil,
                };
                if slot.is_none() {
                    *slot = Some(attachment(device, DEPTH_STENCIL_FORMAT, w, h, samples));
                }
            }
            Method::Texture => {
                for v in views.iter().skip(1) {
                    let level = v.level as usize - 1;
                    if self.pool.len() <= level {
                        self.pool.resize_with(level + 1, Vec::new);
                    }
                    while self.pool[level].len() <= v.slot {
                        self.pool[level].push(colour_target(device, texture_layout, w, h));
                    }
                }
            }
        }
    }
}

/// Most bytes of render targets one raster frame may ask for. A level with
/// many visible portals needs a colour texture per render-texture slot,
/// each the size of the image: past this the device runs out of memory
/// (or takes minutes), so the frame is refused before anything is made.
pub const MAX_TARGET_BYTES: u64 = 1 << 30;

/// Refuses a frame of `size` drawing `views` whose render targets would
/// take more than [`MAX_TARGET_BYTES`]; the bytes they take otherwise.
pub fn check_target_bytes(
    size: (u32, u32),
    views: &[View],
    options: RasterOptions,
) -> Result<u64, crate::RasterError> {
    let bytes = target_bytes(size, views, options);
    if bytes > MAX_TARGET_BYTES {
        return Err(crate::RasterError::TargetMemory {
            width: size.0,
            height: size.1,
            views: views.len(),
            mib: bytes.div_ceil(1 << 20),
            max_mib: MAX_TARGET_BYTES >> 20,
        });
    }
    Ok(bytes)
}

/// The bytes of the render targets a frame of `size` with `views` uses:
/// colour (half floats), depth (with stencil for that method), the output,
/// and one colour texture per render-texture slot.
pub fn target_bytes(size: (u32, u32), views: &[View], options: RasterOptions) -> u64 {
    let pixels = u64::from(size.0) * u64::from(size.1);
    let (depth, slots) = match options.method {
        Method::Texture => {
            let slots: std::collections::HashSet<_> =
                views.iter().skip(1).map(|v| (v.level, v.slot)).collect();
            (4, slots.len() as u64)
        }
        Method::Stencil => (5, 0),
    };
    // Multisampled colour and depth come on top of the resolved ones.
    let msaa = if options.samples > 1 {
        u64::from(options.samples) * (8 + depth)
    } else {
        0
    };
    pixels * (8 + depth + 4 + slots * 8 + msaa)
}

pub(crate) fn colour_target(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    w: u32,
    h: u32,
) -> Target {
    let texture = gpu::plain::texture_2d(
        device,
        "raster colour",
        (w, h),
        COLOUR_FORMAT,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        1,
    );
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

/// The multisampled attachments of a frame drawn with MSAA.
pub(crate) struct Msaa {
    pub samples: u32,
    pub colour: wgpu::TextureView,
    pub depth: wgpu::TextureView,
    pub depth_stencil: Option<wgpu::TextureView>,
}

/// A render attachment that is never sampled.
fn attachment(
    device: &wgpu::Device,
    format: wgpu::TextureFormat,
    w: u32,
    h: u32,
    samples: u32,
) -> wgpu::TextureView {
    gpu::plain::texture_2d(
        device,
        "raster attachment",
        (w, h),
        format,
        wgpu::TextureUsages::RENDER_ATTACHMENT,
        samples,
    )
    .create_view(&Default::default())
}
