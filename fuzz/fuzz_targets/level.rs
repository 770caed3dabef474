//! Level files: any bytes through `Level::parse_bytes` (UTF-8 check,
//! parser, caps, models resolved from a tiny in-memory set) either give a
//! clear error or a level whose references all resolve.

#![no_main]

use libfuzzer_sys::fuzz_target;
use raygate_fuzz::{check_level, model_source};

fuzz_target!(|data: &[u8]| {
    match scene::Level::parse_bytes(data, "fuzz.txt", &mut model_source(None)) {
        Ok(level) => {
            check_level(&level);
            // What `render` and `play` ask of every level they load.
            let _ = level.start_camera();
        }
        // The message is what a user reads: formatting it must not panic.
        Err(e) => drop(e.to_string()),
    }
});
