//! The bounded portal-hop loop (`wgsl/portal.wgsl`), shared by the tracer's
//! shading ([`trace_path`]), the ray query (`query`) and travel (`travel`):
//! one home for the hop rules, each caller deciding only what to do at a
//! segment's end.

use accel::FlatScene;
use accel::layout::{Frame, Link, NO_LINK};
use glam::Vec3;

use crate::bounce::{bounce_square, cosine_direction};
use crate::coherent::{Ahead, Traced};
use crate::light::{LightPaths, SampleId, Shadows, lit, lit_known};
use crate::rim::on_rim;
use crate::shade::{albedo, shading_normal, surface_lit};
use crate::traverse::{Hit, NO_INSTANCE, Ray, closest_hit};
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
fn follow_traced<V: PathVisitor>(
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

/// The tracer's shading along a path: fog, tints, terminal colour.
struct Shader<'a, F> {
    scene: &'a FlatScene,
    frame: &'a Frame,
    lights: &'a LightPaths,
    sample: SampleId,
    /// Diffuse bounces still to take after the next surface hit.
    bounces_left: u32,
    /// Bounces taken so far (which random numbers the next one draws).
    bounce: u32,
    /// Where the path goes on after a bounce, set by `surface`.
    scatter: Option<Ray>,
    fog: Vec3,
    weight: Vec3,
    added: Vec3,
    /// Shadow rays a packet traced ahead for one shading point.
    shadows: Option<&'a Shadows>,
    on_segment: F,
}

impl<F: FnMut(&Ray)> PathVisitor for Shader<'_, F> {
    type Out = Vec3;

    #[inline(always)]
    fn segment(&mut self, ray: &Ray, _skip: u32) {
        (self.on_segment)(ray);
    }

    #[inline(always)]
    fn miss(&mut self, _ray: &Ray) -> Vec3 {
        self.added + self.weight * self.fog
    }

    #[inline(always)]
    fn surface(&mut self, ray: &Ray, hit: &Hit) -> Vec3 {
        if self.bounces_left == 0 {
            let colour = surface_lit(
                self.scene,
                self.frame,
                self.lights,
                hit,
                ray,
                self.sample,
                self.shadows,
            );
            return self.added + self.weight * colour;
        }
        let point = ray.origin + ray.dir * hit.t;
        let normal = shading_normal(self.scene, hit, ray.dir);
        let albedo = albedo(self.scene, hit, point);
        let light = lit_known(
            self.scene,
            self.frame,
            self.lights,
            point,
            normal,
            self.sample,
            self.shadows,
        );
        self.added += self.weight * albedo * light;
        self.weight *= albedo;
        let dir = cosine_direction(normal, bounce_square(self.sample, self.bounce));
        // Off the surface along its normal rather than past an offset
        // along the ray: a point near an edge would otherwise start past
        // the neighbouring wall and leave a closed room.
        let offset =
            self.frame.t_min_absolute + self.frame.t_min_relative * max_abs_component(point);
        self.scatter = Some(Ray {
            origin: point + normal * offset,
            dir,
            t_min: 0.0,
            t_max: f32::MAX,
        });
        self.added
    }

    #[inline(always)]
    fn hop_limit(&mut self, _ray: &Ray, _hit: &Hit) -> Vec3 {
        self.added + self.weight * Vec3::from(self.frame.terminal_colour)
    }

    /// A mirror of reflectance `r` shows `1 − r` of its own diffuse shading
    /// and `r` of what the reflected ray sees.
    #[inline(always)]
    fn mirror(&mut self, ray: &Ray, hit: &Hit, r: f32, next: Ray) -> Option<Ray> {
        if r < 1.0 {
            let own = surface_lit(
                self.scene,
                self.frame,
                self.lights,
                hit,
                ray,
                self.sample,
                self.shadows,
            );
            self.added += self.weight * own * (1.0 - r);
        }
        self.weight *= r;
        Some(next)
    }

    // Out of line: inlined, its setup (the lights, the fog) is hoisted
    // ahead of every path's first segment, most of which never hop.
    #[inline(never)]
    fn portal(&mut self, ray: &Ray, hit: &Hit, link: &Link, next: Ray) -> Ray {
        if link.tint > 0.0 {
            let point = ray.origin + ray.dir * hit.t;
            let normal = shading_normal(self.scene, hit, ray.dir);
            let lit = lit(
                self.scene,
                self.frame,
                self.lights,
                point,
                normal,
                self.sample,
            );
            // mix(1, lit, tint), written as WGSL's mix computes it.
            self.weight *= Vec3::ONE * (1.0 - link.tint) + lit * link.tint;
        }
        let per_hop = self.frame.fog_per_hop;
        if per_hop > 0.0 {
            self.added += self.weight * self.fog * per_hop;
            self.weight *= 1.0 - per_hop;
        }
        next
    }
}

/// Traces one camera ray through up to `frame.max_hops` portals and returns
/// its colour. `on_segment` sees every ray traced (for hop-drift checks).
/// Its light paths are enumerated for this one call: an image traces
/// through [`trace_sample`] with the frame's paths built once.
pub fn trace_path(
    scene: &FlatScene,
    frame: &Frame,
    ray: Ray,
    on_segment: impl FnMut(&Ray),
) -> (Vec3, PathStats) {
    let lights = LightPaths::new(scene, frame);
    trace_sample(scene, frame, &lights, ray, SampleId::SINGLE, on_segment)
}

/// [`trace_path`] for sample `sample` with the frame's light paths.
pub fn trace_sample(
    scene: &FlatScene,
    frame: &Frame,
    lights: &LightPaths,
    ray: Ray,
    sample: SampleId,
    on_segment: impl FnMut(&Ray),
) -> (Vec3, PathStats) {
    let mut nothing = Ahead::none();
    trace_sample_from(scene, frame, lights, ray, &mut nothing, sample, on_segment)
}

/// [`trace_sample`] of a camera ray part of whose path the caller may have
/// traced already (`ahead`; its first segment is `ray` with no instance
/// skipped).
#[inline]
pub(crate) fn trace_sample_from(
    scene: &FlatScene,
    frame: &Frame,
    lights: &LightPaths,
    ray: Ray,
    ahead: &mut Ahead,
    sample: SampleId,
    on_segment: impl FnMut(&Ray),
) -> (Vec3, PathStats) {
    let bounces = frame.bounces.min(scene::limits::MAX_BOUNCES);
    let mut shader = Shader {
        scene,
        frame,
        lights,
        sample,
        bounces_left: bounces,
        bounce: 0,
        scatter: None,
        fog: Vec3::from(frame.fog_colour),
        weight: Vec3::ONE,
        added: Vec3::ZERO,
        shadows: ahead.shadows.as_ref(),
        on_segment,
    };
    // Portal and mirror hops are not scattering events: they spend the
    // path's one hop budget, bounces their own.
    let mut total = PathStats::default();
    let (mut ray, mut hops_left) = (ray, crate::limits::bounded_hops(frame.max_hops));
    loop {
        let (colour, stats) = follow_traced(
            scene,
            frame,
            ray,
            NO_INSTANCE,
            hops_left,
            &mut shader,
            &mut ahead.segments,
        );
        total.rays += stats.rays;
        total.hops += stats.hops;
        hops_left -= stats.hops;
        match shader.scatter.take() {
            Some(next) if shader.weight.max_element() > 0.0 => {
                ray = next;
                shader.bounce += 1;
                shader.bounces_left -= 1;
            }
            _ => return (colour, total),
        }
    }
}
