//! `raygate convert`: every shipped level converted to `.glb` renders
//! identically to its text version on the CPU tracer, and converted back
//! to text renders identically again; a glTF level speaks glTF's
//! coordinates in `ray` and `walk`, a text level Unity's; bad input is
//! refused with exit code 1 and nothing written.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use accel::{BuildQuality, SceneAccel};
use image::RgbaImage;
use scene::{Level, LevelFrame};
use serde_json::{Value, json};
use trace::diff::{PARITY_THRESHOLD, diff};
use world::Camera;

fn raygate(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_raygate"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("raygate runs")
}

fn ok(args: &[&str]) -> Output {
    let out = raygate(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("raygate-convert-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The level's start view on the CPU tracer at 160×90.
fn render(path: &Path) -> RgbaImage {
    let level = Level::load(path).unwrap_or_else(|e| panic!("{e}"));
    let camera = Camera::from_spec(&level.start_camera());
    let accel = SceneAccel::build(&level, BuildQuality::default());
    common::render(
        &mut common::cpu,
        &level,
        &accel,
        &camera,
        &common::settings(160, 90),
    )
}

fn shipped() -> Vec<PathBuf> {
    let mut levels: Vec<PathBuf> = std::fs::read_dir(common::repo().join("levels"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "txt"))
        .collect();
    levels.sort();
    levels
}

#[test]
fn shipped_levels_render_identically_as_glb_and_back_as_text() {
    let dir = scratch("shipped");
    for text in shipped() {
        let stem = text.file_stem().unwrap().to_string_lossy().into_owned();
        let glb = dir.join(format!("{stem}.glb"));
        let back = dir.join(format!("{stem}.txt"));
        ok(&[
            "convert",
            text.to_str().unwrap(),
            "-o",
            glb.to_str().unwrap(),
        ]);
        ok(&[
            "convert",
            glb.to_str().unwrap(),
            "-o",
            back.to_str().unwrap(),
        ]);
        assert_eq!(Level::load(&glb).unwrap().frame, LevelFrame::Gltf);
        let original = render(&text);
        for other in [&glb, &back] {
            let d = diff(&original, &render(other), PARITY_THRESHOLD);
            assert_eq!(d.differing, 0, "{}: {d:?}", other.display());
        }
    }
    // The meshes the text needed were written once each, as OBJ.
    assert!(dir.join("models/cube.obj").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_blender_level_converts_to_text_and_gltf_and_renders_identically() {
    let dir = scratch("blender");
    let glb = common::repo().join("levels/blender-gallery.glb");
    let (text, gltf) = (dir.join("gallery.txt"), dir.join("gallery.gltf"));
    ok(&[
        "convert",
        glb.to_str().unwrap(),
        "-o",
        text.to_str().unwrap(),
    ]);
    ok(&[
        "convert",
        glb.to_str().unwrap(),
        "-o",
        gltf.to_str().unwrap(),
    ]);
    // Blender's ".001" suffix is a valid model name.
    assert!(dir.join("models/planeforward.001.obj").is_file());
    let original = render(&glb);
    for other in [&text, &gltf] {
        let d = diff(&original, &render(other), PARITY_THRESHOLD);
        assert_eq!(d.differing, 0, "{}: {d:?}", other.display());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn what_a_gltf_level_asks_for_and_raygate_refuses_is_a_warning() {
    let dir = scratch("warn");
    let gltf = dir.join("scene0.gltf");
    ok(&["convert", "levels/scene0.txt", "-o", gltf.to_str().unwrap()]);
    let mut doc: Value = serde_json::from_slice(&std::fs::read(&gltf).unwrap()).unwrap();
    let points = json!({ "attributes": { "POSITION": 0 }, "mode": 0 });
    doc["meshes"][0]["primitives"]
        .as_array_mut()
        .unwrap()
        .push(points);
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = json!({ "index": 0 });
    doc["extensions"]["KHR_lights_punctual"]["lights"][0]["type"] = json!("spot");
    doc["nodes"][0]["extras"] = json!({ "glow": 1 });
    std::fs::write(&gltf, serde_json::to_vec(&doc).unwrap()).unwrap();
    let png = dir.join("out.png");
    let out = ok(&[
        "render",
        gltf.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
        "--cpu",
        "--width",
        "32",
        "--height",
        "18",
    ]);
    let log = String::from_utf8_lossy(&out.stderr);
    for needle in [
        "has 1 point or line primitive(s): skipped",
        "materials[0]: base-colour texture refused",
        "lights[0]: spot light refused",
        "unknown extras key \"glow\"",
    ] {
        assert!(
            log.contains(&format!("warning: {}", gltf.display())) && log.contains(needle),
            "{needle}:\n{log}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

fn ray_json(level: &str, eye: [f64; 3], dir: [f64; 3]) -> Value {
    let v = |p: [f64; 3]| format!("{},{},{}", p[0], p[1], p[2]);
    let out = ok(&[
        "ray",
        level,
        &format!("--eye={}", v(eye)),
        &format!("--dir={}", v(dir)),
    ]);
    serde_json::from_slice(&out.stdout).unwrap()
}

fn points(json: &Value) -> Vec<[f64; 3]> {
    json["segments"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|s| s["point"].as_array())
        .map(|p| [0, 1, 2].map(|i| p[i].as_f64().unwrap()))
        .collect()
}

#[test]
fn ray_and_walk_speak_the_levels_own_frame() {
    let dir = scratch("frame");
    let glb = dir.join("scene0.glb");
    ok(&["convert", "levels/scene0.txt", "-o", glb.to_str().unwrap()]);
    let flip = |p: [f64; 3]| [p[0], p[1], -p[2]];
    // Into the portal sphere and out of its partner: same path, each in
    // its own coordinates.
    let (eye, d) = ([-5.0, 0.0, 5.0], [-2.27, 0.0, 3.49]);
    let text = ray_json("levels/scene0.txt", eye, d);
    let gltf = ray_json(glb.to_str().unwrap(), flip(eye), flip(d));
    let (a, b) = (points(&text), points(&gltf));
    assert!(a.len() >= 2, "{text}");
    assert_eq!(a.len(), b.len(), "{text} vs {gltf}");
    for (p, q) in a.iter().zip(&b) {
        let q = flip(*q);
        assert!((0..3).all(|i| (p[i] - q[i]).abs() < 1e-4), "{p:?} vs {q:?}");
    }
    assert_eq!(text["end"], gltf["end"]);
    let walk = |level: &str, f: fn([f64; 3]) -> [f64; 3]| -> Value {
        let v = |p: [f64; 3]| format!("{},{},{}", p[0], p[1], p[2]);
        let args = [
            "walk".to_string(),
            level.to_string(),
            format!("--eye={}", v(f([-3.5, 0.0, 6.0]))),
            format!("--target={}", v(f([-3.5, 0.0, 9.0]))),
            format!("--move={}", v(f([0.0, 0.0, 1.0]))),
        ];
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        serde_json::from_slice(&ok(&args).stdout).unwrap()
    };
    let same = |p: [f64; 3]| p;
    let text = walk("levels/scene0.txt", same);
    let gltf = walk(glb.to_str().unwrap(), flip);
    let eye = |j: &Value| [0, 1, 2].map(|i| j["eye"][i].as_f64().unwrap());
    let (a, b) = (eye(&text), flip(eye(&gltf)));
    assert!(
        (0..3).all(|i| (a[i] - b[i]).abs() < 1e-4),
        "{text} vs {gltf}"
    );
    assert!((a[2] - 7.0).abs() < 1e-4, "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_glb_is_refused_with_exit_1_and_nothing_written() {
    let dir = scratch("bad");
    let bad = dir.join("bad.glb");
    std::fs::write(&bad, b"glTF\x02\0\0\0\xff\xff\0\0").unwrap();
    let out_png = dir.join("out.png");
    let out_txt = dir.join("out.txt");
    let render = raygate(&[
        "render",
        bad.to_str().unwrap(),
        "-o",
        out_png.to_str().unwrap(),
        "--cpu",
    ]);
    let convert = raygate(&[
        "convert",
        bad.to_str().unwrap(),
        "-o",
        out_txt.to_str().unwrap(),
    ]);
    for out in [&render, &convert] {
        assert_eq!(out.status.code(), Some(1));
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(e.contains("bad.glb: the GLB header: declares"), "{e}");
        assert!(!e.contains("panicked"), "{e}");
    }
    assert!(!out_png.exists() && !out_txt.exists());
    let wrong = raygate(&[
        "convert",
        "levels/scene0.txt",
        "-o",
        dir.join("x.obj").to_str().unwrap(),
    ]);
    assert_eq!(wrong.status.code(), Some(1));
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "only bad.glb");
    std::fs::remove_dir_all(&dir).unwrap();
}
