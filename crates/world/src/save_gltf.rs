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

#[cfg(test)]
mod tests {
    use std::path::Path;

    use crate::World;

    #[test]
    fn glb_and_gltf_targets_save_glb_and_gltf_and_load_back() {
        let levels = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../levels");
        let world = World::load(&levels.join("scene0.txt")).unwrap();
        let dir = std::env::temp_dir().join(format!("raygate-save-gltf-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for name in ["saved.glb", "saved.gltf"] {
            let path = dir.join(name);
            world.save_level(&path).unwrap();
            let bytes = std::fs::read(&path).unwrap();
            assert_eq!(bytes.starts_with(b"glTF"), name.ends_with(".glb"), "{name}");
            let back = World::load(&path).unwrap();
            assert_eq!(back.level().instances.len(), world.level().instances.len());
            assert_eq!(back.level().frame, scene::LevelFrame::Gltf);
        }
        // Only the two files: no temporary left behind.
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
