//! Hostile and careless level files: numbers that stop being finite once
//! the tracer rounds them to `f32`, huge files, lines and tokens, too many
//! triangles, and a level whose default light would sit inside its only
//! model. Each is refused with `file:line:column` and a short message, or
//! (the light) placed where it lights the scene.

use std::path::{Path, PathBuf};

use glam::{DVec3, Vec3};
use scene::level::{ModelError, ModelSource};
use scene::limits::MAX_TRIANGLES;
use scene::{Level, LevelError, Mesh};

fn models() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../levels/models")
}

fn parse(text: &str) -> Result<Level, LevelError> {
    Level::parse(text, "t.txt", &models())
}

/// Refused at `line:column` with a short message containing `needle`.
fn fails(text: &str, line: usize, column: usize, needle: &str) {
    let e = parse(text).expect_err("the level must be refused");
    let message = e.to_string();
    assert!(message.len() < 1024, "message of {} bytes", message.len());
    assert_eq!(
        (e.line(), e.column()),
        (Some(line), Some(column)),
        "{message}"
    );
    assert!(message.contains(needle), "{message}");
}

const CUBE: &str = "cube 0 0 0 0 0 0 1 1 1";

#[test]
fn light_colour_beyond_f32_is_refused() {
    // 1e39 is a finite f64 but infinity as f32: a white image before the fix.
    fails(
        &format!("% Light: 0 0 0 1e39 1 1\n{CUBE}"),
        1,
        16,
        "Light r",
    );
    fails(
        &format!("% Light: 0 0 0 1 1 1e7\n{CUBE}"),
        1,
        20,
        "at most 1e6",
    );
    let level = parse(&format!("% Light: 0 3 0 1000 0.5 1\n{CUBE}")).unwrap();
    assert_eq!(level.lights[0].colour, Vec3::new(1000.0, 0.5, 1.0));
}

#[test]
fn positions_and_scales_beyond_f32_are_refused() {
    fails("cube 1e39 0 0 0 0 0 1 1 1", 1, 6, "position x between");
    fails("cube 0 0 0 0 0 0 1 1e31 1", 1, 20, "scale y between");
    fails(
        &format!("% Light: 0 -1e35 0 1 1 1\n{CUBE}"),
        1,
        12,
        "Light y",
    );
    fails(
        &format!("% Camera: 0 0 1e39 0 0 0\n{CUBE}"),
        1,
        15,
        "Camera ez",
    );
    // The inverse of a 1e-31 scale is 1e31 and more: over the bound.
    fails("cube 0 0 0 0 0 0 1e-31 1 1", 1, 18, "invertible transform");
    // Each number is fine, the placed model is not: 1e29 scale of a model
    // reaching 1e29 puts corners at 1e58.
    let tmp = std::env::temp_dir().join(format!("raygate-hostile-far-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    std::fs::write(
        tmp.join("far.obj"),
        "v 1e29 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n",
    )
    .unwrap();
    let e = Level::parse("far 0 0 0 0 0 0 1e29 1 1", "t.txt", &tmp).unwrap_err();
    let _ = std::fs::remove_dir_all(&tmp);
    assert_eq!((e.line(), e.column()), (Some(1), Some(5)), "{e}");
    assert!(e.to_string().contains("beyond"), "{e}");
}

#[test]
fn link_between_portals_of_extreme_scales_is_refused() {
    let text = "portalsphere 0 0 0 0 0 0 1e-20 1e-20 1e-20 name=a\n\
                portalsphere 5 0 0 0 0 0 1e20 1e20 1e20 name=b\n";
    fails(text, 2, 1, "over- or underflows");
}

#[test]
fn huge_tokens_and_lines_give_short_messages() {
    // A token under the line cap is quoted, cut to a few hundred bytes.
    let token = "7".repeat(500_000) + "x";
    fails(&format!("% Fog: {token} 0 0\n{CUBE}"), 1, 8, "bytes)");
    let name = "m".repeat(500_000);
    fails(&format!("{name} 0 0 0 0 0 0 1 1 1"), 1, 1, "unknown model");
    // A 10 MB line is refused as a line.
    let token = "7".repeat(10 << 20);
    fails(
        &format!("{CUBE}\ncube {token} 0 0 0 0 0 1 1 1"),
        2,
        1,
        "longer than",
    );
}

#[test]
fn huge_level_file_is_refused_without_reading_it_whole() {
    // A sparse 2 GB file of zero bytes (valid UTF-8, no newline). Before
    // the fix it was read whole, and its one token quoted in the error.
    let dir = std::env::temp_dir().join(format!("raygate-hostile-big-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("big.txt");
    std::fs::File::create(&path)
        .unwrap()
        .set_len(2 << 30)
        .unwrap();
    let e = Level::load(&path).unwrap_err();
    let _ = std::fs::remove_dir_all(&dir);
    let message = e.to_string();
    assert!(matches!(e, LevelError::Read { .. }), "{message}");
    assert!(
        message.contains("big.txt") && message.contains("larger than"),
        "{message}"
    );
}

/// Models from memory: every name is the same mesh.
fn from_memory(mesh: Mesh) -> impl FnMut(&str) -> Result<Mesh, ModelError> {
    move |_: &str| Ok(mesh.clone())
}

#[test]
fn level_past_the_triangle_cap_is_refused_at_the_model_that_passes_it() {
    let half = Mesh {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        normals: vec![Vec3::Z; 3],
        triangles: vec![[0, 1, 2]; MAX_TRIANGLES / 2 + 1],
    };
    let mut source = from_memory(half);
    let text = "a 0 0 0 0 0 0 1 1 1\nb 0 0 0 0 0 0 1 1 1\n";
    let e = Level::parse_bytes(text.as_bytes(), "cap.txt", &mut source).unwrap_err();
    assert_eq!((e.line(), e.column()), (Some(2), Some(1)), "{e}");
    assert!(
        e.to_string()
            .contains(&format!("more than {MAX_TRIANGLES} triangles")),
        "{e}"
    );
}

#[test]
fn parse_bytes_is_pure_and_reports_unknown_models() {
    let cube = Mesh::load(&models().join("cube.obj")).unwrap();
    let mut source = |name: &str| match name {
        "box" => Ok(cube.clone()),
        _ => Err(ModelError::NotFound {
            tried: vec![format!("memory:{name}")],
        }),
    };
    let level = Level::parse_bytes(b"box 0 0 0 0 0 0 1 1 1\n", "mem.txt", &mut source).unwrap();
    assert_eq!(level.meshes.len(), 1);
    let e = Level::parse_bytes(b"ball 0 0 0 0 0 0 1 1 1\n", "mem.txt", &mut source).unwrap_err();
    assert!(e.to_string().contains("memory:ball"), "{e}");
    // Any `FnMut` resolver is a `ModelSource`.
    fn takes(_: &mut dyn ModelSource) {}
    takes(&mut source);
}

/// The cube's outward faces as (centre, outward normal), world space.
fn cube_faces(level: &Level) -> Vec<(DVec3, DVec3)> {
    let x = level.instances[0].world_from_object;
    let mesh = &level.meshes[0];
    mesh.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| x.transform_point3(mesh.positions[i as usize].as_dvec3()));
            let centre = (a + b + c) / 3.0;
            // The cube is centred on its origin, so outward is away from it.
            let origin = x.transform_point3(DVec3::ZERO);
            let n = (b - a).cross(c - a).normalize();
            let n = if n.dot(centre - origin) < 0.0 { -n } else { n };
            (centre, n)
        })
        .collect()
}

#[test]
fn default_light_and_camera_are_outside_a_closed_model() {
    // One closed cube and no % Light: before the fix every default spot lay
    // inside the cube, so it was lit by ambient only.
    let level = parse("cube 2 1 -3 0 30 0 1.5 1.5 1.5\n").unwrap();
    let light = level.lights[0].position;
    assert_eq!(level.lights[0], level.default_light());
    let (lo, hi) = level.bounds();
    let inside_box = |p: DVec3| p.cmpge(lo).all() && p.cmple(hi).all();
    assert!(
        !inside_box(light),
        "light {light} in the cube's box {lo}..{hi}"
    );
    assert!(level.clearance(light) > 0.02 * (hi - lo).length());
    // A convex model: a face is lit when the light is on its outer side.
    let lit = cube_faces(&level)
        .iter()
        .filter(|(c, n)| n.dot(light - *c) > 0.0)
        .count();
    assert!(lit >= 2, "{lit} of 12 triangles face the light");
    // The camera too is outside, looking at the cube.
    let cam = level.start_camera();
    assert!(!inside_box(cam.eye), "eye {} in the cube", cam.eye);
    let to_cube = ((lo + hi) / 2.0 - cam.eye).normalize();
    assert!((cam.target - cam.eye).normalize().dot(to_cube) > 0.9);
}

#[test]
fn default_light_of_scene0_is_unchanged() {
    // scene0's light was already in open space: the centre of its bounds
    // at the top lies on the divider's end cap, and the default moves on.
    let level = Level::load(&models().join("../scene0.txt")).unwrap();
    let p = scene::unity::point([-3.5, 1.2, 7.0]);
    assert!(
        (level.lights[0].position - p).length() < 1e-9,
        "{}",
        level.lights[0].position
    );
}
