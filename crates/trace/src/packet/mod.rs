//! Coherent rays through the two-level BVH together: groups of four rays,
//! one per SIMD lane, `G` groups to a packet (a 2×2 quad of pixels is one
//! group, a 4×4 block four), so one node fetch serves `4·G` rays and one
//! box test four. The render traces its camera rays, its shadow rays
//! towards each light and its first segments through a portal so.
//!
//! Closest hits are [`closest_hit`]'s, hit for hit. The packet visits nodes
//! in one order for all lanes, which is not each ray's own order, and the
//! order decides only two things: which of two hits at exactly the same `t`
//! wins, and (through the best `t` so far) whether a box or a pending node
//! whose entry lies within rounding of that best `t` is culled. A box test
//! that rounds an entry past a hit inside it can then keep or lose that hit
//! by order alone. So every lane that meets such a near coincidence (a hit
//! rejected within [`NEAR_TIE`] of its best, a hit accepted before the
//! entry of the box holding it, a box or pending node culled within
//! [`NEAR_TIE`] of the best) is traced again on its own by [`closest_hit`];
//! so is a lane whose ray the SIMD formulas cannot take (non-finite
//! values). Every other lane's box and triangle tests are the scalar ones
//! lane for lane (the same operations in the same order, no fused
//! multiply-add), so its hit is the one its own traversal would find
//! (`tests/cpu_traversal.rs` checks).
//!
//! Occlusion ([`occluded`]) needs no retrace for ties: whether a ray hits
//! anything inside its interval does not depend on the visit order (until
//! its first hit a lane's interval is its own, so it enters every box its
//! own traversal would), so a lane simply stops at its first hit.

mod lanes;
mod walk;

use accel::FlatScene;
use glam::{BVec4A, Vec4};

use crate::intersect::safe_inverse;
use crate::traverse::{Hit, NO_INSTANCE, Ray, closest_hit, simd_allowed};
use lanes::{Lanes3, Packet};
use walk::{Best, Mask, any, hit_instance};

/// Rays per group (SIMD lanes).
pub const LANES: usize = 4;

/// Relative distance from a lane's best `t` within which a rejected hit or
/// a culled box sends the lane back to its own traversal: far above the
/// few ulps by which a box entry and a triangle's `t` can round past each
/// other, far below the gaps between a view's surfaces.
const NEAR_TIE: f32 = 1e-4;

/// The closest hits of four fresh rays (no instance skipped), each exactly
/// `closest_hit(scene, &rays[k], NO_INSTANCE, edge)`.
pub fn closest_hits(scene: &FlatScene, rays: &[Ray; LANES], edge: f32) -> [Option<Hit>; LANES] {
    closest_hits_counted(scene, rays, edge).0
}

/// [`closest_hits`] and how many of the lanes were traced again alone (a
/// near coincidence, or a ray the SIMD formulas cannot take): the retrace
/// share the primary bench reports.
pub fn closest_hits_counted(
    scene: &FlatScene,
    rays: &[Ray; LANES],
    edge: f32,
) -> ([Option<Hit>; LANES], u32) {
    let (hits, again) = closest_hits_in(scene, &[*rays], NO_INSTANCE, edge);
    (hits[0], again)
}

/// The closest hits of `G` groups of four rays that all ignore instance
/// `skip` (`NO_INSTANCE` for fresh rays), each exactly
/// `closest_hit(scene, ray, skip, edge)`, and how many lanes were traced
/// again alone.
pub fn closest_hits_in<const G: usize>(
    scene: &FlatScene,
    rays: &[[Ray; LANES]; G],
    skip: u32,
    edge: f32,
) -> ([[Option<Hit>; LANES]; G], u32) {
    closest_hits_masked(scene, rays, &[[true; LANES]; G], skip, edge)
}

/// [`closest_hits_in`] for the wanted lanes only; the others are not
/// traced and answer `None`.
pub fn closest_hits_masked<const G: usize>(
    scene: &FlatScene,
    rays: &[[Ray; LANES]; G],
    wanted: &[[bool; LANES]; G],
    skip: u32,
    edge: f32,
) -> ([[Option<Hit>; LANES]; G], u32) {
    let lanes = wanted.map(|w| BVec4A::new(w[0], w[1], w[2], w[3]));
    let best = trace(scene, rays, &lanes, skip, edge, false);
    let mut hits = best.hits;
    let mut again = 0;
    for g in 0..G {
        let retrace = ((best.unsure[g] | best.unusable[g]) & lanes[g]).bitmask();
        for (k, hit) in hits[g].iter_mut().enumerate() {
            if retrace & (1 << k) != 0 {
                *hit = closest_hit(scene, &rays[g][k], skip, edge);
            }
        }
        again += retrace.count_ones();
    }
    (hits, again)
}

/// Whether each wanted ray of `G` groups of four (fresh rays, no instance
/// skipped) hits anything within its interval, exactly
/// `closest_hit(scene, ray, NO_INSTANCE, edge).is_some()`; the lanes not
/// wanted are not traced and answer `false`.
pub fn occluded<const G: usize>(
    scene: &FlatScene,
    rays: &[[Ray; LANES]; G],
    wanted: &[[bool; LANES]; G],
    edge: f32,
) -> [[bool; LANES]; G] {
    let lanes = wanted.map(|w| BVec4A::new(w[0], w[1], w[2], w[3]));
    let best = trace(scene, rays, &lanes, NO_INSTANCE, edge, true);
    let mut out = [[false; LANES]; G];
    for g in 0..G {
        let retrace = (best.unusable[g] & lanes[g]).bitmask();
        for k in 0..LANES {
            out[g][k] = if retrace & (1 << k) != 0 {
                closest_hit(scene, &rays[g][k], NO_INSTANCE, edge).is_some()
            } else {
                lanes[g].test(k) && best.hits[g][k].is_some()
            };
        }
    }
    out
}

/// The packet walk of both levels for the lanes of `lanes`.
#[inline(always)]
fn trace<const G: usize>(
    scene: &FlatScene,
    rays: &[[Ray; LANES]; G],
    lanes: &Mask<G>,
    skip: u32,
    edge: f32,
    first_hit_ends: bool,
) -> Best<G> {
    let mut best = Best {
        t_max: rays.map(|g| Vec4::from_array(g.map(|r| r.t_max))),
        hits: [[None; LANES]; G],
        unsure: [BVec4A::FALSE; G],
        unusable: [BVec4A::FALSE; G],
        first_hit_ends,
    };
    let mut usable = *lanes;
    for g in 0..G {
        for (k, ray) in rays[g].iter().enumerate() {
            if !simd_allowed(ray.origin, ray.dir, ray) {
                usable[g].set(k, false);
            }
        }
        best.unusable[g] = lanes[g] & !usable[g];
    }
    if !any(&usable) {
        return best;
    }
    let world = Packet {
        origin: rays.map(|g| Lanes3::new(g.map(|r| r.origin))),
        dir: rays.map(|g| Lanes3::new(g.map(|r| r.dir))),
        inv_dir: rays.map(|g| Lanes3::new(g.map(|r| safe_inverse(r.dir)))),
        t_min: rays.map(|g| Vec4::from_array(g.map(|r| r.t_min))),
    };
    walk::walk(
        &scene.tlas_nodes,
        0,
        &world,
        &usable,
        &mut best,
        |leaf, active, entry, best| {
            if leaf.first != skip {
                hit_instance(scene, rays, leaf.first, edge, active, entry, best)
            }
        },
    );
    best
}
