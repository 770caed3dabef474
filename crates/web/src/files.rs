//! A level from files held in memory: the browser has no file system, so
//! a level's text and its models arrive as bytes (compiled in, dropped on
//! the page, picked with a file input) and are parsed exactly as
//! `Level::load` parses them from disk.
//!
//! Files are kept by their base name, since a dropped file has no folder
//! and a level names its models without one: `models/cube.obj` and
//! `cube.obj` are the same file here, and a later one replaces it.

use std::collections::BTreeMap;

use scene::level::{ModelError, ModelSource};
use scene::{Level, LevelError, Mesh};

/// Files by base name.
#[derive(Clone, Debug, Default)]
pub struct Files {
    files: BTreeMap<String, Vec<u8>>,
}

impl Files {
    pub fn new() -> Files {
        Files::default()
    }

    /// Adds (or replaces) the file `name` (a path's folders are dropped).
    pub fn insert(&mut self, name: &str, bytes: impl Into<Vec<u8>>) {
        self.files.insert(base_name(name).to_string(), bytes.into());
    }

    /// The bytes of `name`, if held.
    pub fn get(&self, name: &str) -> Option<&[u8]> {
        self.files.get(base_name(name)).map(Vec::as_slice)
    }

    /// The text level `name`, its models (`<model>.obj`, else
    /// `<model>.ply`, as in a level's `models/` folder) from the files
    /// held. Errors name `name` with the line and column, as from disk.
    pub fn level(&self, name: &str) -> Result<Level, LevelError> {
        let Some(text) = self.get(name) else {
            return Err(LevelError::Read {
                file: name.to_string(),
                message: "no such file among the files given".to_string(),
            });
        };
        Level::parse_bytes(text, name, &mut Models(self))
    }
}

/// The model names of a level, answered from [`Files`].
struct Models<'a>(&'a Files);

impl ModelSource for Models<'_> {
    fn mesh(&mut self, model: &str) -> Result<Mesh, ModelError> {
        let (obj, ply) = (format!("{model}.obj"), format!("{model}.ply"));
        let read = if let Some(bytes) = self.0.get(&obj) {
            Mesh::read_obj(bytes, &obj)
        } else if let Some(bytes) = self.0.get(&ply) {
            Mesh::read_ply(bytes, &ply)
        } else {
            return Err(ModelError::NotFound {
                tried: vec![obj, ply],
            });
        };
        read.map(|(mesh, _)| mesh).map_err(ModelError::Mesh)
    }
}

fn base_name(name: &str) -> &str {
    name.rsplit(['/', '\\']).next().unwrap_or(name)
}

// Natively: the browser has no file system to compare with.
#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    const CUBE: &str = include_str!("../../../levels/models/cube.obj");

    #[test]
    fn a_level_reads_its_models_from_the_files() {
        let mut files = Files::new();
        files.insert("models/cube.obj", CUBE);
        files.insert("box.txt", "% Light: 0 3 0 1 1 1\ncube 0 0 0 0 0 0 1 1 1\n");
        let level = files.level("box.txt").expect("level");
        assert_eq!(level.instances.len(), 1);
        assert_eq!(level.mesh_names, ["cube"]);
        let from_disk = Mesh::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../levels/models/cube.obj"
        )))
        .expect("cube");
        assert_eq!(level.meshes[0].triangles, from_disk.triangles);
    }

    #[test]
    fn a_missing_model_or_level_is_named() {
        let mut files = Files::new();
        files.insert("box.txt", "teapot 0 0 0 0 0 0 1 1 1\n");
        let err = files.level("box.txt").unwrap_err().to_string();
        assert!(
            err.contains("box.txt:1:") && err.contains("teapot.obj"),
            "{err}"
        );
        let err = files.level("gone.txt").unwrap_err().to_string();
        assert!(err.contains("gone.txt"), "{err}");
    }
}
