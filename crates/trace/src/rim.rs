//! Portal rims (WGSL twins `on_rim` and `albedo_of` in `wgsl/shade.wgsl`): the band along a portal quad's edge
//! that is an opaque surface in the rim's colour, so a player sees where
//! a portal is whatever its view shows. It belongs to the portal's surface:
//! traced, lit and shadowed like any surface, seen through other portals
//! and in mirrors, and it blocks light that would pass the portal there.

use accel::layout::{Instance, unpack_rgb8};
use glam::Vec3;

use crate::vec::{transform_point, v3};

/// Whether `point` (flat coordinates) on `inst` lies on its rim: within
/// `rim_width` level units of the edge of the unit quad in the object's XY
/// plane. The distance to each edge is measured along that axis's world
/// length, so a quad scaled 1×2 gets a band of one width all round.
#[inline]
pub fn on_rim(inst: &Instance, point: Vec3) -> bool {
    if inst.rim_width <= 0.0 {
        return false;
    }
    let p = transform_point(&inst.object_from_world, point);
    let m = &inst.world_from_object;
    let sx = Vec3::new(m[0][0], m[1][0], m[2][0]).length();
    let sy = Vec3::new(m[0][1], m[1][1], m[2][1]).length();
    (0.5 - p.x.abs()) * sx < inst.rim_width || (0.5 - p.y.abs()) * sy < inst.rim_width
}

/// The rim's colour.
pub fn rim_colour(inst: &Instance) -> Vec3 {
    let [r, g, b] = unpack_rgb8(inst.rim_colour);
    v3([r, g, b, 0.0])
}
