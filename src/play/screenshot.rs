//! Screenshots: the kernel's output texture (the frame just presented,
//! without anything drawn over it) saved through the atomic PNG writer.

use std::path::Path;

use gpu::Renderer;

/// Saves the renderer's last frame to `path`; returns its size.
pub fn save(renderer: &Renderer, path: &Path) -> anyhow::Result<(u32, u32)> {
    let image = renderer.read_output()?;
    crate::output::save_png(&image, path)?;
    Ok((image.width(), image.height()))
}
