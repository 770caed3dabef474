//! The shipped kernel against the naive one
//! (`examples/naive/`, its BVH2 walk) on the same adapter and rays: the bunny
//! alone (the bunny view of `examples/support/view.rs`) and scene0 from its start camera, 1280×720, one
//! primary ray per pixel. Frames interleaved, medians of
//! `RAYGATE_BENCH_RUNS` (5). Times are dispatch times: GPU timestamps on a
//! real GPU, submit to finished wait on a CPU adapter.
//! `cargo bench --bench kernel` (`RAYGATE_BENCH_SIZE=WxH` for another size).

#[path = "support/progress.rs"]
mod progress;
use progress::say;

#[path = "../examples/support/mod.rs"]
mod support;

use support::{median, runs, size};

fn main() {
    let _bar = progress::shown();
    let runs = runs();
    let ctx = match gpu::GpuContext::new(None) {
        Ok(ctx) => ctx,
        Err(e) => {
            eprintln!("no GPU timings: {e}");
            return;
        }
    };
    let (w, h) = size();
    say!("# Kernel: shipped against naive\n");
    say!(
        "Adapter: {}. {w}×{h} primary rays, median of {runs} interleaved frames.\n",
        ctx.adapter_description()
    );
    say!(
        "| view | triangles | naive ms | naive Mrays/s | shipped ms | shipped Mrays/s | shipped / naive time |"
    );
    say!("|---|---|---|---|---|---|---|");
    for name in ["bunny", "scene0"] {
        let view = support::view::by_name(name, w, h).unwrap_or_else(|e| panic!("{e}"));
        // The seed's lighting (no shadow rays): the naive kernel traces
        // primary rays only.
        let frame = trace::light::seed_lighting(&view.frame);
        let naive = support::naive::NaiveKernel::new(&ctx, &view.world_triangles, &view.frame);
        let options = gpu::KernelOptions::for_scene(view.flat(), view.frame.fog_per_hop);
        let mut shipped =
            gpu::Renderer::new(&ctx, view.flat(), options, w, h).unwrap_or_else(|e| panic!("{e}"));
        // Warm-up: the first dispatch of a pipeline compiles it.
        naive.render();
        shipped.render(&frame).unwrap_or_else(|e| panic!("{e}"));
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for _ in 0..runs {
            a.push(naive.render().0);
            let out = shipped.render(&frame).unwrap_or_else(|e| panic!("{e}"));
            b.push(support::shipped_ms(&ctx, &out));
            progress::tick();
        }
        let (na, sh) = (median(&mut a), median(&mut b));
        let rays = f64::from(w * h);
        say!(
            "| {} | {} | {na:.2} | {:.2} | {sh:.2} | {:.2} | {:.2} |",
            view.name,
            view.world_triangles.len(),
            rays / na / 1e3,
            rays / sh / 1e3,
            sh / na
        );
    }
    say!();
    targets(&ctx, runs);
}

/// The targets for a real GPU: scene0 at 1920×1080 with 8 hops in
/// frames per second, and the bunny's primary rays in Grays/s.
fn targets(ctx: &gpu::GpuContext, runs: usize) {
    say!("| target | shipped ms | result |");
    say!("|---|---|---|");
    for (name, hops) in [("scene0", 8), ("bunny", 0)] {
        let view = support::view::with_hops(name, 1920, 1080, hops.max(1))
            .unwrap_or_else(|e| panic!("{e}"));
        let frame = trace::light::seed_lighting(&view.frame);
        let options = gpu::KernelOptions::for_scene(view.flat(), view.frame.fog_per_hop);
        let mut r = gpu::Renderer::new(ctx, view.flat(), options, 1920, 1080)
            .unwrap_or_else(|e| panic!("{e}"));
        r.render(&frame).unwrap_or_else(|e| panic!("{e}"));
        let mut times = Vec::new();
        let mut rays = 0;
        for _ in 0..runs {
            let out = r.render(&frame).unwrap_or_else(|e| panic!("{e}"));
            times.push(support::shipped_ms(ctx, &out));
            rays = out.rays;
            progress::tick();
        }
        let ms = median(&mut times);
        if hops > 0 {
            say!(
                "| {} 1920×1080, {hops} hops (target 2000 fps on an H100) | {ms:.3} | {:.1} fps |",
                view.name,
                1e3 / ms
            );
        } else {
            say!(
                "| {} 1920×1080 primary rays (target 2 Grays/s on an H100) | {ms:.3} | {:.3} Grays/s |",
                view.name,
                rays as f64 / ms / 1e6
            );
        }
    }
    say!();
}
