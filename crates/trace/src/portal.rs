//! The bounded portal-hop loop (`wgsl/portal.wgsl`).

use accel::FlatScene;
use accel::layout::{Frame, NO_LINK};
use glam::Vec3;

use crate::shade::{irradiance, shading_normal, surface_colour};
use crate::traverse::{NO_INSTANCE, Ray, closest_hit};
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

/// Traces one camera ray through up to `frame.max_hops` portals (at most
/// [`crate::limits::MAX_HOPS`], so a ray between facing portals cannot loop
/// without end, whatever the frame says) and returns its colour.
/// `on_segment` sees every ray traced (for hop-drift checks).
pub fn trace_path(
    scene: &FlatScene,
    frame: &Frame,
    mut ray: Ray,
    mut on_segment: impl FnMut(&Ray),
) -> (Vec3, PathStats) {
    let fog = Vec3::from(frame.fog_colour);
    let mut weight = Vec3::ONE;
    let mut added = Vec3::ZERO;
    let mut skip = NO_INSTANCE;
    let mut stats = PathStats::default();
    let max_hops = crate::limits::bounded_hops(frame.max_hops);
    loop {
        on_segment(&ray);
        stats.rays += 1;
        let Some(hit) = closest_hit(scene, &ray, skip, frame.edge_tolerance) else {
            return (added + weight * fog, stats);
        };
        let inst = &scene.instances[hit.instance as usize];
        if inst.link == NO_LINK {
            return (
                added + weight * surface_colour(scene, frame, &hit, ray.origin, ray.dir),
                stats,
            );
        }
        if stats.hops == max_hops {
            return (added + weight * Vec3::from(frame.terminal_colour), stats);
        }
        let link = &scene.links[inst.link as usize];
        let point = ray.origin + ray.dir * hit.t;
        if link.tint > 0.0 {
            let lit = irradiance(frame, point, shading_normal(scene, &hit, ray.dir));
            // mix(1, lit, tint), written as WGSL's mix computes it.
            weight *= Vec3::ONE * (1.0 - link.tint) + lit * link.tint;
        }
        if frame.fog_per_hop > 0.0 {
            added += weight * fog * frame.fog_per_hop;
            weight *= 1.0 - frame.fog_per_hop;
        }
        ray = continue_through(&link.exit_from_entry, frame, point, ray.dir);
        // The exit portal is skipped for the whole first segment: the ray
        // emerges from its surface and may cross its inside (sphere portals).
        skip = link.exit_instance;
        stats.hops += 1;
    }
}
