//! A [`Level`] as glTF 2.0, `.glb` or `.gltf` (one embedded buffer). Each
//! distinct mesh's data is written once; instances become nodes (the
//! engine frame is glTF's, so transforms go as they are); raygate's own
//! data becomes node and scene `extras` (Blender shows them as custom
//! properties); lights become `KHR_lights_punctual` point lights and the
//! level camera a perspective camera. Reading the result back gives the
//! same level.

use std::collections::HashMap;

use base64::Engine as _;
use glam::{DAffine3, DMat3, DQuat, DVec3, Vec3};
use serde_json::{Map, Value, json};

use super::export_mesh::{Binary, MeshAccessors};
use crate::{Level, LinkMapping};

/// A level that glTF cannot hold.
#[derive(Debug, thiserror::Error)]
#[error("cannot write glTF: {0}")]
pub struct ExportError(String);

/// The level as a binary glTF file.
pub fn to_glb(level: &Level) -> Result<Vec<u8>, ExportError> {
    let (mut json, bin) = document(level, None);
    let mut text =
        serde_json::to_vec(&json_take(&mut json)).map_err(|e| ExportError(e.to_string()))?;
    while !text.len().is_multiple_of(4) {
        text.push(b' ');
    }
    let mut bin = bin;
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + text.len() + 8 + bin.len();
    let total = u32::try_from(total).map_err(|_| ExportError("larger than 4 GiB".into()))?;
    let mut out = Vec::with_capacity(total as usize);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&total.to_le_bytes());
    for (chunk, kind) in [(&text, 0x4E4F_534Au32), (&bin, 0x004E_4942)] {
        out.extend_from_slice(&(chunk.len() as u32).to_le_bytes());
        out.extend_from_slice(&kind.to_le_bytes());
        out.extend_from_slice(chunk);
    }
    Ok(out)
}

/// The level as a `.gltf` file whose buffer is a base64 data URI.
pub fn to_gltf(level: &Level) -> Result<String, ExportError> {
    let (json, _) = document(level, Some(()));
    serde_json::to_string_pretty(&json).map_err(|e| ExportError(e.to_string()))
}

fn json_take(v: &mut Value) -> Value {
    std::mem::take(v)
}

/// An `f32` as the JSON number of its shortest text, so that the file
/// shows `0.1`, not `0.10000000149011612`, and reads back to the same
/// `f32`.
fn short(v: f32) -> Value {
    v.to_string()
        .parse::<f64>()
        .ok()
        .and_then(serde_json::Number::from_f64)
        .map_or(Value::Null, Value::Number)
}

fn shorts(v: Vec3) -> Value {
    Value::Array(v.to_array().map(short).to_vec())
}

/// The JSON document and its binary buffer; `embed` writes the buffer as a
/// data URI instead of a GLB chunk.
fn document(level: &Level, embed: Option<()>) -> (Value, Vec<u8>) {
    let mut bin = Binary::default();
    let data: Vec<MeshAccessors> = level.meshes.iter().map(|m| bin.mesh(m)).collect();
    let (mut nodes, meshes, materials) = instance_nodes(level, &data);
    let lights = light_nodes(level, &mut nodes);
    let mut cameras = Vec::new();
    if let Some(c) = &level.camera {
        cameras.push(json!({
            "type": "perspective",
            "perspective": { "yfov": c.fov_deg.to_radians(), "znear": 0.01 },
        }));
        let mut node = transform(camera_transform(c.eye, c.target, c.up), None);
        node.insert("name".into(), json!("Camera"));
        node.insert("camera".into(), json!(0));
        nodes.push(Value::Object(node));
    }
    let mut buffer = json!({ "byteLength": bin.bytes.len() });
    if embed.is_some() {
        let data = base64::engine::general_purpose::STANDARD.encode(&bin.bytes);
        buffer["uri"] = json!(format!("data:application/octet-stream;base64,{data}"));
    }
    let mut doc = json!({
        "asset": { "version": "2.0", "generator": "raygate" },
        "scene": 0,
        "scenes": [{ "name": level.name, "nodes": (0..nodes.len()).collect::<Vec<_>>(), "extras": scene_extras(level) }],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "accessors": bin.accessors,
        "bufferViews": bin.views,
        "buffers": [buffer],
    });
    if !cameras.is_empty() {
        doc["cameras"] = Value::Array(cameras);
    }
    if !lights.is_empty() {
        doc["extensionsUsed"] = json!(["KHR_lights_punctual"]);
        doc["extensions"] = json!({ "KHR_lights_punctual": { "lights": lights } });
    }
    (doc, bin.bytes)
}

/// One node per instance, and the glTF meshes and materials they use: one
/// glTF mesh per (mesh, albedo), since the albedo is a material, and glTF
/// meshes of one level mesh share its accessors.
fn instance_nodes(level: &Level, data: &[MeshAccessors]) -> (Vec<Value>, Vec<Value>, Vec<Value>) {
    let (mut nodes, mut meshes, mut materials) = (Vec::new(), Vec::new(), Vec::new());
    let mut mesh_of: HashMap<(usize, [u32; 3]), usize> = HashMap::new();
    let names = node_names(level);
    for (i, inst) in level.instances.iter().enumerate() {
        let key = (inst.mesh, inst.albedo.to_array().map(f32::to_bits));
        let mesh = *mesh_of.entry(key).or_insert_with(|| {
            let [r, g, b] = inst.albedo.to_array().map(short);
            materials.push(json!({
                "pbrMetallicRoughness": {
                    "baseColorFactor": [r, g, b, 1.0],
                    "metallicFactor": 0.0,
                    "roughnessFactor": 1.0,
                },
            }));
            let a = data[inst.mesh];
            meshes.push(json!({
                "name": level.mesh_names[inst.mesh],
                "primitives": [{
                    "attributes": { "POSITION": a.position, "NORMAL": a.normal },
                    "indices": a.indices,
                    "material": materials.len() - 1,
                }],
            }));
            meshes.len() - 1
        });
        let mut node = transform(inst.world_from_object, Some(&inst.placement));
        node.insert("mesh".into(), json!(mesh));
        if let Some(name) = &names[i] {
            node.insert("name".into(), json!(name));
        }
        let extras = node_extras(level, i, &names);
        if !extras.is_empty() {
            node.insert("extras".into(), Value::Object(extras));
        }
        nodes.push(Value::Object(node));
    }
    (nodes, meshes, materials)
}

/// The lights as `KHR_lights_punctual` point lights (glTF colours are at
/// most 1, so a brighter one carries the excess as intensity), each on a
/// node appended to `nodes`.
fn light_nodes(level: &Level, nodes: &mut Vec<Value>) -> Vec<Value> {
    let mut lights = Vec::new();
    for light in &level.lights {
        let m = light.colour.max_element();
        let (colour, intensity) = if m > 1.0 {
            (light.colour / m, m)
        } else {
            (light.colour, 1.0)
        };
        let mut l =
            json!({ "type": "point", "color": shorts(colour), "intensity": short(intensity) });
        if light.radius > 0.0 {
            l["extras"] = json!({ "radius": short(light.radius) });
        }
        lights.push(l);
        nodes.push(json!({
            "name": format!("Light{}", lights.len()),
            "translation": light.position.to_array(),
            "extensions": { "KHR_lights_punctual": { "light": lights.len() - 1 } },
        }));
    }
    lights
}

/// Node names: each instance's own, and a made-up unique one for each
/// unnamed portal of a link (links name their partner).
fn node_names(level: &Level) -> Vec<Option<String>> {
    let mut names: Vec<Option<String>> = level.instances.iter().map(|i| i.name.clone()).collect();
    let mut taken: std::collections::HashSet<String> = names.iter().flatten().cloned().collect();
    for link in &level.links {
        for i in [link.a, link.b] {
            if names[i].is_none() {
                let mut n = format!("{}.{i}", level.mesh_names[level.instances[i].mesh]);
                while taken.contains(&n) {
                    n.push('_');
                }
                taken.insert(n.clone());
                names[i] = Some(n);
            }
        }
    }
    names
}

fn node_extras(level: &Level, i: usize, names: &[Option<String>]) -> Map<String, Value> {
    let inst = &level.instances[i];
    let mut extras = Map::new();
    let link = level.links.iter().find(|l| l.a == i || l.b == i);
    if inst.is_portal || link.is_some() {
        extras.insert("portal".into(), json!(link.is_some()));
    }
    if let Some(l) = link.filter(|l| l.a == i) {
        extras.insert("link".into(), json!(names[l.b]));
        let mapping = match l.mapping {
            LinkMapping::Doorway => "doorway".to_string(),
            LinkMapping::Window => "window".to_string(),
            LinkMapping::Euler(d) => crate::LevelFrame::Gltf
                .from_unity_euler(d)
                .map(|v| v.to_string())
                .join(","),
        };
        extras.insert("mapping".into(), json!(mapping));
    }
    if inst.tint != 0.0 {
        extras.insert("tint".into(), short(inst.tint));
    }
    if inst.mirror > 0.0 {
        extras.insert("mirror".into(), short(inst.mirror));
    }
    extras
}

fn scene_extras(level: &Level) -> Value {
    let fog = level.fog.colour.extend(level.fog.per_hop);
    let mut extras = json!({
        "ambient": short(level.ambient),
        "fog": Value::Array(fog.to_array().map(short).to_vec()),
        "terminal": shorts(level.terminal),
        "shadows": level.shadows,
        "light_hops": level.light_hops,
        "bounces": level.bounces,
    });
    if let Some(size) = level.portal_size {
        extras["portal_size"] = json!(size);
    }
    extras
}

/// TRS from the placement where it gives the transform exactly (the usual
/// case), else the matrix itself.
fn transform(x: DAffine3, placement: Option<&crate::Placement>) -> Map<String, Value> {
    let mut node = Map::new();
    let trs = placement.filter(|p| p.world_from_object() == x).map(|p| {
        let rotation = crate::unity::rotation(p.rotation_deg);
        (DQuat::from_mat3(&rotation), DVec3::from_array(p.scale))
    });
    match trs {
        Some((q, s)) => {
            node.insert("translation".into(), json!(x.translation.to_array()));
            node.insert("rotation".into(), json!(q.normalize().to_array()));
            node.insert("scale".into(), json!(s.to_array()));
        }
        None => {
            let m = glam::DMat4::from(x).to_cols_array();
            node.insert("matrix".into(), json!(m));
        }
    }
    node
}

/// A camera node's transform: at `eye`, its −Z toward `target`, its +Y
/// the up reference made orthogonal (borrowing an axis when looking along
/// it, as the engine's camera does).
fn camera_transform(eye: DVec3, target: DVec3, up: DVec3) -> DAffine3 {
    let forward = (target - eye).normalize();
    let reference = if forward.cross(up).length_squared() < 1e-12 {
        if forward.cross(DVec3::NEG_Z).length_squared() < 1e-12 {
            DVec3::X
        } else {
            DVec3::NEG_Z
        }
    } else {
        up
    };
    let right = forward.cross(reference).normalize();
    let true_up = right.cross(forward);
    let rotation = DMat3::from_cols(right, true_up, -forward);
    DAffine3::from_mat3_translation(
        DMat3::from_quat(DQuat::from_mat3(&rotation).normalize()),
        eye,
    )
}
