//! Level hot reload: the level file is watched (`notify`) and read again
//! once it has been quiet for [`DEBOUNCE`] after a change. The folder is
//! watched, not the file, so an editor that saves by writing a temporary
//! and renaming it over the level (a new inode) is still seen; the burst of
//! events such a save makes is one reload. The caller keeps its camera and
//! keeps the last good world when the new text does not load.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use std::time::Duration;

use web_time::Instant;

use anyhow::Context as _;
use notify::{RecursiveMode, Watcher as _};
use scene::LevelError;
use world::World;

/// Quiet time after the last change before the file is read.
pub const DEBOUNCE: Duration = Duration::from_millis(200);

/// Watches one level file.
pub struct Reloader {
    path: PathBuf,
    name: std::ffi::OsString,
    events: Receiver<notify::Result<notify::Event>>,
    /// Kept alive: dropping it stops the watch.
    _watcher: notify::RecommendedWatcher,
    /// When the latest change to the file was seen, if not yet reloaded.
    changed: Option<Instant>,
    /// The load under way on its own thread: the frame's thread never
    /// touches the file (a FIFO in its place would block it in `open`).
    loading: Option<Receiver<Result<World, LevelError>>>,
}

impl Reloader {
    /// Starts watching `level`'s folder for changes to it.
    pub fn watch(level: &Path) -> anyhow::Result<Reloader> {
        let name = level
            .file_name()
            .with_context(|| format!("cannot watch {}: not a file path", level.display()))?
            .to_os_string();
        let folder = match level.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let (sender, events) = channel();
        let mut watcher = notify::recommended_watcher(sender)
            .context("cannot start watching the level file for hot reload")?;
        watcher
            .watch(&folder, RecursiveMode::NonRecursive)
            .with_context(|| format!("cannot watch {} for hot reload", folder.display()))?;
        Ok(Reloader {
            path: level.to_path_buf(),
            name,
            events,
            _watcher: watcher,
            changed: None,
            loading: None,
        })
    }

    /// Never blocks: `Some` once a change has settled and the file has been
    /// read (on another thread), with the world or why it could not be.
    pub fn poll(&mut self) -> Option<Result<World, LevelError>> {
        self.poll_at(Instant::now())
    }

    fn poll_at(&mut self, now: Instant) -> Option<Result<World, LevelError>> {
        loop {
            match self.events.try_recv() {
                Ok(Ok(event)) if self.concerns(&event) => self.changed = Some(now),
                Ok(_) => {}
                Err(TryRecvError::Empty | TryRecvError::Disconnected) => break,
            }
        }
        if let Some(loading) = &self.loading {
            return match loading.try_recv() {
                Ok(result) => {
                    self.loading = None;
                    Some(result)
                }
                Err(TryRecvError::Empty) => None,
                Err(TryRecvError::Disconnected) => {
                    self.loading = None;
                    None
                }
            };
        }
        let changed = self.changed?;
        if now.duration_since(changed) < DEBOUNCE {
            return None;
        }
        self.changed = None;
        let (sender, receiver) = channel();
        let path = self.path.clone();
        std::thread::spawn(move || {
            // The window may have closed meanwhile: nobody to tell.
            let _ = sender.send(World::load(&path));
        });
        self.loading = Some(receiver);
        None
    }

    /// Whether `event` touches the level file (by name: a rename over it
    /// reports the new name).
    fn concerns(&self, event: &notify::Event) -> bool {
        use notify::EventKind;
        matches!(
            event.kind,
            EventKind::Create(_) | EventKind::Modify(_) | EventKind::Any
        ) && event
            .paths
            .iter()
            .any(|p| p.file_name() == Some(self.name.as_os_str()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "% ModelCount: 1\ncube 0 0 0 0 0 0 1 1 1\n";
    const OTHER: &str = "% ModelCount: 2\ncube 0 0 0 0 0 0 1 1 1\ncube 3 0 0 0 0 0 1 1 1\n";

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("raygate-reload-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../levels/models");
        std::os::unix::fs::symlink(models, dir.join("models")).unwrap();
        dir
    }

    /// Polls until a reload arrives (the watcher's thread delivers events
    /// asynchronously), at most 10 s.
    fn next_reload(r: &mut Reloader) -> Result<World, LevelError> {
        let deadline = Instant::now() + Duration::from_secs(10);
        loop {
            if let Some(result) = r.poll() {
                return result;
            }
            assert!(Instant::now() < deadline, "no reload within 10 s");
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    #[test]
    fn a_save_reloads_a_bad_one_reports_and_a_rename_is_seen() {
        let dir = scratch("save");
        let level = dir.join("level.txt");
        std::fs::write(&level, GOOD).unwrap();
        let mut r = Reloader::watch(&level).unwrap();
        assert!(r.poll().is_none(), "nothing changed yet");

        std::fs::write(&level, OTHER).unwrap();
        let world = next_reload(&mut r).expect("the new level loads");
        assert_eq!(world.level().instances.len(), 2);

        std::fs::write(&level, "% ModelCount: 1\ncube 0 0 zero 0 0 0 1 1 1\n").unwrap();
        let err = next_reload(&mut r).expect_err("a bad level is an error");
        assert!(err.to_string().contains("level.txt:2"), "{err}");

        // An editor's save: a temporary renamed over the level.
        let temporary = dir.join(".level.txt.swp");
        std::fs::write(&temporary, GOOD).unwrap();
        std::fs::rename(&temporary, &level).unwrap();
        let world = next_reload(&mut r).expect("the renamed level loads");
        assert_eq!(world.level().instances.len(), 1);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_burst_of_changes_is_one_reload_after_the_quiet_time() {
        let dir = scratch("burst");
        let level = dir.join("level.txt");
        std::fs::write(&level, GOOD).unwrap();
        let mut r = Reloader::watch(&level).unwrap();
        for _ in 0..5 {
            std::fs::write(&level, OTHER).unwrap();
        }
        let world = next_reload(&mut r).expect("loads");
        assert_eq!(world.level().instances.len(), 2);
        // Late events of the same burst may still arrive: at most one more
        // reload, never a stream of them.
        std::thread::sleep(DEBOUNCE * 3);
        let again = (0..3).filter_map(|_| r.poll()).count();
        assert!(again <= 1, "{again}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// A FIFO in the level's place used to block the frame's thread in
    /// `open`: it is refused, from a thread, and polling never blocks.
    #[test]
    fn a_level_replaced_by_a_fifo_is_refused_without_blocking() {
        let dir = scratch("fifo");
        let level = dir.join("level.txt");
        std::fs::write(&level, GOOD).unwrap();
        let mut r = Reloader::watch(&level).unwrap();
        std::fs::remove_file(&level).unwrap();
        let made = std::process::Command::new("mkfifo").arg(&level).status();
        assert!(made.unwrap().success());
        let err = next_reload(&mut r).expect_err("a FIFO is no level");
        assert!(err.to_string().contains("found a FIFO"), "{err}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn other_files_in_the_folder_are_ignored() {
        let dir = scratch("other");
        let level = dir.join("level.txt");
        std::fs::write(&level, GOOD).unwrap();
        let mut r = Reloader::watch(&level).unwrap();
        std::fs::write(dir.join("notes.txt"), "x").unwrap();
        std::thread::sleep(DEBOUNCE * 3);
        assert!(r.poll().is_none());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_gltf_level_reloads_when_written_again() {
        let dir = scratch("gltf");
        let models = dir.join("models");
        let glb = |text: &str| {
            let level = scene::Level::parse(text, "t.txt", &models).unwrap();
            scene::gltf::to_glb(&level).unwrap()
        };
        let level = dir.join("level.glb");
        std::fs::write(&level, glb(GOOD)).unwrap();
        let mut r = Reloader::watch(&level).unwrap();
        std::fs::write(&level, glb(OTHER)).unwrap();
        let world = next_reload(&mut r).expect("the new level loads");
        assert_eq!(world.level().instances.len(), 2);
        assert_eq!(world.level().frame, scene::LevelFrame::Gltf);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
