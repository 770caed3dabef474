//! The device a raster renderer draws on: the window's or the hybrid's
//! own (shared with the kernel, loss watch and all), or one opened for
//! the raster methods alone.

use crate::RasterError;

/// The device a raster renderer draws on, its queue, and the watch on its
/// loss (shared with whatever else uses the device: a device has one).
#[derive(Clone)]
pub struct RasterDevice {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub loss: gpu::readback::DeviceLoss,
}

impl RasterDevice {
    /// `ctx`'s own device (a window's, the hybrid's), with its watch.
    pub fn shared(ctx: &gpu::GpuContext) -> RasterDevice {
        RasterDevice {
            device: ctx.device.clone(),
            queue: ctx.queue.clone(),
            loss: ctx.loss().clone(),
        }
    }
}

/// A device of its own that can run both raster methods on `ctx`'s
/// adapter: the float depth-stencil feature where the adapter has it.
#[cfg(not(target_arch = "wasm32"))]
pub fn open_device(ctx: &gpu::GpuContext) -> Result<RasterDevice, RasterError> {
    let wanted = wgpu::Features::DEPTH32FLOAT_STENCIL8 | wgpu::Features::TIMESTAMP_QUERY;
    let (device, queue) = pollster::block_on(ctx.adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("raygate raster"),
        required_features: ctx.adapter.features() & wanted,
        required_limits: ctx.adapter.limits(),
        experimental_features: wgpu::ExperimentalFeatures::disabled(),
        memory_hints: wgpu::MemoryHints::Performance,
        trace: wgpu::Trace::Off,
    }))
    .map_err(|e| RasterError::Wgpu {
        during: "opening the device",
        message: e.to_string(),
    })?;
    let loss = gpu::readback::DeviceLoss::watch(&device);
    Ok(RasterDevice {
        device,
        queue,
        loss,
    })
}
