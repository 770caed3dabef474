//! A gathered glTF document as level text, in the text format's (Unity)
//! frame, each line with the JSON path it came from, and the text parser's
//! errors moved back to those paths.

use std::collections::HashMap;

use glam::DVec3;

use super::error::GltfError;
use super::gathered::Gathered;
use crate::level::LevelErrorKind;
use crate::limits::quote;
use crate::{LevelError, unity};

/// Level text lines and where in the document each came from.
#[derive(Default)]
pub(super) struct Text {
    pub(super) text: String,
    pub(super) origins: Vec<String>,
}

impl Text {
    fn line(&mut self, line: String, origin: &str) {
        self.text.push_str(&line);
        self.text.push('\n');
        self.origins.push(origin.to_string());
    }
}

fn nums(v: DVec3) -> String {
    v.to_array().map(|x| x.to_string()).join(" ")
}

/// The level text, in the text format's (Unity) frame.
pub(super) fn write_text(g: &Gathered) -> Result<Text, GltfError> {
    let mut t = Text::default();
    let name = g
        .name
        .as_deref()
        .unwrap_or("")
        .replace(char::is_control, " ");
    if name.trim().is_empty() {
        t.line("#".into(), &g.scene_path);
    } else {
        t.line(format!("# Scene Name: {name}"), &g.scene_path);
    }
    for (line, origin) in &g.keys {
        t.line(line.clone(), origin);
    }
    for light in &g.lights {
        let p = nums(unity::to_level(light.position));
        let c = light.colour.map(|c| c.to_string()).join(" ");
        let r = light.radius.map(|r| format!(" {r}")).unwrap_or_default();
        t.line(format!("% Light: {p} {c}{r}"), &light.path);
    }
    if let Some(c) = &g.camera {
        let eye = nums(unity::to_level(c.eye));
        let target = nums(unity::to_level(c.eye + c.forward));
        let up = nums(unity::to_level(c.up));
        t.line(
            format!("% Camera: {eye} {target} {} {up}", c.fov_deg),
            &c.path,
        );
    }
    links(g, &mut t)?;
    for p in &g.placed {
        let (position, rotation, scale) = unity::decompose(p.world);
        let numbers = [position, rotation, scale]
            .iter()
            .flatten()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(" ");
        let mut line = format!("mesh{} {numbers}", p.slot);
        for attribute in p.albedo.iter().chain(&p.extras.attributes) {
            line.push(' ');
            line.push_str(attribute);
        }
        t.line(line, &p.who);
    }
    Ok(t)
}

/// `% Link:` lines from the nodes' `link` extras, naming instances by
/// index. Both portals of a pair may name each other; the first to do so
/// gives the mapping, and the other may only repeat it.
fn links(g: &Gathered, t: &mut Text) -> Result<(), GltfError> {
    let mut by_name: HashMap<&str, Vec<usize>> = HashMap::new();
    for (i, p) in g.placed.iter().enumerate() {
        if let Some(n) = &p.name {
            by_name.entry(n.as_str()).or_default().push(i);
        }
    }
    let mut pairs: HashMap<(usize, usize), Option<&str>> = HashMap::new();
    for (a, p) in g.placed.iter().enumerate() {
        let Some(partner) = &p.extras.link else {
            continue;
        };
        let at = || format!("{}.extras.link", p.who);
        let err = |message: String| GltfError::At {
            path: at(),
            message,
        };
        let b = match by_name.get(partner.as_str()).map(Vec::as_slice) {
            Some([b]) => *b,
            Some(_) => {
                return Err(err(format!(
                    "{} names several nodes: expected a unique node name",
                    quote(partner)
                )));
            }
            None => {
                return Err(err(format!(
                    "no node with a mesh is named {}: expected the partner portal's name",
                    quote(partner)
                )));
            }
        };
        let mapping = p.extras.mapping.as_deref();
        match pairs.get(&(a.min(b), a.max(b))) {
            Some(first) if mapping.is_some() && mapping != *first => {
                return Err(err(
                    "both portals give a mapping and they differ: expected it on one of them"
                        .into(),
                ));
            }
            Some(_) => continue,
            None => {
                pairs.insert((a.min(b), a.max(b)), mapping);
            }
        }
        let m = mapping.map_or_else(|| "doorway".to_string(), unity_mapping);
        t.line(format!("% Link: {a} {b} {m}"), &at());
    }
    Ok(())
}

/// A mapping's `rx,ry,rz`, given about glTF's axes, as the text format's
/// Unity angles; anything else goes to the text parser as it is (which
/// judges it).
fn unity_mapping(text: &str) -> String {
    let parts: Option<Vec<f64>> = text.split(',').map(|p| p.parse().ok()).collect();
    match parts.as_deref() {
        Some(&[x, y, z]) if [x, y, z].iter().all(|v| v.is_finite()) => {
            let u = crate::LevelFrame::Gltf.to_unity_euler([x, y, z]);
            u.map(|v| v.to_string()).join(",")
        }
        _ => text.to_string(),
    }
}

/// A text parser error moved to the JSON path its line came from.
pub(super) fn relocate(e: LevelError, origins: &[String], file: &str) -> LevelError {
    let LevelError::At { line, kind, .. } = e else {
        return e;
    };
    let at = origins
        .get(line.wrapping_sub(1))
        .cloned()
        .unwrap_or_else(|| "the document".into());
    let message = match kind {
        LevelErrorKind::Empty => "no node of the scene has a mesh: expected at least one".into(),
        kind => kind.to_string(),
    };
    LevelError::Gltf {
        file: file.to_string(),
        at,
        message,
    }
}
