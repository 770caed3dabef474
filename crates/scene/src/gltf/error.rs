//! The glTF reader's own error: a message at a JSON path, made a
//! [`LevelError`] naming the file once it leaves the reader.

use crate::level::LevelError;

/// A problem at a place in a glTF document.
#[derive(Debug)]
pub(crate) enum GltfError {
    At { path: String, message: String },
}

impl GltfError {
    pub(super) fn in_file(self, file: &str) -> LevelError {
        let GltfError::At { path, message } = self;
        LevelError::Gltf {
            file: file.to_string(),
            at: path,
            message,
        }
    }
}
