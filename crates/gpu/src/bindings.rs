//! The kernel's bindings: one table ([`BINDINGS`]) that the bind-group
//! layout, the bind group and the adapter check
//! ([`KERNEL_STORAGE_BUFFERS`]) are all derived from. The WGSL twins
//! (`@group(0) @binding(n) var<...> name` in wgsl/layout.wgsl and
//! wgsl/main.wgsl) are checked against it by crates/gpu/tests/shader.rs.
//!
//! This module depends on neither [`crate::context`] nor
//! [`crate::renderer`], so both can use it.

/// The storage texture's format; the kernel stores linear colour clamped to
/// 0..1, exactly the bytes the CPU tracer's `to_rgba8` produces.
pub const OUTPUT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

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

const fn binding(number: u32, name: &'static str, slot: Slot, kind: BindingKind) -> Binding {
    Binding {
        number,
        name,
        slot,
        kind,
    }
}

use BindingKind::{ReadStorage, ReadWriteStorage, WriteTexture};

/// Every binding of the kernel, in binding order.
pub const BINDINGS: [Binding; 11] = [
    binding(0, "frame", Slot::Frame, ReadStorage),
    binding(1, "nodes", Slot::Nodes, ReadStorage),
    binding(2, "light_paths", Slot::LightPaths, ReadStorage),
    binding(3, "triangles", Slot::Triangles, ReadStorage),
    binding(4, "normals", Slot::Normals, ReadStorage),
    binding(5, "instances", Slot::Instances, ReadStorage),
    binding(6, "links", Slot::Links, ReadStorage),
    binding(7, "output", Slot::Output, WriteTexture),
    binding(8, "stats", Slot::Stats, ReadWriteStorage),
    binding(9, "pass_range", Slot::PassRange, ReadStorage),
    binding(10, "accum", Slot::Accum, ReadWriteStorage),
];

const fn count_storage(bindings: &[Binding]) -> u32 {
    let mut n = 0;
    let mut i = 0;
    while i < bindings.len() {
        if !matches!(bindings[i].kind, WriteTexture) {
            n += 1;
        }
        i += 1;
    }
    n
}

/// Storage buffers the kernel binds in its one stage (every binding of
/// [`BINDINGS`] but the output texture).
pub const KERNEL_STORAGE_BUFFERS: u32 = count_storage(&BINDINGS);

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
    fn storage_count_excludes_only_the_texture() {
        assert_eq!(KERNEL_STORAGE_BUFFERS as usize, BINDINGS.len() - 1);
    }
}
