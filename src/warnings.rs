//! What a run does not refuse but a person must be told, said the same way
//! wherever it arises: never a silently different image. The level
//! loaders' own warnings come through the `log` facade ([`install`]).

use scene::Level;

/// Warns of every model whose triangles were all degenerate: its
/// instances draw nothing (a level of such models renders black).
pub fn empty_models(level: &Level) {
    for (name, mesh) in level.mesh_names.iter().zip(&level.meshes) {
        if mesh.triangles.is_empty() {
            eprintln!(
                "warning: model {name:?} has no triangle that is not degenerate: its instances draw nothing"
            );
        }
    }
}

/// Warns that `renderer` (a raster one) leaves out `missing` (from
/// `trace::light::features_beyond_the_seed`): the raster renderers shade
/// with the seed's lighting. `remedy` says how to get it traced.
pub fn raster_lighting(renderer: raster::RendererKind, missing: &[&str], remedy: &str) {
    if matches!(renderer, raster::RendererKind::Raster(_)) && !missing.is_empty() {
        eprintln!(
            "warning: the {} does not trace {}: {remedy}",
            renderer.name(),
            missing.join(", ")
        );
    }
}

/// The level loaders' warnings (a glTF texture, spot light or point
/// primitive refused; degenerate triangles dropped) reach stderr through
/// this logger. Only the `scene` crate's records are shown: the GPU
/// libraries log their own chatter through the same facade.
struct Stderr;

impl log::Log for Stderr {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn && metadata.target().starts_with("scene")
    }

    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            eprintln!("warning: {}", record.args());
        }
    }

    fn flush(&self) {}
}

static STDERR: Stderr = Stderr;

/// Installs the stderr logger once; a second call does nothing.
pub fn install() {
    if log::set_logger(&STDERR).is_ok() {
        log::set_max_level(log::LevelFilter::Warn);
    }
}
