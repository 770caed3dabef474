//! Level files: any bytes through `Level::load` (UTF-8 check, parser,
//! model loading from a tiny fixed set) either give a clear error or a
//! level whose references all resolve.

#![no_main]

use libfuzzer_sys::fuzz_target;
use raygate_fuzz::{check_level, scratch_file};

fuzz_target!(|data: &[u8]| {
    let path = scratch_file("level.txt", data);
    match scene::Level::load(&path) {
        Ok(level) => {
            check_level(&level);
            // What `render` and `play` ask of every level they load.
            let _ = level.start_camera();
        }
        // The message is what a user reads: formatting it must not panic.
        Err(e) => drop(e.to_string()),
    }
});
