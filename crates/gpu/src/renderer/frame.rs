//! The small buffers the kernel binds for each frame and pass: the frame
//! record, the pass range and the counters.

use accel::layout::Frame;

use super::plan::PassRange;
use super::readback::STATS_BYTES;
use crate::error::GpuError;
use crate::texels::TexelArray;

/// The frame record, the pass range and the counters, as bound.
#[derive(Debug)]
pub(super) struct FrameBuffers {
    /// The frame record (`accel::layout::Frame`) as texels.
    pub(super) frame_texels: TexelArray,
    pub(super) pass_range: wgpu::Buffer,
    /// The kernel's counters (`array<atomic<u32>, 4>`).
    pub(super) stats: wgpu::Buffer,
}

impl FrameBuffers {
    pub(super) fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<FrameBuffers, GpuError> {
        let buffer = |label, size, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage,
                mapped_at_creation: false,
            })
        };
        use wgpu::BufferUsages as U;
        let frame = Frame::default();
        let frame_texels = TexelArray::upload(device, queue, "frame", bytemuck::bytes_of(&frame))?;
        let pass_range = buffer(
            "pass range",
            std::mem::size_of::<PassRange>() as u64,
            U::STORAGE | U::COPY_DST,
        );
        let stats = buffer("stats", STATS_BYTES, U::STORAGE | U::COPY_DST | U::COPY_SRC);
        Ok(FrameBuffers {
            frame_texels,
            pass_range,
            stats,
        })
    }

    /// Writes the frame record; its size never changes, so neither does
    /// the texture sized for it.
    pub(super) fn write_frame(&self, queue: &wgpu::Queue, frame: &Frame) {
        self.frame_texels
            .write_at(queue, 0, bytemuck::bytes_of(frame));
    }

    /// Writes the pass range; it lands before the next submission.
    pub(super) fn write_pass(&self, queue: &wgpu::Queue, range: &PassRange) {
        queue.write_buffer(&self.pass_range, 0, bytemuck::bytes_of(range));
    }
}
