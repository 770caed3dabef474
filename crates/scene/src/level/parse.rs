//! The level text format: the seed's Figure 5 plus raygate's extensions
//! (`levels/README.md`). One pass over the lines; links are resolved at the
//! end because they may name instances placed further down.

use std::collections::HashMap;
use std::path::Path;

use glam::{DMat3, Vec3};

use super::error::{LevelError, LevelErrorKind as K};
use super::models::{ModelDir, ModelError, ModelSource};
use super::{CameraSpec, Fog, Instance, Level, PointLight, PortalLink};
use crate::mesh::Mesh;
use crate::unity;

/// The tracer shades with at most this many point lights.
pub const MAX_LIGHTS: usize = 4;

const KEYS: [&str; 7] = [
    "ModelCount",
    "Link",
    "Light",
    "Ambient",
    "Fog",
    "Terminal",
    "Camera",
];
const TRANSFORM: [&str; 9] = [
    "position x",
    "position y",
    "position z",
    "rotation x",
    "rotation y",
    "rotation z",
    "scale x",
    "scale y",
    "scale z",
];

pub fn load(path: &Path) -> Result<Level, LevelError> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| LevelError::Read {
        file: file.clone(),
        message: e.to_string(),
    })?;
    let model_dir = path.parent().unwrap_or(Path::new("")).join("models");
    parse(&bytes, &file, &mut ModelDir { dir: &model_dir })
}

pub fn parse<'a>(
    bytes: &'a [u8],
    file: &'a str,
    models: &'a mut dyn ModelSource,
) -> Result<Level, LevelError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        // The prefix up to the bad byte is valid UTF-8 by definition.
        let good = std::str::from_utf8(&bytes[..e.valid_up_to()]).unwrap_or_default();
        let last = good.rsplit('\n').next().unwrap_or_default();
        LevelError::At {
            file: file.to_string(),
            line: good.matches('\n').count() + 1,
            column: last.chars().count() + 1,
            kind: K::NotUtf8,
        }
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut p = Parser {
        file,
        models,
        name: None,
        meshes: Vec::new(),
        mesh_names: Vec::new(),
        mesh_of: HashMap::new(),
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
        model_count: None,
        seen: HashMap::new(),
    };
    for (i, raw) in text.lines().enumerate() {
        let line = Line {
            file,
            number: i + 1,
            end: raw.chars().count() + 1,
        };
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

#[derive(Clone, Copy)]
struct Tok<'a> {
    text: &'a str,
    col: usize,
}

/// Whitespace-separated tokens of `s`; columns are 1-based and count `base`
/// characters before `s`.
fn tokens(s: &str, base: usize) -> Vec<Tok<'_>> {
    let mut out = Vec::new();
    let mut start = None;
    for (col, (byte, ch)) in s.char_indices().enumerate() {
        match (ch.is_whitespace(), start) {
            (true, Some((b, c))) => {
                out.push(Tok {
                    text: &s[b..byte],
                    col: base + c + 1,
                });
                start = None;
            }
            (false, None) => start = Some((byte, col)),
            _ => {}
        }
    }
    if let Some((b, c)) = start {
        out.push(Tok {
            text: &s[b..],
            col: base + c + 1,
        });
    }
    out
}

fn quote(s: &str) -> String {
    format!("\"{s}\"")
}

/// Where we are, for errors.
struct Line<'a> {
    file: &'a str,
    number: usize,
    /// Column just past the last character.
    end: usize,
}

impl Line<'_> {
    fn err(&self, column: usize, kind: K) -> LevelError {
        LevelError::At {
            file: self.file.to_string(),
            line: self.number,
            column,
            kind,
        }
    }

    fn expected(&self, column: usize, expected: impl Into<String>, found: String) -> LevelError {
        self.err(
            column,
            K::Expected {
                expected: expected.into(),
                found,
            },
        )
    }

    fn number(&self, tok: Tok, what: &str) -> Result<f64, LevelError> {
        match tok.text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(self.err(
                tok.col,
                K::NotFinite {
                    what: what.to_string(),
                    found: tok.text.to_string(),
                },
            )),
            Err(_) => Err(self.expected(tok.col, format!("a number for {what}"), quote(tok.text))),
        }
    }

    /// A number in `range`, reported as `what`.
    fn ranged(&self, tok: Tok, what: &str, range: (f64, f64)) -> Result<f64, LevelError> {
        let v = self.number(tok, what)?;
        if v < range.0 || v > range.1 {
            let expected = if range.1.is_finite() {
                format!("{what} in {}..{}", range.0, range.1)
            } else {
                format!("{what} of at least {}", range.0)
            };
            return Err(self.expected(tok.col, expected, quote(tok.text)));
        }
        Ok(v)
    }

    /// Between `required` and `names.len()` numbers after `key`.
    fn numbers(
        &self,
        key: &str,
        toks: &[Tok],
        names: &[&str],
        required: usize,
    ) -> Result<Vec<f64>, LevelError> {
        if toks.len() < required || toks.len() > names.len() {
            let col = toks.get(names.len()).map_or(self.end, |t| t.col);
            let count = if required == names.len() {
                required.to_string()
            } else {
                format!("{required} or {}", names.len())
            };
            return Err(self.expected(
                col,
                format!("{count} numbers after {key}: ({})", names.join(" ")),
                toks.len().to_string(),
            ));
        }
        toks.iter()
            .zip(names)
            .map(|(t, n)| self.number(*t, &format!("{key} {n}")))
            .collect()
    }

    /// Three numbers in 0..1 (or at least 0 when `unbounded`), as a colour.
    fn colour(&self, key: &str, toks: &[Tok], unbounded: bool) -> Result<Vec3, LevelError> {
        let range = (0.0, if unbounded { f64::INFINITY } else { 1.0 });
        let mut c = [0.0; 3];
        for (i, (t, n)) in toks.iter().zip(["r", "g", "b"]).enumerate() {
            c[i] = self.ranged(*t, &format!("{key} {n}"), range)? as f32;
        }
        Ok(Vec3::from_array(c))
    }
}

/// `rx,ry,rz` in degrees; each part is reported at its own column.
fn link_euler(line: &Line, m: Tok) -> Result<[f64; 3], LevelError> {
    let parts: Vec<&str> = m.text.split(',').collect();
    if parts.len() != 3 {
        let expected = "doorway, window or rx,ry,rz (degrees, Unity convention)";
        return Err(line.expected(m.col, expected, quote(m.text)));
    }
    let mut deg = [0.0; 3];
    let mut col = m.col;
    for (i, (part, n)) in parts.iter().zip(["rx", "ry", "rz"]).enumerate() {
        deg[i] = line.number(Tok { text: part, col }, &format!("Link rotation {n}"))?;
        col += part.chars().count() + 1;
    }
    Ok(deg)
}

/// A `% Link:` line, resolved once every instance is known.
struct PendingLink<'a> {
    line: usize,
    a: Tok<'a>,
    b: Tok<'a>,
    rotation: DMat3,
}

struct Parser<'a> {
    file: &'a str,
    models: &'a mut dyn ModelSource,
    name: Option<String>,
    meshes: Vec<Mesh>,
    mesh_names: Vec<String>,
    mesh_of: HashMap<String, usize>,
    instances: Vec<Instance>,
    names: HashMap<String, usize>,
    links: Vec<PendingLink<'a>>,
    lights: Vec<PointLight>,
    ambient: f32,
    fog: Fog,
    terminal: Option<Vec3>,
    camera: Option<CameraSpec>,
    /// Declared count, with the line and column of its value.
    model_count: Option<(usize, usize, usize)>,
    /// Line each single-use key was first given on.
    seen: HashMap<&'static str, usize>,
}

impl<'a> Parser<'a> {
    fn at(&self, line: usize, column: usize, kind: K) -> LevelError {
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

    fn key(&mut self, line: &Line, raw: &'a str) -> Result<(), LevelError> {
        let col_of = |byte: usize| raw[..byte].chars().count() + 1;
        let after = raw.len() - raw.trim_start().len() + 1; // just past '%'
        let rest = &raw[after..];
        let Some(colon) = rest.find(':') else {
            let first = tokens(rest, col_of(after) - 1);
            let found = first
                .first()
                .map_or("end of line".into(), |t| quote(t.text));
            let col = first.first().map_or(line.end, |t| t.col);
            return Err(line.expected(col, "\"% Key: value\"", found));
        };
        let key_text = rest[..colon].trim();
        let key_col = col_of(after + (colon - rest[..colon].trim_start().len()));
        let values = tokens(&rest[colon + 1..], col_of(after + colon + 1) - 1);
        let Some(&key) = KEYS.iter().find(|k| k.eq_ignore_ascii_case(key_text)) else {
            return Err(line.err(
                key_col,
                K::UnknownKey {
                    key: key_text.to_string(),
                },
            ));
        };
        if !matches!(key, "Link" | "Light") {
            if let Some(&first_line) = self.seen.get(key) {
                return Err(line.err(
                    key_col,
                    K::DuplicateKey {
                        key: key.to_string(),
                        first_line,
                    },
                ));
            }
            self.seen.insert(key, line.number);
        }
        match key {
            "ModelCount" => self.model_count(line, &values),
            "Link" => self.link(line, &values),
            "Light" => self.light(line, key_col, &values),
            "Ambient" => {
                line.numbers(key, &values, &["a"], 1)?;
                self.ambient = line.ranged(values[0], "Ambient a", (0.0, 1.0))? as f32;
                Ok(())
            }
            "Fog" => {
                line.numbers(key, &values, &["r", "g", "b", "per_hop"], 3)?;
                let colour = line.colour(key, &values, false)?;
                let per_hop = match values.get(3) {
                    Some(t) => line.ranged(*t, "Fog per_hop", (0.0, 1.0))? as f32,
                    None => 0.0,
                };
                self.fog = Fog { colour, per_hop };
                Ok(())
            }
            "Terminal" => {
                line.numbers(key, &values, &["r", "g", "b"], 3)?;
                self.terminal = Some(line.colour(key, &values, false)?);
                Ok(())
            }
            _ => self.camera(line, key_col, &values),
        }
    }

    fn model_count(&mut self, line: &Line, values: &[Tok]) -> Result<(), LevelError> {
        let expected = "one whole number after ModelCount";
        match values {
            [t] => match t.text.parse::<usize>() {
                Ok(n) => {
                    self.model_count = Some((n, line.number, t.col));
                    Ok(())
                }
                Err(_) => Err(line.expected(t.col, expected, quote(t.text))),
            },
            [] => Err(line.expected(line.end, expected, "end of line".into())),
            [_, extra, ..] => Err(line.expected(extra.col, expected, quote(extra.text))),
        }
    }

    fn link(&mut self, line: &Line, values: &[Tok<'a>]) -> Result<(), LevelError> {
        let expected = "two portals and an optional doorway, window or rx,ry,rz after Link";
        let (a, b, mapping) = match values {
            [a, b] => (*a, *b, None),
            [a, b, m] => (*a, *b, Some(*m)),
            [_, _, _, extra, ..] => {
                return Err(line.expected(extra.col, expected, quote(extra.text)));
            }
            _ => return Err(line.expected(line.end, expected, "end of line".into())),
        };
        let rotation = match mapping {
            None => PortalLink::doorway_rotation(),
            Some(m) if m.text == "doorway" => PortalLink::doorway_rotation(),
            Some(m) if m.text == "window" => DMat3::IDENTITY,
            Some(m) => unity::rotation(link_euler(line, m)?),
        };
        self.links.push(PendingLink {
            line: line.number,
            a,
            b,
            rotation,
        });
        Ok(())
    }

    fn light(&mut self, line: &Line, key_col: usize, values: &[Tok]) -> Result<(), LevelError> {
        if self.lights.len() == MAX_LIGHTS {
            return Err(line.err(key_col, K::TooManyLights { max: MAX_LIGHTS }));
        }
        let v = line.numbers("Light", values, &["x", "y", "z", "r", "g", "b"], 6)?;
        self.lights.push(PointLight {
            position: unity::point([v[0], v[1], v[2]]),
            colour: line.colour("Light", &values[3..], true)?,
        });
        Ok(())
    }

    fn camera(&mut self, line: &Line, key_col: usize, values: &[Tok]) -> Result<(), LevelError> {
        let names = ["ex", "ey", "ez", "tx", "ty", "tz", "fov_deg"];
        let v = line.numbers("Camera", values, &names, 6)?;
        let fov_deg = match values.get(6) {
            Some(t) => {
                let fov = line.number(*t, "Camera fov_deg")?;
                if !crate::camera::fov_ok(fov) {
                    return Err(line.expected(t.col, crate::camera::FOV_RULE, quote(t.text)));
                }
                fov
            }
            None => crate::camera::DEFAULT_FOV_DEG,
        };
        let eye = unity::point([v[0], v[1], v[2]]);
        let target = unity::point([v[3], v[4], v[5]]);
        if !crate::camera::look_ok(eye, target) {
            return Err(line.expected(
                key_col,
                crate::camera::TARGET_RULE,
                "the same point".into(),
            ));
        }
        self.camera = Some(CameraSpec {
            eye,
            target,
            fov_deg,
        });
        Ok(())
    }

    fn instance(&mut self, line: &Line, raw: &str) -> Result<(), LevelError> {
        let toks = tokens(raw, 0);
        let Some((&model, rest)) = toks.split_first() else {
            return Ok(());
        };
        if model.text.contains(['/', '\\', '=']) || model.text.starts_with('.') {
            return Err(line.expected(
                model.col,
                "a model name without path separators",
                quote(model.text),
            ));
        }
        let count = rest
            .iter()
            .position(|t| t.text.contains('='))
            .unwrap_or(rest.len());
        let (nums, attributes) = rest.split_at(count);
        if nums.len() != 9 {
            let col = nums
                .get(9)
                .or(attributes.first())
                .map_or(line.end, |t| t.col);
            return Err(line.err(col, K::NumberCount { found: nums.len() }));
        }
        let mut v = [0.0; 9];
        for (i, (t, what)) in nums.iter().zip(TRANSFORM).enumerate() {
            v[i] = line.number(*t, what)?;
        }
        for (i, axis) in ['x', 'y', 'z'].into_iter().enumerate() {
            if v[6 + i] == 0.0 {
                return Err(line.err(nums[6 + i].col, K::ZeroScale { axis }));
            }
        }
        let world_from_object =
            unity::world_from_object([v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]);
        if !world_from_object.is_finite() || !world_from_object.inverse().is_finite() {
            return Err(line.err(nums[6].col, K::BadTransform));
        }

        let mut instance = Instance {
            mesh: 0,
            world_from_object,
            albedo: Vec3::splat(0.8),
            is_portal: model.text.to_ascii_lowercase().starts_with("portal"),
            tint: 0.0,
            name: None,
            line: line.number,
        };
        self.attributes(line, attributes, &mut instance)?;
        instance.mesh = self.mesh(line, model)?;
        if let Some(name) = &instance.name {
            self.names.insert(name.clone(), self.instances.len());
        }
        self.instances.push(instance);
        Ok(())
    }

    fn attributes(
        &self,
        line: &Line,
        toks: &[Tok],
        instance: &mut Instance,
    ) -> Result<(), LevelError> {
        let mut seen: Vec<&str> = Vec::new();
        for t in toks {
            let bad = |expected: &str| {
                line.err(
                    t.col,
                    K::BadAttribute {
                        attribute: t.text.to_string(),
                        expected: expected.to_string(),
                    },
                )
            };
            let Some((key, value)) = t.text.split_once('=') else {
                return Err(bad("key=value after the 9 numbers"));
            };
            if seen.contains(&key) {
                return Err(bad("each attribute at most once"));
            }
            seen.push(key);
            match key {
                "albedo" => {
                    // NaN fails the range test too.
                    let parts: Vec<Option<f32>> = value
                        .split(',')
                        .map(|s| s.parse().ok().filter(|c| (0.0..=1.0).contains(c)))
                        .collect();
                    match parts[..] {
                        [Some(r), Some(g), Some(b)] => instance.albedo = Vec3::new(r, g, b),
                        _ => return Err(bad("albedo=r,g,b with three numbers in 0..1")),
                    }
                }
                "name" => {
                    let ok = !value.is_empty()
                        && !value.bytes().all(|b| b.is_ascii_digit())
                        && !value.contains(',');
                    if !ok {
                        return Err(bad("name=ID with an ID that is not a number"));
                    }
                    if let Some(&i) = self.names.get(value) {
                        return Err(line.err(
                            t.col,
                            K::DuplicateName {
                                name: value.to_string(),
                                first_line: self.instances[i].line,
                            },
                        ));
                    }
                    instance.name = Some(value.to_string());
                }
                "portal" => {
                    instance.is_portal = match value {
                        "true" => true,
                        "false" => false,
                        _ => return Err(bad("portal=true or portal=false")),
                    };
                }
                "tint" => match value.parse::<f32>() {
                    Ok(v) if (0.0..=1.0).contains(&v) => instance.tint = v,
                    _ => return Err(bad("tint=t with t in 0..1")),
                },
                _ => return Err(bad("one of albedo=, name=, portal=, tint=")),
            }
        }
        Ok(())
    }

    /// Index of `model`'s mesh, loading it on first use.
    fn mesh(&mut self, line: &Line, model: Tok) -> Result<usize, LevelError> {
        if let Some(&i) = self.mesh_of.get(model.text) {
            return Ok(i);
        }
        let mesh = self.models.mesh(model.text).map_err(|e| {
            let name = model.text.to_string();
            let kind = match e {
                ModelError::NotFound { tried } => K::UnknownModel { model: name, tried },
                ModelError::Mesh(error) => K::Mesh { model: name, error },
            };
            line.err(model.col, kind)
        })?;
        self.meshes.push(mesh);
        self.mesh_names.push(model.text.to_string());
        self.mesh_of
            .insert(model.text.to_string(), self.meshes.len() - 1);
        Ok(self.meshes.len() - 1)
    }

    /// `model (instance i, line n)`, or the instance's name in quotes.
    fn describe(&self, i: usize) -> String {
        let inst = &self.instances[i];
        let label = match &inst.name {
            Some(name) => quote(name),
            None => self.mesh_names[inst.mesh].clone(),
        };
        format!("{label} (instance {i}, line {})", inst.line)
    }

    fn resolve(&self, line: usize, tok: Tok) -> Result<usize, LevelError> {
        let count = self.instances.len();
        let index = self
            .names
            .get(tok.text)
            .copied()
            .or_else(|| tok.text.parse::<usize>().ok());
        let Some(i) = index.filter(|&i| i < count) else {
            return Err(self.at(
                line,
                tok.col,
                K::UnknownInstance {
                    reference: tok.text.to_string(),
                    count,
                },
            ));
        };
        if !self.instances[i].is_portal {
            return Err(self.at(
                line,
                tok.col,
                K::NotAPortal {
                    instance: self.describe(i),
                },
            ));
        }
        Ok(i)
    }

    /// Explicit links first, then the seed's rule: remaining portals pair up
    /// in file order with the doorway mapping.
    fn resolve_links(&self) -> Result<Vec<PortalLink>, LevelError> {
        let mut linked_on: Vec<Option<usize>> = vec![None; self.instances.len()];
        let mut links = Vec::new();
        for l in &self.links {
            let a = self.resolve(l.line, l.a)?;
            let b = self.resolve(l.line, l.b)?;
            if a == b {
                return Err(self.at(
                    l.line,
                    l.b.col,
                    K::SelfLink {
                        portal: self.describe(a),
                    },
                ));
            }
            for (i, tok) in [(a, l.a), (b, l.b)] {
                if let Some(first_line) = linked_on[i] {
                    let portal = self.describe(i);
                    return Err(self.at(l.line, tok.col, K::LinkedTwice { portal, first_line }));
                }
                linked_on[i] = Some(l.line);
            }
            links.push(PortalLink {
                a,
                b,
                rotation: l.rotation,
            });
        }
        let unlinked: Vec<usize> = (0..self.instances.len())
            .filter(|&i| self.instances[i].is_portal && linked_on[i].is_none())
            .collect();
        if let (true, Some(&last)) = (unlinked.len() % 2 == 1, unlinked.last()) {
            let kind = K::UnpairedPortal {
                portal: self.describe(last),
                unlinked: unlinked.len(),
            };
            return Err(self.at(self.instances[last].line, 1, kind));
        }
        for pair in unlinked.chunks_exact(2) {
            links.push(PortalLink {
                a: pair[0],
                b: pair[1],
                rotation: PortalLink::doorway_rotation(),
            });
        }
        Ok(links)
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
        };
        if level.lights.is_empty() {
            level.lights.push(level.default_light());
        }
        Ok(level)
    }
}
