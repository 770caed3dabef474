//! Edits: each checks its input first (a refused edit changes nothing),
//! then updates the level and the acceleration data together and records
//! the flat arrays it changed. A moved or added instance keeps its mesh's
//! bottom level; the top level is rebuilt.

use accel::Dirty;
use glam::{DAffine3, DMat3};
use scene::level::{f32_safe, link_travels, within_world};
use scene::{Instance, LinkMapping, Placement, PortalLink};

use crate::{World, WorldError};

impl World {
    /// Places `instance` last and returns its index. Its `world_from_object`
    /// is made from its `placement`; its mesh must be one the level has
    /// loaded. A portal stays unlinked until [`World::link`].
    pub fn add_instance(&mut self, mut instance: Instance) -> Result<usize, WorldError> {
        let count = self.level.meshes.len();
        if instance.mesh >= count {
            return Err(WorldError::NoMesh {
                mesh: instance.mesh,
                count,
            });
        }
        if let Some(name) = &instance.name {
            self.check_name(name)?;
        }
        instance.world_from_object = self.checked(instance.mesh, &instance.placement)?;
        instance.line = 0;
        let index = self.accel.add_instance(
            instance.mesh,
            instance.world_from_object,
            instance.albedo,
            instance.tint,
            instance.is_portal,
        );
        self.accel.set_mirror(index, instance.mirror);
        self.level.instances.push(instance);
        self.apply_rim(index);
        self.mark(Dirty {
            instances: true,
            links: false,
            tlas: true,
        });
        Ok(index)
    }

    /// The mesh loaded for model `name`, loading it from `dir` (as the
    /// level loader does: `NAME.obj`, else `NAME.ply`) if the level has
    /// none yet. Loading one grows the bottom-level arrays, which no dirty
    /// flag covers: do it before any GPU copy of the world is made.
    pub fn model(&mut self, name: &str, dir: &std::path::Path) -> Result<usize, WorldError> {
        self.model_from(name, &mut scene::level::ModelDir { dir })
    }

    /// [`World::model`], the mesh asked of `models` (files in memory, in a
    /// browser) rather than a folder.
    pub fn model_from(
        &mut self,
        name: &str,
        models: &mut dyn scene::level::ModelSource,
    ) -> Result<usize, WorldError> {
        if let Some(i) = self.level.mesh_names.iter().position(|n| n == name) {
            return Ok(i);
        }
        let mesh = models.mesh(name).map_err(|e| WorldError::Model {
            name: name.to_string(),
            message: e.to_string(),
        })?;
        let total: usize = self.level.meshes.iter().map(|m| m.triangles.len()).sum();
        if total + mesh.triangles.len() > scene::limits::MAX_TRIANGLES {
            return Err(WorldError::Model {
                name: name.to_string(),
                message: "the level's models would pass the triangle limit".into(),
            });
        }
        self.accel.add_mesh(&mesh, accel::BuildQuality::default());
        self.level.meshes.push(mesh);
        self.level.mesh_names.push(name.to_string());
        self.mark(Dirty::ALL);
        Ok(self.level.meshes.len() - 1)
    }

    /// Moves, turns or scales instance `index`.
    pub fn move_instance(&mut self, index: usize, placement: Placement) -> Result<(), WorldError> {
        self.check_index(index)?;
        let x = self.checked(self.level.instances[index].mesh, &placement)?;
        let links = self.links_of(index);
        for &l in &links {
            let link = &self.level.links[l];
            let at = |i: usize| {
                if i == index {
                    x
                } else {
                    self.level.instances[i].world_from_object
                }
            };
            check_mapping(link.a, link.b, at(link.a), at(link.b), link.rotation)?;
        }
        let instance = &mut self.level.instances[index];
        instance.placement = placement;
        instance.world_from_object = x;
        self.accel.move_instance(index, x);
        self.apply_rim(index);
        self.mark(Dirty {
            instances: true,
            links: !links.is_empty(),
            tlas: true,
        });
        Ok(())
    }

    /// Removes instance `index` and the link it is in; later instances
    /// move down by one.
    pub fn remove_instance(&mut self, index: usize) -> Result<(), WorldError> {
        self.check_index(index)?;
        self.level.links.retain(|l| l.a != index && l.b != index);
        let shift = |i: usize| if i > index { i - 1 } else { i };
        for link in &mut self.level.links {
            link.a = shift(link.a);
            link.b = shift(link.b);
        }
        self.level.instances.remove(index);
        self.balls.retain(|b| b.instance != index);
        for ball in &mut self.balls {
            ball.instance = shift(ball.instance);
            ball.ignoring = match ball.ignoring {
                i if i == index as u32 => trace::NO_INSTANCE,
                i if i != trace::NO_INSTANCE && i > index as u32 => i - 1,
                i => i,
            };
        }
        self.accel.relink(self.unshifted_pairs(index));
        self.accel.remove_instance(index);
        self.mark(Dirty::ALL);
        Ok(())
    }

    /// Links portals `a` and `b` with `mapping`; a link either was in
    /// before is dropped.
    pub fn link(&mut self, a: usize, b: usize, mapping: LinkMapping) -> Result<(), WorldError> {
        for i in [a, b] {
            self.check_index(i)?;
            if !self.level.instances[i].is_portal {
                return Err(WorldError::NotAPortal(i));
            }
        }
        if a == b {
            return Err(WorldError::SelfLink(a));
        }
        let rotation = mapping.rotation();
        let x = |i: usize| self.level.instances[i].world_from_object;
        check_mapping(a, b, x(a), x(b), rotation)?;
        self.level
            .links
            .retain(|l| ![a, b].contains(&l.a) && ![a, b].contains(&l.b));
        self.level.links.push(PortalLink {
            a,
            b,
            mapping,
            rotation,
        });
        self.relink();
        Ok(())
    }

    /// Swaps every doorway link to the window mapping and every window
    /// link to the doorway (the seed's two mappings); links with their own
    /// rotation stay. Returns how many links changed. Only the link arrays
    /// are rewritten.
    pub fn swap_doorway_and_window(&mut self) -> Result<usize, WorldError> {
        let swaps: Vec<(usize, usize, LinkMapping)> = self
            .level
            .links
            .iter()
            .filter_map(|l| match l.mapping {
                LinkMapping::Doorway => Some((l.a, l.b, LinkMapping::Window)),
                LinkMapping::Window => Some((l.a, l.b, LinkMapping::Doorway)),
                LinkMapping::Euler(_) => None,
            })
            .collect();
        for &(a, b, mapping) in &swaps {
            self.link(a, b, mapping)?;
        }
        Ok(swaps.len())
    }

    /// Drops the link portal `index` is in; returns whether there was one.
    pub fn unlink(&mut self, index: usize) -> Result<bool, WorldError> {
        self.check_index(index)?;
        let before = self.level.links.len();
        self.level.links.retain(|l| l.a != index && l.b != index);
        let unlinked = self.level.links.len() != before;
        if unlinked {
            self.relink();
        }
        Ok(unlinked)
    }

    /// Places a portal (`instance` with `is_portal` set) and links it to
    /// `other` with `mapping`; returns its index. Everything is checked
    /// before anything changes.
    pub fn place_portal(
        &mut self,
        mut instance: Instance,
        other: usize,
        mapping: LinkMapping,
    ) -> Result<usize, WorldError> {
        self.check_index(other)?;
        if !self.level.instances[other].is_portal {
            return Err(WorldError::NotAPortal(other));
        }
        if instance.mesh >= self.level.meshes.len() {
            return Err(WorldError::NoMesh {
                mesh: instance.mesh,
                count: self.level.meshes.len(),
            });
        }
        let index = self.level.instances.len();
        let x = self.checked(instance.mesh, &instance.placement)?;
        let x_other = self.level.instances[other].world_from_object;
        check_mapping(index, other, x, x_other, mapping.rotation())?;
        instance.is_portal = true;
        let index = self.add_instance(instance)?;
        self.link(index, other, mapping)?;
        Ok(index)
    }

    fn relink(&mut self) {
        let pairs = self
            .level
            .links
            .iter()
            .map(|l| (l.a, l.b, l.rotation))
            .collect();
        self.accel.relink(pairs);
        self.mark(Dirty {
            instances: true,
            links: true,
            tlas: false,
        });
    }

    /// The level's pairs in the numbering from before instance `removed`
    /// was taken out (what the acceleration data still uses).
    fn unshifted_pairs(&self, removed: usize) -> Vec<(usize, usize, DMat3)> {
        let unshift = |i: usize| if i >= removed { i + 1 } else { i };
        self.level
            .links
            .iter()
            .map(|l| (unshift(l.a), unshift(l.b), l.rotation))
            .collect()
    }

    fn links_of(&self, index: usize) -> Vec<usize> {
        (0..self.level.links.len())
            .filter(|&l| self.level.links[l].a == index || self.level.links[l].b == index)
            .collect()
    }

    pub(crate) fn mark(&mut self, dirty: Dirty) {
        self.dirty = self.dirty.union(dirty);
    }

    fn check_index(&self, index: usize) -> Result<(), WorldError> {
        let count = self.level.instances.len();
        if index >= count {
            return Err(WorldError::NoInstance { index, count });
        }
        Ok(())
    }

    /// The loader's name rules, plus what a saved line could not hold.
    fn check_name(&self, name: &str) -> Result<(), WorldError> {
        let ok = !name.is_empty()
            && !name.bytes().all(|b| b.is_ascii_digit())
            && !name.contains([',', '='])
            && !name.chars().any(char::is_whitespace)
            && self
                .level
                .instances
                .iter()
                .all(|i| i.name.as_deref() != Some(name));
        if ok {
            Ok(())
        } else {
            Err(WorldError::BadName(name.to_string()))
        }
    }
}

impl World {
    /// The transform placing `mesh` at `p`, if the loader would accept
    /// it: finite, no zero scale, (with its inverse) within f32's safe
    /// range, and the placed mesh within the level's world bound.
    fn checked(&self, mesh: usize, p: &Placement) -> Result<DAffine3, WorldError> {
        let finite = [p.position, p.rotation_deg, p.scale]
            .iter()
            .flatten()
            .all(|v| v.is_finite());
        let x = p.world_from_object();
        let ok = finite
            && !p.scale.contains(&0.0)
            && f32_safe(x)
            && f32_safe(x.inverse())
            && within_world(&self.level.meshes[mesh], x);
        if ok {
            Ok(x)
        } else {
            Err(WorldError::BadPlacement {
                position: p.position,
                rotation_deg: p.rotation_deg,
                scale: p.scale,
            })
        }
    }
}

/// The loader's link check ([`link_travels`]) on `M = X_b · R · X_a⁻¹`.
fn check_mapping(
    a: usize,
    b: usize,
    xa: DAffine3,
    xb: DAffine3,
    rotation: DMat3,
) -> Result<(), WorldError> {
    let m = xb * DAffine3::from_mat3(rotation) * xa.inverse();
    if link_travels(m) {
        Ok(())
    } else {
        Err(WorldError::BadLink { a, b })
    }
}
