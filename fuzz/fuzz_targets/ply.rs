//! PLY (ASCII and binary): any bytes through `Mesh::load` either give a
//! clear error or a mesh that upholds the `Mesh` invariants.

#![no_main]

use libfuzzer_sys::fuzz_target;
use raygate_fuzz::{check_mesh, scratch_file};

fuzz_target!(|data: &[u8]| {
    let path = scratch_file("input.ply", data);
    match scene::Mesh::load(&path) {
        Ok(mesh) => check_mesh(&mesh),
        Err(e) => drop(e.to_string()),
    }
});
