//! A glTF document to a [`Level`]: what the file says is gathered from the
//! JSON, written as level text (in the text format's frame) with the
//! meshes served from memory, and judged by the text parser, so every
//! rule on values, links, lights and the camera has one home. The parser's
//! errors are moved back to the JSON path or node they came from, and the
//! exact composed transforms replace the Euler placements the text
//! carried.

use std::collections::HashMap;

use super::buffers::{self, ResourceSource};
use super::error::GltfError;
use super::gathered::{Gathered, Placed};
use super::json::At;
use super::{as_text, container, extras, lights, materials, meshes, nodes};
use crate::level::{MAX_LIGHTS, ModelError, f32_safe, within_world};
use crate::limits::{
    MAX_GLTF_BYTES, MAX_GLTF_JSON_BYTES, MAX_TRIANGLES, MAX_VERTICES, MAX_WORLD, quote,
};
use crate::mesh::Mesh;
use crate::{Level, LevelError, LevelFrame};

/// Extensions a file may require: the only one raygate reads.
const SUPPORTED: [&str; 1] = ["KHR_lights_punctual"];

pub(super) fn read(
    bytes: &[u8],
    file: &str,
    files: &mut dyn ResourceSource,
) -> Result<Level, LevelError> {
    if bytes.len() as u64 > MAX_GLTF_BYTES {
        return Err(LevelError::Read {
            file: file.to_string(),
            message: format!("larger than {MAX_GLTF_BYTES} bytes: expected a glTF level"),
        });
    }
    let gathered = gather(bytes, file, files).map_err(|e| e.in_file(file))?;
    build(gathered, file)
}

fn gather(bytes: &[u8], file: &str, files: &mut dyn ResourceSource) -> Result<Gathered, GltfError> {
    let c = container::split(bytes)?;
    if c.json.len() as u64 > MAX_GLTF_JSON_BYTES {
        return Err(GltfError::At {
            path: "the JSON".into(),
            message: format!(
                "{} bytes: expected at most {MAX_GLTF_JSON_BYTES} (meshes belong in buffers)",
                c.json.len()
            ),
        });
    }
    let value: serde_json::Value = serde_json::from_slice(c.json).map_err(|e| GltfError::At {
        path: "the JSON".into(),
        message: format!("{e}: expected glTF's JSON"),
    })?;
    let root = At::root(&value);
    check_header(&root)?;
    let buffers = buffers::load(&root, c.bin, files)?;
    check_images(&root)?;
    let mut g = Gathered::default();
    let scene_index = root.whole_or("scene", 0)?;
    let scene = root.need("scenes")?.index(scene_index)?;
    g.scene_path = scene.path.clone();
    g.name = scene
        .get("name")?
        .map(|n| n.string())
        .transpose()?
        .map(str::to_string);
    g.keys = extras::scene(&scene, file)?;
    let mut cache = Cache::default();
    for p in nodes::walk(&root)? {
        g.visit(&root, &buffers, &p, file, &mut cache)?;
    }
    Ok(g)
}

/// Meshes already converted, by geometry, and albedos by glTF mesh.
#[derive(Default)]
struct Cache {
    slot_of: HashMap<String, usize>,
    slot_of_mesh: HashMap<usize, usize>,
    albedo_of: HashMap<usize, Option<String>>,
    /// Vertices and triangles of the distinct meshes so far.
    vertices: usize,
    triangles: usize,
}

impl Gathered {
    /// What one node of the scene adds: a light, the camera, an instance.
    fn visit(
        &mut self,
        root: &At,
        buffers: &[std::borrow::Cow<'_, [u8]>],
        p: &nodes::Placed,
        file: &str,
        cache: &mut Cache,
    ) -> Result<(), GltfError> {
        let node = root.need("nodes")?.index(p.node)?;
        let name = node
            .get("name")?
            .map(|n| n.string())
            .transpose()?
            .map(str::to_string);
        let who = match &name {
            Some(n) => format!("{} {}", node.path, quote(n)),
            None => node.path.clone(),
        };
        if let Some(light) = lights::light(root, &node, p.world, file)? {
            if self.lights.len() < MAX_LIGHTS {
                self.lights.push(light);
            } else {
                log::warn!(
                    "{file}: {}: refused: raygate shades at most {MAX_LIGHTS} lights",
                    light.path
                );
            }
        }
        if self.camera.is_none() {
            self.camera = lights::camera(root, &node, p.world, file)?;
        }
        let node_extras = extras::node(&node, &who, file)?;
        let Some(mesh_at) = node.get("mesh")? else {
            if !node_extras.attributes.is_empty() || node_extras.link.is_some() {
                log::warn!("{file}: {who}: raygate extras on a node without a mesh: ignored");
            }
            return Ok(());
        };
        let index = mesh_at.whole()?;
        let slot = self.slot(root, buffers, index, file, cache)?;
        let albedo = match cache.albedo_of.get(&index) {
            Some(a) => a.clone(),
            None => {
                let a = materials::albedo(root, meshes::material(root, index)?, file)?;
                cache.albedo_of.insert(index, a.clone());
                a
            }
        };
        if self.meshes[slot]
            .as_ref()
            .is_some_and(|m| m.triangles.is_empty())
        {
            log::warn!("{file}: {who}: its mesh has no triangles: skipped");
            return Ok(());
        }
        self.placed.push(Placed {
            world: p.world,
            slot,
            albedo,
            name,
            who,
            extras: node_extras,
        });
        Ok(())
    }

    /// The distinct mesh glTF mesh `index` is, converted on first use.
    fn slot(
        &mut self,
        root: &At,
        buffers: &[std::borrow::Cow<'_, [u8]>],
        index: usize,
        file: &str,
        cache: &mut Cache,
    ) -> Result<usize, GltfError> {
        if let Some(&slot) = cache.slot_of_mesh.get(&index) {
            return Ok(slot);
        }
        let key = meshes::geometry_key(root, index)?;
        let slot = match cache.slot_of.get(&key) {
            Some(&slot) => slot,
            None => {
                let mesh = meshes::convert(root, buffers, index, file)?;
                // Meshes may share accessors, so the file's size alone does
                // not bound them: the level's distinct meshes together stay
                // within the caps one mesh has.
                cache.vertices += mesh.positions.len();
                cache.triangles += mesh.triangles.len();
                if cache.vertices > MAX_VERTICES || cache.triangles > MAX_TRIANGLES {
                    return Err(root.need("meshes")?.index(index)?.err(format!(
                        "the level's meshes have more than {MAX_VERTICES} vertices or {MAX_TRIANGLES} triangles together: expected fewer"
                    )));
                }
                self.meshes.push(Some(mesh));
                self.mesh_names.push(meshes::mesh_name(root, index)?);
                cache.slot_of.insert(key, self.meshes.len() - 1);
                self.meshes.len() - 1
            }
        };
        cache.slot_of_mesh.insert(index, slot);
        Ok(slot)
    }
}

/// glTF 2 only, and no required extension raygate does not read.
fn check_header(root: &At) -> Result<(), GltfError> {
    let version = root.need("asset")?.need("version")?;
    if !version.string()?.starts_with('2') {
        return Err(version.err("expected glTF version 2.x"));
    }
    let Some(required) = root.get("extensionsRequired")? else {
        return Ok(());
    };
    let mut unknown = Vec::new();
    for e in required.items()? {
        let name = e.string()?;
        if !SUPPORTED.contains(&name) {
            unknown.push(quote(name));
        }
    }
    if unknown.is_empty() {
        return Ok(());
    }
    Err(required.err(format!(
        "requires {}: raygate supports only {}",
        unknown.join(", "),
        SUPPORTED.join(", ")
    )))
}

/// Image URIs are never read, but one that would leave the level's folder
/// is refused like a buffer's.
fn check_images(root: &At) -> Result<(), GltfError> {
    let Some(images) = root.get("images")? else {
        return Ok(());
    };
    for image in images.items()? {
        if let Some(uri) = image.get("uri")? {
            let text = uri.string()?;
            if !text.starts_with("data:") {
                buffers::local_path(text).map_err(|m| uri.err(m))?;
            }
        }
    }
    Ok(())
}

fn build(mut g: Gathered, file: &str) -> Result<Level, LevelError> {
    let text = as_text::write_text(&g).map_err(|e| e.in_file(file))?;
    let mut models = |model: &str| -> Result<Mesh, ModelError> {
        let slot: Option<usize> = model.strip_prefix("mesh").and_then(|s| s.parse().ok());
        match slot
            .and_then(|s| g.meshes.get_mut(s))
            .and_then(Option::take)
        {
            Some(mesh) => Ok(mesh),
            None => Err(ModelError::NotFound {
                tried: vec![model.to_string()],
            }),
        }
    };
    let mut level = Level::parse_bytes(text.text.as_bytes(), file, &mut models)
        .map_err(|e| as_text::relocate(e, &text.origins, file))?;
    for (instance, placed) in level.instances.iter_mut().zip(&g.placed) {
        let x = placed.world;
        if !f32_safe(x.inverse()) || !within_world(&level.meshes[instance.mesh], x) {
            return Err(LevelError::Gltf {
                file: file.to_string(),
                at: placed.who.clone(),
                message: format!("placed mesh is not invertible or reaches beyond ±{MAX_WORLD:e}"),
            });
        }
        instance.world_from_object = x;
        instance.name = placed.name.clone();
        instance.line = 0;
    }
    for name in &mut level.mesh_names {
        let slot: usize = name
            .strip_prefix("mesh")
            .and_then(|s| s.parse().ok())
            .unwrap_or(0);
        if let Some(real) = g.mesh_names.get(slot) {
            *name = real.clone();
        }
    }
    level.frame = LevelFrame::Gltf;
    Ok(level)
}
