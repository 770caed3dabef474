//! Diffuse shading (`wgsl/shade.wgsl`): albedo × Σ light colour × max(N·L, 0)
//! plus the ambient floor, and what it reads of a hit (its shading normal
//! and albedo). [`irradiance`] is the seed's model, without shadows;
//! `crate::light::surface_lit` adds what `crate::light` decides (shadows
//! and light through portals) when the frame asks for it.

use accel::FlatScene;
use accel::layout::Frame;
use glam::Vec3;

use crate::rim::{on_rim, rim_colour};
use crate::traverse::Hit;
use crate::vec::{transform_normal, v3};

/// World-space shading normal at `hit`, interpolated from the vertex normals
/// by the barycentrics and turned to face the incoming ray (triangles are
/// double-sided).
#[inline(always)]
pub fn shading_normal(scene: &FlatScene, hit: &Hit, dir: Vec3) -> Vec3 {
    let n = &scene.normals[hit.triangle as usize];
    let w = 1.0 - hit.u - hit.v;
    let mut object = v3(n.n0) * w + v3(n.n1) * hit.u + v3(n.n2) * hit.v;
    if object.length_squared() == 0.0 {
        let tri = &scene.triangles[hit.triangle as usize];
        object = (v3(tri.v1) - v3(tri.v0)).cross(v3(tri.v2) - v3(tri.v0));
    }
    let inst = &scene.instances[hit.instance as usize];
    let world = transform_normal(&inst.object_from_world, object).normalize_or_zero();
    if world.dot(dir) > 0.0 { -world } else { world }
}

/// Light arriving at `point` with normal `normal`: ambient + Σ c · max(N·L, 0).
#[inline(always)]
pub fn irradiance(frame: &Frame, point: Vec3, normal: Vec3) -> Vec3 {
    let mut sum = Vec3::splat(frame.ambient);
    for light in &frame.lights[..frame.light_count as usize] {
        let to_light = (Vec3::from(light.position) - point).normalize_or_zero();
        sum += Vec3::from(light.colour) * normal.dot(to_light).max(0.0);
    }
    sum
}

/// Shaded colour of a non-portal surface, unshadowed.
pub fn surface_colour(
    scene: &FlatScene,
    frame: &Frame,
    hit: &Hit,
    origin: Vec3,
    dir: Vec3,
) -> Vec3 {
    let point = origin + dir * hit.t;
    let normal = shading_normal(scene, hit, dir);
    albedo(scene, hit, point) * irradiance(frame, point, normal)
}

/// The albedo of the instance whose record shades `hit` at `point` (the
/// member a merged tree's triangle came from), its rim's colour on a
/// portal's rim. WGSL twin: `albedo_of` in shade.wgsl.
#[inline(always)]
pub fn albedo(scene: &FlatScene, hit: &Hit, point: Vec3) -> Vec3 {
    let source = scene.source_instance(hit.instance, hit.triangle);
    let inst = &scene.instances[source as usize];
    if on_rim(inst, point) {
        return rim_colour(inst);
    }
    Vec3::from(inst.albedo)
}
