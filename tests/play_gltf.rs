//! `raygate play --script` on a glTF level under Xvfb: the printed pose and
//! a script's `set` speak glTF's coordinates (a text level's `(x, y, z)` is
//! the converted level's `(x, y, −z)`), and `save` to a `.glb` writes glTF.

#![cfg(target_os = "linux")]

#[path = "common/window.rs"]
mod window;

use std::time::Duration;

use glam::DVec3;
use scene::Level;
use serde_json::Value;
use window::{Session, played, run_with_limit};

#[test]
fn pose_set_and_save_speak_gltf_on_a_gltf_level() {
    let s = Session::new("play-gltf", 630);
    // scene0 looking from Unity (0, 0, 6) at its right sphere portal,
    // written as glTF: the eye is glTF (0, 0, −6), looking down −Z.
    let text = std::fs::read_to_string("levels/scene0.txt")
        .unwrap()
        .replacen(
            "% ModelCount",
            "% Camera: 0 0 6 0 0 8.49 60\n% ModelCount",
            1,
        );
    let level = Level::parse(&text, "start.txt", std::path::Path::new("levels/models")).unwrap();
    let glb = s.dir.join("start.glb");
    std::fs::write(&glb, scene::gltf::to_glb(&level).unwrap()).unwrap();
    let saved = s.dir.join("saved.glb");
    // Instance 1 is the cube; move it to glTF (1, 2, −3), a quarter turn
    // about glTF's +Y.
    let script = format!(
        "pose\nset 1 1 2 -3 0 90 0 0.5 0.5 0.5\nsave {}\nquit\n",
        saved.display()
    );
    let script_path = s.dir.join("gltf.script");
    std::fs::write(&script_path, script).unwrap();
    let args = [
        "play",
        glb.to_str().unwrap(),
        "--script",
        script_path.to_str().unwrap(),
        "--width",
        "64",
        "--height",
        "36",
    ];
    let out = run_with_limit(s.command(&args), Duration::from_secs(300), "raygate play");
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    played(out);
    let pose: Value = serde_json::from_str(text.lines().next().unwrap_or(""))
        .unwrap_or_else(|e| panic!("{e}: {text}"));
    let v = |k: &str| DVec3::from_array([0, 1, 2].map(|i| pose[k][i].as_f64().unwrap()));
    assert!(
        (v("eye") - DVec3::new(0.0, 0.0, -6.0)).length() < 1e-9,
        "{pose}"
    );
    assert!((v("forward") - DVec3::NEG_Z).length() < 1e-9, "{pose}");
    let back = Level::load(&saved).unwrap();
    let x = back.instances[1].world_from_object;
    assert!(
        (x.translation - DVec3::new(1.0, 2.0, -3.0)).length() < 1e-9,
        "{x:?}"
    );
    // glTF's quarter turn about +Y takes +X to −Z; scale 0.5 first.
    let image = x.transform_vector3(DVec3::X);
    assert!(
        (image - DVec3::new(0.0, 0.0, -0.5)).length() < 1e-9,
        "{image:?}"
    );
}
