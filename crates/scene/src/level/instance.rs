//! Instance lines: `model px py pz rx ry rz sx sy sz [key=value ...]`.

use std::collections::HashMap;

use glam::{DAffine3, Vec3};

use super::error::{LevelError, LevelErrorKind as K};
use super::finite::f32_safe;
use super::geometry::world_box;
use super::models::{ModelError, ModelSource};
use super::tokens::{Line, Tok, tokens};
use super::{Instance, Placement};
use crate::limits::{MAX_TRIANGLES, MAX_WORLD, cut, quote};
use crate::mesh::Mesh;

/// The nine numbers of an instance's placement, as messages name them
/// (also `play --script`'s `set`).
pub const TRANSFORM_FIELDS: [&str; 9] = [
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

/// The instances placed so far and the meshes they use, each model's
/// loaded once from `models`.
pub(super) struct Placed<'a> {
    models: &'a mut dyn ModelSource,
    pub meshes: Vec<Mesh>,
    pub mesh_names: Vec<String>,
    mesh_of: HashMap<String, usize>,
    /// Triangles of all distinct meshes so far.
    triangles: usize,
    pub instances: Vec<Instance>,
    /// `name=` to instance index.
    pub names: HashMap<String, usize>,
}

impl<'a> Placed<'a> {
    pub(super) fn new(models: &'a mut dyn ModelSource) -> Placed<'a> {
        Placed {
            models,
            meshes: Vec::new(),
            mesh_names: Vec::new(),
            mesh_of: HashMap::new(),
            triangles: 0,
            instances: Vec::new(),
            names: HashMap::new(),
        }
    }

    /// `model (instance i, line n)`, or the instance's name in quotes.
    pub(super) fn describe(&self, i: usize) -> String {
        let inst = &self.instances[i];
        let label = match &inst.name {
            Some(name) => quote(name),
            None => cut(&self.mesh_names[inst.mesh]),
        };
        format!("{label} (instance {i}, line {})", inst.line)
    }

    /// One instance line.
    pub(super) fn instance(&mut self, line: &Line, raw: &str) -> Result<(), LevelError> {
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
        let (placement, world_from_object) = transform(line, nums)?;

        let mut instance = Instance {
            mesh: 0,
            world_from_object,
            placement,
            albedo: Vec3::splat(0.8),
            is_portal: model.text.to_ascii_lowercase().starts_with("portal"),
            tint: 0.0,
            mirror: 0.0,
            name: None,
            line: line.number,
        };
        self.attributes(line, attributes, &mut instance)?;
        if instance.is_portal && instance.mirror > 0.0 {
            let col = attributes
                .iter()
                .find(|t| t.text.starts_with("mirror="))
                .map_or(model.col, |t| t.col);
            return Err(line.err(
                col,
                K::BadAttribute {
                    attribute: format!("mirror={}", instance.mirror),
                    expected: "mirror= on a surface that is not a portal (or portal=false)"
                        .to_string(),
                },
            ));
        }
        instance.mesh = self.mesh(line, model)?;
        if !within_world(&self.meshes[instance.mesh], world_from_object) {
            return Err(line.err(nums[0].col, K::BeyondWorld { max: MAX_WORLD }));
        }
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
                "mirror" => match value.parse::<f32>() {
                    Ok(v) if (0.0..=1.0).contains(&v) => instance.mirror = v,
                    _ => return Err(bad("mirror=R with R in 0..1")),
                },
                _ => return Err(bad("one of albedo=, name=, portal=, tint=, mirror=")),
            }
        }
        Ok(())
    }

    /// Index of `model`'s mesh, loading it on first use; refuses a level
    /// whose distinct meshes together pass [`MAX_TRIANGLES`].
    fn mesh(&mut self, line: &Line, model: Tok) -> Result<usize, LevelError> {
        if let Some(&i) = self.mesh_of.get(model.text) {
            return Ok(i);
        }
        let mesh = self.models.mesh(model.text).map_err(|e| {
            let name = model.text.to_string();
            let kind = match e {
                ModelError::NotFound { tried } => K::UnknownModel { model: name, tried },
                ModelError::Mesh(error) => K::Mesh { model: name, error },
                e @ ModelError::NotRegular { .. } => K::ModelNotFile {
                    model: name,
                    message: e.to_string(),
                },
            };
            line.err(model.col, kind)
        })?;
        self.triangles += mesh.triangles.len();
        if self.triangles > MAX_TRIANGLES {
            return Err(line.err(model.col, K::TooManyTriangles { max: MAX_TRIANGLES }));
        }
        self.meshes.push(mesh);
        self.mesh_names.push(model.text.to_string());
        self.mesh_of
            .insert(model.text.to_string(), self.meshes.len() - 1);
        Ok(self.meshes.len() - 1)
    }
}

/// The nine numbers as an object-to-world transform that, like its
/// inverse, stays finite in `f32`.
fn transform(line: &Line, nums: &[Tok]) -> Result<(Placement, DAffine3), LevelError> {
    let mut v = [0.0; 9];
    for (i, (t, what)) in nums.iter().zip(TRANSFORM_FIELDS).enumerate() {
        v[i] = line.number(*t, what)?;
    }
    for (i, axis) in ['x', 'y', 'z'].into_iter().enumerate() {
        if v[6 + i] == 0.0 {
            return Err(line.err(nums[6 + i].col, K::ZeroScale { axis }));
        }
    }
    let placement = Placement {
        position: [v[0], v[1], v[2]],
        rotation_deg: [v[3], v[4], v[5]],
        scale: [v[6], v[7], v[8]],
    };
    let x = placement.world_from_object();
    if !f32_safe(x) || !f32_safe(x.inverse()) {
        return Err(line.err(nums[6].col, K::BadTransform));
    }
    Ok((placement, x))
}

/// Whether `mesh` placed by `x` stays within ±[`MAX_WORLD`].
pub fn within_world(mesh: &Mesh, x: DAffine3) -> bool {
    let (lo, hi) = world_box(mesh, x);
    let reach = lo.abs().max(hi.abs());
    reach.is_finite() && reach.max_element() <= MAX_WORLD
}
