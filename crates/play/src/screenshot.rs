//! Screenshots: the current renderer's output (the frame just presented,
//! without the HUD, which is drawn on the surface image only) saved through
//! the atomic PNG writer, at the window's size: a frame traced at a lower
//! scale is upscaled as `render --scale` upscales.

use std::path::Path;

use image::RgbaImage;

/// Saves `shown` (the last frame, at its traced size) to `path` at `size`;
/// returns the size.
pub fn save(shown: RgbaImage, path: &Path, size: (u32, u32)) -> anyhow::Result<(u32, u32)> {
    let image = crate::output::at_size(shown, size);
    crate::output::save_png(&image, path)?;
    Ok((image.width(), image.height()))
}
