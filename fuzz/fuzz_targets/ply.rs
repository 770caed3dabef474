//! PLY (ASCII and binary): any bytes through `Mesh::read_ply` either give a
//! clear error or a mesh that upholds the `Mesh` invariants.

#![no_main]

use libfuzzer_sys::fuzz_target;
use raygate_fuzz::check_mesh;

fuzz_target!(|data: &[u8]| {
    match scene::Mesh::read_ply(data, "fuzz.ply") {
        Ok((mesh, _)) => check_mesh(&mesh),
        Err(e) => drop(e.to_string()),
    }
});
