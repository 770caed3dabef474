//! glTF 2.0 levels (`.gltf` with external or data-URI buffers, `.glb`).
//!
//! glTF's frame (right-handed, +Y up, metres) is the engine's, so node
//! transforms are used as they are, composed in `f64`. The document is
//! read by hand from its JSON (`json`), every accessor checked against the
//! bytes behind it (`accessors`), so a malformed or hostile file is refused
//! with its JSON path and never panics or allocates beyond its size.
//!
//! raygate's own data rides in `extras`, checked by the text format's own
//! rules: the loader writes what the file says as level text (`assemble`)
//! and lets the text parser judge it, then puts back the exact transforms.

use std::path::Path;

use crate::level::{Level, LevelError};

mod accessors;
mod as_text;
mod assemble;
mod buffers;
mod container;
mod error;
mod export;
mod export_mesh;
mod extras;
mod gathered;
mod json;
mod lights;
mod materials;
mod meshes;
mod nodes;

pub use buffers::{Folder, NoFiles, ResourceSource};
pub use export::{ExportError, to_glb, to_gltf};

/// Whether `path` names a glTF file (`.gltf` or `.glb`, any case).
pub fn is_gltf(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

/// Loads a glTF level; external buffers are read from its folder.
pub fn load(path: &Path) -> Result<Level, LevelError> {
    let file = path.display().to_string();
    let bytes = crate::level::read_capped(path, crate::limits::MAX_GLTF_BYTES)?;
    let dir = path.parent().unwrap_or(Path::new(""));
    parse_bytes(&bytes, &file, &mut Folder { dir })
}

/// Reads a glTF level's bytes; `file` is what errors call it and `files`
/// answers for external buffers. A pure function of its inputs, for
/// fuzzing.
pub fn parse_bytes(
    bytes: &[u8],
    file: &str,
    files: &mut dyn ResourceSource,
) -> Result<Level, LevelError> {
    assemble::read(bytes, file, files)
}
