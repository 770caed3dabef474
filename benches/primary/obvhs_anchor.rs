//! obvhs' own BVH2 and CWBVH (its Medium build) over the view's world-space
//! triangles, each traversing the very same rays with obvhs' triangle test.

use glam::Vec3A;
use obvhs::ray::{Ray as ObRay, RayHit};
use obvhs::triangle::Triangle;
use trace::Ray;

fn triangles(world: &[[glam::Vec3; 3]]) -> Vec<Triangle> {
    world
        .iter()
        .map(|t| Triangle {
            v0: t[0].into(),
            v1: t[1].into(),
            v2: t[2].into(),
        })
        .collect()
}

fn ob_ray(r: &Ray) -> ObRay {
    ObRay::new(Vec3A::from(r.origin), Vec3A::from(r.dir), r.t_min, r.t_max)
}

pub struct Bvh2Anchor {
    bvh: obvhs::bvh2::Bvh2,
    /// Triangles in the BVH's primitive order (no indirection per test).
    ordered: Vec<Triangle>,
}

impl Bvh2Anchor {
    pub fn new(world: &[[glam::Vec3; 3]]) -> Bvh2Anchor {
        let tris = triangles(world);
        let bvh = obvhs::bvh2::builder::build_bvh2_from_tris(
            &tris,
            obvhs::BvhBuildParams::medium_build(),
            &mut Default::default(),
        );
        let ordered = bvh
            .primitive_indices
            .iter()
            .map(|&i| tris[i as usize])
            .collect();
        Bvh2Anchor { bvh, ordered }
    }

    /// Hits among `rays`.
    pub fn trace(&self, rays: &[Ray]) -> usize {
        rays.iter()
            .filter(|r| {
                let mut hit = RayHit::none();
                self.bvh
                    .ray_traverse(ob_ray(r), &mut hit, |r, id| self.ordered[id].intersect(r))
            })
            .count()
    }
}

pub struct CwBvhAnchor {
    bvh: obvhs::cwbvh::CwBvh,
    ordered: Vec<Triangle>,
}

impl CwBvhAnchor {
    pub fn new(world: &[[glam::Vec3; 3]]) -> CwBvhAnchor {
        let tris = triangles(world);
        let bvh = obvhs::cwbvh::builder::build_cwbvh_from_tris(
            &tris,
            obvhs::BvhBuildParams::medium_build(),
            &mut Default::default(),
        );
        let ordered = bvh
            .primitive_indices
            .iter()
            .map(|&i| tris[i as usize])
            .collect();
        CwBvhAnchor { bvh, ordered }
    }

    pub fn trace(&self, rays: &[Ray]) -> usize {
        rays.iter()
            .filter(|r| {
                let mut hit = RayHit::none();
                self.bvh
                    .ray_traverse(ob_ray(r), &mut hit, |r, id| self.ordered[id].intersect(r))
            })
            .count()
    }
}
