//! Bytes to flattened acceleration data, no rendering: the input is a level,
//! optionally followed by a NUL byte and a model file (OBJ, or PLY when it
//! starts with `ply`) the level may place as `fuzzmodel`. The level is
//! loaded, both BVH levels built and flattened, re-origined at the start
//! camera as `play` and `render` do, and every index in the flat arrays
//! must land inside its array.

#![no_main]

use accel::{BuildQuality, SceneAccel};
use libfuzzer_sys::fuzz_target;
use raygate_fuzz::{check_flat, check_level, model_dir, scratch_file};

fuzz_target!(|data: &[u8]| {
    let (level_bytes, model) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], Some(&data[i + 1..])),
        None => (data, None),
    };
    let dir = model_dir();
    for ext in ["obj", "ply"] {
        let _ = std::fs::remove_file(dir.join(format!("fuzzmodel.{ext}")));
    }
    if let Some(model) = model {
        let ext = if model.starts_with(b"ply") {
            "ply"
        } else {
            "obj"
        };
        std::fs::write(dir.join(format!("fuzzmodel.{ext}")), model).expect("write the model");
    }
    let path = scratch_file("level.txt", level_bytes);
    let Ok(level) = scene::Level::load(&path) else {
        return;
    };
    check_level(&level);
    let mut accel = SceneAccel::build(&level, BuildQuality::default());
    check_flat(&accel);
    let _ = accel.flat.check_depth(64);
    accel.set_origin(level.start_camera().eye);
    check_flat(&accel);
});
