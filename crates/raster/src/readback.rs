//! The 8-bit output copied into a mappable buffer and read back through
//! the shared readback, every way that can fail an error.

use std::time::Duration;

use image::RgbaImage;

use gpu::readback::DeviceLoss;

use crate::RasterError;
use crate::targets::Targets;

pub fn encode_copy(t: &Targets, encoder: &mut wgpu::CommandEncoder) {
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture: &t.output,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &t.readback,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(t.padded_row),
                rows_per_image: Some(t.height),
            },
        },
        wgpu::Extent3d {
            width: t.width,
            height: t.height,
            depth_or_array_layers: 1,
        },
    );
}

/// Waits for `submission` (which copied the output) and returns the image:
/// the readback every renderer shares (`gpu::readback`), a lost device an
/// error like a timeout or a failed map.
#[cfg(not(target_arch = "wasm32"))]
pub fn read(
    (device, loss): (&wgpu::Device, &DeviceLoss),
    t: &Targets,
    submission: wgpu::SubmissionIndex,
    timeout: Duration,
) -> Result<RgbaImage, RasterError> {
    let image = gpu::readback::map_read(
        device,
        loss,
        (&t.readback, Some(submission)),
        timeout,
        |bytes| gpu::readback::unpad(t.width, t.height, t.padded_row, bytes),
    )?;
    Ok(image)
}
