//! Reading GPU results back on the host, for every renderer on a device
//! (the kernel's and the raster renderers'): map a buffer once its copy is
//! done, wait at most a timeout, check that the device is still alive, and
//! take the image rows out of their padded layout. One home for the
//! sequence and for what counts as its failure.

use std::sync::{Arc, Mutex};
#[cfg(not(target_arch = "wasm32"))]
use std::time::Duration;

use image::RgbaImage;

use crate::error::GpuError;
use crate::oneshot;

/// Watches a device for loss: its lost callback records why. A device has
/// one such callback, so every renderer on it shares one watch.
#[derive(Clone, Debug, Default)]
pub struct DeviceLoss(Arc<Mutex<Option<String>>>);

impl DeviceLoss {
    /// Installs the watch on `device` (replacing any lost callback it had).
    pub fn watch(device: &wgpu::Device) -> DeviceLoss {
        let loss = DeviceLoss::default();
        let record = loss.0.clone();
        device.set_device_lost_callback(move |reason, message| {
            if let Ok(mut l) = record.lock() {
                *l = Some(if message.is_empty() {
                    format!("{reason:?}")
                } else {
                    format!("{reason:?}: {message}")
                });
            }
        });
        loss
    }

    /// Why the device was lost, once it has been.
    pub fn reason(&self) -> Option<String> {
        self.0.lock().ok().and_then(|l| l.clone())
    }

    /// `Err(DeviceLost)` once `device` is gone. Polls first (without
    /// waiting) so that a loss the driver has reported is seen.
    pub fn check(&self, device: &wgpu::Device) -> Result<(), GpuError> {
        if self.reason().is_none() {
            let _ = device.poll(wgpu::PollType::Poll);
        }
        match self.reason() {
            Some(reason) => Err(GpuError::DeviceLost(reason)),
            None => Ok(()),
        }
    }
}

/// Maps `buffer` for reading once `submission` (every submission when
/// `None`) is done, waiting at most `timeout`, hands its bytes to `read`
/// and unmaps it. A lost device, a timeout or a failed map is an error,
/// and `read` never sees bytes from it.
#[cfg(not(target_arch = "wasm32"))]
pub fn map_read<T>(
    device: &wgpu::Device,
    loss: &DeviceLoss,
    (buffer, submission): (&wgpu::Buffer, Option<wgpu::SubmissionIndex>),
    timeout: Duration,
    read: impl FnOnce(&[u8]) -> T,
) -> Result<T, GpuError> {
    let (tx, rx) = oneshot::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |r| tx.send(r));
    let polled = device.poll(wgpu::PollType::Wait {
        submission_index: submission,
        timeout: Some(timeout),
    });
    loss.check(device)?;
    match polled {
        Ok(_) => {}
        Err(wgpu::PollError::Timeout) => {
            return Err(GpuError::Timeout {
                during: "reading results back",
                seconds: timeout.as_secs_f64(),
            });
        }
        Err(e) => return Err(GpuError::Map(e.to_string())),
    }
    let mapped = rx
        .try_take()
        .ok_or_else(|| GpuError::Map("the map callback never ran".to_string()))?;
    read_mapped(buffer, mapped, read)
}

/// [`map_read`] for the browser, where the page's event loop runs the map
/// and nothing may block: awaits the map instead of polling the device.
/// The browser's own watchdog stands in for the timeout; a device it
/// loses meanwhile is still an error.
#[cfg(target_arch = "wasm32")]
pub async fn map_read_async<T>(
    device: &wgpu::Device,
    loss: &DeviceLoss,
    buffer: &wgpu::Buffer,
    read: impl FnOnce(&[u8]) -> T,
) -> Result<T, GpuError> {
    let (tx, rx) = oneshot::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |r| tx.send(r));
    let mapped = rx.await;
    loss.check(device)?;
    read_mapped(buffer, mapped, read)
}

/// `read` of the mapped bytes of `buffer`, then unmaps it; a failed map
/// is an error.
fn read_mapped<T>(
    buffer: &wgpu::Buffer,
    mapped: Result<(), wgpu::BufferAsyncError>,
    read: impl FnOnce(&[u8]) -> T,
) -> Result<T, GpuError> {
    mapped.map_err(|e| GpuError::Map(e.to_string()))?;
    let out = {
        let view = buffer
            .get_mapped_range(..)
            .map_err(|e| GpuError::Map(e.to_string()))?;
        read(&view)
    };
    buffer.unmap();
    Ok(out)
}

/// The `width`×`height` RGBA8 image in `bytes`, whose rows are
/// `padded_row` bytes apart (a texture copy's row alignment).
pub fn unpad(width: u32, height: u32, padded_row: u32, bytes: &[u8]) -> RgbaImage {
    let row = width as usize * 4;
    let mut pixels = Vec::with_capacity(row * height as usize);
    for y in 0..height as usize {
        let start = y * padded_row as usize;
        pixels.extend_from_slice(&bytes[start..start + row]);
    }
    RgbaImage::from_raw(width, height, pixels).expect("rows cover the image")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unpad_drops_each_rows_padding() {
        // 2×2 pixels, rows padded to 12 bytes: the padding bytes are 9.
        let mut bytes = vec![9u8; 24];
        for (y, x) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            let at = y * 12 + x * 4;
            bytes[at..at + 4].copy_from_slice(&[y as u8, x as u8, 0, 255]);
        }
        let image = unpad(2, 2, 12, &bytes);
        assert_eq!(image.get_pixel(1, 1).0, [1, 1, 0, 255]);
        assert!(image.pixels().all(|p| p.0[2] == 0), "no padding byte kept");
    }
}
