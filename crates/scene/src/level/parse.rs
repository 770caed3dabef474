//! The level text format: the seed's Figure 5 plus raygate's extensions
//! (`levels/README.md`). A pure function of the file's bytes and a
//! [`ModelSource`]: one pass over the lines (keys in `keys`, instances in
//! `instance`), links resolved at the end (`links`) because they may name
//! instances placed further down.

use std::path::Path;

use super::Level;
use super::capped::too_large;
use super::error::{LevelError, LevelErrorKind as K};
use super::instance::Placed;
use super::keys::Keys;
use super::links::Links;
use super::models::ModelSource;
use super::tokens::Line;
use crate::limits::{MAX_LEVEL_BYTES, MAX_LIGHT_PATHS, MAX_LINE_BYTES, light_paths};

pub(super) fn parse<'a>(
    bytes: &'a [u8],
    file: &'a str,
    models: &'a mut dyn ModelSource,
) -> Result<Level, LevelError> {
    if bytes.len() as u64 > MAX_LEVEL_BYTES {
        return Err(too_large(file, MAX_LEVEL_BYTES));
    }
    let text = utf8(bytes, file)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut p = Parser::new(file, models);
    for (i, raw) in text.lines().enumerate() {
        let line = Line {
            file,
            number: i + 1,
            end: raw.chars().count() + 1,
        };
        if raw.len() > MAX_LINE_BYTES {
            return Err(line.err(
                1,
                K::LineTooLong {
                    max: MAX_LINE_BYTES,
                },
            ));
        }
        let body = raw.trim_start();
        if let Some(comment) = body.strip_prefix('#') {
            p.comment(comment);
        } else if body.starts_with('%') {
            p.keys.key(&line, raw, &mut p.links)?;
        } else if !body.is_empty() {
            p.placed.instance(&line, raw)?;
        }
    }
    p.finish()
}

/// The text, or where its first byte that is not UTF-8 is.
fn utf8<'a>(bytes: &'a [u8], file: &str) -> Result<&'a str, LevelError> {
    std::str::from_utf8(bytes).map_err(|e| {
        // The prefix up to the bad byte is valid UTF-8 by definition.
        let good = std::str::from_utf8(&bytes[..e.valid_up_to()]).unwrap_or_default();
        let last = good.rsplit('\n').next().unwrap_or_default();
        let (line, column) = (good.matches('\n').count() + 1, last.chars().count() + 1);
        LevelError::at(file, line, column, K::NotUtf8)
    })
}

/// Everything gathered so far, each part of the format in the type that
/// reads it: `%` keys ([`Keys`]), instance lines ([`Placed`]) and links
/// ([`Links`], resolved at the end).
struct Parser<'a> {
    file: &'a str,
    name: Option<String>,
    keys: Keys,
    placed: Placed<'a>,
    links: Links<'a>,
}

impl<'a> Parser<'a> {
    fn new(file: &'a str, models: &'a mut dyn ModelSource) -> Self {
        Parser {
            file,
            name: None,
            keys: Keys::new(),
            placed: Placed::new(models),
            links: Links::new(),
        }
    }

    fn at(&self, line: usize, column: usize, kind: K) -> LevelError {
        LevelError::at(self.file, line, column, kind)
    }

    fn comment(&mut self, rest: &str) {
        let Some((k, v)) = rest.split_once(':') else {
            return;
        };
        if k.trim().eq_ignore_ascii_case("scene name") && !v.trim().is_empty() {
            self.name = Some(v.trim().to_string());
        }
    }

    fn finish(self) -> Result<Level, LevelError> {
        let found = self.placed.instances.len();
        match self.keys.model_count {
            Some((declared, line, col)) if declared != found => {
                return Err(self.at(line, col, K::ModelCount { declared, found }));
            }
            _ => {}
        }
        if self.placed.instances.is_empty() {
            return Err(self.at(1, 1, K::Empty));
        }
        let links = self.links.resolve(self.file, &self.placed)?;
        let name = self.name.unwrap_or_else(|| {
            Path::new(self.file)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default()
        });
        let (keys, placed) = (self.keys, self.placed);
        let mut level = Level {
            name,
            meshes: placed.meshes,
            mesh_names: placed.mesh_names,
            instances: placed.instances,
            links,
            lights: keys.lights,
            ambient: keys.ambient,
            fog: keys.fog,
            terminal: keys.terminal.unwrap_or(keys.fog.colour),
            camera: keys.camera,
            portal_size: keys.portal_size,
            shadows: keys.shadows,
            light_hops: keys.light_hops,
            bounces: keys.bounces,
            portal_rim: keys.portal_rim,
            frame: crate::LevelFrame::Unity,
        };
        if level.lights.is_empty() {
            level.lights.push(level.default_light());
        }
        let paths = |hops| light_paths(level.lights.len(), level.links.len(), hops);
        if keys.light_hops_at.is_none() {
            // The default asks for no more than the cap allows.
            while paths(level.light_hops) > MAX_LIGHT_PATHS {
                level.light_hops -= 1;
            }
        }
        let paths = paths(level.light_hops);
        if paths > MAX_LIGHT_PATHS {
            let (line, column) = keys.light_hops_at.unwrap_or((1, 1));
            return Err(LevelError::at(
                self.file,
                line,
                column,
                K::TooManyLightPaths {
                    hops: level.light_hops,
                    pairs: level.links.len(),
                    lights: level.lights.len(),
                    paths,
                    max: MAX_LIGHT_PATHS,
                },
            ));
        }
        Ok(level)
    }
}
