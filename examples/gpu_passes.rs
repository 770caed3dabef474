//! How an offscreen frame splits into passes on the adapter at hand:
//! `cargo run --release --example gpu_passes -- LEVEL WIDTH HEIGHT SPP [FRAMES]`
//! renders the level's start view FRAMES times (default 3; the first also
//! compiles the pipeline) and prints, per frame, the number of passes,
//! the longest and median pass, the GPU time of all passes and the wall
//! time of the frame.

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 4 {
        eprintln!("usage: gpu_passes LEVEL WIDTH HEIGHT SPP [FRAMES]");
        std::process::exit(2);
    }
    let number = |i: usize| -> u32 {
        args[i]
            .parse()
            .unwrap_or_else(|_| panic!("{:?} is not a number", args[i]))
    };
    let (width, height, samples) = (number(1), number(2), number(3));
    let frames = args.get(4).map_or(3, |_| number(4));
    let level =
        scene::Level::load(std::path::Path::new(&args[0])).unwrap_or_else(|e| panic!("{e}"));
    let mut world = world::World::new(level);
    let settings = trace::RenderSettings {
        width,
        height,
        samples_per_pixel: samples,
        ..Default::default()
    };
    let frame = world
        .frame(&world.camera(), &settings)
        .unwrap_or_else(|e| panic!("{e}"));
    let accel = world.accel();
    let ctx = gpu::GpuContext::new(None).unwrap_or_else(|e| panic!("{e}"));
    println!("adapter: {}", ctx.adapter_description());
    let options = gpu::KernelOptions::for_scene(&accel.flat, frame.fog_per_hop);
    let mut renderer = gpu::Renderer::new(&ctx, &accel.flat, options, width, height)
        .unwrap_or_else(|e| panic!("{e}"));
    for i in 0..frames {
        let out = renderer.render(&frame).unwrap_or_else(|e| panic!("{e}"));
        let mut times: Vec<f64> = out
            .passes
            .iter()
            .map(|p| p.gpu_ms.unwrap_or(p.wall_ms))
            .collect();
        times.sort_by(f64::total_cmp);
        println!(
            "frame {i}: {} passes, longest {:.1} ms, median {:.1} ms, shortest {:.1} ms; \
             GPU {:.1} ms, wall {:.1} ms",
            out.passes.len(),
            out.longest_pass_ms(),
            times[times.len() / 2],
            times[0],
            out.gpu_ms.unwrap_or(f64::NAN),
            out.wall_ms
        );
    }
}
