//! Bytes to flattened acceleration data, no rendering: the input is a level,
//! optionally followed by a NUL byte and a model file (OBJ, or PLY when it
//! starts with `ply`) the level may place as `fuzzmodel`. The level is
//! parsed, both BVH levels built and flattened, re-origined at the start
//! camera as `play` and `render` do, and every index in the flat arrays
//! must land inside its array, every leaf box hold its triangles and the
//! two levels fit the kernel's stack.

#![no_main]

use accel::{BuildQuality, SceneAccel};
use libfuzzer_sys::fuzz_target;
use raygate_fuzz::{check_flat, check_level, model_source};

fuzz_target!(|data: &[u8]| {
    let (level_bytes, model) = match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], Some(&data[i + 1..])),
        None => (data, None),
    };
    let Ok(level) = scene::Level::parse_bytes(level_bytes, "fuzz.txt", &mut model_source(model))
    else {
        return;
    };
    check_level(&level);
    let mut accel = SceneAccel::build(&level, BuildQuality::default());
    check_flat(&accel);
    accel.set_origin(level.start_camera().eye);
    check_flat(&accel);
});
