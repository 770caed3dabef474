//! GPU timestamps around a raster frame: one before its first pass and
//! one after its resolve, so its GPU time covers the frame's passes as the
//! kernel's timestamps cover its dispatches (not the readback). Written
//! by empty passes on the output, which need only the adapter's
//! `TIMESTAMP_QUERY`.

use std::time::Duration;

use gpu::readback::DeviceLoss;

use crate::RasterError;

pub(crate) struct FrameTimer {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    period_ns: f64,
}

impl FrameTimer {
    /// `None` where the device has no timestamp queries.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Option<FrameTimer> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: 16,
                usage,
                mapped_at_creation: false,
            })
        };
        use wgpu::BufferUsages as U;
        Some(FrameTimer {
            set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("raster frame timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            }),
            resolve: buffer("raster timestamps", U::QUERY_RESOLVE | U::COPY_SRC),
            readback: buffer("raster timestamps readback", U::MAP_READ | U::COPY_DST),
            period_ns: f64::from(queue.get_timestamp_period()),
        })
    }

    /// An empty pass on `view` that writes timestamp `index` (0 before the
    /// frame, 1 after it).
    pub fn mark(&self, encoder: &mut wgpu::CommandEncoder, view: &wgpu::TextureView, index: u32) {
        let writes = wgpu::RenderPassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: Some(index),
            end_of_pass_write_index: None,
        };
        let load = wgpu::LoadOp::Load;
        gpu::plain::colour_pass(encoder, "raster timestamp", view, load, Some(writes));
    }

    /// Timestamp writes for a pass that brackets a whole frame on its own
    /// (the hybrid's one raster pass): no empty passes needed.
    pub fn pass_writes(&self) -> wgpu::RenderPassTimestampWrites<'_> {
        wgpu::RenderPassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: Some(0),
            end_of_pass_write_index: Some(1),
        }
    }

    /// Copies the two timestamps where [`FrameTimer::read_ms`] reads them.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.set, 0..2, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, 16);
    }

    /// The frame's GPU time, ms, once `submission` is done; `None` where
    /// the two timestamps are not in order (some drivers wrap them).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn read_ms(
        &self,
        (device, loss): (&wgpu::Device, &DeviceLoss),
        submission: wgpu::SubmissionIndex,
        timeout: Duration,
    ) -> Result<Option<f64>, RasterError> {
        let ticks = gpu::readback::map_read(
            device,
            loss,
            (&self.readback, Some(submission)),
            timeout,
            |b| [0, 8].map(|at| u64::from_le_bytes(b[at..at + 8].try_into().expect("8 bytes"))),
        )?;
        Ok((ticks[1] > ticks[0]).then(|| (ticks[1] - ticks[0]) as f64 * self.period_ns / 1e6))
    }
}
