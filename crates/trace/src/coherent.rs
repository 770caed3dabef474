//! The render's coherent rays, traced in packets ahead of shading: a
//! quad's camera rays, the first segment past a portal or mirror for the
//! lanes that entered the same one, and the shadow rays towards each
//! direct light from the points those segments reach. Shading then takes
//! each answer where it would have traced the ray itself ([`Ahead`]),
//! checking that the ray (or the shading point) is the very one traced
//! ahead, so whatever diverges (deeper hops, bounces, light through
//! portals) is traced ray by ray as before and the image stays the
//! single-ray traversal's bit for bit.

use accel::FlatScene;
use accel::layout::{Frame, NO_LINK};
use glam::Vec3;

use crate::light::{LightPaths, SampleId, Shadows, shadow_ray, surface_lit};
use crate::packet::{self, LANES};
use crate::path::Ahead;
use crate::portal::{Traced, continue_through, reflect};
use crate::rim::on_rim;
use crate::shade::shading_normal;
use crate::traverse::{Hit, Ray};

/// Traces a quad's camera rays `rays` (sample `samples` of each lane) and
/// what follows them coherently into `ahead`. The lanes of `inside` are
/// the quad's pixels inside the image (the others are neither traced past
/// the camera ray nor shaded).
#[inline(always)]
pub(crate) fn trace_quad(
    scene: &FlatScene,
    frame: &Frame,
    lights: &LightPaths,
    rays: &[Ray; LANES],
    inside: [bool; LANES],
    samples: &[SampleId; LANES],
    ahead: &mut [Ahead; LANES],
) {
    let hits = packet::closest_hits(scene, rays, frame.edge_tolerance);
    // The segment whose end each lane is shaded at, once known.
    let mut last: [Option<(Ray, Hit)>; LANES] = [None; LANES];
    let mut next: [Option<(Ray, u32)>; LANES] = [None; LANES];
    let (mut hopped, shadowed) = (false, frame.shadows != 0);
    for k in 0..LANES {
        ahead[k].segments = Traced {
            first: Some(hits[k]),
            later: None,
        };
        ahead[k].shadows = None;
        let Some(hit) = hits[k].filter(|_| inside[k]) else {
            continue;
        };
        if ends_on_surface(scene, &rays[k], &hit) {
            if shadowed {
                last[k] = Some((rays[k], hit));
            }
        } else {
            next[k] = hop(scene, frame, &rays[k], &hit);
            hopped |= next[k].is_some();
        }
    }
    if hopped {
        first_hops(scene, frame, &mut next, ahead, &mut last);
    }
    if shadowed {
        shadows(scene, frame, lights, &last, samples, ahead);
    }
}

/// The colour of a camera ray's path that ends on its first segment with
/// neither a hop nor a bounce (a miss, or a plain surface in a frame
/// without bounces), from its hit traced ahead: the hop loop's shader's
/// own arithmetic (nothing added yet, full weight), without its setup.
/// `None` for any other path.
#[inline(always)]
pub(crate) fn first_segment_colour(
    scene: &FlatScene,
    frame: &Frame,
    lights: &LightPaths,
    ray: &Ray,
    ahead: &Ahead,
    sample: SampleId,
) -> Option<Vec3> {
    let (added, weight) = (Vec3::ZERO, Vec3::ONE);
    let Some(hit) = ahead.segments.first? else {
        return Some(added + weight * Vec3::from(frame.fog_colour));
    };
    let inst = &scene.instances[hit.instance as usize];
    if frame.bounces != 0 || inst.link != NO_LINK || inst.mirror > 0.0 {
        return None;
    }
    let shadows = ahead.shadows.as_ref();
    let colour = surface_lit(scene, frame, lights, &hit, ray, sample, shadows);
    Some(added + weight * colour)
}

/// Whether the hop loop shades `hit` as a surface (neither a mirror nor a
/// portal, or a portal's rim), as `portal::follow_traced` decides.
#[inline(always)]
fn ends_on_surface(scene: &FlatScene, ray: &Ray, hit: &Hit) -> bool {
    let inst = &scene.instances[hit.instance as usize];
    if inst.link == NO_LINK {
        return inst.mirror <= 0.0;
    }
    on_rim(inst, ray.origin + ray.dir * hit.t)
}

/// Where the hop loop takes a camera ray that hit portal or mirror `hit`
/// on its first segment: the continued ray and the instance it skips, as
/// `portal::follow_traced` makes them; `None` at the hop limit.
fn hop(scene: &FlatScene, frame: &Frame, ray: &Ray, hit: &Hit) -> Option<(Ray, u32)> {
    if crate::limits::bounded_hops(frame.max_hops) == 0 {
        return None;
    }
    let inst = &scene.instances[hit.instance as usize];
    if inst.link == NO_LINK {
        return Some((reflect(scene, frame, ray, hit), hit.instance));
    }
    let point = ray.origin + ray.dir * hit.t;
    let link = &scene.links[inst.link as usize];
    let next = continue_through(&link.exit_from_entry, frame, point, ray.dir);
    Some((next, link.exit_instance))
}

/// Traces the continued rays of `next` in packets, one per instance they
/// skip (the lanes that went through the same portal or mirror), adding
/// each as its lane's second known segment and, where it ends on a
/// surface, as the segment the lane is shaded at.
fn first_hops(
    scene: &FlatScene,
    frame: &Frame,
    next: &mut [Option<(Ray, u32)>; LANES],
    ahead: &mut [Ahead; LANES],
    last: &mut [Option<(Ray, Hit)>; LANES],
) {
    while let Some(skip) = next.iter().flatten().map(|&(_, s)| s).next() {
        let mut wanted = [false; LANES];
        let mut rays = [IDLE; LANES];
        for k in 0..LANES {
            if let Some((ray, s)) = next[k]
                && s == skip
            {
                (rays[k], wanted[k], next[k]) = (ray, true, None);
            }
        }
        let (hits, _) =
            packet::closest_hits_masked(scene, &rays, wanted, skip, frame.edge_tolerance);
        for k in (0..LANES).filter(|&k| wanted[k]) {
            ahead[k].segments.later = Some((rays[k], skip, hits[k]));
            if let Some(hit) = hits[k]
                && ends_on_surface(scene, &rays[k], &hit)
            {
                last[k] = Some((rays[k], hit));
            }
        }
    }
}

/// The shadow rays from each lane's shading point towards every direct
/// light path, one packet per path.
fn shadows(
    scene: &FlatScene,
    frame: &Frame,
    lights: &LightPaths,
    last: &[Option<(Ray, Hit)>; LANES],
    samples: &[SampleId; LANES],
    ahead: &mut [Ahead; LANES],
) {
    if last.iter().all(Option::is_none) {
        return;
    }
    let shading = last.map(|l| {
        l.map(|(ray, hit)| {
            let point = ray.origin + ray.dir * hit.t;
            (point, shading_normal(scene, &hit, ray.dir))
        })
    });
    for k in 0..LANES {
        ahead[k].shadows = shading[k].map(|(point, normal)| Shadows {
            point,
            normal,
            answered: 0,
            reached: 0,
        });
    }
    for (i, path) in lights.paths.iter().enumerate().take(64) {
        if path.hops != 0 {
            continue;
        }
        let rays: [Option<Ray>; LANES] = std::array::from_fn(|k| {
            let (point, normal) = shading[k]?;
            shadow_ray(frame, path, point, normal, samples[k])
        });
        let wanted = rays.map(|r| r.is_some());
        let blocked = packet::occluded(
            scene,
            &rays.map(|r| r.unwrap_or(IDLE)),
            wanted,
            frame.edge_tolerance,
        );
        for k in 0..LANES {
            if let Some(s) = ahead[k].shadows.as_mut() {
                s.answered |= 1 << i;
                s.reached |= u64::from(wanted[k] && !blocked[k]) << i;
            }
        }
    }
}

/// A ray for a lane that traces nothing.
const IDLE: Ray = Ray {
    origin: Vec3::ZERO,
    dir: Vec3::Z,
    t_min: 0.0,
    t_max: 0.0,
};
