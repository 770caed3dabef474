//! The bounded portal-hop loop (`wgsl/portal.wgsl`), shared by the tracer's
//! shading (`crate::path`), the ray query (`query`) and travel (`travel`):
//! one home for the hop rules, each caller deciding only what to do at a
//! segment's end.

use accel::FlatScene;
use accel::layout::{Frame, Link, NO_LINK};
use glam::Vec3;

use crate::rim::on_rim;
use crate::shade::shading_normal;
use crate::traverse::{Hit, Ray, closest_hit};
use crate::vec::{max_abs_component, transform_point, transform_vector};

/// What one path cost.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PathStats {
    /// Rays traced: one per segment between portals.
    pub rays: u32,
    /// Portals passed through.
    pub hops: u32,
}

/// Where a ray continues after entering a portal at `point`:
/// `M · point` along `normalize(M · dir)`, starting past a magnitude-relative
/// offset so the offset scales with the scene's coordinates.
pub fn continue_through(m: &accel::layout::Rows3x4, frame: &Frame, point: Vec3, dir: Vec3) -> Ray {
    let origin = transform_point(m, point);
    let dir = transform_vector(m, dir).normalize();
    let t_min = frame.t_min_absolute + frame.t_min_relative * max_abs_component(origin);
    Ray {
        origin,
        dir,
        t_min,
        t_max: f32::MAX,
    }
}

/// What a caller of [`follow`] does where a segment ends. The loop owns the
/// rules (which instance is skipped, when the hop limit applies, where a ray
/// continues); the visitor only reacts.
pub trait PathVisitor {
    /// What the path returns.
    type Out;
    /// A segment is about to be traced; `skip` is the instance it ignores.
    fn segment(&mut self, _ray: &Ray, _skip: u32) {}
    /// The hit the loop acts on; the default keeps the closest hit.
    /// Travel uses it to let a portal carve the wall it sits on.
    #[inline(always)]
    fn choose(&mut self, _scene: &FlatScene, _ray: &Ray, _skip: u32, hit: Hit) -> Hit {
        hit
    }
    /// The segment left the scene (or reached its `t_max`).
    fn miss(&mut self, ray: &Ray) -> Self::Out;
    /// The segment ended on a surface that is not a portal.
    fn surface(&mut self, ray: &Ray, hit: &Hit) -> Self::Out;
    /// The segment entered a portal after `max_hops` crossings.
    fn hop_limit(&mut self, ray: &Ray, hit: &Hit) -> Self::Out;
    /// The segment entered a portal; `next` is the continued ray, which the
    /// visitor may shorten (its `t_max`) before it is traced.
    fn portal(&mut self, ray: &Ray, hit: &Hit, link: &Link, next: Ray) -> Ray;
    /// The segment hit a mirror of reflectance `mirror` (`Instance::mirror`)
    /// and `next` is the reflected ray: the visitor follows it (`Some`, a
    /// hop) or stops there as on any surface (`None`, the default: travel
    /// and shadow rays meet a mirror as a wall).
    fn mirror(&mut self, _ray: &Ray, _hit: &Hit, _mirror: f32, _next: Ray) -> Option<Ray> {
        None
    }
}

/// Follows `ray` through up to `max_hops` portals and mirrors (at most
/// [`crate::limits::MAX_HOPS`], so a ray between facing portals or mirrors
/// cannot loop without end, whatever the caller asks). `skip` is the
/// instance the first segment ignores (`NO_INSTANCE` for a fresh ray). A
/// mirror is a portal onto itself through a reflection: the reflected ray
/// ignores that mirror for its first segment, and the hop counts.
pub fn follow<V: PathVisitor>(
    scene: &FlatScene,
    frame: &Frame,
    ray: Ray,
    skip: u32,
    max_hops: u32,
    visitor: &mut V,
) -> (V::Out, PathStats) {
    let mut nothing = Traced::NONE;
    follow_traced(scene, frame, ray, skip, max_hops, visitor, &mut nothing)
}

/// [`follow`] taking the closest hits of the segments the caller traced
/// ahead (`traced`: the render's packets) instead of tracing them again.
#[inline]
pub(crate) fn follow_traced<V: PathVisitor>(
    scene: &FlatScene,
    frame: &Frame,
    mut ray: Ray,
    mut skip: u32,
    max_hops: u32,
    visitor: &mut V,
    traced: &mut Traced,
) -> (V::Out, PathStats) {
    let mut stats = PathStats::default();
    let max_hops = crate::limits::bounded_hops(max_hops);
    loop {
        visitor.segment(&ray, skip);
        stats.rays += 1;
        let found = match traced.segment(&ray, skip) {
            Some(traced) => traced,
            None => closest_hit(scene, &ray, skip, frame.edge_tolerance),
        };
        let Some(hit) = found else {
            return (visitor.miss(&ray), stats);
        };
        let hit = visitor.choose(scene, &ray, skip, hit);
        let inst = &scene.instances[hit.instance as usize];
        if inst.link == NO_LINK && inst.mirror > 0.0 {
            if stats.hops == max_hops {
                return (visitor.hop_limit(&ray, &hit), stats);
            }
            let next = reflect(scene, frame, &ray, &hit);
            match visitor.mirror(&ray, &hit, inst.mirror, next) {
                Some(next) => {
                    ray = next;
                    skip = hit.instance;
                    stats.hops += 1;
                    continue;
                }
                None => return (visitor.surface(&ray, &hit), stats),
            }
        }
        // A portal's rim is an opaque surface like any other.
        if inst.link == NO_LINK || on_rim(inst, ray.origin + ray.dir * hit.t) {
            return (visitor.surface(&ray, &hit), stats);
        }
        if stats.hops == max_hops {
            return (visitor.hop_limit(&ray, &hit), stats);
        }
        let link = &scene.links[inst.link as usize];
        let point = ray.origin + ray.dir * hit.t;
        let next = continue_through(&link.exit_from_entry, frame, point, ray.dir);
        ray = visitor.portal(&ray, &hit, link, next);
        // The exit portal is skipped for the whole first segment: the ray
        // emerges from its surface and may cross its inside (sphere portals).
        skip = link.exit_instance;
        stats.hops += 1;
    }
}

/// A segment traced ahead: its ray, the instance it skips, its closest hit.
pub(crate) type Segment = (Ray, u32, Option<Hit>);

/// Segments traced ahead, until the path asks for them: the first one's
/// closest hit (the caller's own ray, so it is given without a check) and
/// a later segment's ray, the instance it skips and its closest hit.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Traced {
    pub first: Option<Option<Hit>>,
    pub later: Option<Segment>,
}

impl Traced {
    pub const NONE: Traced = Traced {
        first: None,
        later: None,
    };

    /// The closest hit of the path's next segment, `ray` skipping `skip`,
    /// if it was traced ahead (each answer is given once).
    #[inline(always)]
    pub fn segment(&mut self, ray: &Ray, skip: u32) -> Option<Option<Hit>> {
        if let Some(hit) = self.first.take() {
            return Some(hit);
        }
        match self.later {
            Some((traced, s, hit)) if s == skip && traced == *ray => {
                self.later = None;
                Some(hit)
            }
            _ => None,
        }
    }
}

/// The ray `ray` continues on after it hits mirror `hit`: reflected about
/// the shading normal, from the hit point, starting past the same
/// magnitude-relative offset as a continued portal ray.
pub fn reflect(scene: &FlatScene, frame: &Frame, ray: &Ray, hit: &Hit) -> Ray {
    let point = ray.origin + ray.dir * hit.t;
    let n = shading_normal(scene, hit, ray.dir);
    let dir = (ray.dir - n * (2.0 * ray.dir.dot(n))).normalize();
    Ray {
        origin: point,
        dir,
        t_min: frame.t_min_absolute + frame.t_min_relative * max_abs_component(point),
        t_max: f32::MAX,
    }
}
