//! Writing a world back as a level file (`levels/README.md`) that loads to
//! the same world: every number is written so that it parses back to the
//! same bits, and everything a default would fill in is written out.

use std::fmt::Write as _;
use std::path::Path;

use scene::{Level, LinkMapping, unity};

use crate::{World, WorldError};

impl World {
    /// The level as it is now, with its camera, as level file text.
    pub fn to_level_text(&self) -> String {
        level_text(&self.level)
    }

    /// Writes [`World::to_level_text`] to `path` atomically
    /// ([`scene::files::write_atomic`]): on any failure an existing file
    /// is kept. A camera the loader would refuse (a non-finite point, a
    /// target on the eye) is refused before anything is written. Models
    /// are found beside a level file, so save it where the level's
    /// `models/` folder is.
    pub fn save(&self, path: &Path) -> Result<(), WorldError> {
        let error = |message: String| WorldError::Write {
            path: path.display().to_string(),
            message,
        };
        if let Some(c) = &self.level.camera {
            let ok = scene::camera::look_ok(c.eye, c.target)
                && scene::camera::fov_ok(c.fov_deg)
                && scene::camera::up_ok(c.eye, c.target, c.up);
            if !ok {
                return Err(error(format!(
                    "the camera (eye {}, target {}): expected {}",
                    c.eye,
                    c.target,
                    scene::camera::TARGET_RULE
                )));
            }
        }
        scene::files::write_bytes_atomic(path, self.to_level_text().as_bytes())
            .map_err(|e| error(e.to_string()))
    }
}

/// `level` as level file text. Links name instances by index. A portal in
/// no link is written as `portal=false`: the loader would pair it with
/// the next unlinked one, and unlinked it traces as a plain surface anyway.
pub fn level_text(level: &Level) -> String {
    let mut out = String::new();
    out.push_str("# Scene file written by raygate\n");
    out.push_str(&format!("# Scene Name: {}\n", level.name));
    for line in key_lines(level).into_iter().chain(instance_lines(level)) {
        out.push_str(&line);
        out.push('\n');
    }
    out
}

/// The level's `% Key: value` lines, in the order the loader documents.
fn key_lines(level: &Level) -> Vec<String> {
    let mut lines = vec![
        format!("% ModelCount: {}", level.instances.len()),
        format!("% Ambient: {}", f32_text(level.ambient)),
    ];
    let fog = level.fog.colour.to_array().map(f32_text).join(" ");
    lines.push(format!("% Fog: {fog} {}", f32_text(level.fog.per_hop)));
    let terminal = level.terminal.to_array().map(f32_text).join(" ");
    lines.push(format!("% Terminal: {terminal}"));
    let shadows = if level.shadows { "on" } else { "off" };
    lines.push(format!("% Shadows: {shadows}"));
    lines.push(format!("% LightHops: {}", level.light_hops));
    lines.push(format!("% Bounces: {}", level.bounces));
    lines.push(format!(
        "% PortalRim: {}",
        scene::level::portal_rim_text(level.portal_rim)
    ));
    for light in &level.lights {
        let colour = light.colour.to_array().map(f32_text).join(" ");
        lines.push(format!(
            "% Light: {} {colour} {}",
            point_text(light.position),
            f32_text(light.radius)
        ));
    }
    if let Some(camera) = &level.camera {
        let up = if camera.up == glam::DVec3::Y {
            String::new()
        } else {
            format!(" {}", point_text(camera.up))
        };
        lines.push(format!(
            "% Camera: {} {} {}{up}",
            point_text(camera.eye),
            point_text(camera.target),
            camera.fov_deg
        ));
    }
    if let Some([w, h]) = level.portal_size {
        lines.push(format!("% PortalSize: {w} {h}"));
    }
    for link in &level.links {
        lines.push(format!(
            "% Link: {} {} {}",
            link.a,
            link.b,
            mapping_text(&link.mapping)
        ));
    }
    lines
}

/// One line per instance: model, placement and attributes.
fn instance_lines(level: &Level) -> impl Iterator<Item = String> + '_ {
    let linked = |i: usize| level.links.iter().any(|l| l.a == i || l.b == i);
    level
        .instances
        .iter()
        .enumerate()
        .map(move |(i, instance)| {
            let p = &instance.placement;
            let numbers = [p.position, p.rotation_deg, p.scale]
                .iter()
                .flatten()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(" ");
            let mut text = format!("{} {numbers}", level.mesh_names[instance.mesh]);
            let albedo = instance.albedo.to_array().map(f32_text).join(",");
            // `write!` to a String cannot fail.
            let _ = write!(
                text,
                " albedo={albedo} portal={} tint={}",
                instance.is_portal && linked(i),
                f32_text(instance.tint)
            );
            if instance.mirror > 0.0 {
                let _ = write!(text, " mirror={}", f32_text(instance.mirror));
            }
            if let Some(name) = &instance.name {
                let _ = write!(text, " name={name}");
            }
            text
        })
}

/// An engine point in level coordinates.
fn point_text(p: glam::DVec3) -> String {
    unity::point(p.to_array())
        .to_array()
        .map(|v| v.to_string())
        .join(" ")
}

fn mapping_text(mapping: &LinkMapping) -> String {
    match mapping {
        LinkMapping::Doorway => "doorway".into(),
        LinkMapping::Window => "window".into(),
        LinkMapping::Euler(deg) => deg.map(|v| v.to_string()).join(","),
    }
}

/// The shortest text of `v` that reads back to `v` both as an f32 and as
/// an f64 rounded to f32 (the loader reads some values each way), else
/// the exact f64 value.
fn f32_text(v: f32) -> String {
    let short = v.to_string();
    match short.parse::<f64>() {
        Ok(d) if d as f32 == v => short,
        _ => f64::from(v).to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::f32_text;

    #[test]
    fn f32_text_reads_back_both_ways() {
        for v in [
            0.8f32,
            0.1,
            1.0 / 3.0,
            0.0,
            1.0,
            f32::MIN_POSITIVE,
            0.123_456_79,
        ] {
            let t = f32_text(v);
            assert_eq!(t.parse::<f32>().unwrap(), v, "{t}");
            assert_eq!(t.parse::<f64>().unwrap() as f32, v, "{t}");
        }
    }
}
