//! Scene arrays bound as textures ([`BindingKind::ReadTexels`]): the array's
//! bytes unchanged, 16 to a texel, [`TEXEL_ROW`] texels to a row, the last
//! row padded with zeros. The layout the CPU tracer reads is the same; only
//! the shaders' loads change (`texel` in wgsl/layout.wgsl). The kernel's
//! renderer and the raster renderers, which share layout.wgsl, both bind
//! their arrays this way.
//!
//! [`BindingKind::ReadTexels`]: crate::bindings::BindingKind::ReadTexels

use crate::bindings::{TEXEL_BYTES, TEXEL_FORMAT, TEXEL_ROW};
use crate::error::GpuError;

/// One scene array in a texture.
#[derive(Debug)]
pub struct TexelArray {
    name: &'static str,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    /// Rows allocated (at least one).
    rows: u32,
}

/// Bytes in one texture row.
const ROW_BYTES: u64 = TEXEL_ROW as u64 * TEXEL_BYTES;

/// Rows an array of `bytes` bytes takes (at least one).
fn rows_for(bytes: u64) -> u64 {
    bytes.div_ceil(ROW_BYTES).max(1)
}

/// Whether an array of `size` bytes fits a texture on a device with
/// `limits` (its rows against `max_texture_dimension_2d`).
pub fn check_texels(limits: &wgpu::Limits, array: &'static str, size: u64) -> Result<(), GpuError> {
    let max_rows = u64::from(limits.max_texture_dimension_2d);
    if rows_for(size) > max_rows {
        return Err(GpuError::SceneTooLarge {
            array,
            size,
            limit: "max_texture_dimension_2d (rows of the array's texture, 4096 texels of 16 bytes each)",
            limit_value: max_rows * ROW_BYTES,
        });
    }
    Ok(())
}

impl TexelArray {
    /// A texture of `rows` rows (checked by the caller).
    fn allocate(device: &wgpu::Device, name: &'static str, rows: u32) -> TexelArray {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some(name),
            size: wgpu::Extent3d {
                width: TEXEL_ROW,
                height: rows,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: TEXEL_FORMAT,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        TexelArray {
            name,
            texture,
            view,
            rows,
        }
    }

    /// Checks `bytes` (a multiple of 16 long) against the device limits,
    /// then uploads them.
    pub fn upload(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        name: &'static str,
        bytes: &[u8],
    ) -> Result<TexelArray, GpuError> {
        check_texels(&device.limits(), name, bytes.len() as u64)?;
        let array = TexelArray::allocate(device, name, rows_for(bytes.len() as u64) as u32);
        array.write(queue, bytes);
        Ok(array)
    }

    /// What a bind group binds.
    pub fn view(&self) -> &wgpu::TextureView {
        &self.view
    }

    /// Bytes allocated.
    pub fn capacity(&self) -> u64 {
        u64::from(self.rows) * ROW_BYTES
    }

    /// Writes `bytes` from the start: whole rows, then the part of the
    /// last row they reach (a multiple of 16 bytes, as every array is).
    fn write(&self, queue: &wgpu::Queue, bytes: &[u8]) {
        debug_assert_eq!(bytes.len() as u64 % TEXEL_BYTES, 0);
        let full_rows = bytes.len() as u64 / ROW_BYTES;
        let rest = (bytes.len() as u64 - full_rows * ROW_BYTES) / TEXEL_BYTES;
        let write = |row: u64, data: &[u8], width: u32, height: u32| {
            queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &self.texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d {
                        x: 0,
                        y: row as u32,
                        z: 0,
                    },
                    aspect: wgpu::TextureAspect::All,
                },
                data,
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(ROW_BYTES as u32),
                    rows_per_image: Some(height),
                },
                wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
            );
        };
        let split = (full_rows * ROW_BYTES) as usize;
        if full_rows > 0 {
            write(0, &bytes[..split], TEXEL_ROW, full_rows as u32);
        }
        if rest > 0 {
            write(full_rows, &bytes[split..], rest as u32, 1);
        }
    }

    /// Rewrites the array's first `bytes.len()` bytes, growing it (a new
    /// texture, by half again) only when they do not fit; the rest stays.
    /// Returns whether the texture was replaced.
    pub fn rewrite(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        bytes: &[u8],
    ) -> Result<bool, GpuError> {
        let size = bytes.len() as u64;
        let limits = device.limits();
        check_texels(&limits, self.name, size)?;
        if size <= self.capacity() {
            self.write(queue, bytes);
            return Ok(false);
        }
        let needed = rows_for(size);
        let rows = (needed + needed / 2)
            .min(u64::from(limits.max_texture_dimension_2d))
            .max(needed);
        *self = TexelArray::allocate(device, self.name, rows as u32);
        self.write(queue, bytes);
        Ok(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_round_up_and_never_vanish() {
        assert_eq!(rows_for(0), 1);
        assert_eq!(rows_for(16), 1);
        assert_eq!(rows_for(ROW_BYTES), 1);
        assert_eq!(rows_for(ROW_BYTES + 16), 2);
    }

    #[test]
    fn arrays_past_the_texture_height_are_refused_before_allocation() {
        let limits = wgpu::Limits {
            max_texture_dimension_2d: 4096,
            ..wgpu::Limits::default()
        };
        assert!(check_texels(&limits, "nodes", 4096 * ROW_BYTES).is_ok());
        let err = check_texels(&limits, "nodes", 4096 * ROW_BYTES + 16).unwrap_err();
        assert!(err.to_string().contains("nodes array"), "{err}");
    }
}
