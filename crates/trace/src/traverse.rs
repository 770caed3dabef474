//! Two-level closest-hit traversal (`wgsl/traverse.wgsl`).
//!
//! Both levels visit nodes in the kernel's order: both children of an inner
//! node tested per step, the nearer (the first on a tie) taken and the other
//! pushed with its entry distance, pops skipping nodes that begin past the
//! best hit. The arithmetic is the kernel's formula for formula; only its
//! evaluation is fast (boxes as SIMD lanes, no per-ray stack clearing), so
//! the hits are bit for bit those of the plain scalar traversal
//! (`tests/cpu_traversal.rs`). A ray with a non-finite origin, direction or
//! interval (which never hits a triangle) takes [`crate::intersect`]'s
//! scalar formulas, so even its node visits stay as they were.

use std::mem::MaybeUninit;

use accel::FlatScene;
use accel::layout::{Node, Triangle};
use glam::{Vec3, Vec3A};

use crate::intersect::{
    TriangleHit, moller_trumbore, moller_trumbore_a, ray_box, ray_box_a, safe_inverse,
};
use crate::vec::{transform_point, transform_vector};

/// Entries of each traversal stack; trees deeper than this are rejected
/// before tracing (`accel::FlatScene::check_depth`).
pub const STACK_SIZE: usize = accel::layout::STACK_SIZE as usize;
pub use accel::layout::NO_INSTANCE;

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

/// A ray prepared for one level's box and triangle tests.
trait LevelRay: Copy {
    fn enters(&self, node: &Node, t_min: f32, t_max: f32) -> Option<f32>;
    fn triangle(&self, tri: &Triangle, t_min: f32, t_max: f32, edge: f32) -> Option<TriangleHit>;
}

/// The common case, in SIMD lanes: origin and direction finite and the
/// ray's interval not NaN, so that no lane is ever NaN and the lane-wise
/// tests give the scalar ones' answers exactly ([`simd_allowed`]).
#[derive(Clone, Copy)]
struct SimdRay {
    origin: Vec3A,
    dir: Vec3A,
    inv_dir: Vec3A,
}

/// Anything else: [`crate::intersect`]'s scalar formulas, whose NaN
/// handling the SIMD box test does not reproduce.
#[derive(Clone, Copy)]
struct ScalarRay {
    origin: Vec3,
    dir: Vec3,
    inv_dir: Vec3,
}

pub(crate) fn simd_allowed(origin: Vec3, dir: Vec3, ray: &Ray) -> bool {
    origin.is_finite() && dir.is_finite() && !ray.t_min.is_nan() && !ray.t_max.is_nan()
}

impl LevelRay for SimdRay {
    #[inline(always)]
    fn enters(&self, node: &Node, t_min: f32, t_max: f32) -> Option<f32> {
        ray_box_a(node, self.origin, self.inv_dir, t_min, t_max)
    }

    #[inline(always)]
    fn triangle(&self, tri: &Triangle, t_min: f32, t_max: f32, edge: f32) -> Option<TriangleHit> {
        moller_trumbore_a(tri, self.origin, self.dir, t_min, t_max, edge)
    }
}

impl LevelRay for ScalarRay {
    #[inline(always)]
    fn enters(&self, node: &Node, t_min: f32, t_max: f32) -> Option<f32> {
        ray_box(node, self.origin, self.inv_dir, t_min, t_max)
    }

    #[inline(always)]
    fn triangle(&self, tri: &Triangle, t_min: f32, t_max: f32, edge: f32) -> Option<TriangleHit> {
        moller_trumbore(tri, self.origin, self.dir, t_min, t_max, edge)
    }
}

/// A traversal stack of pending `(node, entry distance)` pairs, never
/// cleared: only entries below `depth` are read.
struct Stack {
    entries: [MaybeUninit<(u32, f32)>; STACK_SIZE],
    depth: usize,
}

impl Stack {
    #[inline(always)]
    fn new() -> Stack {
        Stack {
            entries: [MaybeUninit::uninit(); STACK_SIZE],
            depth: 0,
        }
    }

    /// Panics on overflow, as indexing a full array would: only a tree
    /// deeper than [`STACK_SIZE`], which the builders rule out, gets here.
    #[inline(always)]
    fn push(&mut self, entry: (u32, f32)) {
        self.entries[self.depth] = MaybeUninit::new(entry);
        self.depth += 1;
    }

    #[inline(always)]
    fn pop(&mut self) -> Option<(u32, f32)> {
        if self.depth == 0 {
            return None;
        }
        self.depth -= 1;
        // SAFETY: every entry below `depth` was written by `push`.
        Some(unsafe { self.entries[self.depth].assume_init() })
    }
}

/// Visits the BVH rooted at `root` front to back and calls `leaf` for each
/// leaf whose box the ray enters before `*t_max`. `leaf` may lower `*t_max`.
#[inline(always)]
fn walk(
    nodes: &[Node],
    root: u32,
    ray: &impl LevelRay,
    t_min: f32,
    t_max: &mut f32,
    mut leaf: impl FnMut(&Node, &mut f32),
) {
    if ray.enters(&nodes[root as usize], t_min, *t_max).is_none() {
        return;
    }
    let mut stack = Stack::new();
    let mut index = root;
    loop {
        let node = &nodes[index as usize];
        if node.count == 0 {
            let a = node.first;
            let pair = &nodes[a as usize..a as usize + 2];
            let ta = ray.enters(&pair[0], t_min, *t_max);
            let tb = ray.enters(&pair[1], t_min, *t_max);
            match (ta, tb) {
                (Some(ta), Some(tb)) => {
                    let (near, far, t_far) = if ta <= tb {
                        (a, a + 1, tb)
                    } else {
                        (a + 1, a, ta)
                    };
                    stack.push((far, t_far));
                    index = near;
                    continue;
                }
                (Some(_), None) => {
                    index = a;
                    continue;
                }
                (None, Some(_)) => {
                    index = a + 1;
                    continue;
                }
                (None, None) => {}
            }
        } else {
            leaf(node, t_max);
        }
        // Pop the nearest pending node that still lies before the best hit.
        loop {
            let Some((next, t_near)) = stack.pop() else {
                return;
            };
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
    let visit = |leaf: &Node, t_max: &mut f32| {
        let instance = leaf.first;
        if instance != skip {
            hit_instance(scene, ray, instance, edge_tolerance, t_max, &mut best);
        }
    };
    let nodes = &scene.tlas_nodes;
    if simd_allowed(ray.origin, ray.dir, ray) {
        let world = SimdRay {
            origin: ray.origin.into(),
            dir: ray.dir.into(),
            inv_dir: inv_dir.into(),
        };
        walk(nodes, 0, &world, ray.t_min, &mut t_max, visit);
    } else {
        let world = ScalarRay {
            origin: ray.origin,
            dir: ray.dir,
            inv_dir,
        };
        walk(nodes, 0, &world, ray.t_min, &mut t_max, visit);
    }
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
    let inv_dir = safe_inverse(dir);
    if simd_allowed(origin, dir, ray) {
        let object = SimdRay {
            origin: origin.into(),
            dir: dir.into(),
            inv_dir: inv_dir.into(),
        };
        walk_triangles(scene, ray, &object, instance, edge_tolerance, t_max, best);
    } else {
        let object = ScalarRay {
            origin,
            dir,
            inv_dir,
        };
        walk_triangles(scene, ray, &object, instance, edge_tolerance, t_max, best);
    }
}

/// Walks `instance`'s bottom level with `object`, the ray in its space.
#[inline(always)]
fn walk_triangles(
    scene: &FlatScene,
    ray: &Ray,
    object: &impl LevelRay,
    instance: u32,
    edge_tolerance: f32,
    t_max: &mut f32,
    best: &mut Option<Hit>,
) {
    let inst = &scene.instances[instance as usize];
    let triangles = &scene.triangles[..];
    walk(
        &scene.blas_nodes,
        inst.blas_root,
        object,
        ray.t_min,
        t_max,
        |leaf, t_max| {
            let first = leaf.first as usize;
            let leaf_triangles = &triangles[first..first + leaf.count as usize];
            for (k, tri) in leaf_triangles.iter().enumerate() {
                if let Some(h) = object.triangle(tri, ray.t_min, *t_max, edge_tolerance) {
                    *t_max = h.t;
                    *best = Some(Hit {
                        t: h.t,
                        u: h.u,
                        v: h.v,
                        instance,
                        triangle: leaf.first + k as u32,
                    });
                }
            }
        },
    );
}
