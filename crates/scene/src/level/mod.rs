//! Levels: the seed's text format (Figure 5) plus raygate's backward-compatible
//! extensions. `levels/README.md` documents every key.

use glam::{DAffine3, DMat3, DVec3, Vec3};

use crate::mesh::Mesh;

mod capped;
mod defaults;
mod error;
mod finite;
mod geometry;
mod instance;
mod keys;
mod links;
mod load;
mod models;
mod parse;
mod rim;
mod tokens;

pub use capped::read_capped;
pub use defaults::{CAMERA_HEIGHT, CLEARANCE, DEFAULT_FOV_DEG, LIGHT_HEIGHT};
pub use error::{LevelError, LevelErrorKind};
pub use finite::{f32_safe, link_travels};
pub use instance::{TRANSFORM_FIELDS, within_world};
pub use keys::{MAX_LIGHTS, PORTAL_SIZE_RANGE};
pub use models::{ModelDir, ModelError, ModelSource};
pub use rim::{DEFAULT_PORTAL_RIM, portal_rim_text};

/// A loaded level, in engine coordinates (right-handed, Y up).
#[derive(Clone, Debug)]
pub struct Level {
    /// From `# Scene Name:` when present, else the file stem.
    pub name: String,
    /// Distinct meshes; instances refer to them by index.
    pub meshes: Vec<Mesh>,
    /// Model name each mesh was loaded for (parallel to `meshes`).
    pub mesh_names: Vec<String>,
    pub instances: Vec<Instance>,
    /// One entry per linked pair; each pair is traversable both ways.
    pub links: Vec<PortalLink>,
    /// Never empty after loading: a level without `% Light:` gets
    /// [`Level::default_light`].
    pub lights: Vec<PointLight>,
    pub ambient: f32,
    pub fog: Fog,
    /// Colour of a pixel whose ray would pass through more than `max_hops`
    /// portals. Defaults to the fog colour.
    pub terminal: Vec3,
    pub camera: Option<CameraSpec>,
    /// `% PortalSize: w h`: the portal gun's quad, level units; `None`
    /// for the gun's default.
    pub portal_size: Option<[f64; 2]>,
    /// `% Shadows:`: whether lights cast shadows (default on).
    pub shadows: bool,
    /// `% LightHops:`: most portals light passes to reach a point (default
    /// [`DEFAULT_LIGHT_HOPS`], lowered where the level's portal pairs would
    /// pass [`crate::limits::MAX_LIGHT_PATHS`]; 0 switches light through
    /// portals off), at most [`crate::limits::MAX_LIGHT_HOPS`].
    pub light_hops: u32,
    /// `% Bounces:`: diffuse bounces per path (default 0), at most
    /// [`crate::limits::MAX_BOUNCES`].
    pub bounces: u32,
    /// `% PortalRim:`: the colours of the portal gun's two portals' rims,
    /// first and second (default [`DEFAULT_PORTAL_RIM`]); `None` is off.
    pub portal_rim: Option<[Vec3; 2]>,
    /// The coordinates the level's file, and every interface that shows
    /// or takes its points, speak.
    pub frame: crate::LevelFrame,
}

/// `% LightHops:` when the level does not say.
pub const DEFAULT_LIGHT_HOPS: u32 = 2;

/// One placed model.
#[derive(Clone, Debug)]
pub struct Instance {
    pub mesh: usize,
    /// Object to world, engine coordinates, kept in f64 so that link
    /// transforms and far-from-origin placement lose nothing before upload.
    /// A loaded level's is `placement.world_from_object()`.
    pub world_from_object: DAffine3,
    /// The nine numbers of the instance line, as written: what a saved
    /// level writes back, so a round trip loses no bit. Tracing reads
    /// only `world_from_object`.
    pub placement: Placement,
    pub albedo: Vec3,
    /// True when the model name starts with `portal` (any case) or the line sets
    /// `portal=true`.
    pub is_portal: bool,
    /// Figure 13's diffuse tint on portal surfaces: 0 shows the far side
    /// unshaded, 1 multiplies it fully by the portal's own diffuse lighting.
    pub tint: f32,
    /// `mirror=R`: the fraction of a ray that a hit reflects (0..1; 0 is
    /// no mirror). A portal cannot be a mirror.
    pub mirror: f32,
    /// Optional `name=` on the instance line; links may refer to it.
    pub name: Option<String>,
    /// 1-based line of the level file that placed this instance.
    pub line: usize,
}

/// An instance line's position, Euler rotation (degrees) and scale, in
/// level (Unity) coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    pub position: [f64; 3],
    pub rotation_deg: [f64; 3],
    pub scale: [f64; 3],
}

impl Placement {
    /// The engine's object-to-world transform (`unity::world_from_object`).
    pub fn world_from_object(&self) -> DAffine3 {
        crate::unity::world_from_object(self.position, self.rotation_deg, self.scale)
    }
}

/// How a `% Link:` line maps one portal's object frame onto the other's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LinkMapping {
    /// A half turn about the object Y axis (the default).
    Doorway,
    /// The identity (seed Figure 10).
    Window,
    /// Euler degrees in the Unity convention.
    Euler([f64; 3]),
}

impl LinkMapping {
    /// The rotation `R_link` between the portals' object frames.
    pub fn rotation(&self) -> DMat3 {
        match self {
            LinkMapping::Doorway => PortalLink::doorway_rotation(),
            LinkMapping::Window => DMat3::IDENTITY,
            LinkMapping::Euler(deg) => crate::unity::rotation(*deg),
        }
    }
}

/// A linked portal pair. A ray entering `a` continues from `b` via
/// `M = X_b · rotation · X_a⁻¹`; entering `b` continues from `a` via the
/// inverse.
#[derive(Clone, Debug)]
pub struct PortalLink {
    pub a: usize,
    pub b: usize,
    /// What the link line said; `rotation` is `mapping.rotation()`.
    pub mapping: LinkMapping,
    /// Rotation between the portals' object frames. The doorway mapping
    /// (default) is a half turn about the object Y axis: what enters `a`'s
    /// front leaves `b`'s front. The window mapping (seed Figure 10) is the
    /// identity.
    pub rotation: DMat3,
}

impl PortalLink {
    pub fn doorway_rotation() -> DMat3 {
        DMat3::from_rotation_y(std::f64::consts::PI)
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    pub position: DVec3,
    pub colour: Vec3,
    /// Radius of a spherical area light (soft shadows); 0 is a point light.
    pub radius: f32,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fog {
    /// Colour of rays that leave the scene and the colour fog fades to.
    pub colour: Vec3,
    /// Fraction of the remaining view replaced by fog at each portal hop
    /// (0 disables per-hop fog).
    pub per_hop: f32,
}

/// A camera in engine coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraSpec {
    pub eye: DVec3,
    pub target: DVec3,
    /// Vertical field of view, degrees.
    pub fov_deg: f64,
    /// The image's up reference (made orthogonal to the view): +Y unless
    /// `% Camera:` gives one, e.g. for a pose rolled by a portal.
    pub up: DVec3,
}
