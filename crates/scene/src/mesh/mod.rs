//! Triangle meshes and their loaders.

use std::path::Path;

mod common;
mod normals;
mod obj;
mod obj_write;
mod ply;
mod ply_header;
mod source;

use source::Source;

pub use common::{Mesh, MeshError, MeshStats};
pub(crate) use common::{finish, valid_position};
pub use normals::{drop_degenerate_triangles, smooth_vertex_normals};
pub use obj_write::obj_text;

impl Mesh {
    /// Loads an OBJ or PLY file, chosen by extension.
    pub fn load(path: &Path) -> Result<Mesh, MeshError> {
        Self::load_with_stats(path).map(|(mesh, _)| mesh)
    }

    /// [`Mesh::load`], also reporting what was dropped.
    pub fn load_with_stats(path: &Path) -> Result<(Mesh, MeshStats), MeshError> {
        let source = Source::File(path);
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
        {
            Some(ext) if ext == "obj" => obj::read(&source),
            Some(ext) if ext == "ply" => ply::read(&source),
            _ => Err(MeshError::UnsupportedFormat {
                path: path.display().to_string(),
            }),
        }
    }

    /// Reads an OBJ file's bytes; `name` is what errors call the file. No
    /// file system access (a pure entry point, for fuzzing).
    pub fn read_obj(bytes: &[u8], name: &str) -> Result<(Mesh, MeshStats), MeshError> {
        obj::read(&Source::Bytes { name, bytes })
    }

    /// Reads a PLY file's bytes (ASCII or binary); `name` is what errors
    /// call the file. No file system access (a pure entry point, for
    /// fuzzing).
    pub fn read_ply(bytes: &[u8], name: &str) -> Result<(Mesh, MeshStats), MeshError> {
        ply::read(&Source::Bytes { name, bytes })
    }
}
