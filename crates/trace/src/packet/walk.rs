//! The packet's walk of one level and its bottom-level leaves.

use std::mem::MaybeUninit;

use accel::FlatScene;
use accel::layout::Node;
use glam::{BVec4A, Vec3, Vec4};

use super::lanes::{Lanes3, Packet, triangle};
use super::{LANES, NEAR_TIE};
use crate::intersect::safe_inverse;
use crate::traverse::{Hit, Ray, STACK_SIZE, simd_allowed};
use crate::vec::{transform_point, transform_vector};

/// A lane mask per group of four rays.
pub(super) type Mask<const G: usize> = [BVec4A; G];

/// Whether any lane of any group is set.
#[inline(always)]
pub(super) fn any<const G: usize>(mask: &Mask<G>) -> bool {
    mask.iter().fold(BVec4A::FALSE, |a, &b| a | b).any()
}

/// The lanes' progress: best `t` so far, the best hits, the lanes that met
/// a near coincidence and those the SIMD formulas could not take.
pub(super) struct Best<const G: usize> {
    pub t_max: [Vec4; G],
    pub hits: [[Option<Hit>; LANES]; G],
    pub unsure: Mask<G>,
    pub unusable: Mask<G>,
    /// Whether a lane's first hit ends it (occlusion): its best `t` then
    /// drops below every entry, so no box takes the lane again.
    pub first_hit_ends: bool,
}

impl<const G: usize> Best<G> {
    #[inline(always)]
    fn near_tie(&self, g: usize) -> Vec4 {
        self.t_max[g] * (1.0 + NEAR_TIE)
    }
}

/// A box test in every lane: which lanes enter `node` before their best
/// `t`, with their entry distances; lanes culled by their best `t` alone
/// and within [`NEAR_TIE`] of it are marked unsure.
#[inline(always)]
fn enters<const G: usize>(
    node: &Node,
    ray: &Packet<G>,
    lanes: &Mask<G>,
    best: &mut Best<G>,
) -> (Mask<G>, [Vec4; G]) {
    let axis = |min: f32, max: f32, o: Vec4, inv: Vec4| {
        let t0 = (Vec4::splat(min) - o) * inv;
        let t1 = (Vec4::splat(max) - o) * inv;
        (t0.min(t1), t0.max(t1))
    };
    let mut inside = [BVec4A::FALSE; G];
    let mut entry = [Vec4::ZERO; G];
    for g in 0..G {
        let (o, inv) = (&ray.origin[g], &ray.inv_dir[g]);
        let (lx, hx) = axis(node.min[0], node.max[0], o.x, inv.x);
        let (ly, hy) = axis(node.min[1], node.max[1], o.y, inv.y);
        let (lz, hz) = axis(node.min[2], node.max[2], o.z, inv.z);
        let near = lx.max(ly).max(lz.max(ray.t_min[g]));
        let far = hx.min(hy).min(hz) * crate::intersect::SLAB_ROBUST;
        let in_slabs = near.cmple(far) & lanes[g];
        let before_best = near.cmple(best.t_max[g]);
        best.unsure[g] |= in_slabs & !before_best & near.cmple(best.near_tie(g));
        inside[g] = in_slabs & before_best;
        entry[g] = near;
    }
    (inside, entry)
}

/// A pending node: its index, the lanes that entered it, their entries.
type Pending<const G: usize> = (u32, Mask<G>, [Vec4; G]);

/// The smallest entry among the lanes of `lanes`.
#[inline(always)]
fn nearest<const G: usize>(lanes: &Mask<G>, t: &[Vec4; G]) -> f32 {
    let mut m = Vec4::INFINITY;
    for g in 0..G {
        m = m.min(Vec4::select(lanes[g], t[g], Vec4::INFINITY));
    }
    m.min_element()
}

/// The packet's version of `traverse::walk`: both children tested per step,
/// the lanes that entered either go on, the child the nearest lane enters
/// first is taken first, pops drop the lanes whose best lies before the
/// entry. `leaf` gets the lanes that reached the leaf and their entries.
#[inline(always)]
pub(super) fn walk<const G: usize>(
    nodes: &[Node],
    root: u32,
    ray: &Packet<G>,
    lanes: &Mask<G>,
    best: &mut Best<G>,
    mut leaf: impl FnMut(&Node, &Mask<G>, &[Vec4; G], &mut Best<G>),
) {
    let (mut active, mut entry) = enters(&nodes[root as usize], ray, lanes, best);
    if !any(&active) {
        return;
    }
    let mut stack = [MaybeUninit::<Pending<G>>::uninit(); STACK_SIZE];
    let mut depth = 0;
    let mut index = root;
    loop {
        let node = &nodes[index as usize];
        if node.count == 0 {
            let a = node.first;
            let pair = &nodes[a as usize..a as usize + 2];
            let (in_a, ta) = enters(&pair[0], ray, &active, best);
            let (in_b, tb) = enters(&pair[1], ray, &active, best);
            match (any(&in_a), any(&in_b)) {
                (true, true) => {
                    let a_first = nearest(&in_a, &ta) <= nearest(&in_b, &tb);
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
            leaf(node, &active, &entry, best);
        }
        loop {
            if depth == 0 {
                return;
            }
            depth -= 1;
            // SAFETY: every entry below `depth` was written above.
            let (next, lanes, t_near) = unsafe { stack[depth].assume_init() };
            let mut keep = [BVec4A::FALSE; G];
            for g in 0..G {
                keep[g] = lanes[g] & t_near[g].cmple(best.t_max[g]);
                best.unsure[g] |= lanes[g] & !keep[g] & t_near[g].cmple(best.near_tie(g));
            }
            if any(&keep) {
                (index, active, entry) = (next, keep, t_near);
                break;
            }
        }
    }
}

/// The rays of `rays` in instance `instance`'s object space, and the lanes
/// of `lanes` the SIMD formulas can take there.
#[inline(always)]
fn object_packet<const G: usize>(
    scene: &FlatScene,
    rays: &[[Ray; LANES]; G],
    instance: u32,
    lanes: &Mask<G>,
) -> (Packet<G>, Mask<G>) {
    let m = &scene.instances[instance as usize].object_from_world;
    let zero = Lanes3::new([Vec3::ZERO; LANES]);
    let mut object = Packet {
        origin: [zero; G],
        dir: [zero; G],
        inv_dir: [zero; G],
        t_min: [Vec4::ZERO; G],
    };
    let mut usable = *lanes;
    for g in 0..G {
        let origin = rays[g].map(|r| transform_point(m, r.origin));
        let dir = rays[g].map(|r| transform_vector(m, r.dir));
        for (k, ray) in rays[g].iter().enumerate() {
            if !simd_allowed(origin[k], dir[k], ray) {
                usable[g].set(k, false);
            }
        }
        object.origin[g] = Lanes3::new(origin);
        object.dir[g] = Lanes3::new(dir);
        object.inv_dir[g] = Lanes3::new(dir.map(safe_inverse));
        object.t_min[g] = Vec4::from_array(rays[g].map(|r| r.t_min));
    }
    (object, usable)
}

/// One instance's bottom level for the lanes `lanes`, which entered its
/// top-level leaf at `leaf_entry`.
pub(super) fn hit_instance<const G: usize>(
    scene: &FlatScene,
    rays: &[[Ray; LANES]; G],
    instance: u32,
    edge: f32,
    lanes: &Mask<G>,
    leaf_entry: &[Vec4; G],
    best: &mut Best<G>,
) {
    let (object, usable) = object_packet(scene, rays, instance, lanes);
    for g in 0..G {
        best.unusable[g] |= lanes[g] & !usable[g];
    }
    if !any(&usable) {
        return;
    }
    let inst = &scene.instances[instance as usize];
    let triangles = &scene.triangles[..];
    walk(
        &scene.blas_nodes,
        inst.blas_root,
        &object,
        &usable,
        best,
        |leaf, active, entry, best| {
            let first = leaf.first as usize;
            let leaf_triangles = &triangles[first..first + leaf.count as usize];
            for g in (0..G).filter(|&g| active[g].any()) {
                let entered = entry[g].max(leaf_entry[g]);
                for (k, tri) in leaf_triangles.iter().enumerate() {
                    let (hit, t, u, v) = triangle(tri, &object, g, edge);
                    let hit = hit & active[g];
                    let closer = hit & t.cmplt(best.t_max[g]);
                    best.unsure[g] |=
                        (hit & !closer & t.cmple(best.near_tie(g))) | (closer & t.cmplt(entered));
                    if !closer.any() {
                        continue;
                    }
                    let ended = if best.first_hit_ends {
                        Vec4::NEG_INFINITY
                    } else {
                        t
                    };
                    best.t_max[g] = Vec4::select(closer, ended, best.t_max[g]);
                    let bits = closer.bitmask();
                    for lane in (0..LANES).filter(|lane| bits & (1 << lane) != 0) {
                        best.hits[g][lane] = Some(Hit {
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
