//! Four coherent rays through the two-level BVH at once, one per SIMD
//! lane: rays from one eye (or towards one light) share most of their node
//! visits, so one box test serves four rays. The render traces its camera
//! rays (2×2 quads of pixels), its shadow rays towards each direct light
//! and its first segments past a portal or mirror so.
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
mod quad;

use accel::FlatScene;
use glam::BVec4A;

use crate::traverse::{Hit, NO_INSTANCE, Ray, closest_hit};

pub use lanes::LANES;

/// The closest hits of four fresh rays (no instance skipped), each exactly
/// `closest_hit(scene, &rays[k], NO_INSTANCE, edge)`.
#[inline]
pub fn closest_hits(scene: &FlatScene, rays: &[Ray; LANES], edge: f32) -> [Option<Hit>; LANES] {
    closest_hits_counted(scene, rays, edge).0
}

/// [`closest_hits`] and how many of the lanes were traced again alone (a
/// near coincidence, or a ray the SIMD formulas cannot take): the retrace
/// share the primary bench reports.
#[inline]
pub fn closest_hits_counted(
    scene: &FlatScene,
    rays: &[Ray; LANES],
    edge: f32,
) -> ([Option<Hit>; LANES], u32) {
    closest_hits_masked(scene, rays, [true; LANES], NO_INSTANCE, edge)
}

/// The closest hits of the wanted lanes of four rays that all ignore
/// instance `skip` (`NO_INSTANCE` for fresh rays), each exactly
/// `closest_hit(scene, ray, skip, edge)`, the others `None` untraced; and
/// how many lanes were traced again alone.
#[inline]
pub fn closest_hits_masked(
    scene: &FlatScene,
    rays: &[Ray; LANES],
    wanted: [bool; LANES],
    skip: u32,
    edge: f32,
) -> ([Option<Hit>; LANES], u32) {
    let lanes = BVec4A::from_array(wanted);
    let best = quad::trace(scene, rays, lanes, skip, edge, false);
    let retrace = ((best.unsure | best.unusable) & lanes).bitmask();
    let mut hits = best.hits;
    for (k, hit) in hits.iter_mut().enumerate() {
        if retrace & (1 << k) != 0 {
            *hit = closest_hit(scene, &rays[k], skip, edge);
        }
    }
    (hits, retrace.count_ones())
}

/// Whether each wanted ray of four (fresh rays, no instance skipped) hits
/// anything within its interval, exactly
/// `closest_hit(scene, ray, NO_INSTANCE, edge).is_some()`; the lanes not
/// wanted are not traced and answer `false`.
#[inline]
pub fn occluded(
    scene: &FlatScene,
    rays: &[Ray; LANES],
    wanted: [bool; LANES],
    edge: f32,
) -> [bool; LANES] {
    let lanes = BVec4A::from_array(wanted);
    let best = quad::trace(scene, rays, lanes, NO_INSTANCE, edge, true);
    let retrace = (best.unusable & lanes).bitmask();
    std::array::from_fn(|k| {
        if retrace & (1 << k) != 0 {
            closest_hit(scene, &rays[k], NO_INSTANCE, edge).is_some()
        } else {
            wanted[k] && best.hits[k].is_some()
        }
    })
}
