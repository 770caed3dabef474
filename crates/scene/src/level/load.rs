//! Reading a level file from disk: the only file system access of level
//! loading besides the models (`ModelDir`). The read is bounded, so a huge
//! file is refused after [`MAX_LEVEL_BYTES`] bytes instead of being read
//! whole.

use std::io::Read;
use std::path::Path;

use super::models::ModelDir;
use super::{Level, LevelError};
use crate::limits::MAX_LEVEL_BYTES;

pub(super) fn load(path: &Path) -> Result<Level, LevelError> {
    let file = path.display().to_string();
    let read_error = |message: String| LevelError::Read {
        file: file.clone(),
        message,
    };
    let handle = std::fs::File::open(path).map_err(|e| read_error(e.to_string()))?;
    // One byte past the cap is enough for the parser to refuse it.
    let mut bytes = Vec::new();
    handle
        .take(MAX_LEVEL_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| read_error(e.to_string()))?;
    let model_dir = path.parent().unwrap_or(Path::new("")).join("models");
    super::parse::parse(&bytes, &file, &mut ModelDir { dir: &model_dir })
}
