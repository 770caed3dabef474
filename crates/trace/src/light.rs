//! Direct light with shadows, directly and through portals.
//!
//! A light reaches a shading point along a *light path*: straight, or
//! through a chain of directed portal links. For a chain `l1 … lk` with
//! maps `M = M_k ⋯ M_1` (each `exit_from_entry`), the light at `P` has a
//! virtual image at `V = M⁻¹ · P`: a straight shadow ray from the point
//! towards `V` that enters the chain's portals in order is carried by the
//! hop loop ([`crate::portal::follow`]) onto a ray that passes `P`. The
//! light counts when that ray enters exactly the chain's portals and then
//! reaches `P` unblocked. Any mesh, any mapping, scaled links included:
//! affine maps take lines to lines, so `V` is exact for all of them.
//!
//! Scaled links: with `s` the length scale from the virtual image's side
//! to the light's (`|det M|^(1/3)`, exact for uniform scale), the virtual
//! light has radius `r / s` and the light's own colour. The seed's model
//! has no distance falloff (a light adds `c · cos θ` at any distance), and
//! similarities keep angles, so a point lit through a chain gets exactly
//! what its image on the light's side (`M · point`, `M`'s normal) gets
//! directly: the view through a portal is unchanged in brightness, and so
//! is the light. (A model with `1/d²` falloff would use the real path
//! length `s · |V − point|` instead of the virtual one.)
//!
//! Chains are enumerated once per frame on the host
//! ([`accel::LightPaths`], which the kernel reads too): they depend only on
//! the links and lights, not on the shading point. Each shading point then traces one shadow path per light path: with `L`
//! lights, `P` portal pairs (`D = 2P` directed links) and `N` light hops,
//! `L · (1 + Σ_{k=1..N} D (D − 1)^(k−1))` paths of up to `k + 1` segments
//! each, capped by [`scene::limits::MAX_LIGHT_PATHS`] (the shortest chains
//! first). A chain's shadow ray is first tested against its first portal
//! alone, so a point that cannot see that portal costs one bottom-level
//! walk, not a traversal.

use accel::FlatScene;
pub use accel::LightPaths;
use accel::layout::{Frame, LightPath, Link};
use glam::Vec3;

use crate::portal::{PathVisitor, follow};
pub use crate::sample::SampleId;
use crate::sample::concentric_disk;
use crate::shade::{albedo, irradiance, shading_normal};
use crate::traverse::{Hit, NO_INSTANCE, Ray, closest_hit, instance_hit};
use crate::vec::{max_abs_component, transform_point};

/// The frame's lighting features beyond the seed's model (shadows, light
/// through portals, bounces, mirrors), by name: what a renderer that has
/// only the seed's shading must say it leaves out.
pub fn features_beyond_the_seed(scene: &FlatScene, frame: &Frame) -> Vec<&'static str> {
    let mut out = Vec::new();
    if frame.shadows != 0 {
        out.push("shadows");
        if frame.light_hops > 0 && !scene.links.is_empty() {
            out.push("light through portals");
        }
    }
    if scene.instances.iter().any(|i| i.mirror > 0.0) {
        out.push("mirrors");
    }
    if frame.bounces > 0 {
        out.push("bounces");
    }
    out
}

/// `frame` with only the seed's lighting: no shadows, light hops or
/// bounces (mirrors are the scene's).
pub fn seed_lighting(frame: &Frame) -> Frame {
    Frame {
        shadows: 0,
        light_hops: 0,
        bounces: 0,
        ..*frame
    }
}

/// How far off a surface at `point` a ray leaving it starts, relative to
/// the magnitude of its coordinates as for continued rays.
fn leave_offset(frame: &Frame, point: Vec3) -> f32 {
    frame.t_min_absolute + frame.t_min_relative * max_abs_component(point)
}

/// Light arriving at `point` (normal `normal`, facing the viewer) with
/// shadows: ambient plus every light path that reaches it. With
/// `frame.shadows == 0` it is [`crate::shade::irradiance`], bit for bit.
#[inline]
pub fn lit(
    scene: &FlatScene,
    frame: &Frame,
    lights: &LightPaths,
    point: Vec3,
    normal: Vec3,
    sample: SampleId,
) -> Vec3 {
    lit_known(scene, frame, lights, point, normal, sample, None)
}

/// Which light paths reach one shading point, found ahead of its shading
/// by a packet of shadow rays ([`shadow_ray`]'s rays, whose answers are
/// [`reaches`]'s): the point and normal they were traced for, the paths
/// answered (bit `i` for path `i`) and of those the ones that get through.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shadows {
    pub point: Vec3,
    pub normal: Vec3,
    pub answered: u64,
    pub reached: u64,
}

/// [`lit`], taking each answer `known` holds for this very point and
/// normal instead of tracing it again.
#[inline]
pub(crate) fn lit_known(
    scene: &FlatScene,
    frame: &Frame,
    lights: &LightPaths,
    point: Vec3,
    normal: Vec3,
    sample: SampleId,
    known: Option<&Shadows>,
) -> Vec3 {
    if frame.shadows == 0 {
        return irradiance(frame, point, normal);
    }
    let known = known.filter(|k| k.point == point && k.normal == normal);
    let mut sum = Vec3::splat(frame.ambient);
    for (i, path) in lights.paths.iter().enumerate() {
        let target = aim(path, point, sample.light_square());
        let to_light = target - point;
        let cos = normal.dot(to_light.normalize_or_zero());
        if cos <= 0.0 {
            continue;
        }
        let answer = known
            .filter(|k| i < 64 && k.answered & (1 << i) != 0)
            .map(|k| k.reached & (1 << i) != 0);
        // Off the surface along its normal, towards the light: a shadow ray
        // started past an offset along itself could start past the wall
        // next to an edge and let light into a corner.
        let origin = point + normal * leave_offset(frame, point);
        if !answer.unwrap_or_else(|| reaches(scene, frame, path, origin, target)) {
            continue;
        }
        sum += Vec3::from(path.colour) * cos;
    }
    sum
}

/// Shaded colour of a non-portal surface with the frame's lighting
/// (shadows, light through portals); with shadows off it is
/// [`crate::shade::surface_colour`], bit for bit. `known` may hold its shadow rays'
/// answers, traced ahead.
#[inline(always)]
pub fn surface_lit(
    scene: &FlatScene,
    frame: &Frame,
    lights: &LightPaths,
    hit: &Hit,
    ray: &Ray,
    sample: SampleId,
    known: Option<&Shadows>,
) -> Vec3 {
    let point = ray.origin + ray.dir * hit.t;
    let normal = shading_normal(scene, hit, ray.dir);
    let light = lit_known(scene, frame, lights, point, normal, sample, known);
    albedo(scene, hit, point) * light
}

/// The straight shadow ray [`lit`] traces from `point` (normal `normal`)
/// towards direct light path `path` (`hops == 0`) for `sample`: `None`
/// where the light does not face the point or the ray is degenerate
/// (either way the light adds nothing there). Whether anything blocks it
/// is [`reaches`]'s answer.
#[inline]
pub(crate) fn shadow_ray(
    frame: &Frame,
    path: &LightPath,
    point: Vec3,
    normal: Vec3,
    sample: SampleId,
) -> Option<Ray> {
    debug_assert_eq!(path.hops, 0);
    let target = aim(path, point, sample.light_square());
    let cos = normal.dot((target - point).normalize_or_zero());
    let origin = point + normal * leave_offset(frame, point);
    let offset = target - origin;
    let distance = offset.length();
    if cos <= 0.0 || distance.is_nan() || distance <= 0.0 {
        return None;
    }
    Some(Ray {
        origin,
        dir: offset / distance,
        t_min: 0.0,
        t_max: distance,
    })
}

/// The point of `path`'s light a shadow ray from `point` aims at: its
/// centre, or for an area light the square's point mapped onto the disk
/// that faces `point` (concentric mapping keeps the strata).
fn aim(path: &LightPath, point: Vec3, square: (f32, f32)) -> Vec3 {
    if path.radius <= 0.0 {
        return Vec3::from(path.position);
    }
    let position = Vec3::from(path.position);
    let w = (position - point).normalize_or_zero();
    let (a, b) = w.any_orthonormal_pair();
    let (dx, dy) = concentric_disk(square);
    position + (a * dx + b * dy) * path.radius
}

/// Whether a shadow ray from `origin` (just off the surface) towards
/// `target` (on `path`'s virtual light) gets through.
fn reaches(scene: &FlatScene, frame: &Frame, path: &LightPath, origin: Vec3, target: Vec3) -> bool {
    let offset = target - origin;
    let distance = offset.length();
    if distance.is_nan() || distance <= 0.0 {
        return false;
    }
    let ray = Ray {
        origin,
        dir: offset / distance,
        t_min: 0.0,
        t_max: distance,
    };
    if path.hops == 0 {
        return closest_hit(scene, &ray, NO_INSTANCE, frame.edge_tolerance).is_none();
    }
    // The first portal alone first: most points cannot see it.
    let first = Ray {
        t_max: f32::MAX,
        ..ray
    };
    if instance_hit(scene, &first, path.entries[0], frame.edge_tolerance).is_none() {
        return false;
    }
    // The kernel maps it the same way: f32 rows, no f64.
    let real_target = transform_point(&path.light_from_virtual, target);
    let mut chain = Chain {
        path,
        real_target,
        crossed: 0,
        blocked: false,
    };
    follow(scene, frame, first, NO_INSTANCE, path.hops, &mut chain).0
}

/// A shadow ray along a chain: each portal it enters must be the chain's
/// next, and past the last one it must reach the light.
struct Chain<'a> {
    path: &'a LightPath,
    real_target: Vec3,
    crossed: u32,
    blocked: bool,
}

/// A ray that hits nothing: ends a blocked chain at once.
const NOWHERE: f32 = -1.0;

impl PathVisitor for Chain<'_> {
    type Out = bool;

    fn miss(&mut self, _ray: &Ray) -> bool {
        !self.blocked && self.crossed == self.path.hops
    }

    fn surface(&mut self, _ray: &Ray, _hit: &Hit) -> bool {
        false
    }

    fn hop_limit(&mut self, _ray: &Ray, _hit: &Hit) -> bool {
        false
    }

    fn portal(&mut self, _ray: &Ray, hit: &Hit, _link: &Link, mut next: Ray) -> Ray {
        let expected = self.path.entries[self.crossed as usize];
        self.crossed += 1;
        if hit.instance != expected {
            self.blocked = true;
        } else if self.crossed == self.path.hops {
            // The last segment ends at the light.
            let along = (self.real_target - next.origin).dot(next.dir);
            if along > next.t_min {
                next.t_max = along;
            } else {
                self.blocked = true;
            }
        }
        if self.blocked {
            next.t_max = NOWHERE;
        }
        next
    }
}
