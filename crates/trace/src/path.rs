//! The tracer's shading along one sample's path (`trace_path_from` in
//! `wgsl/portal.wgsl`): the hop loop ([`crate::portal::follow`]) with a
//! visitor that adds fog and tints at portals, mirrors' reflections, the
//! terminal colour at the hop limit, direct light at surfaces and the
//! diffuse bounces that continue the path.

use accel::FlatScene;
use accel::layout::{Frame, Link};
use glam::Vec3;

use crate::bounce::{bounce_square, cosine_direction};
use crate::light::{LightPaths, SampleId, Shadows, lit, lit_known, surface_lit};
use crate::portal::{PathStats, PathVisitor, Traced, follow_traced};
use crate::shade::{albedo, shading_normal};
use crate::traverse::{Hit, NO_INSTANCE, Ray};
use crate::vec::max_abs_component;

/// What a packet traced ahead for one path: its camera ray's closest hit,
/// the segment past the portal or mirror that ray entered, and the shadow
/// rays of the point it is shaded at.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Ahead {
    pub segments: Traced,
    pub shadows: Option<Shadows>,
}

impl Ahead {
    /// Nothing traced ahead.
    #[inline(always)]
    pub fn none() -> Ahead {
        // Field by field, not `Traced::NONE`: a constant is copied in with
        // a call to memcpy, and the render makes one of these per lane.
        Ahead {
            segments: Traced {
                first: None,
                later: None,
            },
            shadows: None,
        }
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

impl<F> Shader<'_, F> {
    /// The colour of surface `hit` under the frame's lighting, with the
    /// shadow rays traced ahead for it.
    #[inline(always)]
    fn own_colour(&self, ray: &Ray, hit: &Hit) -> Vec3 {
        surface_lit(
            self.scene,
            self.frame,
            self.lights,
            hit,
            ray,
            self.sample,
            self.shadows,
        )
    }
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
            let colour = self.own_colour(ray, hit);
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
            let own = self.own_colour(ray, hit);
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
