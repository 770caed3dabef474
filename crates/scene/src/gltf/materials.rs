//! Materials: `baseColorFactor` is the albedo. A base-colour texture is
//! refused with a warning (raygate shades one colour per instance), never
//! dropped silently. A primitive without a material takes the text
//! format's default albedo.

use super::error::GltfError;
use super::json::At;

/// The `albedo=` attribute for `material`, if it sets one.
pub(super) fn albedo(
    root: &At,
    material: Option<usize>,
    file: &str,
) -> Result<Option<String>, GltfError> {
    let Some(index) = material else {
        return Ok(None);
    };
    let material = root.need("materials")?.index(index)?;
    let Some(pbr) = material.get("pbrMetallicRoughness")? else {
        return Ok(Some("albedo=1,1,1".into()));
    };
    if pbr.get("baseColorTexture")?.is_some() {
        log::warn!(
            "{file}: {}: base-colour texture refused: raygate shades one colour per instance, so baseColorFactor alone is the albedo",
            material.path
        );
    }
    let [r, g, b] = match pbr.get("baseColorFactor")? {
        Some(f) => {
            let [r, g, b, _alpha] = f.numbers::<4>()?;
            [r, g, b]
        }
        None => [1.0; 3],
    };
    Ok(Some(format!("albedo={r},{g},{b}")))
}
