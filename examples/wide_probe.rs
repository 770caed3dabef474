//! Wide nodes on this adapter, in the simplest kernel that shows them: the
//! naive kernel over obvhs' BVH2 against the same tree collapsed into a
//! BVH4 (`support::wide`) and against obvhs' compressed wide BVH8 over the
//! same triangles, each from storage buffers and from texels, frames
//! interleaved so machine drift hits all alike. Prints each one's median
//! and its ratio to the BVH2 walk on the same storage, and checks the trees
//! find the same hits (all but exact ties, at most 0.1% of pixels).
//!
//! `cargo run --release --example wide_probe -- [bunny|scene0|large] [WIDTH HEIGHT [N]]`
//! (default: bunny 1280 720 5).

mod support;

use support::naive::{NaiveKernel, Tree, Variant};

const TREES: [Tree; 3] = [Tree::Bvh2, Tree::Bvh4, Tree::CwBvh];

fn main() {
    let (view, n) = support::view::from_args();
    let (w, h) = (view.frame.width, view.frame.height);
    let ctx = gpu::GpuContext::new(None).unwrap_or_else(|e| panic!("{e}"));
    let (nodes, ordered) = support::naive::build(&view.world_triangles);
    // Storage buffers only where the triangles fit one binding (the large
    // level's do not on lavapipe).
    let triangle_bytes = std::mem::size_of_val(ordered.as_slice()) as u64;
    let fits = triangle_bytes <= ctx.device.limits().max_storage_buffer_binding_size;
    let storages: &[bool] = if fits { &[false, true] } else { &[true] };
    let kernels: Vec<(Variant, NaiveKernel)> = storages
        .iter()
        .flat_map(|&textures| TREES.map(|tree| Variant { textures, tree }))
        .map(|variant| {
            let kernel = NaiveKernel::with_tree(&ctx, &nodes, &ordered, &view.frame, variant);
            (variant, kernel)
        })
        .collect();
    // Warm-up (the first dispatch compiles), and the hits compared.
    let images: Vec<image::RgbaImage> = kernels.iter().map(|(_, k)| k.render().1).collect();
    // Exact ties (a ray through a shared edge, within the edge tolerance)
    // may go to either triangle as the visit order changes, and the
    // compressed tree's boxes are a little larger; anything more is a
    // wrong walk.
    let differing = images
        .iter()
        .map(|i| {
            i.pixels()
                .zip(images[0].pixels())
                .filter(|(a, b)| a != b)
                .count()
        })
        .max()
        .unwrap_or(0);
    if differing * 1000 > (w * h) as usize {
        let hits: Vec<usize> = images.iter().map(support::naive::hits).collect();
        eprintln!("the walks disagree on {differing} pixels (hits: {hits:?})");
        std::process::exit(1);
    }
    let mut times = vec![Vec::with_capacity(n); kernels.len()];
    for _ in 0..n {
        for (t, (_, k)) in times.iter_mut().zip(&kernels) {
            t.push(k.render().0);
        }
    }
    let medians: Vec<f64> = times.iter_mut().map(|t| support::median(t)).collect();
    let rays = f64::from(w * h);
    println!(
        "{} {w}x{h}, {n} interleaved frames, on {}",
        view.name,
        ctx.adapter_description()
    );
    let counts: Vec<String> = kernels[..TREES.len()]
        .iter()
        .map(|(v, k)| format!("{} {} nodes", v.tree.name(), k.nodes))
        .collect();
    println!(
        "{}; {} triangles; {:.1}% hit; {differing} pixels differ (ties)",
        counts.join(", "),
        ordered.len(),
        100.0 * support::naive::hits(&images[0]) as f64 / rays
    );
    for (set, m) in kernels.chunks(TREES.len()).zip(medians.chunks(TREES.len())) {
        let storage = if set[0].0.textures {
            "texels"
        } else {
            "buffers"
        };
        let cells: Vec<String> = set
            .iter()
            .zip(m)
            .map(|((v, _), ms)| {
                format!(
                    "{} {ms:.1} ms ({:.2} Mrays/s, {:.2}× BVH2)",
                    v.tree.name(),
                    rays / ms / 1e3,
                    ms / m[0]
                )
            })
            .collect();
        println!("{storage}: {}", cells.join("; "));
    }
}
