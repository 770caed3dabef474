//! Small helpers over layout arrays (`[f32; 4]` rows and vectors).

use accel::layout::Rows3x4;
use glam::{Vec3, Vec4};

pub fn v3(a: [f32; 4]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

/// `rows · (p, 1)`.
pub fn transform_point(m: &Rows3x4, p: Vec3) -> Vec3 {
    let p = p.extend(1.0);
    Vec3::new(
        Vec4::from(m[0]).dot(p),
        Vec4::from(m[1]).dot(p),
        Vec4::from(m[2]).dot(p),
    )
}

/// `rows · (d, 0)`.
pub fn transform_vector(m: &Rows3x4, d: Vec3) -> Vec3 {
    Vec3::new(v3(m[0]).dot(d), v3(m[1]).dot(d), v3(m[2]).dot(d))
}

/// `transpose(linear(rows)) · n`: object normals to world with the
/// object-from-world rows (the inverse transpose of world-from-object).
pub fn transform_normal(object_from_world: &Rows3x4, n: Vec3) -> Vec3 {
    v3(object_from_world[0]) * n.x + v3(object_from_world[1]) * n.y + v3(object_from_world[2]) * n.z
}

pub fn max_abs_component(p: Vec3) -> f32 {
    p.abs().max_element()
}
