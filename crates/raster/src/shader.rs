//! The raster shader source: the kernel's layout, traversal types and
//! shading (modules of `gpu::shader::KERNEL_FILES`, the same text the
//! kernel is built from) followed by `raster.wgsl`, its entry, which binds
//! the `frame` they take from their entry as storage.

use gpu::shader::Module;

/// The kernel modules the raster shader needs, in order.
const KERNEL_PARTS: [&str; 4] = [
    "layout.wgsl",
    "intersect.wgsl",
    "traverse.wgsl",
    "shade.wgsl",
];

pub const RASTER_WGSL: &str = include_str!("raster.wgsl");

/// The modules composed, the entry last: what `source` concatenates and
/// what `gpu::shader::contract::check` holds.
pub fn modules() -> Vec<Module> {
    let mut out: Vec<Module> = KERNEL_PARTS
        .iter()
        .map(|part| {
            *gpu::shader::kernel_file(part)
                .expect("the kernel has every file the raster shader names")
        })
        .collect();
    out.push(Module {
        name: "raster.wgsl",
        text: RASTER_WGSL,
        from_entry: &[],
    });
    out
}

pub fn source() -> String {
    let mut out = String::new();
    for m in modules() {
        out.push_str(&format!("// ---- {} ----\n{}\n", m.name, m.text));
    }
    out
}
