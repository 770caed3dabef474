//! raygate's own data in glTF `extras` (Blender's custom properties),
//! turned into the text format's words so that the text format's rules
//! check them: node extras become instance attributes (`portal=true`,
//! `tint=0.5`, `mirror=0.8`), scene extras become `% Key:` lines. A key
//! raygate does not know is a warning naming its node; a bad value is an
//! error naming the node and the key.

use serde_json::Value;

use super::error::GltfError;
use super::json::At;

/// What a node's extras say.
#[derive(Default)]
pub(super) struct NodeExtras {
    /// Instance attributes, e.g. `portal=true tint=0.5`.
    pub attributes: Vec<String>,
    /// The partner portal's node name and the mapping's text.
    pub link: Option<String>,
    pub mapping: Option<String>,
}

/// The value as the text format's word(s), parts joined by `sep`; `None`
/// for a value no key takes (objects, nested arrays, text with spaces).
fn words(value: &Value, sep: &str) -> Option<String> {
    match value {
        Value::Bool(b) => Some(b.to_string()),
        Value::Number(n) => Some(n.to_string()),
        Value::String(s) => {
            let parts: Vec<&str> = s
                .split(|c: char| c == ',' || c.is_whitespace())
                .filter(|p| !p.is_empty())
                .collect();
            (!parts.is_empty()).then(|| parts.join(sep))
        }
        Value::Array(items) => {
            let parts: Option<Vec<String>> = items
                .iter()
                .map(|v| v.as_number().map(|n| n.to_string()))
                .collect();
            parts.filter(|p| !p.is_empty()).map(|p| p.join(sep))
        }
        _ => None,
    }
}

fn bad(at: &At, expected: &str) -> GltfError {
    at.err(format!("expected {expected}"))
}

/// `who` names the node in warnings, e.g. `node 3 "Door"`.
pub(super) fn node(node: &At, who: &str, file: &str) -> Result<NodeExtras, GltfError> {
    let mut out = NodeExtras::default();
    let Some(extras) = node.get("extras")? else {
        return Ok(out);
    };
    let Some(map) = extras.value.as_object() else {
        return Ok(out);
    };
    for key in map.keys() {
        let Some(at) = extras.get(key)? else { continue };
        match key.as_str() {
            "portal" => {
                let on = match at.value {
                    Value::Bool(b) => *b,
                    Value::Number(n) if n.as_f64() == Some(1.0) => true,
                    Value::Number(n) if n.as_f64() == Some(0.0) => false,
                    Value::String(s) if s == "true" || s == "false" => s == "true",
                    _ => return Err(bad(&at, "true, false, 1 or 0")),
                };
                out.attributes.push(format!("portal={on}"));
            }
            "tint" | "mirror" => {
                let text = at.value.as_number().ok_or_else(|| bad(&at, "a number"))?;
                out.attributes.push(format!("{key}={text}"));
            }
            "link" => out.link = Some(at.string()?.to_string()),
            "mapping" => {
                let text = words(at.value, ",")
                    .ok_or_else(|| bad(&at, "doorway, window or rx,ry,rz (degrees)"))?;
                out.mapping = Some(text);
            }
            _ => log::warn!(
                "{file}: {who}: unknown extras key {}: ignored (raygate reads portal, link, mapping, tint, mirror)",
                crate::limits::quote(key)
            ),
        }
    }
    if out.mapping.is_some() && out.link.is_none() {
        return Err(extras.err("mapping without link: expected a link naming the partner portal"));
    }
    Ok(out)
}

/// The text format's `% Key:` for each scene extras key.
const SCENE_KEYS: [(&str, &str); 8] = [
    ("ambient", "Ambient"),
    ("fog", "Fog"),
    ("terminal", "Terminal"),
    ("shadows", "Shadows"),
    ("light_hops", "LightHops"),
    ("bounces", "Bounces"),
    ("portal_size", "PortalSize"),
    ("portal_rim", "PortalRim"),
];

/// The scene's extras as `% Key: value` lines, each with its JSON path.
pub(super) fn scene(scene: &At, file: &str) -> Result<Vec<(String, String)>, GltfError> {
    let mut out = Vec::new();
    let Some(extras) = scene.get("extras")? else {
        return Ok(out);
    };
    let Some(map) = extras.value.as_object() else {
        return Ok(out);
    };
    for key in map.keys() {
        let Some(at) = extras.get(key)? else { continue };
        let Some(&(_, text_key)) = SCENE_KEYS.iter().find(|(k, _)| k == key) else {
            log::warn!(
                "{file}: {}: unknown extras key {}: ignored (raygate reads {})",
                scene.path,
                crate::limits::quote(key),
                SCENE_KEYS.map(|(k, _)| k).join(", ")
            );
            continue;
        };
        let value = match at.value {
            Value::Bool(b) if matches!(text_key, "Shadows" | "PortalRim") => {
                if *b { "on" } else { "off" }.to_string()
            }
            // `r,g,b r,g,b`: its commas and its one space are the key's own.
            Value::String(s) if text_key == "PortalRim" => {
                s.split_whitespace().collect::<Vec<_>>().join(" ")
            }
            Value::Number(n) if text_key == "Shadows" && n.as_f64() == Some(1.0) => "on".into(),
            Value::Number(n) if text_key == "Shadows" && n.as_f64() == Some(0.0) => "off".into(),
            v => words(v, " ").ok_or_else(|| bad(&at, "a number, numbers, or text"))?,
        };
        out.push((format!("% {text_key}: {value}"), at.path.clone()));
    }
    Ok(out)
}
