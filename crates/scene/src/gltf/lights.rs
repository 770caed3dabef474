//! `KHR_lights_punctual` lights and the scene's first camera, as the text
//! format's `% Light:` and `% Camera:` values (engine coordinates here;
//! the caller writes them in the text format's frame). A light of colour
//! `c` and intensity `i` shines `c·i`. The engine has point lights only:
//! spot and directional lights are refused with a warning, and so is a
//! light's `range` (the light is kept, shining without a limit).

use glam::{DAffine3, DVec3};

use super::error::GltfError;
use super::json::At;

pub(super) struct Light {
    pub position: DVec3,
    pub colour: [f64; 3],
    /// From the light's `extras.radius`: a spherical light's radius.
    pub radius: Option<f64>,
    pub path: String,
}

/// The point light a node carries, if any.
pub(super) fn light(
    root: &At,
    node: &At,
    world: DAffine3,
    file: &str,
) -> Result<Option<Light>, GltfError> {
    let Some(ext) = node.get("extensions")? else {
        return Ok(None);
    };
    let Some(reference) = ext.get("KHR_lights_punctual")? else {
        return Ok(None);
    };
    let index = reference.need("light")?.whole()?;
    let lights = root
        .need("extensions")?
        .need("KHR_lights_punctual")?
        .need("lights")?;
    let light = lights.index(index)?;
    let kind = light.need("type")?;
    match kind.string()? {
        "point" => {}
        other => {
            log::warn!(
                "{file}: {}: {other} light refused: raygate has point lights only",
                light.path
            );
            return Ok(None);
        }
    }
    if light.get("range")?.is_some() {
        log::warn!(
            "{file}: {}: range refused: raygate's lights reach without limit",
            light.path
        );
    }
    let colour = match light.get("color")? {
        Some(c) => c.numbers::<3>()?,
        None => [1.0; 3],
    };
    let intensity = match light.get("intensity")? {
        Some(i) => i.number()?,
        None => 1.0,
    };
    let radius = match light.get("extras")? {
        Some(extras) if extras.value.is_object() => {
            extras.get("radius")?.map(|r| r.number()).transpose()?
        }
        _ => None,
    };
    Ok(Some(Light {
        position: world.transform_point3(DVec3::ZERO),
        colour: colour.map(|c| c * intensity),
        radius,
        path: light.path.clone(),
    }))
}

pub(super) struct Camera {
    pub eye: DVec3,
    pub forward: DVec3,
    pub up: DVec3,
    pub fov_deg: f64,
    pub path: String,
}

/// The perspective camera a node carries: at the node's origin, looking
/// down its −Z with its +Y up.
pub(super) fn camera(
    root: &At,
    node: &At,
    world: DAffine3,
    file: &str,
) -> Result<Option<Camera>, GltfError> {
    let Some(reference) = node.get("camera")? else {
        return Ok(None);
    };
    let camera = root.need("cameras")?.index(reference.whole()?)?;
    let Some(perspective) = camera.get("perspective")? else {
        log::warn!("{file}: {}: not a perspective camera: refused", camera.path);
        return Ok(None);
    };
    let yfov = perspective.need("yfov")?.number()?;
    let forward = world.transform_vector3(DVec3::NEG_Z).normalize_or_zero();
    let up = world.transform_vector3(DVec3::Y).normalize_or_zero();
    Ok(Some(Camera {
        eye: world.transform_point3(DVec3::ZERO),
        forward,
        up,
        fov_deg: yfov.to_degrees(),
        path: camera.path.clone(),
    }))
}
