//! The level text format: the seed's Figure 5 plus raygate's extensions
//! (`levels/README.md`). A pure function of the file's bytes and a
//! [`ModelSource`]: one pass over the lines (keys in `keys`, instances in
//! `instance`), links resolved at the end (`links`) because they may name
//! instances placed further down.

use std::collections::HashMap;
use std::path::Path;

use glam::Vec3;

use super::error::{LevelError, LevelErrorKind as K};
use super::links::PendingLink;
use super::models::ModelSource;
use super::tokens::Line;
use super::{CameraSpec, Fog, Instance, Level, PointLight};
use crate::limits::{MAX_LEVEL_BYTES, MAX_LIGHT_PATHS, MAX_LINE_BYTES, light_paths};
use crate::mesh::Mesh;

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
            p.key(&line, raw)?;
        } else if !body.is_empty() {
            p.instance(&line, raw)?;
        }
    }
    p.finish()
}

/// A level file past [`MAX_LEVEL_BYTES`].
pub(super) fn too_large(file: &str, max: u64) -> LevelError {
    LevelError::Read {
        file: file.to_string(),
        message: format!("larger than {max} bytes: expected a level file"),
    }
}

/// The text, or where its first byte that is not UTF-8 is.
fn utf8<'a>(bytes: &'a [u8], file: &str) -> Result<&'a str, LevelError> {
    std::str::from_utf8(bytes).map_err(|e| {
        // The prefix up to the bad byte is valid UTF-8 by definition.
        let good = std::str::from_utf8(&bytes[..e.valid_up_to()]).unwrap_or_default();
        let last = good.rsplit('\n').next().unwrap_or_default();
        LevelError::At {
            file: file.to_string(),
            line: good.matches('\n').count() + 1,
            column: last.chars().count() + 1,
            kind: K::NotUtf8,
        }
    })
}

/// Everything gathered so far; the line handlers live beside the parts of
/// the format they read.
pub(super) struct Parser<'a> {
    pub file: &'a str,
    pub models: &'a mut dyn ModelSource,
    pub name: Option<String>,
    pub meshes: Vec<Mesh>,
    pub mesh_names: Vec<String>,
    pub mesh_of: HashMap<String, usize>,
    /// Triangles of all distinct meshes so far.
    pub triangles: usize,
    pub instances: Vec<Instance>,
    pub names: HashMap<String, usize>,
    pub links: Vec<PendingLink<'a>>,
    pub lights: Vec<PointLight>,
    pub ambient: f32,
    pub fog: Fog,
    pub terminal: Option<Vec3>,
    pub camera: Option<CameraSpec>,
    pub portal_size: Option<[f64; 2]>,
    pub shadows: bool,
    pub light_hops: u32,
    pub bounces: u32,
    pub portal_rim: Option<[Vec3; 2]>,
    /// Line and column of `% LightHops:`'s value, for the light-path cap.
    pub light_hops_at: Option<(usize, usize)>,
    /// Declared count, with the line and column of its value.
    pub model_count: Option<(usize, usize, usize)>,
    /// Line each single-use key was first given on.
    pub seen: HashMap<&'static str, usize>,
}

impl<'a> Parser<'a> {
    fn new(file: &'a str, models: &'a mut dyn ModelSource) -> Self {
        Parser {
            file,
            models,
            name: None,
            meshes: Vec::new(),
            mesh_names: Vec::new(),
            mesh_of: HashMap::new(),
            triangles: 0,
            instances: Vec::new(),
            names: HashMap::new(),
            links: Vec::new(),
            lights: Vec::new(),
            ambient: 0.1,
            fog: Fog {
                colour: Vec3::ZERO,
                per_hop: 0.0,
            },
            terminal: None,
            camera: None,
            portal_size: None,
            shadows: true,
            light_hops: super::DEFAULT_LIGHT_HOPS,
            bounces: 0,
            portal_rim: Some(super::rim::DEFAULT_PORTAL_RIM),
            light_hops_at: None,
            model_count: None,
            seen: HashMap::new(),
        }
    }

    pub fn at(&self, line: usize, column: usize, kind: K) -> LevelError {
        LevelError::At {
            file: self.file.to_string(),
            line,
            column,
            kind,
        }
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
        let found = self.instances.len();
        match self.model_count {
            Some((declared, line, col)) if declared != found => {
                return Err(self.at(line, col, K::ModelCount { declared, found }));
            }
            _ => {}
        }
        if self.instances.is_empty() {
            return Err(self.at(1, 1, K::Empty));
        }
        let links = self.resolve_links()?;
        let name = self.name.unwrap_or_else(|| {
            Path::new(self.file)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default()
        });
        let mut level = Level {
            name,
            meshes: self.meshes,
            mesh_names: self.mesh_names,
            instances: self.instances,
            links,
            lights: self.lights,
            ambient: self.ambient,
            fog: self.fog,
            terminal: self.terminal.unwrap_or(self.fog.colour),
            camera: self.camera,
            portal_size: self.portal_size,
            shadows: self.shadows,
            light_hops: self.light_hops,
            bounces: self.bounces,
            portal_rim: self.portal_rim,
            frame: crate::LevelFrame::Unity,
        };
        if level.lights.is_empty() {
            level.lights.push(level.default_light());
        }
        let paths = |hops| light_paths(level.lights.len(), level.links.len(), hops);
        if self.light_hops_at.is_none() {
            // The default asks for no more than the cap allows.
            while paths(level.light_hops) > MAX_LIGHT_PATHS {
                level.light_hops -= 1;
            }
        }
        let paths = paths(level.light_hops);
        if paths > MAX_LIGHT_PATHS {
            let (line, column) = self.light_hops_at.unwrap_or((1, 1));
            return Err(LevelError::At {
                file: self.file.to_string(),
                line,
                column,
                kind: K::TooManyLightPaths {
                    hops: level.light_hops,
                    pairs: level.links.len(),
                    lights: level.lights.len(),
                    paths,
                    max: MAX_LIGHT_PATHS,
                },
            });
        }
        Ok(level)
    }
}
