//! Reading a file's bytes up to a cap: a file larger than the cap is
//! refused by its size, or, where it has none, after reading one byte
//! more, never read whole. Both level formats read through it.

use std::io::Read;
use std::path::Path;

use super::error::LevelError;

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
        return Err(too_large(&file, max));
    }
    // The size may have grown since it was read; one byte past the cap is
    // enough for the parser to refuse it.
    let mut bytes = Vec::new();
    handle
        .take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| read_error(e.to_string()))?;
    if bytes.len() as u64 > max {
        return Err(too_large(&file, max));
    }
    Ok(bytes)
}

/// A level file past [`MAX_LEVEL_BYTES`].
pub(super) fn too_large(file: &str, max: u64) -> LevelError {
    LevelError::Read {
        file: file.to_string(),
        message: format!("larger than {max} bytes: expected a level file"),
    }
}
