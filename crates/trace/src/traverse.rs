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

use crate::intersect::{TriangleHit, moller_trumbore, moller_trumbore_a, ray_box, safe_inverse};
use crate::simd::{PairRay, all_finite, ray_box_pair, safe_inverse_a, transform_ray};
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

/// A ray prepared for one level's box and triangle tests.
trait LevelRay: Copy {
    fn enters(&self, node: &Node, t_min: f32, t_max: f32) -> Option<f32>;
    /// [`LevelRay::enters`] of both nodes: a mask (bit 0 for `pair[0]`,
    /// bit 1 for `pair[1]`) and the entry distances where it is set.
    fn enters_pair(&self, pair: &[Node; 2], t_min: f32, t_max: f32) -> (u32, f32, f32);
    fn triangle(&self, tri: &Triangle, t_min: f32, t_max: f32, edge: f32) -> Option<TriangleHit>;
}

/// The common case, in SIMD lanes: origin and direction finite and the
/// ray's interval not NaN, so that no lane is ever NaN and the lane-wise
/// tests give the scalar ones' answers exactly ([`simd_allowed`]).
/// `WIDE`: the box pairs in AVX ([`crate::simd::ray_box_pair_avx`]).
#[derive(Clone, Copy)]
struct SimdRay<const WIDE: bool> {
    origin: Vec3A,
    dir: Vec3A,
    boxes: PairRay,
}

impl<const WIDE: bool> SimdRay<WIDE> {
    #[inline(always)]
    fn new(origin: Vec3A, dir: Vec3A) -> SimdRay<WIDE> {
        SimdRay {
            origin,
            dir,
            boxes: PairRay::new(origin, safe_inverse_a(dir)),
        }
    }
}

/// Anything else: [`crate::intersect`]'s scalar formulas, whose NaN
/// handling the SIMD box test does not reproduce.
#[derive(Clone, Copy)]
struct ScalarRay {
    origin: Vec3,
    dir: Vec3,
    inv_dir: Vec3,
}

#[inline(always)]
fn simd_allowed(origin: Vec3A, dir: Vec3A, ray: &Ray) -> bool {
    all_finite(origin, dir) && !ray.t_min.is_nan() && !ray.t_max.is_nan()
}

impl<const WIDE: bool> LevelRay for SimdRay<WIDE> {
    #[inline(always)]
    fn enters(&self, node: &Node, t_min: f32, t_max: f32) -> Option<f32> {
        let (mask, t, _) = ray_box_pair(&[*node; 2], &self.boxes, t_min, t_max);
        (mask & 1 != 0).then_some(t)
    }

    #[inline(always)]
    fn enters_pair(&self, pair: &[Node; 2], t_min: f32, t_max: f32) -> (u32, f32, f32) {
        #[cfg(target_arch = "x86_64")]
        if WIDE {
            // SAFETY: only `hit_instance_avx`, on a CPU with AVX, makes a
            // wide ray.
            return unsafe { crate::simd::ray_box_pair_avx(pair, &self.boxes, t_min, t_max) };
        }
        ray_box_pair(pair, &self.boxes, t_min, t_max)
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
    fn enters_pair(&self, pair: &[Node; 2], t_min: f32, t_max: f32) -> (u32, f32, f32) {
        let a = self.enters(&pair[0], t_min, t_max);
        let b = self.enters(&pair[1], t_min, t_max);
        let mask = a.is_some() as u32 | (b.is_some() as u32) << 1;
        (mask, a.unwrap_or(0.0), b.unwrap_or(0.0))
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
            let pair: &[Node; 2] = nodes[a as usize..a as usize + 2]
                .try_into()
                .expect("a range of two nodes");
            let (mask, ta, tb) = ray.enters_pair(pair, t_min, *t_max);
            match mask {
                3 => {
                    let (near, far, t_far) = if ta <= tb {
                        (a, a + 1, tb)
                    } else {
                        (a + 1, a, ta)
                    };
                    stack.push((far, t_far));
                    index = near;
                    continue;
                }
                1 => {
                    index = a;
                    continue;
                }
                2 => {
                    index = a + 1;
                    continue;
                }
                _ => {}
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
#[inline]
pub fn closest_hit(scene: &FlatScene, ray: &Ray, skip: u32, edge_tolerance: f32) -> Option<Hit> {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU has AVX.
        return unsafe { closest_hit_avx(scene, ray, skip, edge_tolerance) };
    }
    closest_hit_here::<false>(scene, ray, skip, edge_tolerance)
}

/// [`closest_hit`] without its AVX path, for tests on CPUs that have AVX.
#[doc(hidden)]
pub fn closest_hit_sse(
    scene: &FlatScene,
    ray: &Ray,
    skip: u32,
    edge_tolerance: f32,
) -> Option<Hit> {
    closest_hit_here::<false>(scene, ray, skip, edge_tolerance)
}

/// [`closest_hit`] compiled for AVX: the same SSE arithmetic in VEX
/// encoding, whose three-operand forms spare the register copies.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn closest_hit_avx(scene: &FlatScene, ray: &Ray, skip: u32, edge_tolerance: f32) -> Option<Hit> {
    closest_hit_here::<true>(scene, ray, skip, edge_tolerance)
}

/// The top level; `AVX`: the bottom levels in [`hit_instance_avx`] (a
/// closure is compiled without its caller's target features).
#[inline(always)]
fn closest_hit_here<const AVX: bool>(
    scene: &FlatScene,
    ray: &Ray,
    skip: u32,
    edge_tolerance: f32,
) -> Option<Hit> {
    let mut best: Option<Hit> = None;
    let mut t_max = ray.t_max;
    let visit = |leaf: &Node, t_max: &mut f32| {
        let instance = leaf.first;
        if instance != skip {
            hit_instance_for::<AVX>(scene, ray, instance, edge_tolerance, t_max, &mut best);
        }
    };
    let nodes = &scene.tlas_nodes;
    if simd_allowed(ray.origin.into(), ray.dir.into(), ray) {
        let world = SimdRay::<false>::new(ray.origin.into(), ray.dir.into());
        walk(nodes, 0, &world, ray.t_min, &mut t_max, visit);
    } else {
        let world = ScalarRay {
            origin: ray.origin,
            dir: ray.dir,
            inv_dir: safe_inverse(ray.dir),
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
    hit_instance::<false>(scene, ray, instance, edge_tolerance, &mut t_max, &mut best);
    best
}

#[inline(always)]
fn hit_instance_for<const AVX: bool>(
    scene: &FlatScene,
    ray: &Ray,
    instance: u32,
    edge_tolerance: f32,
    t_max: &mut f32,
    best: &mut Option<Hit>,
) {
    #[cfg(target_arch = "x86_64")]
    if AVX {
        // SAFETY: only `closest_hit_avx`, on a CPU with AVX, gets here.
        return unsafe { hit_instance_avx(scene, ray, instance, edge_tolerance, t_max, best) };
    }
    hit_instance::<false>(scene, ray, instance, edge_tolerance, t_max, best)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn hit_instance_avx(
    scene: &FlatScene,
    ray: &Ray,
    instance: u32,
    edge_tolerance: f32,
    t_max: &mut f32,
    best: &mut Option<Hit>,
) {
    hit_instance::<true>(scene, ray, instance, edge_tolerance, t_max, best)
}

/// Tests one instance's bottom level, lowering `*t_max` and replacing
/// `*best` with every closer hit.
#[inline(always)]
fn hit_instance<const WIDE: bool>(
    scene: &FlatScene,
    ray: &Ray,
    instance: u32,
    edge_tolerance: f32,
    t_max: &mut f32,
    best: &mut Option<Hit>,
) {
    let inst = &scene.instances[instance as usize];
    // Object space keeps t: the direction is transformed, not normalised.
    let (origin, dir) = transform_ray(&inst.object_from_world, ray.origin, ray.dir);
    if simd_allowed(origin, dir, ray) {
        let object = SimdRay::<WIDE>::new(origin, dir);
        walk_triangles(scene, ray, &object, instance, edge_tolerance, t_max, best);
    } else {
        let object = ScalarRay {
            origin: transform_point(&inst.object_from_world, ray.origin),
            dir: transform_vector(&inst.object_from_world, ray.dir),
            inv_dir: safe_inverse(transform_vector(&inst.object_from_world, ray.dir)),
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
