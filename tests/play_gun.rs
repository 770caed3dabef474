//! The portal gun in `raygate play --script` under Xvfb, in
//! `levels/gun-room.txt`: a shot at the pedestal is refused with a message,
//! portal 1 goes on the left wall, portal 2 on the right wall, a thrown
//! ball lands, and one step walks through portal 2 and out of portal 1.
//! The gun's messages reach the HUD. The printed pose is on the far side; the screenshot matches
//! `raygate render --cpu` of the level the script saved (which starts at
//! that pose) within the parity tolerance (`trace::diff::PARITY_THRESHOLD` /
//! `PARITY_FRACTION`), on the kernel (`--gpu`) and the CPU tracer (`--cpu`).

#![cfg(target_os = "linux")]

#[path = "common/window.rs"]
mod window;

use std::path::Path;
use std::time::Duration;

use serde_json::Value;
use window::{Session, describe, played, run_with_limit};

const WIDTH: &str = "160";
const HEIGHT: &str = "90";

fn vec3(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("an array");
    [0, 1, 2].map(|i| a[i].as_f64().expect("a number"))
}

#[test]
fn scripted_portals_on_the_kernel_walk_through_and_match_the_saved_level() {
    scripted_portals_walk_through_and_match_the_saved_level("--gpu", 410);
}

#[test]
fn scripted_portals_on_the_cpu_tracer_walk_through_and_match_the_saved_level() {
    scripted_portals_walk_through_and_match_the_saved_level("--cpu", 420);
}

fn scripted_portals_walk_through_and_match_the_saved_level(tracer: &str, display: u32) {
    let s = Session::new(&format!("gun{tracer}"), display);
    // The level and its models side by side in the scratch folder, so the
    // saved level finds them too.
    let level = s.dir.join("gun-room.txt");
    std::fs::copy("levels/gun-room.txt", &level).unwrap();
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("levels/models");
    std::os::unix::fs::symlink(models, s.dir.join("models")).unwrap();
    let (shot, saved, reference) = (
        s.dir.join("after.png"),
        s.dir.join("saved.txt"),
        s.dir.join("reference.png"),
    );
    // The start camera is at (0, 1.5, -3) facing +z. Looking down at the
    // pedestal's 1 x 1 face: refused. Then left (-x) for portal 1, right
    // (+x) for portal 2, a ball thrown ahead and left to land, and one
    // 7-unit step along +x: 6 to portal 2, out of portal 1 at x = -6,
    // and on 1.
    let script = format!(
        "turn 0 -12.5\nplace 1\nturn 0 12.5\nturn -90 0\nplace 1\nturn 180 0\nplace 2\n\
         turn -90 0\nthrow\nwait 90\nturn 90 0\nmove 7 0 0\npose\nsave {}\nscreenshot {}\nquit\n",
        saved.display(),
        shot.display()
    );
    let script_path = s.dir.join("gun.script");
    std::fs::write(&script_path, script).unwrap();
    let args = [
        "play",
        level.to_str().unwrap(),
        "--script",
        script_path.to_str().unwrap(),
        "--width",
        WIDTH,
        "--height",
        HEIGHT,
        tracer,
    ];
    let out = run_with_limit(s.command(&args), Duration::from_secs(300), "raygate play");
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    let log = played(out);
    assert!(
        log.contains("portal 1 refused: the surface is too small"),
        "the pedestal shot was not refused:\n{log}"
    );
    // The gun's last word reached the HUD (it once stopped at the gun).
    assert!(
        log.contains("HUD message: portal 2 placed; the pair is linked"),
        "the HUD was not given the gun's message:\n{log}"
    );
    let pose: Value = serde_json::from_str(stdout.lines().last().unwrap_or(""))
        .unwrap_or_else(|e| panic!("{e}:\n{log}"));
    assert_eq!(pose["crossed"], 1, "{pose}");
    let eye = vec3(&pose["eye"]);
    let forward = vec3(&pose["forward"]);
    let far_side = [-5.0, 1.5, -3.0];
    assert!(
        (0..3).all(|i| (eye[i] - far_side[i]).abs() < 1e-2),
        "ended at {eye:?}, expected about {far_side:?}"
    );
    assert!(forward[0] > 0.999, "facing {forward:?}, expected +x");

    let saved_text = std::fs::read_to_string(&saved).unwrap();
    for needed in [
        "name=portal1",
        "name=portal2",
        "portalquad",
        "sphere",
        "% Link:",
    ] {
        assert!(
            saved_text.contains(needed),
            "{needed} not saved:\n{saved_text}"
        );
    }
    let render_args = [
        "render",
        saved.to_str().unwrap(),
        "--cpu",
        "--output",
        reference.to_str().unwrap(),
        "--width",
        WIDTH,
        "--height",
        HEIGHT,
    ];
    let render = run_with_limit(s.command(&render_args), Duration::from_secs(300), "render");
    assert!(render.status.success(), "{}", describe(&render));
    let a = image::open(&shot).expect("screenshot PNG").to_rgba8();
    let b = image::open(&reference).expect("reference PNG").to_rgba8();
    let diff = trace::diff::diff(&a, &b, trace::diff::PARITY_THRESHOLD);
    assert!(
        diff.within(trace::diff::PARITY_FRACTION),
        "{diff:?}: screenshot {} against render {}\n{log}",
        shot.display(),
        reference.display()
    );
}
