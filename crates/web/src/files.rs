//! A level from files in memory: the files a page was given (picked,
//! dropped, or fetched from the site's shipped levels), by name. The
//! level's models are its files `NAME.obj` or `NAME.ply` (in `models/` or
//! not), and a glTF level's external buffers are its files by URI, so a
//! level reads the same here as from its folder natively.

use std::collections::BTreeMap;

use scene::Level;
use scene::level::{ModelError, ModelSource};
use scene::mesh::Mesh;

/// Files by name (a path relative to the level, `models/cube.obj`, or a
/// bare file name).
#[derive(Clone, Debug, Default)]
pub struct Files(BTreeMap<String, Vec<u8>>);

impl Files {
    pub fn new() -> Files {
        Files::default()
    }

    /// Adds (or replaces) `name`.
    pub fn insert(&mut self, name: impl Into<String>, bytes: impl Into<Vec<u8>>) {
        self.0.insert(name.into(), bytes.into());
    }

    /// Adds every file of `other`, replacing those of the same name.
    pub fn extend(&mut self, other: Files) {
        self.0.extend(other.0);
    }

    /// The bytes of `name`, looked up as given, then by its last component
    /// (a dropped folder's files arrive with their folder names).
    pub fn get(&self, name: &str) -> Option<&[u8]> {
        if let Some(bytes) = self.0.get(name) {
            return Some(bytes);
        }
        let base = |n: &str| n.rsplit('/').next().unwrap_or(n).to_string();
        let wanted = base(name);
        self.0
            .iter()
            .find(|(n, _)| base(n) == wanted)
            .map(|(_, b)| b.as_slice())
    }

    /// Whether a file of that name is here.
    pub fn contains(&self, name: &str) -> bool {
        self.get(name).is_some()
    }

    /// The level `file` (one of these files): a text level or glTF, its
    /// models and buffers from these files.
    pub fn level(&self, file: &str) -> Result<Level, String> {
        let bytes = self
            .get(file)
            .ok_or_else(|| format!("{file}: no such file among those given"))?;
        let lower = file.to_ascii_lowercase();
        let result = if lower.ends_with(".gltf") || lower.ends_with(".glb") {
            scene::gltf::parse_bytes(bytes, file, &mut Buffers(self))
        } else {
            Level::parse_bytes(bytes, file, &mut Models(self))
        };
        result.map_err(|e| e.to_string())
    }
}

/// The models a text level names, in the order it names them: what a
/// page must fetch before [`Files::level`] can read it. Names come from a
/// parse that answers every model with a stand-in, so a level that fails
/// for another reason still lists what it names before the failure.
pub fn models_named(text: &[u8], file: &str) -> Vec<String> {
    let mut names = Vec::new();
    let mut stand_in = |name: &str| -> Result<Mesh, ModelError> {
        names.push(name.to_string());
        Mesh::read_obj(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", name)
            .map(|(mesh, _)| mesh)
            .map_err(ModelError::Mesh)
    };
    let _ = Level::parse_bytes(text, file, &mut stand_in);
    names
}

/// Where a shipped level's model `name` may be, in the order tried.
pub fn model_file_names(name: &str) -> [String; 2] {
    [format!("models/{name}.obj"), format!("models/{name}.ply")]
}

struct Models<'a>(&'a Files);

impl ModelSource for Models<'_> {
    fn mesh(&mut self, model: &str) -> Result<Mesh, ModelError> {
        // Looked up by base name, so `models/` or a dropped folder's own
        // name in front changes nothing.
        let tried = [format!("{model}.obj"), format!("{model}.ply")];
        for name in &tried {
            if let Some(bytes) = self.0.get(name) {
                return read_mesh(bytes, name);
            }
        }
        Err(ModelError::NotFound {
            tried: tried.to_vec(),
        })
    }
}

fn read_mesh(bytes: &[u8], name: &str) -> Result<Mesh, ModelError> {
    let read = if name.ends_with(".ply") {
        Mesh::read_ply(bytes, name)
    } else {
        Mesh::read_obj(bytes, name)
    };
    read.map(|(mesh, _)| mesh).map_err(ModelError::Mesh)
}

struct Buffers<'a>(&'a Files);

impl scene::gltf::ResourceSource for Buffers<'_> {
    fn read(&mut self, uri: &str, max: u64) -> Result<Vec<u8>, String> {
        let bytes = self
            .0
            .get(uri)
            .ok_or_else(|| format!("{uri} was not given"))?;
        if bytes.len() as u64 > max {
            return Err(format!("{uri} is larger than {max} bytes"));
        }
        Ok(bytes.to_vec())
    }
}

/// Models any level may use without shipping them: the portal gun's
/// portal and ball.
pub fn gun_models() -> Files {
    let mut files = Files::new();
    // The names are the world's; the bytes are the shipped models of them.
    files.insert(
        format!("{}.obj", world::PORTAL_MODEL),
        &include_bytes!("../../../levels/models/portalquad.obj")[..],
    );
    files.insert(
        format!("{}.obj", world::BALL_MODEL),
        &include_bytes!("../../../levels/models/sphere.obj")[..],
    );
    files
}

/// A [`ModelSource`] over `files`.
pub fn model_source(files: &Files) -> impl ModelSource + '_ {
    Models(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shipped(level: &str) -> Files {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../levels");
        let mut files = Files::new();
        let text = std::fs::read(root.join(level)).unwrap();
        for name in models_named(&text, level) {
            for candidate in model_file_names(&name) {
                if let Ok(bytes) = std::fs::read(root.join(&candidate)) {
                    files.insert(candidate, bytes);
                    break;
                }
            }
        }
        files.insert(level, text);
        files
    }

    #[test]
    fn a_level_from_memory_equals_the_level_from_its_folder() {
        for level in ["scene0.txt", "corridor.txt", "dark-room.txt"] {
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../levels")
                .join(level);
            let from_disk = Level::load(&path).unwrap();
            let from_memory = shipped(level).level(level).unwrap();
            assert_eq!(
                from_memory.instances.len(),
                from_disk.instances.len(),
                "{level}"
            );
            assert_eq!(from_memory.meshes.len(), from_disk.meshes.len(), "{level}");
            for (a, b) in from_memory.meshes.iter().zip(&from_disk.meshes) {
                assert_eq!(a.triangles.len(), b.triangles.len(), "{level}");
            }
        }
    }

    #[test]
    fn the_models_a_level_names_are_listed_in_order() {
        let text = b"cube 0 0 0 0 0 0 1 1 1\nsphere 1 0 0 0 0 0 1 1 1\ncube 2 0 0 0 0 0 1 1 1\n";
        assert_eq!(models_named(text, "t.txt"), ["cube", "sphere"]);
    }

    #[test]
    fn a_missing_model_and_a_bad_line_are_named() {
        let mut files = Files::new();
        files.insert("a.txt", b"teapot 0 0 0 0 0 0 1 1 1\n".to_vec());
        let e = files.level("a.txt").unwrap_err();
        assert!(e.contains("teapot.obj") && e.contains("teapot.ply"), "{e}");
        files.insert(
            "models/cube.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec(),
        );
        files.insert("b.txt", b"cube 0 0 zero 0 0 0 1 1 1\n".to_vec());
        let e = files.level("b.txt").unwrap_err();
        assert!(e.starts_with("b.txt:1:"), "{e}");
    }

    #[test]
    fn the_gun_models_arm_the_gun() {
        let level = shipped("corridor.txt").level("corridor.txt").unwrap();
        let mut world = world::World::new(level);
        let gun = gun_models();
        world.arm_gun_from(&mut model_source(&gun)).unwrap();
        assert!(
            world
                .level()
                .mesh_names
                .iter()
                .any(|n| n == world::PORTAL_MODEL)
        );
        assert!(
            world
                .level()
                .mesh_names
                .iter()
                .any(|n| n == world::BALL_MODEL)
        );
    }

    #[test]
    fn a_dropped_folders_files_are_found_by_their_own_names() {
        let mut files = Files::new();
        files.insert(
            "mine/models/cube.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec(),
        );
        files.insert("mine/room.txt", b"cube 0 0 0 0 0 0 1 1 1\n".to_vec());
        let level = files.level("room.txt").unwrap();
        assert_eq!(level.instances.len(), 1);
    }
}
