//! The level loaders' warnings on stderr: what a file asked for that
//! raygate refused or changed (a glTF texture, spot light or point
//! primitive; degenerate triangles dropped) is never silent. Only the
//! `scene` crate's records are shown: the GPU libraries log their own
//! chatter through the same facade.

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
