//! The naive kernel (`examples/naive/`, its BVH2 walk) against the
//! shipped one on the same adapter and view, frames interleaved so machine
//! drift hits both alike; prints each one's median and their ratio.
//!
//! `cargo run --release --example naive_kernel -- [bunny|scene0] [WIDTH HEIGHT [N]]`
//! (default: bunny 1280 720 5). `RAYGATE_NAIVE_PNG=DIR` also writes both
//! images.

mod support;

fn main() {
    let (view, n) = support::view::from_args();
    let (w, h) = (view.frame.width, view.frame.height);
    let ctx = gpu::GpuContext::new(None).unwrap_or_else(|e| panic!("{e}"));
    let naive = support::naive::NaiveKernel::new(&ctx, &view.world_triangles, &view.frame);
    let options = gpu::KernelOptions::for_scene(view.flat(), view.frame.fog_per_hop);
    let mut shipped =
        gpu::Renderer::new(&ctx, view.flat(), options, w, h).unwrap_or_else(|e| panic!("{e}"));
    // Warm-up: the first dispatch of each pipeline compiles it.
    let (_, naive_image) = naive.render();
    let shipped_image = shipped.render(&view.frame).unwrap().image;
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for _ in 0..n {
        a.push(naive.render().0);
        b.push(support::shipped_ms(
            &ctx,
            &shipped.render(&view.frame).unwrap(),
        ));
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (na, sh) = (median(&mut a), median(&mut b));
    let rays = f64::from(w * h);
    println!("{} {w}x{h} on {}", view.name, ctx.adapter_description());
    println!(
        "naive kernel ({} nodes, {} triangles): {na:.1} ms, {:.2} Mrays/s, {:.1}% hit",
        naive.nodes,
        view.world_triangles.len(),
        rays / na / 1e3,
        100.0 * support::naive::hits(&naive_image) as f64 / rays
    );
    println!(
        "shipped kernel: {sh:.1} ms, {:.2} Mrays/s; shipped / naive = {:.2}",
        rays / sh / 1e3,
        sh / na
    );
    if let Some(dir) = std::env::var_os("RAYGATE_NAIVE_PNG") {
        let dir = std::path::PathBuf::from(dir);
        naive_image.save(dir.join("naive.png")).unwrap();
        shipped_image.save(dir.join("shipped.png")).unwrap();
    }
}
