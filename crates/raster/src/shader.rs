//! The raster shader source: the kernel's layout, traversal types and
//! shading (`gpu::shader::KERNEL_FILES`, the same text the kernel is built
//! from) followed by `raster.wgsl`.

/// The kernel files the raster shader needs, in order.
const KERNEL_PARTS: [&str; 4] = [
    "layout.wgsl",
    "intersect.wgsl",
    "traverse.wgsl",
    "shade.wgsl",
];

pub const RASTER_WGSL: &str = include_str!("raster.wgsl");

pub fn source() -> String {
    let mut out = String::new();
    for part in KERNEL_PARTS {
        let (name, text) = gpu::shader::KERNEL_FILES
            .iter()
            .find(|(name, _)| *name == part)
            .expect("the kernel has every file the raster shader names");
        out.push_str(&format!("// ---- wgsl/{name} ----\n{text}\n"));
    }
    out.push_str("// ---- crates/raster/src/raster.wgsl ----\n");
    out.push_str(RASTER_WGSL);
    out
}
