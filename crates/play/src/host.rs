//! The one seam between the window and where it runs. Natively the level
//! is a file, watched for hot reload, and news goes to the terminal; in a
//! browser levels come from the page (picked, or files dropped on it) and
//! news goes to the page. Everything else the window does is the same.

use scene::level::ModelSource;
use world::World;

use crate::pose::LevelPose;

/// A level the host hands the window.
pub enum Offered {
    /// The level's file changed: the same level again, the camera kept.
    Reloaded(World),
    /// Another level, seen from its own camera.
    Opened(World),
}

/// What happened, for the person at the window and for tests.
#[derive(Clone, Copy, Debug)]
pub enum News<'a> {
    /// The window's GPU is up; `tracer` names the tracer and why.
    Started { level: &'a str, tracer: &'a str },
    /// A frame was presented by `renderer`; `pose` is the camera's, level
    /// coordinates.
    Presented {
        frames: u32,
        pose: &'a LevelPose,
        renderer: &'a str,
    },
    /// A script's `pose` command.
    Pose(&'a serde_json::Value),
    /// A level offered did not load (`file:line:col …`); the last good one
    /// stays.
    LevelRefused(&'a str),
    /// The window stopped on an error.
    Failed(&'a str),
}

/// Where the window runs.
pub trait Host {
    /// A level to take, or why the one offered did not load. Never blocks.
    fn poll_level(&mut self) -> Option<Result<Offered, String>>;

    /// Where the portal gun's and the balls' models come from.
    fn gun_models(&mut self) -> Box<dyn ModelSource + '_>;

    /// Passes news on.
    fn tell(&mut self, news: News<'_>);
}

/// The native host: the level file, hot reload and the terminal.
#[cfg(not(target_arch = "wasm32"))]
pub struct FileHost {
    level: std::path::PathBuf,
    reloader: Option<crate::reload::Reloader>,
}

#[cfg(not(target_arch = "wasm32"))]
impl FileHost {
    /// Watches `level` for hot reload; where it cannot, says why and goes
    /// on without.
    pub fn new(level: &std::path::Path) -> FileHost {
        let reloader = match crate::reload::Reloader::watch(level) {
            Ok(r) => Some(r),
            Err(e) => {
                eprintln!("raygate play: {e:#}; no hot reload");
                None
            }
        };
        FileHost {
            level: level.to_path_buf(),
            reloader,
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl Host for FileHost {
    fn poll_level(&mut self) -> Option<Result<Offered, String>> {
        let result = self.reloader.as_mut()?.poll()?;
        Some(result.map(Offered::Reloaded).map_err(|e| e.to_string()))
    }

    fn gun_models(&mut self) -> Box<dyn ModelSource + '_> {
        let dir = scene::files::parent(&self.level).join("models");
        Box::new(move |name: &str| scene::level::ModelDir { dir: &dir }.mesh(name))
    }

    fn tell(&mut self, news: News<'_>) {
        // The rest is printed where it happens, as before a host existed.
        if let News::Pose(json) = news {
            println!("{json}");
        }
    }
}
