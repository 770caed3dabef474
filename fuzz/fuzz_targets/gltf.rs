//! glTF levels: any bytes through `scene::gltf::parse_bytes` (GLB
//! container, JSON, buffers, accessors, node tree, extras judged by the
//! text parser), with no external files, either give a clear error or a
//! level whose references all resolve; such a level written back as
//! `.glb` reads back too.

#![no_main]

use libfuzzer_sys::fuzz_target;
use raygate_fuzz::check_level;
use scene::gltf::{NoFiles, parse_bytes, to_glb};

fuzz_target!(|data: &[u8]| {
    match parse_bytes(data, "fuzz.glb", &mut NoFiles) {
        Ok(level) => {
            check_level(&level);
            let _ = level.start_camera();
            let glb = to_glb(&level).expect("a loaded level exports");
            let back = parse_bytes(&glb, "back.glb", &mut NoFiles);
            let back = back.unwrap_or_else(|e| panic!("an exported level reads back: {e}"));
            assert_eq!(back.instances.len(), level.instances.len());
        }
        // The message is what a user reads: formatting it must not panic.
        Err(e) => drop(e.to_string()),
    }
});
