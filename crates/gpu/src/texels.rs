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
            limit: "max_texture_dimension_2d (the rows of the array's texture, TEXEL_ROW texels each)",
            limit_value: max_rows * ROW_BYTES,
        });
    }
    Ok(())
}

/// A rectangle of texels one texture write covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Block {
    row: u64,
    column: u64,
    width: u64,
    height: u64,
}

/// The writes that put `count` texels in order from texel `first` on: the
/// rest of a started row, then whole rows at once, then the start of the
/// last row.
fn blocks(first: u64, count: u64) -> impl Iterator<Item = Block> {
    let row_texels = u64::from(TEXEL_ROW);
    let (mut texel, end) = (first, first + count);
    std::iter::from_fn(move || {
        if texel == end {
            return None;
        }
        let (row, column, left) = (texel / row_texels, texel % row_texels, end - texel);
        let (width, height) = if column == 0 && left >= row_texels {
            (row_texels, left / row_texels)
        } else {
            ((row_texels - column).min(left), 1)
        };
        texel += width * height;
        Some(Block {
            row,
            column,
            width,
            height,
        })
    })
}

impl TexelArray {
    /// A texture of `rows` rows (checked by the caller).
    fn allocate(device: &wgpu::Device, name: &'static str, rows: u32) -> TexelArray {
        let texture = crate::plain::texture_2d(
            device,
            name,
            (TEXEL_ROW, rows),
            TEXEL_FORMAT,
            wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            1,
        );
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
        array.write_at(queue, 0, bytes);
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

    /// Writes `bytes` (a multiple of 16 long) from texel `first` on, in the
    /// writes [`blocks`] lays out. Panics past the capacity, which callers
    /// size beforehand.
    pub fn write_at(&self, queue: &wgpu::Queue, first: u64, bytes: &[u8]) {
        assert_eq!(
            bytes.len() as u64 % TEXEL_BYTES,
            0,
            "{}: whole texels",
            self.name
        );
        let end = first * TEXEL_BYTES + bytes.len() as u64;
        assert!(
            end <= self.capacity(),
            "{}: write past the texture",
            self.name
        );
        let mut data = bytes;
        for block in blocks(first, bytes.len() as u64 / TEXEL_BYTES) {
            let (part, rest) = data.split_at((block.width * block.height * TEXEL_BYTES) as usize);
            queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &self.texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d {
                        x: block.column as u32,
                        y: block.row as u32,
                        z: 0,
                    },
                    aspect: wgpu::TextureAspect::All,
                },
                part,
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some((block.width * TEXEL_BYTES) as u32),
                    rows_per_image: Some(block.height as u32),
                },
                wgpu::Extent3d {
                    width: block.width as u32,
                    height: block.height as u32,
                    depth_or_array_layers: 1,
                },
            );
            data = rest;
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
            self.write_at(queue, 0, bytes);
            return Ok(false);
        }
        let needed = rows_for(size);
        let rows = (needed + needed / 2)
            .min(u64::from(limits.max_texture_dimension_2d))
            .max(needed);
        *self = TexelArray::allocate(device, self.name, rows as u32);
        self.write_at(queue, 0, bytes);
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

    /// Every texel from `first` on lands exactly once, in order, and no
    /// write runs past a row's end.
    #[test]
    fn writes_cover_each_texel_once_in_rows() {
        let row = u64::from(TEXEL_ROW);
        for (first, count) in [
            (0, 0),
            (0, 1),
            (1, 7),
            (0, row),
            (0, 3 * row + 5),
            (row - 2, 2 * row + 9),
            (5, row - 5),
        ] {
            let mut next = first;
            for b in blocks(first, count) {
                assert_eq!(b.row * row + b.column, next, "{first}+{count}: {b:?}");
                assert!(
                    b.column + b.width <= row && b.width > 0 && b.height > 0,
                    "{b:?}"
                );
                assert!(
                    b.height == 1 || b.column == 0,
                    "whole rows start a row: {b:?}"
                );
                next += b.width * b.height;
            }
            assert_eq!(next, first + count, "{first}+{count}");
        }
        // A started row, its whole rows in one write, then the rest.
        let shapes: Vec<_> = blocks(row - 2, 2 * row + 9)
            .map(|b| (b.width, b.height))
            .collect();
        assert_eq!(shapes, [(2, 1), (row, 2), (7, 1)]);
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
