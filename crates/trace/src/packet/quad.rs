//! One packet of four rays, one per SIMD lane, through both levels.

use std::mem::MaybeUninit;

use accel::FlatScene;
use accel::layout::{Node, Triangle};
use glam::{BVec4A, Vec4};

use super::lanes::{LANES, Lanes3, intervals_not_nan, lane_values, transform_point_lanes};
use crate::traverse::{Hit, Ray, STACK_SIZE};

/// Relative distance from a lane's best `t` within which a rejected hit or
/// a culled box sends the lane back to its own traversal: far above the
/// few ulps by which a box entry and a triangle's `t` can round past each
/// other, far below the gaps between a view's surfaces.
const NEAR_TIE: f32 = 1e-4;

/// Four rays in one level's space.
struct Packet {
    origin: Lanes3,
    dir: Lanes3,
    inv_dir: Lanes3,
    t_min: Vec4,
}

/// The lanes' progress: best `t` so far, the best hits, the lanes that met
/// a near coincidence and those the SIMD formulas could not take.
pub(super) struct Best {
    pub t_max: Vec4,
    pub hits: [Option<Hit>; LANES],
    pub unsure: BVec4A,
    pub unusable: BVec4A,
    /// Whether a lane's first hit ends it (occlusion): its best `t` then
    /// drops below every entry, so no box takes the lane again.
    first_hit_ends: bool,
}

impl Best {
    #[inline(always)]
    fn near_tie(&self) -> Vec4 {
        self.t_max * (1.0 + NEAR_TIE)
    }
}

/// A box test in every lane: which lanes enter `node` before their best
/// `t`, with their entry distances; lanes culled by their best `t` alone
/// and within [`NEAR_TIE`] of it are marked unsure.
#[inline(always)]
fn enters(node: &Node, ray: &Packet, lanes: BVec4A, best: &mut Best) -> (BVec4A, Vec4) {
    let axis = |min: f32, max: f32, o: Vec4, inv: Vec4| {
        let t0 = (Vec4::splat(min) - o) * inv;
        let t1 = (Vec4::splat(max) - o) * inv;
        (t0.min(t1), t0.max(t1))
    };
    let (lx, hx) = axis(node.min[0], node.max[0], ray.origin.x, ray.inv_dir.x);
    let (ly, hy) = axis(node.min[1], node.max[1], ray.origin.y, ray.inv_dir.y);
    let (lz, hz) = axis(node.min[2], node.max[2], ray.origin.z, ray.inv_dir.z);
    let near = lx.max(ly).max(lz.max(ray.t_min));
    let far = hx.min(hy).min(hz) * crate::intersect::SLAB_ROBUST;
    let in_slabs = near.cmple(far) & lanes;
    let before_best = near.cmple(best.t_max);
    best.unsure |= in_slabs & !before_best & near.cmple(best.near_tie());
    (in_slabs & before_best, near)
}

/// A pending node: its index, the lanes that entered it, their entries.
type Pending = (u32, BVec4A, Vec4);

/// The packet's version of `traverse::walk`: both children tested per step,
/// the lanes that entered either go on, the child the nearest lane enters
/// first is taken first, pops drop the lanes whose best lies before the
/// entry. `leaf` gets the lanes that reached the leaf and their entries.
#[inline(always)]
fn walk(
    nodes: &[Node],
    root: u32,
    ray: &Packet,
    lanes: BVec4A,
    best: &mut Best,
    mut leaf: impl FnMut(&Node, BVec4A, Vec4, &mut Best),
) {
    let (mut active, mut entry) = enters(&nodes[root as usize], ray, lanes, best);
    if !active.any() {
        return;
    }
    let mut stack = [MaybeUninit::<Pending>::uninit(); STACK_SIZE];
    let mut depth = 0;
    let mut index = root;
    loop {
        let node = &nodes[index as usize];
        if node.count == 0 {
            let a = node.first;
            let pair = &nodes[a as usize..a as usize + 2];
            let (in_a, ta) = enters(&pair[0], ray, active, best);
            let (in_b, tb) = enters(&pair[1], ray, active, best);
            match (in_a.any(), in_b.any()) {
                (true, true) => {
                    let nearest = |lanes: BVec4A, t: Vec4| {
                        Vec4::select(lanes, t, Vec4::INFINITY).min_element()
                    };
                    let a_first = nearest(in_a, ta) <= nearest(in_b, tb);
                    let (near, far) = if a_first {
                        ((a, in_a, ta), (a + 1, in_b, tb))
                    } else {
                        ((a + 1, in_b, tb), (a, in_a, ta))
                    };
                    // Deeper than the builders allow panics, as in `walk`.
                    stack[depth] = MaybeUninit::new(far);
                    depth += 1;
                    (index, active, entry) = near;
                    continue;
                }
                (true, false) => {
                    (index, active, entry) = (a, in_a, ta);
                    continue;
                }
                (false, true) => {
                    (index, active, entry) = (a + 1, in_b, tb);
                    continue;
                }
                (false, false) => {}
            }
        } else {
            leaf(node, active, entry, best);
        }
        loop {
            if depth == 0 {
                return;
            }
            depth -= 1;
            // SAFETY: every entry below `depth` was written above.
            let (next, lanes, t_near) = unsafe { stack[depth].assume_init() };
            let keep = lanes & t_near.cmple(best.t_max);
            best.unsure |= lanes & !keep & t_near.cmple(best.near_tie());
            if keep.any() {
                (index, active, entry) = (next, keep, t_near);
                break;
            }
        }
    }
}

/// Möller–Trumbore against one triangle in every lane, `intersect`'s
/// formulas lane for lane: the lanes with a hit past `t_min` (whatever
/// their best) and the hits' `t`, `u`, `v`.
#[inline(always)]
fn triangle(tri: &Triangle, ray: &Packet, edge: f32) -> (BVec4A, Vec4, Vec4, Vec4) {
    let v0 = [tri.v0[0], tri.v0[1], tri.v0[2]];
    let e1 = [tri.v1[0] - v0[0], tri.v1[1] - v0[1], tri.v1[2] - v0[2]];
    let e2 = [tri.v2[0] - v0[0], tri.v2[1] - v0[1], tri.v2[2] - v0[2]];
    let p = ray.dir.cross(e2);
    let det = p.dot_one(e1);
    let inv_det = Vec4::ONE / det;
    let s = ray.origin.minus(v0);
    let u = s.dot(&p) * inv_det;
    let q = s.cross(e1);
    let v = ray.dir.dot(&q) * inv_det;
    let t = q.dot_one(e2) * inv_det;
    let (lo, hi) = (Vec4::splat(-edge), Vec4::splat(1.0 + edge));
    let hit = det.cmpne(Vec4::ZERO)
        & u.cmpge(lo)
        & u.cmple(hi)
        & v.cmpge(lo)
        & (u + v).cmple(hi)
        & t.cmpgt(ray.t_min);
    (hit, t, u, v)
}

/// One instance's bottom level for the lanes `lanes`, which entered its
/// top-level leaf at `leaf_entry`.
fn hit_instance(
    scene: &FlatScene,
    rays: &[Ray; LANES],
    instance: u32,
    edge: f32,
    lanes: BVec4A,
    leaf_entry: Vec4,
    best: &mut Best,
) {
    let inst = &scene.instances[instance as usize];
    let m = &inst.object_from_world;
    let world_origin = Lanes3::of(|k| rays[k].origin);
    let world_dir = Lanes3::of(|k| rays[k].dir);
    let origin = Lanes3 {
        x: transform_point_lanes(m[0], &world_origin),
        y: transform_point_lanes(m[1], &world_origin),
        z: transform_point_lanes(m[2], &world_origin),
    };
    let dir = Lanes3 {
        x: world_dir.dot_one([m[0][0], m[0][1], m[0][2]]),
        y: world_dir.dot_one([m[1][0], m[1][1], m[1][2]]),
        z: world_dir.dot_one([m[2][0], m[2][1], m[2][2]]),
    };
    let usable = lanes & origin.finite() & dir.finite() & intervals_not_nan(rays);
    best.unusable |= lanes & !usable;
    if !usable.any() {
        return;
    }
    let object = Packet {
        origin,
        dir,
        inv_dir: dir.safe_inverse(),
        t_min: lane_values(|k| rays[k].t_min),
    };
    let triangles = &scene.triangles[..];
    walk(
        &scene.blas_nodes,
        inst.blas_root,
        &object,
        usable,
        best,
        |leaf, active, entry, best| {
            let entered = entry.max(leaf_entry);
            let first = leaf.first as usize;
            for (k, tri) in triangles[first..first + leaf.count as usize]
                .iter()
                .enumerate()
            {
                let (hit, t, u, v) = triangle(tri, &object, edge);
                let hit = hit & active;
                let closer = hit & t.cmplt(best.t_max);
                best.unsure |=
                    (hit & !closer & t.cmple(best.near_tie())) | (closer & t.cmplt(entered));
                if !closer.any() {
                    continue;
                }
                let ended = if best.first_hit_ends {
                    Vec4::NEG_INFINITY
                } else {
                    t
                };
                best.t_max = Vec4::select(closer, ended, best.t_max);
                let bits = closer.bitmask();
                for lane in 0..LANES {
                    if bits & (1 << lane) != 0 {
                        best.hits[lane] = Some(Hit {
                            t: t[lane],
                            u: u[lane],
                            v: v[lane],
                            instance,
                            triangle: leaf.first + k as u32,
                        });
                    }
                }
            }
        },
    );
}

/// The packet walk of both levels for the lanes of `lanes`, ignoring
/// instance `skip`.
pub(super) fn trace(
    scene: &FlatScene,
    rays: &[Ray; LANES],
    lanes: BVec4A,
    skip: u32,
    edge: f32,
    first_hit_ends: bool,
) -> Best {
    let mut best = Best {
        t_max: lane_values(|k| rays[k].t_max),
        hits: [None; LANES],
        unsure: BVec4A::FALSE,
        unusable: BVec4A::FALSE,
        first_hit_ends,
    };
    let (origin, dir) = (Lanes3::of(|k| rays[k].origin), Lanes3::of(|k| rays[k].dir));
    let usable = lanes & origin.finite() & dir.finite() & intervals_not_nan(rays);
    best.unusable = lanes & !usable;
    if usable.any() {
        let world = Packet {
            origin,
            dir,
            inv_dir: dir.safe_inverse(),
            t_min: lane_values(|k| rays[k].t_min),
        };
        walk(
            &scene.tlas_nodes,
            0,
            &world,
            usable,
            &mut best,
            |leaf, active, entry, best| {
                if leaf.first != skip {
                    hit_instance(scene, rays, leaf.first, edge, active, entry, best)
                }
            },
        );
    }
    best
}
