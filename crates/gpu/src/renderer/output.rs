//! The storage texture the kernel writes, its readback buffer, the poison
//! it holds before a frame, and the running sums of a frame's samples.

use super::OUTPUT_FORMAT;

/// What the output texture holds before each frame: magenta with zero
/// alpha. The kernel always writes alpha 1, so a pixel still equal to this
/// after a frame was never written.
pub const POISON: wgpu::Color = wgpu::Color {
    r: 1.0,
    g: 0.0,
    b: 1.0,
    a: 0.0,
};
/// [`POISON`] as the bytes a readback returns.
pub const POISON_RGBA: [u8; 4] = [255, 0, 255, 0];

/// The storage texture the kernel writes and what reads it back.
#[derive(Debug)]
pub(super) struct Output {
    pub(super) texture: wgpu::Texture,
    pub(super) view: wgpu::TextureView,
    pub(super) width: u32,
    pub(super) height: u32,
    pub(super) padded_row: u32,
    pub(super) readback: wgpu::Buffer,
}

impl Output {
    pub(super) fn new(device: &wgpu::Device, width: u32, height: u32) -> Output {
        let texture = crate::plain::texture_2d(
            device,
            "raygate output",
            (width, height),
            OUTPUT_FORMAT,
            wgpu::TextureUsages::STORAGE_BINDING
                | wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            1,
        );
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let padded_row = (width * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("raygate output readback"),
            size: padded_row as u64 * height as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Output {
            texture,
            view,
            width,
            height,
            padded_row,
            readback,
        }
    }
}

/// Bytes of one pixel's running sum (`vec4<f32>`).
pub(super) const ACCUM_BYTES_PER_PIXEL: u64 = 16;

/// The running per-pixel sums of a frame whose samples span several
/// passes. One sample per pixel never reads or writes it, so it stays a
/// placeholder until a frame needs more.
#[derive(Debug)]
pub(super) struct Accumulator {
    pub(super) buffer: wgpu::Buffer,
    /// Pixels it holds.
    pub(super) pixels: u64,
}

impl Accumulator {
    pub(super) fn new(device: &wgpu::Device, pixels: u64) -> Accumulator {
        Accumulator {
            buffer: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("raygate sample accumulator"),
                size: pixels.max(1) * ACCUM_BYTES_PER_PIXEL,
                usage: wgpu::BufferUsages::STORAGE,
                mapped_at_creation: false,
            }),
            pixels,
        }
    }
}

/// Bytes of the accumulator a `width`×`height` frame needs, or why the
/// device cannot hold it.
pub(super) fn check_accumulator(
    limits: &wgpu::Limits,
    width: u32,
    height: u32,
) -> Result<u64, crate::GpuError> {
    let bytes = u64::from(width) * u64::from(height) * ACCUM_BYTES_PER_PIXEL;
    let limit = limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size);
    if bytes > limit {
        return Err(crate::GpuError::AccumulatorTooLarge {
            width,
            height,
            bytes,
            limit,
        });
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    /// The running sums of a full-HD window fit one storage binding of
    /// WebGPU's default limits, so a browser refines its frames.
    #[test]
    fn a_full_hd_accumulator_fits_webgpus_default_binding() {
        let defaults = wgpu::Limits::default();
        assert!(super::check_accumulator(&defaults, 1920, 1080).is_ok());
        assert!(super::check_accumulator(&defaults, 8192, 8192).is_err());
    }
}
