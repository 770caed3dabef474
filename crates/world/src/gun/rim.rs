//! Which instances show a rim: the gun's two portals (named `portal1` and
//! `portal2`, of the gun's quad model), in the level's `% PortalRim:`
//! colours, so that a player sees where they are whatever they show.

use glam::Vec3;
use scene::Level;

use super::PORTAL_MODEL;
use crate::World;

/// A rim's width as a fraction of the portal's shorter side: thin enough
/// to leave the view through it, wide enough to see at a distance, and
/// the same look at any `% PortalSize:`.
const RIM_FRACTION: f64 = 0.06;

/// The rim colour and width (level units) of instance `index`, if it is
/// one of the gun's portals and the level has rims on.
fn rim_of(level: &Level, index: usize) -> Option<(Vec3, f32)> {
    let colours = level.portal_rim?;
    let inst = &level.instances[index];
    let colour = match inst.name.as_deref()? {
        "portal1" => colours[0],
        "portal2" => colours[1],
        _ => return None,
    };
    if level.mesh_names.get(inst.mesh).map(String::as_str) != Some(PORTAL_MODEL) {
        return None;
    }
    let [w, h, _] = inst.placement.scale;
    Some((colour, (RIM_FRACTION * w.abs().min(h.abs())) as f32))
}

impl World {
    /// Gives instance `index` the rim [`rim_of`] says, or none.
    pub(crate) fn apply_rim(&mut self, index: usize) {
        let (colour, width) = rim_of(&self.level, index).unwrap_or((Vec3::ZERO, 0.0));
        self.accel.set_rim(index, colour, width);
    }

    /// Takes instance `index`'s rim away until its next edit: for a
    /// comparison with the same view without rims.
    pub fn clear_rim(&mut self, index: usize) {
        self.accel.set_rim(index, Vec3::ZERO, 0.0);
        self.mark(accel::Dirty::ALL);
    }

    /// [`World::apply_rim`] for every instance: after a build.
    pub(crate) fn apply_rims(&mut self) {
        for index in 0..self.level.instances.len() {
            self.apply_rim(index);
        }
    }
}
