//! The ways to make a [`Level`]: from a file on disk (the only file system
//! access of level loading besides the models, `ModelDir`, and a glTF
//! level's buffers), from text, from bytes. Above both formats, so that
//! neither depends on the other's loader.

use std::path::Path;

use super::capped::read_capped;
use super::models::{ModelDir, ModelSource};
use super::{Level, LevelError};
use crate::limits::MAX_LEVEL_BYTES;

impl Level {
    /// Parses a level file and loads the models it names from the
    /// `models/` folder beside it; a `.gltf` or `.glb` file is read as
    /// glTF ([`crate::gltf`]).
    pub fn load(path: &Path) -> Result<Level, LevelError> {
        if crate::gltf::is_gltf(path) {
            return crate::gltf::load(path);
        }
        let bytes = read_capped(path, MAX_LEVEL_BYTES)?;
        let file = path.display().to_string();
        let model_dir = path.parent().unwrap_or(Path::new("")).join("models");
        super::parse::parse(&bytes, &file, &mut ModelDir { dir: &model_dir })
    }

    /// Parses level text; models are looked up in `model_dir`.
    pub fn parse(text: &str, file: &str, model_dir: &Path) -> Result<Level, LevelError> {
        super::parse::parse(text.as_bytes(), file, &mut ModelDir { dir: model_dir })
    }

    /// Parses a level file's bytes, asking `models` for each model it
    /// names; `file` is what errors call the file. A pure function of its
    /// inputs (no file system access unless `models` does it), for fuzzing.
    pub fn parse_bytes(
        bytes: &[u8],
        file: &str,
        models: &mut dyn ModelSource,
    ) -> Result<Level, LevelError> {
        super::parse::parse(bytes, file, models)
    }
}
