//! The HUD's fonts. egui 0.38's own font crate is not on the registry
//! this project builds from, so egui is built without `default_fonts` and
//! gets the same two faces from the previous release of that crate.

use std::sync::Arc;

use egui::{FontData, FontDefinitions, FontFamily};

/// Hack for monospace (with Ubuntu Light as its fallback), Ubuntu Light
/// for proportional text, as egui's defaults have them.
pub fn definitions() -> FontDefinitions {
    let mut fonts = FontDefinitions::empty();
    fonts.font_data.insert(
        "Hack".to_owned(),
        Arc::new(FontData::from_static(epaint_default_fonts::HACK_REGULAR)),
    );
    fonts.font_data.insert(
        "Ubuntu-Light".to_owned(),
        Arc::new(FontData::from_static(epaint_default_fonts::UBUNTU_LIGHT)),
    );
    fonts.families.insert(
        FontFamily::Monospace,
        vec!["Hack".to_owned(), "Ubuntu-Light".to_owned()],
    );
    fonts
        .families
        .insert(FontFamily::Proportional, vec!["Ubuntu-Light".to_owned()]);
    fonts
}
