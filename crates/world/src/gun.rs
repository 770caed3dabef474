//! The portal gun: a shot from the eye follows the tracer's ray query
//! (`trace::query`, so it passes through linked portals) to a surface and
//! places a flat quad portal there, on the surface's plane and facing out
//! of it, slid to fit inside the surface's coplanar patch. A new shot
//! replaces the portal of its colour; once both exist they are linked as a
//! doorway.

use std::fmt;
use std::path::Path;

use glam::{DMat3, DVec2, DVec3};
use scene::{Instance, LinkMapping, Placement, unity};
use trace::query::{LevelCoords, PathEnd, query};

use crate::{World, WorldError};

mod fit;
mod rim;
mod surface;

pub use fit::unity_euler_deg;
use fit::{portal_basis, slide};

use surface::{Surface, overlap};

/// The portal quad's model: a unit square in the model's XY plane centred
/// on the origin, facing engine −Z (the level's +Z, an instance's forward),
/// so a placement's scale is the portal's width and height.
pub const PORTAL_MODEL: &str = "portalquad";
/// A portal's width and height without `% PortalSize:`, level units.
pub const DEFAULT_PORTAL_SIZE: [f64; 2] = [1.0, 2.0];
/// How far a portal sits in front of its surface, level units, so that it
/// does not z-fight with it. Rays hit the quad this far (or more, at an
/// angle) before the wall; the tracer's hit distances are good to a few
/// f32 ulps of the coordinates relative to the render origin (the eye),
/// about 1e-6 at 10 units and 1e-4 at 1,000, so the quad always wins
/// within a level's usual reach, and 2 mm is invisible. A body that
/// enters the portal does so before it reaches the wall (travel keeps a
/// radius from walls, far more than this).
pub const SURFACE_OFFSET: f64 = 2e-3;

/// Which of the gun's two portals.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PortalColour {
    One,
    Two,
}

impl PortalColour {
    /// 1 or 2.
    pub fn from_number(n: u32) -> Option<PortalColour> {
        match n {
            1 => Some(PortalColour::One),
            2 => Some(PortalColour::Two),
            _ => None,
        }
    }

    /// The instance name the portal gets (and is found by).
    pub fn name(self) -> &'static str {
        match self {
            PortalColour::One => "portal1",
            PortalColour::Two => "portal2",
        }
    }

    pub fn other(self) -> PortalColour {
        match self {
            PortalColour::One => PortalColour::Two,
            PortalColour::Two => PortalColour::One,
        }
    }

    /// What the portal shows while it has no partner: its colour.
    fn albedo(self) -> glam::Vec3 {
        match self {
            PortalColour::One => scene::level::DEFAULT_PORTAL_RIM[0],
            PortalColour::Two => scene::level::DEFAULT_PORTAL_RIM[1],
        }
    }
}

/// Where a shot placed its portal, level coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placed {
    pub colour: PortalColour,
    pub instance: usize,
    /// The portal's centre on the surface (the quad sits
    /// [`SURFACE_OFFSET`] in front of it along `normal`).
    pub centre: DVec3,
    /// Unit normal, out of the surface toward the shooter.
    pub normal: DVec3,
    /// Unit up and right in the portal's plane (`right = up × normal`).
    pub up: DVec3,
    pub right: DVec3,
    /// How far the portal was slid from the hit point to fit.
    pub slid: f64,
    /// Whether the shot left both portals linked as a doorway.
    pub linked: bool,
}

/// Why a shot placed no portal. A refused shot changes nothing.
#[derive(Clone, Debug, PartialEq)]
pub enum Refusal {
    /// The shot left the level.
    Nothing,
    /// The shot passed through as many portals as it may.
    HopLimit,
    /// The shot ended on a portal (one without a partner, or the level's).
    Portal,
    /// The surface is smaller than the portal (or not a plane patch the
    /// portal fits in anywhere near the hit).
    TooSmall { size: [f64; 2] },
    /// It would overlap the gun's other portal.
    Overlaps,
    /// The portal quad's model is not loaded: see [`World::arm_gun`].
    NoModel,
    /// The world refused the edit.
    Edit(WorldError),
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Refusal::Nothing => write!(f, "no surface under the crosshair"),
            Refusal::HopLimit => write!(f, "the shot passed the portal hop limit"),
            Refusal::Portal => write!(f, "cannot place a portal on a portal"),
            Refusal::TooSmall { size: [w, h] } => {
                write!(f, "the surface is too small for a {w} x {h} portal")
            }
            Refusal::Overlaps => write!(f, "the portal would overlap the other portal"),
            Refusal::NoModel => write!(
                f,
                "the portal gun's model {PORTAL_MODEL:?} is not loaded (World::arm_gun)"
            ),
            Refusal::Edit(e) => write!(f, "the portal cannot be placed there: {e}"),
        }
    }
}

impl std::error::Error for Refusal {}

impl World {
    /// Loads the gun's models (the portal quad and the ball) from `dir`,
    /// a level's `models/` folder, unless the level has them. Call it
    /// before a GPU copy of the world is made: it grows the bottom levels.
    pub fn arm_gun(&mut self, dir: &Path) -> Result<(), WorldError> {
        self.arm_gun_from(&mut scene::level::ModelDir { dir })
    }

    /// [`World::arm_gun`], the models asked of `models`.
    pub fn arm_gun_from(
        &mut self,
        models: &mut dyn scene::level::ModelSource,
    ) -> Result<(), WorldError> {
        self.model_from(PORTAL_MODEL, models)?;
        self.model_from(crate::ball::BALL_MODEL, models)?;
        Ok(())
    }

    /// The portal size a shot places: `% PortalSize:` or the default.
    pub fn portal_size(&self) -> [f64; 2] {
        self.level.portal_size.unwrap_or(DEFAULT_PORTAL_SIZE)
    }

    /// The gun's portal of `colour`, if placed.
    pub fn gun_portal(&self, colour: PortalColour) -> Option<usize> {
        self.instance_named(colour.name())
    }

    /// Shoots portal `colour` from `eye` along `dir` (level coordinates),
    /// through up to `max_hops` portals.
    pub fn shoot_portal(
        &mut self,
        colour: PortalColour,
        eye: DVec3,
        dir: DVec3,
        max_hops: u32,
    ) -> Result<Placed, Refusal> {
        let (placed, mesh) = self.aim_portal(colour, eye, dir, max_hops)?;
        self.put_portal(placed, mesh, self.portal_size())
    }

    /// Where [`World::shoot_portal`] would place portal `colour`, with the
    /// portal model's mesh, or why it would refuse; changes nothing, so the
    /// crosshair can tell before the click.
    pub fn aim_portal(
        &self,
        colour: PortalColour,
        eye: DVec3,
        dir: DVec3,
        max_hops: u32,
    ) -> Result<(Placed, usize), Refusal> {
        let mesh = self
            .level
            .mesh_names
            .iter()
            .position(|n| n == PORTAL_MODEL)
            .ok_or(Refusal::NoModel)?;
        let size = self.portal_size();
        let dir = dir.try_normalize().ok_or(Refusal::Nothing)?;
        let frame = self.tolerance_frame(max_hops);
        // The gun works in its placements' frame, which is Unity's.
        let coords = LevelCoords {
            origin: self.origin(),
            frame: scene::LevelFrame::Unity,
        };
        let path = query(self.flat(), &frame, coords, eye, dir, max_hops);
        let last = path.segments.last().ok_or(Refusal::Nothing)?;
        let (hit, t) = match (path.end, last.hit, last.t) {
            (PathEnd::Surface, Some(hit), Some(t)) => (hit, t),
            (PathEnd::HopLimit, ..) => return Err(Refusal::HopLimit),
            _ => return Err(Refusal::Nothing),
        };
        let instance = hit.instance as usize;
        if self.level.instances[instance].is_portal {
            return Err(Refusal::Portal);
        }
        let too_small = Refusal::TooSmall { size };
        let surface = Surface::hit(&self.level, instance, last.origin, last.direction, t)
            .ok_or(too_small.clone())?;
        let (right, up) = portal_basis(surface.normal, last.direction);
        let (offset, slid) = slide(&surface, right, up, size, hit.point).ok_or(too_small)?;
        let centre = surface.point + right * offset.x + up * offset.y;
        let placed = Placed {
            colour,
            instance: 0,
            centre,
            normal: surface.normal,
            up,
            right,
            slid,
            linked: false,
        };
        if self.overlaps_other(&placed, size, surface.tolerance) {
            return Err(Refusal::Overlaps);
        }
        Ok((placed, mesh))
    }

    /// Moves or adds the portal, then links the pair if both exist.
    fn put_portal(
        &mut self,
        mut placed: Placed,
        mesh: usize,
        size: [f64; 2],
    ) -> Result<Placed, Refusal> {
        let position = placed.centre + placed.normal * SURFACE_OFFSET;
        let rotation = DMat3::from_cols(placed.right, placed.up, placed.normal);
        let placement = Placement {
            position: position.to_array(),
            rotation_deg: unity_euler_deg(rotation),
            scale: [size[0], size[1], 1.0],
        };
        let colour = placed.colour;
        placed.instance = match self.gun_portal(colour) {
            Some(index) => {
                self.move_instance(index, placement)
                    .map_err(Refusal::Edit)?;
                index
            }
            None => self
                .add_instance(Instance {
                    mesh,
                    world_from_object: placement.world_from_object(),
                    placement,
                    albedo: colour.albedo(),
                    is_portal: true,
                    tint: 0.0,
                    mirror: 0.0,
                    name: Some(colour.name().to_string()),
                    line: 0,
                })
                .map_err(Refusal::Edit)?,
        };
        if let Some(other) = self.gun_portal(colour.other()) {
            let linked = self.level.links.iter().any(|l| {
                (l.a, l.b) == (placed.instance, other) || (l.b, l.a) == (placed.instance, other)
            });
            if !linked {
                // A refused link leaves the portal placed but unlinked.
                self.link(placed.instance, other, LinkMapping::Doorway)
                    .map_err(Refusal::Edit)?;
            }
            placed.linked = true;
        }
        Ok(placed)
    }

    /// Whether the portal `placed` (of `size`) would overlap the other
    /// colour's: only a portal on the same plane and side can.
    fn overlaps_other(&self, placed: &Placed, size: [f64; 2], tolerance: f64) -> bool {
        let Some(other) = self.gun_portal(placed.colour.other()) else {
            return false;
        };
        let corners = self.quad_corners(other);
        let plane = placed.normal.dot(placed.centre) + SURFACE_OFFSET;
        let coplanar = corners
            .iter()
            .all(|c| (placed.normal.dot(*c) - plane).abs() <= tolerance + SURFACE_OFFSET * 1e-3);
        if !coplanar {
            return false;
        }
        let to_2d = |p: DVec3| {
            let d = p - placed.centre;
            DVec2::new(d.dot(placed.right), d.dot(placed.up))
        };
        let (hw, hh) = (size[0] / 2.0, size[1] / 2.0);
        let mine = [
            DVec2::new(-hw, -hh),
            DVec2::new(hw, -hh),
            DVec2::new(hw, hh),
            DVec2::new(-hw, hh),
        ];
        overlap(&mine, &corners.map(to_2d), tolerance)
    }

    /// A portal quad's corners in level coordinates, in order.
    fn quad_corners(&self, instance: usize) -> [DVec3; 4] {
        let x = self.level.instances[instance].world_from_object;
        [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]
            .map(|(u, v)| unity::to_level(x.transform_point3(DVec3::new(u, v, 0.0))))
    }

    pub(crate) fn instance_named(&self, name: &str) -> Option<usize> {
        self.level
            .instances
            .iter()
            .position(|i| i.name.as_deref() == Some(name))
    }
}
