//! `raygate convert IN -o OUT`: a level from one format to the other, the
//! format chosen by each file's extension (`.txt` text, `.glb`/`.gltf`
//! glTF). Both frames are mapped exactly, so the converted level renders
//! the same image from the mapped camera. A text level names its models,
//! so converting to text finds each mesh in the `models/` folder beside the
//! output, or writes it there as OBJ. Every check runs before anything is
//! written; each file is written atomically.

use std::path::{Path, PathBuf};

use anyhow::Context;
use scene::{Level, Mesh, gltf};

use crate::cli::ConvertArgs;
use play::output;

pub fn run(args: &ConvertArgs) -> anyhow::Result<()> {
    let out = &args.output;
    check_target(out)?;
    let level = Level::load(&args.input)?;
    if gltf::is_gltf(out) {
        let glb = out
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("glb"));
        let bytes = if glb {
            gltf::to_glb(&level)?
        } else {
            gltf::to_gltf(&level)?.into_bytes()
        };
        output::save_bytes(&bytes, out)?;
    } else {
        let models = out.parent().unwrap_or(Path::new("")).join("models");
        let (text, new_models) = text_level(&level, &models)?;
        if !new_models.is_empty() {
            std::fs::create_dir_all(&models)
                .with_context(|| format!("cannot create {}", models.display()))?;
        }
        for (path, mesh) in &new_models {
            output::save_bytes(scene::mesh::obj_text(mesh).as_bytes(), path)?;
        }
        output::save_bytes(text.as_bytes(), out)?;
    }
    eprintln!(
        "raygate convert: wrote {} ({} instances, {} meshes)",
        out.display(),
        level.instances.len(),
        level.meshes.len()
    );
    Ok(())
}

/// Only the formats `convert` writes, where a file can be written.
fn check_target(out: &Path) -> anyhow::Result<()> {
    let ext = out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    anyhow::ensure!(
        matches!(ext.as_deref(), Some("txt" | "glb" | "gltf")),
        "-o {}: expected a level file ending in .txt, .glb or .gltf",
        out.display()
    );
    output::check_writable(out, "-o")
}

/// The level as text, and the models it needs that `models` lacks. A mesh
/// whose name is taken there by a different model is refused.
fn text_level(level: &Level, models: &Path) -> anyhow::Result<(String, Vec<(PathBuf, Mesh)>)> {
    for (i, inst) in level.instances.iter().enumerate() {
        let x = inst.placement.world_from_object();
        let scale = 1.0
            + inst
                .world_from_object
                .to_cols_array()
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()));
        anyhow::ensure!(
            x.abs_diff_eq(inst.world_from_object, 1e-9 * scale),
            "instance {i} ({}): its transform has a shear, which the text format (position, rotation, scale) cannot hold",
            inst.name.as_deref().unwrap_or(&level.mesh_names[inst.mesh])
        );
    }
    let mut named = level.clone();
    let mut new_models = Vec::new();
    let mut used: Vec<String> = Vec::new();
    for (i, mesh) in level.meshes.iter().enumerate() {
        let mut name = model_name(&level.mesh_names[i]);
        while used.contains(&name) {
            name.push('_');
        }
        used.push(name.clone());
        match find_model(models, &name)? {
            Some(existing) if existing == *mesh => {}
            Some(_) => anyhow::bail!(
                "{}: a different model is already called {name:?}: expected the level's mesh or none (convert into another folder)",
                models.display()
            ),
            None => new_models.push((models.join(format!("{name}.obj")), mesh.clone())),
        }
        named.mesh_names[i] = name;
    }
    Ok((world::level_text(&named), new_models))
}

/// A glTF mesh name as a text-format model name (no spaces, path
/// separators, `=` or leading dot).
fn model_name(name: &str) -> String {
    let mut out: String = name
        .chars()
        .map(|c| {
            if c.is_whitespace() || matches!(c, '/' | '\\' | '=' | '#' | '%') {
                '_'
            } else {
                c
            }
        })
        .collect();
    if out.is_empty() || out.starts_with('.') {
        out.insert_str(0, "mesh");
    }
    out
}

/// The mesh `models/<name>.obj` or `.ply` holds, if either exists.
fn find_model(models: &Path, name: &str) -> anyhow::Result<Option<Mesh>> {
    for ext in ["obj", "ply"] {
        let path = models.join(format!("{name}.{ext}"));
        if path.is_file() {
            return Ok(Some(Mesh::load(&path)?));
        }
    }
    Ok(None)
}
