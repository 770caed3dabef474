//! Keeping platform probes that cannot serve out of the user's stderr.
//!
//! Mesa's Vulkan device-select layer (an implicit layer, loaded into every
//! Vulkan instance) asks a Wayland compositor which GPU drives the display
//! while adapters are enumerated. Without `XDG_RUNTIME_DIR` no compositor
//! can be reached, and libwayland prints `error: XDG_RUNTIME_DIR is invalid
//! or not set in the environment.` straight to stderr: a line that reads as
//! raygate's own error after a render that succeeded. The layer only orders
//! the adapters, and raygate ranks them itself (`context::choose`), so
//! where there is no runtime directory the layer is switched off through
//! the variable its manifest names for that.

use std::path::Path;

/// The device-select layer's own off switch (its manifest's
/// `disable_environment`).
pub const DEVICE_SELECT_OFF: &str = "NODEVICE_SELECT";

/// Whether the device-select layer's display probe would fail here: no
/// runtime directory, so no Wayland socket, and the user has not set the
/// switch either way.
pub fn display_probe_cannot_serve(runtime_dir: Option<&Path>, switch_set: bool) -> bool {
    !switch_set && !runtime_dir.is_some_and(Path::is_dir)
}

/// Switches off the probes that cannot serve on this machine (see the
/// module docs). Call it first thing in `main`, before any thread starts:
/// it sets a process environment variable.
pub fn quiet_platform_probes() {
    let runtime_dir = std::env::var_os("XDG_RUNTIME_DIR");
    let switch_set = std::env::var_os(DEVICE_SELECT_OFF).is_some();
    if display_probe_cannot_serve(runtime_dir.as_deref().map(Path::new), switch_set) {
        // SAFETY: called from `main` before any other thread exists, so no
        // thread can read the environment while it changes.
        unsafe { std::env::set_var(DEVICE_SELECT_OFF, "1") };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_missing_runtime_dir_switches_the_layer_off() {
        assert!(display_probe_cannot_serve(None, false));
        assert!(display_probe_cannot_serve(
            Some(Path::new("/no/such/runtime/dir")),
            false
        ));
        assert!(!display_probe_cannot_serve(Some(Path::new("/tmp")), false));
        // The user's own setting wins either way.
        assert!(!display_probe_cannot_serve(None, true));
    }
}
