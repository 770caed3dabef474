//! Recording a frame's work: the pass range, the frame's start (the
//! poison clear and the counters' reset), the dispatch, and the copies
//! of the counters and the image, shared by offscreen frames and the
//! window's.

use super::Renderer;
use super::fault::Fault;
use super::output::{Accumulator, POISON, check_accumulator};
use super::plan::PassRange;
use super::readback::{POISON_QUERIES, STATS_BYTES, TIMESTAMP_OFFSET, scoped};
use crate::error::GpuError;

impl Renderer {
    /// Makes the accumulator hold a `width`×`height` frame.
    pub(super) fn ensure_accumulator(&mut self, width: u32, height: u32) -> Result<(), GpuError> {
        let pixels = u64::from(width) * u64::from(height);
        if self.accumulator.pixels >= pixels {
            return Ok(());
        }
        check_accumulator(&self.ctx.device.limits(), width, height)?;
        let device = &self.ctx.device;
        self.accumulator = scoped(&self.ctx, "allocating the sample accumulator", || {
            Accumulator::new(device, pixels)
        })?;
        self.rebind();
        Ok(())
    }

    /// Writes the pass range; it lands before the next submission.
    pub(super) fn write_pass(&self, range: &PassRange) {
        self.frame.write_pass(&self.ctx.queue, range);
    }

    /// The dispatch of `range` (whose range is written), after the
    /// poison and the counter reset when it is a frame's `first` pass.
    pub(super) fn encode_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        range: &PassRange,
        first: bool,
    ) {
        if first {
            self.encode_frame_start(encoder);
        }
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("raygate kernel"),
            timestamp_writes: self.readback.timestamps.as_ref().map(|t| {
                wgpu::ComputePassTimestampWrites {
                    query_set: &t.set,
                    beginning_of_pass_write_index: Some(0),
                    end_of_pass_write_index: Some(1),
                }
            }),
        });
        self.kernel
            .dispatch(&mut pass, self.output.width, range.rows());
    }

    /// The poison clear and the counters' reset.
    pub(super) fn encode_frame_start(&self, encoder: &mut wgpu::CommandEncoder) {
        if self.poison {
            let _ = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("poison output"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &self.output.view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(POISON),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: self.readback.timestamps.as_ref().map(|t| {
                    wgpu::RenderPassTimestampWrites {
                        query_set: &t.set,
                        beginning_of_pass_write_index: Some(POISON_QUERIES.start),
                        end_of_pass_write_index: Some(POISON_QUERIES.start + 1),
                    }
                }),
                occlusion_query_set: None,
                multiview_mask: None,
            });
        }
        match self.fault {
            Fault::RayCounterStart(rays) => {
                let words = [rays as u32, 0, (rays >> 32) as u32, 0];
                self.ctx
                    .queue
                    .write_buffer(&self.frame.stats, 0, bytemuck::cast_slice(&words));
            }
            _ => encoder.clear_buffer(&self.frame.stats, 0, None),
        }
    }

    /// Copies the stats (and resolved timestamps) into `dst`.
    pub(super) fn encode_stats_copy(&self, encoder: &mut wgpu::CommandEncoder, dst: &wgpu::Buffer) {
        encoder.copy_buffer_to_buffer(&self.frame.stats, 0, dst, 0, STATS_BYTES);
        if let Some(t) = &self.readback.timestamps {
            encoder.resolve_query_set(&t.set, 0..2, &t.resolve, 0);
            encoder.copy_buffer_to_buffer(&t.resolve, 0, dst, TIMESTAMP_OFFSET, 16);
        }
    }

    pub(super) fn encode_image_copy(&self, encoder: &mut wgpu::CommandEncoder) {
        let o = &self.output;
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &o.texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &o.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(o.padded_row),
                    rows_per_image: Some(o.height),
                },
            },
            wgpu::Extent3d {
                width: o.width,
                height: o.height,
                depth_or_array_layers: 1,
            },
        );
    }
}
