//! Where a level's model names come from. The parser asks a
//! [`ModelSource`] for each name and never touches the file system itself;
//! [`ModelDir`] is the usual source (a level's `models/` folder), and tests
//! and fuzzing can answer from memory.

use std::path::{Path, PathBuf};

use crate::mesh::{Mesh, MeshError};

/// Why a model name gave no mesh.
#[derive(Debug)]
pub enum ModelError {
    /// No such model; `tried` lists where it was looked for.
    NotFound { tried: Vec<String> },
    /// Something is at `path` but it is `found` (a folder, a FIFO, a
    /// device, a broken symbolic link), not a model file.
    NotRegular { path: String, found: String },
    /// It was found but could not be loaded.
    Mesh(MeshError),
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ModelError::NotFound { tried } => write!(f, "not found (tried {})", tried.join(", ")),
            ModelError::NotRegular { path, found } => {
                write!(f, "{path} is {found}: expected a regular OBJ or PLY file")
            }
            ModelError::Mesh(e) => e.fmt(f),
        }
    }
}

/// Resolves a model name (the first word of an instance line) to its mesh.
/// Called once per distinct name.
pub trait ModelSource {
    fn mesh(&mut self, model: &str) -> Result<Mesh, ModelError>;
}

impl<F: FnMut(&str) -> Result<Mesh, ModelError>> ModelSource for F {
    fn mesh(&mut self, model: &str) -> Result<Mesh, ModelError> {
        self(model)
    }
}

/// Models as `<dir>/<name>.obj`, else `<dir>/<name>.ply`.
pub struct ModelDir<'a> {
    pub dir: &'a Path,
}

impl ModelSource for ModelDir<'_> {
    fn mesh(&mut self, model: &str) -> Result<Mesh, ModelError> {
        let tried: Vec<PathBuf> = ["obj", "ply"]
            .iter()
            .map(|ext| self.dir.join(format!("{model}.{ext}")))
            .collect();
        for path in &tried {
            if let Some(found) = found_at(path)? {
                return Mesh::load(found).map_err(ModelError::Mesh);
            }
        }
        Err(ModelError::NotFound {
            tried: tried.iter().map(|p| p.display().to_string()).collect(),
        })
    }
}

/// `Some(path)` when a regular file is there (directly or through a
/// symbolic link), `None` when nothing is; anything else that is there is
/// named, never opened (a FIFO would block).
fn found_at(path: &Path) -> Result<Option<&Path>, ModelError> {
    let not_regular = |found: String| ModelError::NotRegular {
        path: path.display().to_string(),
        found,
    };
    let Ok(link) = std::fs::symlink_metadata(path) else {
        return Ok(None);
    };
    match std::fs::metadata(path) {
        Ok(meta) if meta.is_file() => Ok(Some(path)),
        Ok(meta) => Err(not_regular(crate::files::describe(&meta).to_string())),
        Err(_) if link.file_type().is_symlink() => {
            let to =
                std::fs::read_link(path).map_or_else(|_| "?".into(), |t| t.display().to_string());
            Err(not_regular(format!("a broken symbolic link to {to}")))
        }
        Err(e) => Err(not_regular(format!("unreadable ({e})"))),
    }
}
