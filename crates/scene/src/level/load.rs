//! Reading a level file from disk: the only file system access of level
//! loading besides the models (`ModelDir`) and a glTF level's buffers. A file larger than
//! [`MAX_LEVEL_BYTES`] is refused by its size, or, where it has none, after
//! reading one byte more, never read whole.

use std::io::Read;
use std::path::Path;

use super::models::ModelDir;
use super::{Level, LevelError};
use crate::limits::MAX_LEVEL_BYTES;

pub(super) fn load(path: &Path) -> Result<Level, LevelError> {
    if crate::gltf::is_gltf(path) {
        return crate::gltf::load(path);
    }
    let bytes = read_capped(path, MAX_LEVEL_BYTES)?;
    let file = path.display().to_string();
    let model_dir = path.parent().unwrap_or(Path::new("")).join("models");
    super::parse::parse(&bytes, &file, &mut ModelDir { dir: &model_dir })
}

/// A level file's bytes, refused when longer than `max`.
pub fn read_capped(path: &Path, max: u64) -> Result<Vec<u8>, LevelError> {
    let file = path.display().to_string();
    let read_error = |message: String| LevelError::Read {
        file: file.clone(),
        message,
    };
    // Before opening: a FIFO would block the open, a device never end.
    crate::files::regular_or_absent(path).map_err(|e| read_error(e.to_string()))?;
    let handle = std::fs::File::open(path).map_err(|e| read_error(e.to_string()))?;
    if handle
        .metadata()
        .is_ok_and(|m| m.is_file() && m.len() > max)
    {
        return Err(super::parse::too_large(&file, max));
    }
    // The size may have grown since it was read; one byte past the cap is
    // enough for the parser to refuse it.
    let mut bytes = Vec::new();
    handle
        .take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| read_error(e.to_string()))?;
    if bytes.len() as u64 > max {
        return Err(super::parse::too_large(&file, max));
    }
    Ok(bytes)
}
