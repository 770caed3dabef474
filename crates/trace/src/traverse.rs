//! Two-level closest-hit traversal (`wgsl/traverse.wgsl`).

use accel::FlatScene;
use accel::layout::Node;
use glam::Vec3;

use crate::intersect::{moller_trumbore, ray_box, safe_inverse};
use crate::vec::{transform_point, transform_vector};

/// Entries of each traversal stack; trees deeper than this are rejected
/// before tracing (`accel::FlatScene::check_depth`).
pub const STACK_SIZE: usize = accel::layout::STACK_SIZE as usize;
/// `skip` value that skips no instance.
pub const NO_INSTANCE: u32 = u32::MAX;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    pub dir: Vec3,
    pub t_min: f32,
    pub t_max: f32,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub t: f32,
    pub u: f32,
    pub v: f32,
    pub instance: u32,
    /// Global index into `FlatScene::triangles`.
    pub triangle: u32,
}

/// Visits the BVH rooted at `root` front to back and calls `leaf` for each
/// leaf whose box the ray enters before `*t_max`. `leaf` may lower `*t_max`.
fn walk(
    nodes: &[Node],
    root: u32,
    origin: Vec3,
    inv_dir: Vec3,
    t_min: f32,
    t_max: &mut f32,
    mut leaf: impl FnMut(&Node, &mut f32),
) {
    if ray_box(&nodes[root as usize], origin, inv_dir, t_min, *t_max).is_none() {
        return;
    }
    let mut stack = [(0u32, 0f32); STACK_SIZE];
    let mut depth = 0;
    let mut index = root;
    loop {
        let node = &nodes[index as usize];
        if node.count == 0 {
            let (a, b) = (node.first, node.first + 1);
            let ta = ray_box(&nodes[a as usize], origin, inv_dir, t_min, *t_max);
            let tb = ray_box(&nodes[b as usize], origin, inv_dir, t_min, *t_max);
            match (ta, tb) {
                (Some(ta), Some(tb)) => {
                    let (near, far, t_far) = if ta <= tb { (a, b, tb) } else { (b, a, ta) };
                    stack[depth] = (far, t_far);
                    depth += 1;
                    index = near;
                    continue;
                }
                (Some(_), None) => {
                    index = a;
                    continue;
                }
                (None, Some(_)) => {
                    index = b;
                    continue;
                }
                (None, None) => {}
            }
        } else {
            leaf(node, t_max);
        }
        // Pop the nearest pending node that still lies before the best hit.
        loop {
            if depth == 0 {
                return;
            }
            depth -= 1;
            let (next, t_near) = stack[depth];
            if t_near <= *t_max {
                index = next;
                break;
            }
        }
    }
}

/// The closest hit along `ray` over the whole scene, ignoring instance
/// `skip` (the portal a continued ray emerges from).
pub fn closest_hit(scene: &FlatScene, ray: &Ray, skip: u32, edge_tolerance: f32) -> Option<Hit> {
    let mut best: Option<Hit> = None;
    let mut t_max = ray.t_max;
    let inv_dir = safe_inverse(ray.dir);
    walk(
        &scene.tlas_nodes,
        0,
        ray.origin,
        inv_dir,
        ray.t_min,
        &mut t_max,
        |leaf, t_max| {
            let instance = leaf.first;
            if instance != skip {
                hit_instance(scene, ray, instance, edge_tolerance, t_max, &mut best);
            }
        },
    );
    best
}

/// The closest hit along `ray` on one instance only (travel asks whether it
/// is still inside the portal it came out of).
pub fn instance_hit(
    scene: &FlatScene,
    ray: &Ray,
    instance: u32,
    edge_tolerance: f32,
) -> Option<Hit> {
    let mut best = None;
    let mut t_max = ray.t_max;
    hit_instance(scene, ray, instance, edge_tolerance, &mut t_max, &mut best);
    best
}

/// Tests one instance's bottom level, lowering `*t_max` and replacing
/// `*best` with every closer hit.
#[inline(always)]
fn hit_instance(
    scene: &FlatScene,
    ray: &Ray,
    instance: u32,
    edge_tolerance: f32,
    t_max: &mut f32,
    best: &mut Option<Hit>,
) {
    let inst = &scene.instances[instance as usize];
    // Object space keeps t: the direction is transformed, not normalised.
    let origin = transform_point(&inst.object_from_world, ray.origin);
    let dir = transform_vector(&inst.object_from_world, ray.dir);
    let inv = safe_inverse(dir);
    walk(
        &scene.blas_nodes,
        inst.blas_root,
        origin,
        inv,
        ray.t_min,
        t_max,
        |leaf, t_max| {
            for triangle in leaf.first..leaf.first + leaf.count {
                let tri = &scene.triangles[triangle as usize];
                if let Some(h) =
                    moller_trumbore(tri, origin, dir, ray.t_min, *t_max, edge_tolerance)
                {
                    *t_max = h.t;
                    *best = Some(Hit {
                        t: h.t,
                        u: h.u,
                        v: h.v,
                        instance,
                        triangle,
                    });
                }
            }
        },
    );
}
