//! Static instances merged into shared bottom levels (`accel::Merge`)
//! against every instance its own: the CPU render and the kernel on the same
//! frames, interleaved, medians of `RAYGATE_BENCH_RUNS` (5). scene0 and
//! scene0-colour from their start cameras with the seed's lighting (primary
//! rays and portal hops), the large level from its start camera; and each
//! build's bottom-level time (one build each).
//! `cargo bench --bench merge` (`RAYGATE_BENCH_SIZE=WxH`, default 1280×720).

#[path = "support/progress.rs"]
mod progress;
use progress::say;

use std::path::PathBuf;
use std::time::Instant;

use accel::{BuildQuality, Merge};
use world::{Camera, World};

#[path = "../examples/support/mod.rs"]
mod support;

use support::{median, runs, size};

struct Side {
    world: World,
    frame: accel::layout::Frame,
    kernel: Option<gpu::Renderer>,
    cpu: Vec<f64>,
    gpu: Vec<f64>,
}

fn side(
    level: &scene::Level,
    merge: Merge,
    ctx: Option<&gpu::GpuContext>,
    (w, h): (u32, u32),
) -> Side {
    let camera = Camera::from_spec(&level.start_camera());
    let settings = trace::RenderSettings {
        width: w,
        height: h,
        ..trace::RenderSettings::default()
    };
    let mut world = World::with_merge(level.clone(), BuildQuality::default(), merge);
    let frame = world
        .frame(&camera, &settings)
        .unwrap_or_else(|e| panic!("{e}"));
    let frame = trace::light::seed_lighting(&frame);
    let kernel = ctx.map(|ctx| {
        let options = gpu::KernelOptions::for_scene(world.flat(), frame.fog_per_hop);
        gpu::Renderer::new(ctx, world.flat(), options, w, h).unwrap_or_else(|e| panic!("{e}"))
    });
    Side {
        world,
        frame,
        kernel,
        cpu: Vec::new(),
        gpu: Vec::new(),
    }
}

impl Side {
    fn run(&mut self, ctx: Option<&gpu::GpuContext>) {
        let t = Instant::now();
        std::hint::black_box(trace::render(self.world.flat(), &self.frame));
        self.cpu.push(t.elapsed().as_secs_f64() * 1e3);
        if let (Some(k), Some(ctx)) = (self.kernel.as_mut(), ctx) {
            let out = k.render(&self.frame).unwrap_or_else(|e| panic!("{e}"));
            self.gpu.push(support::shipped_ms(ctx, &out));
        }
        progress::tick();
    }

    /// The bottom levels' build, the merge included.
    fn build_ms(&self) -> f64 {
        self.world.accel().times.blas.as_secs_f64() * 1e3
    }

    fn leaves(&self) -> usize {
        self.world
            .flat()
            .tlas_nodes
            .iter()
            .filter(|n| n.count > 0)
            .count()
    }
}

fn main() {
    let _bar = progress::shown();
    let runs = runs();
    let ctx = gpu::GpuContext::new(None)
        .map_err(|e| eprintln!("no kernel timings: {e}"))
        .ok();
    let (w, h) = size();
    say!("# Static instances merged against every instance its own\n");
    if let Some(ctx) = &ctx {
        say!("Adapter: {}.", ctx.adapter_description());
    }
    say!(
        "{w}×{h}, median of {runs} interleaved frames; CPU render at {} threads.\n",
        rayon::current_num_threads()
    );
    say!(
        "| level | top-level leaves, own / merged | bottom levels built in ms, own / merged | CPU own ms | CPU merged ms | merged / own | kernel own ms | kernel merged ms | merged / own |"
    );
    say!("|---|---|---|---|---|---|---|---|---|");
    let levels = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("levels");
    for name in ["scene0.txt", "scene0-colour.txt", "large.txt"] {
        let level = scene::Level::load(&levels.join(name)).unwrap_or_else(|e| panic!("{e}"));
        let mut own = side(&level, Merge::None, ctx.as_ref(), (w, h));
        let mut merged = side(&level, Merge::Static, ctx.as_ref(), (w, h));
        // Warm-up: first dispatches compile, first renders fault pages in.
        own.run(ctx.as_ref());
        merged.run(ctx.as_ref());
        for side in [&mut own, &mut merged] {
            side.cpu.clear();
            side.gpu.clear();
        }
        for _ in 0..runs {
            own.run(ctx.as_ref());
            merged.run(ctx.as_ref());
        }
        let (co, cm) = (median(&mut own.cpu), median(&mut merged.cpu));
        let kernel = match (own.gpu.is_empty(), merged.gpu.is_empty()) {
            (false, false) => {
                let (go, gm) = (median(&mut own.gpu), median(&mut merged.gpu));
                format!("{go:.1} | {gm:.1} | {:.2}", gm / go)
            }
            _ => "- | - | -".into(),
        };
        say!(
            "| {} | {} / {} | {:.1} / {:.1} | {co:.1} | {cm:.1} | {:.2} | {kernel} |",
            level.name,
            own.leaves(),
            merged.leaves(),
            own.build_ms(),
            merged.build_ms(),
            cm / co
        );
    }
}
