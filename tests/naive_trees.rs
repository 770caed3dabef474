//! The naive kernel's trees (`examples/naive/`), the yardstick of the
//! kernel benches and the wide-node probe: obvhs' BVH2, that tree collapsed
//! into a BVH4 and obvhs' compressed wide BVH8, each read from storage
//! buffers and from texels, find the same primary hits on the GPU adapter
//! (lavapipe where there is no GPU). Tolerance: the walks may differ only
//! on exact ties, a ray through an edge two triangles share within the
//! edge tolerance, which either may take as the visit order changes: at
//! most 0.1% of pixels.

#[path = "../examples/support/mod.rs"]
mod support;

use support::naive::{NaiveKernel, Tree, Variant};

const TREES: [Tree; 3] = [Tree::Bvh2, Tree::Bvh4, Tree::CwBvh];

fn every_tree_finds_the_bvh2_hits(view: &str) {
    let view = support::view::by_name(view, 160, 90).unwrap_or_else(|e| panic!("{e}"));
    let ctx = gpu::GpuContext::new(None).unwrap_or_else(|e| panic!("{e}"));
    let (nodes, ordered) = support::naive::build(&view.world_triangles);
    let image = |variant| {
        NaiveKernel::with_tree(&ctx, &nodes, &ordered, &view.frame, variant)
            .render()
            .1
    };
    let reference = image(Variant::default());
    let pixels = reference.pixels().len();
    let hits = support::naive::hits(&reference);
    // The bunny leaves sky around it; scene0 is a closed room.
    assert!(
        hits > pixels / 10,
        "{}: {hits} of {pixels} pixels hit: not a view to compare walks on",
        view.name
    );
    for textures in [false, true] {
        for tree in TREES {
            let variant = Variant { textures, tree };
            let other = image(variant);
            let differing = other
                .pixels()
                .zip(reference.pixels())
                .filter(|(a, b)| a != b)
                .count();
            assert!(
                differing * 1000 <= pixels,
                "{}: {variant:?} differs from the BVH2 walk on {differing} of {pixels} pixels",
                view.name
            );
        }
    }
}

#[test]
fn the_bunny_is_hit_alike_by_every_tree() {
    every_tree_finds_the_bvh2_hits("bunny");
}

#[test]
fn scene0_is_hit_alike_by_every_tree() {
    every_tree_finds_the_bvh2_hits("scene0");
}
