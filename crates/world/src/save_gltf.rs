//! Saving a world as glTF when the target's extension asks for it
//! (`.glb`, `.gltf`); any other target is a text level ([`World::save`]).

use std::path::Path;

use crate::{World, WorldError};

impl World {
    /// Writes the level, with its camera, to `path`: glTF for a `.glb` or
    /// `.gltf` target (the meshes travel inside it), else level text.
    pub fn save_level(&self, path: &Path) -> Result<(), WorldError> {
        if !scene::gltf::is_gltf(path) {
            return self.save(path);
        }
        let write_error = |message: String| WorldError::Write {
            path: path.display().to_string(),
            message,
        };
        let glb = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("glb"));
        let bytes = if glb {
            scene::gltf::to_glb(&self.level)
        } else {
            scene::gltf::to_gltf(&self.level).map(String::into_bytes)
        }
        .map_err(|e| write_error(e.to_string()))?;
        // Beside the target, then renamed over it: a failed write leaves
        // the old file as it was.
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let temp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
        let result = std::fs::write(&temp, &bytes).and_then(|()| std::fs::rename(&temp, path));
        if let Err(e) = result {
            let _ = std::fs::remove_file(&temp);
            return Err(write_error(e.to_string()));
        }
        Ok(())
    }
}
