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
    /// It was found but could not be loaded.
    Mesh(MeshError),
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
        match tried.iter().find(|p| p.is_file()) {
            Some(path) => Mesh::load(path).map_err(ModelError::Mesh),
            None => Err(ModelError::NotFound {
                tried: tried.iter().map(|p| p.display().to_string()).collect(),
            }),
        }
    }
}
