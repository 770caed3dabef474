//! The kernel's bindings: one table ([`BINDINGS`]) that the bind-group
//! layout, the bind group and the adapter check
//! ([`KERNEL_STORAGE_BUFFERS`], [`KERNEL_SAMPLED_TEXTURES`]) are all
//! derived from. The WGSL twins
//! (`@group(0) @binding(n) var<...> name` in wgsl/layout.wgsl and
//! wgsl/main.wgsl) are checked against it by crates/gpu/tests/shader.rs.
//!
//! This module depends on neither [`crate::context`] nor
//! [`crate::renderer`], so both can use it.

/// The storage texture's format; the kernel stores linear colour clamped to
/// 0..1, exactly the bytes the CPU tracer's `to_rgba8` produces.
pub const OUTPUT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// Bytes per texel of a [`BindingKind::ReadTexels`] array (`rgba32uint`).
pub const TEXEL_BYTES: u64 = 16;

/// Texels per row of a [`BindingKind::ReadTexels`] array: element `i`'s
/// texels start at texel `i · size / 16`, row `t / TEXEL_ROW`, column
/// `t % TEXEL_ROW` (`const TEXEL_ROW` in wgsl/layout.wgsl is its twin). A
/// power of two, so that the kernel's division is a shift; every WebGPU
/// device takes textures this wide.
pub const TEXEL_ROW: u32 = 4096;

/// The hybrid renderer's visibility buffer: per pixel the instance and the
/// triangle (in the flat arrays) of the nearest rasterised surface, or
/// `accel::layout::NO_INSTANCE` twice where nothing was drawn.
pub const VISIBILITY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg32Uint;

/// A [`VISIBILITY_FORMAT`] instance id meaning "trace this pixel's first
/// hit": drawn where a mesh too dense to rasterise cheaply stands in as
/// its box (`TRACE_FIRST_HIT` in wgsl/layout.wgsl).
pub const TRACE_FIRST_HIT: u32 = 0xffff_fffe;

/// The format of a [`BindingKind::ReadTexels`] array.
pub const TEXEL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;

/// What a binding holds (each is one resource the renderer owns).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Slot {
    Frame,
    /// Both BVH levels in one array.
    Nodes,
    /// The frame's light paths (`accel::LightPaths`), after a count.
    LightPaths,
    Triangles,
    Normals,
    Instances,
    Links,
    Output,
    Stats,
    PassRange,
    Accum,
    /// The hybrid renderer's visibility buffer ([`VISIBILITY_FORMAT`]).
    Visibility,
}

/// How the kernel accesses a binding.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BindingKind {
    /// `var<storage, read>`.
    ReadStorage,
    /// `var<storage, read_write>`.
    ReadWriteStorage,
    /// `texture_storage_2d<OUTPUT_FORMAT, write>`.
    WriteTexture,
    /// `texture_2d<u32>`: an array's bytes as [`TEXEL_FORMAT`] texels,
    /// [`TEXEL_ROW`] to a row, read with `textureLoad`. The hot arrays are
    /// bound this way: lavapipe fetches texels with gathers where it loops
    /// over the lanes for every storage-buffer load (BENCHMARKS.md 13).
    /// The hybrid's visibility buffer ([`VISIBILITY_FORMAT`]) is bound
    /// the same way.
    ReadTexels,
}

/// One binding of group 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Binding {
    pub number: u32,
    /// The WGSL variable's name.
    pub name: &'static str,
    pub slot: Slot,
    pub kind: BindingKind,
}

/// The binding that holds `slot`.
pub fn binding_of(slot: Slot) -> &'static Binding {
    BINDINGS
        .iter()
        .find(|b| b.slot == slot)
        .expect("every slot has a binding")
}

const fn binding(number: u32, name: &'static str, slot: Slot, kind: BindingKind) -> Binding {
    Binding {
        number,
        name,
        slot,
        kind,
    }
}

use BindingKind::{ReadStorage, ReadTexels, ReadWriteStorage, WriteTexture};

/// Every binding of the kernel, in binding order.
pub const BINDINGS: [Binding; 12] = [
    binding(0, "frame_texels", Slot::Frame, ReadTexels),
    binding(1, "nodes", Slot::Nodes, ReadTexels),
    binding(2, "light_paths", Slot::LightPaths, ReadTexels),
    binding(3, "triangles", Slot::Triangles, ReadTexels),
    binding(4, "normals", Slot::Normals, ReadTexels),
    binding(5, "instances", Slot::Instances, ReadTexels),
    binding(6, "links", Slot::Links, ReadTexels),
    binding(7, "output", Slot::Output, WriteTexture),
    binding(8, "stats", Slot::Stats, ReadWriteStorage),
    binding(9, "pass_range", Slot::PassRange, ReadStorage),
    binding(10, "accum", Slot::Accum, ReadWriteStorage),
    binding(11, "visibility", Slot::Visibility, ReadTexels),
];

const fn count_kind(bindings: &[Binding], storage: bool) -> u32 {
    let mut n = 0;
    let mut i = 0;
    while i < bindings.len() {
        let is_storage = matches!(bindings[i].kind, ReadStorage | ReadWriteStorage);
        if is_storage == storage && !matches!(bindings[i].kind, WriteTexture) {
            n += 1;
        }
        i += 1;
    }
    n
}

/// Storage buffers the kernel binds in its one stage.
pub const KERNEL_STORAGE_BUFFERS: u32 = count_kind(&BINDINGS, true);

/// Sampled textures (the [`BindingKind::ReadTexels`] arrays) the kernel
/// binds in its one stage.
pub const KERNEL_SAMPLED_TEXTURES: u32 = count_kind(&BINDINGS, false);

impl Binding {
    /// This binding's entry of the bind-group layout.
    pub fn layout_entry(&self) -> wgpu::BindGroupLayoutEntry {
        let buffer = |read_only| wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        };
        wgpu::BindGroupLayoutEntry {
            binding: self.number,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: match self.kind {
                ReadStorage => buffer(true),
                ReadWriteStorage => buffer(false),
                WriteTexture => wgpu::BindingType::StorageTexture {
                    access: wgpu::StorageTextureAccess::WriteOnly,
                    format: OUTPUT_FORMAT,
                    view_dimension: wgpu::TextureViewDimension::D2,
                },
                ReadTexels => wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Uint,
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
            },
            count: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_ascend_and_slots_are_unique() {
        for (i, b) in BINDINGS.iter().enumerate() {
            assert!(i == 0 || BINDINGS[i - 1].number < b.number, "{b:?}");
            assert!(
                BINDINGS[..i]
                    .iter()
                    .all(|o| o.slot != b.slot && o.name != b.name),
                "{b:?} repeated"
            );
        }
    }

    #[test]
    fn counts_split_the_table() {
        assert_eq!(
            KERNEL_SAMPLED_TEXTURES, 8,
            "the frame, every scene array and the visibility buffer"
        );
        assert_eq!(
            (KERNEL_STORAGE_BUFFERS + KERNEL_SAMPLED_TEXTURES) as usize,
            BINDINGS.len() - 1,
            "every binding but the output texture"
        );
    }

    #[test]
    fn texel_rows_divide_by_shifting() {
        assert!(TEXEL_ROW.is_power_of_two());
        assert_eq!(TEXEL_FORMAT.block_copy_size(None), Some(TEXEL_BYTES as u32));
    }
}
