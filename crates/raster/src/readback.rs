//! The 8-bit output copied into a mappable buffer and read back, every
//! way that can fail an error.

use std::time::Duration;

use image::RgbaImage;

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

/// Waits for `submission` (which copied the output) and returns the image.
pub fn read(
    device: &wgpu::Device,
    t: &Targets,
    submission: wgpu::SubmissionIndex,
    timeout: Duration,
) -> Result<RgbaImage, RasterError> {
    let (tx, rx) = std::sync::mpsc::channel();
    t.readback.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = tx.send(r);
    });
    let polled = device.poll(wgpu::PollType::Wait {
        submission_index: Some(submission),
        timeout: Some(timeout),
    });
    let failed = |message: String| RasterError::Wgpu {
        during: "reading the image back",
        message,
    };
    match polled {
        Ok(_) => {}
        Err(wgpu::PollError::Timeout) => {
            return Err(RasterError::Timeout {
                seconds: timeout.as_secs_f64(),
            });
        }
        Err(e) => return Err(failed(e.to_string())),
    }
    match rx.try_recv() {
        Ok(Ok(())) => {}
        Ok(Err(e)) => return Err(failed(e.to_string())),
        Err(_) => return Err(failed("the map callback never ran".into())),
    }
    let row = t.width as usize * 4;
    let mut pixels = Vec::with_capacity(row * t.height as usize);
    {
        let bytes = t
            .readback
            .get_mapped_range(..)
            .map_err(|e| failed(e.to_string()))?;
        for y in 0..t.height as usize {
            let at = y * t.padded_row as usize;
            pixels.extend_from_slice(&bytes[at..at + row]);
        }
    }
    t.readback.unmap();
    Ok(RgbaImage::from_raw(t.width, t.height, pixels).expect("rows cover the image"))
}
