//! The ray query: where a ray in level coordinates goes, segment by segment,
//! under exactly the tracer's hop rules ([`crate::portal::follow`]):
//! through portals and off mirrors, each a hop.

use accel::FlatScene;
use accel::layout::{Frame, Link, NO_LINK};
use glam::{DVec3, Vec3};
use scene::{Level, LevelFrame};

use crate::portal::{PathVisitor, follow};
use crate::shade::shading_normal;
use crate::traverse::{Hit, NO_INSTANCE, Ray};

/// Level coordinates (the level's [`LevelFrame`]) in f64 against the flat
/// scene's (engine, right-handed, relative to the render origin, f32).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LevelCoords {
    /// The engine point stored as zero in the flat arrays
    /// (`accel::SceneAccel::origin`).
    pub origin: DVec3,
    pub frame: LevelFrame,
}

impl LevelCoords {
    pub fn point_to_flat(&self, p: DVec3) -> Vec3 {
        (self.frame.point(p.to_array()) - self.origin).as_vec3()
    }

    pub fn direction_to_flat(&self, d: DVec3) -> Vec3 {
        self.frame.direction(d.to_array()).as_vec3()
    }

    pub fn point_to_level(&self, p: Vec3) -> DVec3 {
        self.frame.to_level(p.as_dvec3() + self.origin)
    }

    pub fn direction_to_level(&self, d: Vec3) -> DVec3 {
        self.frame.to_level(d.as_dvec3())
    }
}

/// What a flat scene's instance indices mean in the level: kept apart from
/// the arrays the tracer reads.
#[derive(Clone, Debug, Default)]
pub struct InstanceNames {
    /// `name=` per instance, if any.
    pub names: Vec<Option<String>>,
    /// Model name per instance.
    pub models: Vec<String>,
}

impl InstanceNames {
    pub fn from_level(level: &Level) -> InstanceNames {
        InstanceNames {
            names: level.instances.iter().map(|i| i.name.clone()).collect(),
            models: level
                .instances
                .iter()
                .map(|i| level.mesh_names[i.mesh].clone())
                .collect(),
        }
    }
}

/// Where a segment ended, in level coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentHit {
    pub instance: u32,
    pub point: DVec3,
    /// Unit shading normal, turned to face the segment (the tracer's rule).
    pub normal: DVec3,
    pub portal: bool,
    /// The reflectance where the hit is a mirror (`mirror=R`): the path
    /// reflects off it, or ends there at the hop limit.
    pub mirror: Option<f32>,
}

/// One straight piece of a path, in level coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub origin: DVec3,
    /// Unit direction.
    pub direction: DVec3,
    /// Distance to the hit; `None` for a segment that leaves the scene.
    pub t: Option<f64>,
    pub hit: Option<SegmentHit>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathEnd {
    Surface,
    Miss,
    HopLimit,
}

impl PathEnd {
    /// The name the `ray` command prints.
    pub fn as_str(self) -> &'static str {
        match self {
            PathEnd::Surface => "surface",
            PathEnd::Miss => "miss",
            PathEnd::HopLimit => "hop-limit",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct RayPath {
    pub segments: Vec<Segment>,
    pub end: PathEnd,
}

struct Recorder<'a> {
    scene: &'a FlatScene,
    coords: LevelCoords,
    segments: Vec<Segment>,
}

impl Recorder<'_> {
    fn record(&mut self, ray: &Ray, hit: Option<&Hit>) {
        let coords = self.coords;
        let t = hit.map(|h| f64::from(h.t));
        let hit = hit.map(|h| {
            let inst = &self.scene.instances[h.instance as usize];
            let portal = inst.link != NO_LINK;
            SegmentHit {
                instance: self.scene.source_instance(h.instance, h.triangle),
                point: coords.point_to_level(ray.origin + ray.dir * h.t),
                normal: coords.direction_to_level(shading_normal(self.scene, h, ray.dir)),
                portal,
                // The hop loop's rule: a portal is never a mirror.
                mirror: (!portal && inst.mirror > 0.0).then_some(inst.mirror),
            }
        });
        self.segments.push(Segment {
            origin: coords.point_to_level(ray.origin),
            direction: coords.direction_to_level(ray.dir),
            t,
            hit,
        });
    }
}

impl PathVisitor for Recorder<'_> {
    type Out = PathEnd;

    fn miss(&mut self, ray: &Ray) -> PathEnd {
        self.record(ray, None);
        PathEnd::Miss
    }

    fn surface(&mut self, ray: &Ray, hit: &Hit) -> PathEnd {
        self.record(ray, Some(hit));
        PathEnd::Surface
    }

    fn hop_limit(&mut self, ray: &Ray, hit: &Hit) -> PathEnd {
        self.record(ray, Some(hit));
        PathEnd::HopLimit
    }

    fn portal(&mut self, ray: &Ray, hit: &Hit, _link: &Link, next: Ray) -> Ray {
        self.record(ray, Some(hit));
        next
    }

    /// Followed, as the image's rays follow it.
    fn mirror(&mut self, ray: &Ray, hit: &Hit, _mirror: f32, next: Ray) -> Option<Ray> {
        self.record(ray, Some(hit));
        Some(next)
    }
}

/// The path of the ray from `origin` along `direction` (level coordinates;
/// the direction need not be unit, but must be finite and non-zero) through
/// up to `max_hops` portals and mirrors. `frame` supplies the tracer's tolerances (its
/// `t_min_*` and `edge_tolerance`); its camera is not used.
pub fn query(
    scene: &FlatScene,
    frame: &Frame,
    coords: LevelCoords,
    origin: DVec3,
    direction: DVec3,
    max_hops: u32,
) -> RayPath {
    let ray = Ray {
        origin: coords.point_to_flat(origin),
        dir: coords.direction_to_flat(direction.normalize()),
        t_min: 0.0,
        t_max: f32::MAX,
    };
    query_flat(scene, frame, coords, ray, max_hops)
}

/// [`query`] for a ray already in the flat scene's coordinates (a camera's
/// primary ray), reported in level coordinates.
pub fn query_flat(
    scene: &FlatScene,
    frame: &Frame,
    coords: LevelCoords,
    ray: Ray,
    max_hops: u32,
) -> RayPath {
    let mut recorder = Recorder {
        scene,
        coords,
        segments: Vec::new(),
    };
    let (end, _) = follow(scene, frame, ray, NO_INSTANCE, max_hops, &mut recorder);
    RayPath {
        segments: recorder.segments,
        end,
    }
}
