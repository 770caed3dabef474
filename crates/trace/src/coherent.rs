//! The render's coherent rays, traced in packets ahead of shading: a
//! block's camera rays, the first segment past a portal or mirror for the
//! lanes that entered the same one, and the shadow rays towards each
//! direct light from the points those segments reach. Shading then takes
//! each answer where it would have traced the ray itself ([`Known`]),
//! checking that the ray (or the shading point) is the very one traced
//! ahead, so whatever diverges (deeper hops, bounces, light through
//! portals) is traced ray by ray as before and the image stays the
//! single-ray traversal's bit for bit.

use accel::FlatScene;
use accel::layout::{Frame, NO_LINK};
use glam::Vec3;

use crate::light::{LightPaths, SampleId, Shadows, shadow_ray};
use crate::packet::{self, LANES};
use crate::portal::{continue_through, reflect};
use crate::rim::on_rim;
use crate::shade::shading_normal;
use crate::traverse::{Hit, NO_INSTANCE, Ray};

/// A segment traced ahead: its ray, the instance it skips, its closest hit.
type Segment = (Ray, u32, Option<Hit>);

/// What a packet traced ahead for one path.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Known {
    segments: [Option<Segment>; 2],
    pub shadows: Option<Shadows>,
}

impl Known {
    pub const NONE: Known = Known {
        segments: [None, None],
        shadows: None,
    };

    /// The closest hit of `ray` skipping `skip`, if it was traced ahead
    /// (each answer is given once).
    #[inline(always)]
    pub fn segment(&mut self, ray: &Ray, skip: u32) -> Option<Option<Hit>> {
        for slot in &mut self.segments {
            if let Some((traced, s, hit)) = *slot
                && s == skip
                && traced == *ray
            {
                *slot = None;
                return Some(hit);
            }
        }
        None
    }
}

/// Lanes of `G` groups of four.
type Lanes<T, const G: usize> = [[T; LANES]; G];

/// Traces a block's camera rays `rays` (sample `samples` of each lane) and
/// what follows them coherently; the lanes of `inside` are the block's
/// pixels inside the image (the others are neither traced past the camera
/// ray nor shaded).
pub(crate) fn trace_block<const G: usize>(
    scene: &FlatScene,
    frame: &Frame,
    lights: &LightPaths,
    rays: &Lanes<Ray, G>,
    inside: &Lanes<bool, G>,
    samples: &Lanes<SampleId, G>,
) -> Lanes<Known, G> {
    let edge = frame.edge_tolerance;
    let (hits, _) = packet::closest_hits_in(scene, rays, NO_INSTANCE, edge);
    let mut known = [[Known::NONE; LANES]; G];
    // The segment whose end each lane is shaded at, once known.
    let mut last: Lanes<Option<(Ray, Hit)>, G> = [[None; LANES]; G];
    let mut next: Lanes<Option<(Ray, u32)>, G> = [[None; LANES]; G];
    for g in 0..G {
        for k in 0..LANES {
            known[g][k].segments[0] = Some((rays[g][k], NO_INSTANCE, hits[g][k]));
            let Some(hit) = hits[g][k].filter(|_| inside[g][k]) else {
                continue;
            };
            if ends_on_surface(scene, &rays[g][k], &hit) {
                last[g][k] = Some((rays[g][k], hit));
            } else {
                next[g][k] = hop(scene, frame, &rays[g][k], &hit);
            }
        }
    }
    first_hops(scene, frame, &mut next, &mut known, &mut last);
    if frame.shadows != 0 {
        shadows(scene, frame, lights, &last, samples, &mut known);
    }
    known
}

/// Whether the hop loop shades `hit` as a surface (neither a mirror nor a
/// portal, or a portal's rim), as `portal::follow_traced` decides.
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
/// skip (the lanes that went through the same portal), adding each as
/// its lane's second known segment and, where it ends on a surface, as
/// the segment the lane is shaded at.
fn first_hops<const G: usize>(
    scene: &FlatScene,
    frame: &Frame,
    next: &mut Lanes<Option<(Ray, u32)>, G>,
    known: &mut Lanes<Known, G>,
    last: &mut Lanes<Option<(Ray, Hit)>, G>,
) {
    while let Some(skip) = next.iter().flatten().flatten().map(|&(_, s)| s).next() {
        let mut wanted = [[false; LANES]; G];
        let mut rays = [[Ray {
            origin: Vec3::ZERO,
            dir: Vec3::Z,
            t_min: 0.0,
            t_max: f32::MAX,
        }; LANES]; G];
        for g in 0..G {
            for k in 0..LANES {
                if let Some((ray, s)) = next[g][k]
                    && s == skip
                {
                    (rays[g][k], wanted[g][k], next[g][k]) = (ray, true, None);
                }
            }
        }
        let (hits, _) =
            packet::closest_hits_masked(scene, &rays, &wanted, skip, frame.edge_tolerance);
        for g in 0..G {
            for k in (0..LANES).filter(|&k| wanted[g][k]) {
                known[g][k].segments[1] = Some((rays[g][k], skip, hits[g][k]));
                if let Some(hit) = hits[g][k]
                    && ends_on_surface(scene, &rays[g][k], &hit)
                {
                    last[g][k] = Some((rays[g][k], hit));
                }
            }
        }
    }
}

/// The shadow rays from each lane's shading point towards every direct
/// light path, one packet per path.
fn shadows<const G: usize>(
    scene: &FlatScene,
    frame: &Frame,
    lights: &LightPaths,
    last: &Lanes<Option<(Ray, Hit)>, G>,
    samples: &Lanes<SampleId, G>,
    known: &mut Lanes<Known, G>,
) {
    let mut shading = [[None; LANES]; G];
    for g in 0..G {
        for k in 0..LANES {
            shading[g][k] = last[g][k].map(|(ray, hit)| {
                let point = ray.origin + ray.dir * hit.t;
                let normal = shading_normal(scene, &hit, ray.dir);
                (point, normal)
            });
            known[g][k].shadows = shading[g][k].map(|(point, normal)| Shadows {
                point,
                normal,
                answered: 0,
                reached: 0,
            });
        }
    }
    for (i, path) in lights.paths.iter().enumerate().take(64) {
        if path.hops != 0 {
            continue;
        }
        let rays: Lanes<Option<Ray>, G> = std::array::from_fn(|g| {
            std::array::from_fn(|k| {
                let (point, normal) = shading[g][k]?;
                shadow_ray(frame, path, point, normal, samples[g][k])
            })
        });
        let wanted = rays.map(|group| group.map(|r| r.is_some()));
        let blocked = packet::occluded(
            scene,
            &rays.map(|group| group.map(|r| r.unwrap_or(IDLE))),
            &wanted,
            frame.edge_tolerance,
        );
        for g in 0..G {
            for k in 0..LANES {
                if let Some(s) = known[g][k].shadows.as_mut() {
                    s.answered |= 1 << i;
                    s.reached |= u64::from(wanted[g][k] && !blocked[g][k]) << i;
                }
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
