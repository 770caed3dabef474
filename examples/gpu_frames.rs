//! Renders a level's start view N times on the GPU kernel and prints the
//! median frame time: a probe for kernel work (run it under
//! `valgrind --tool=callgrind` with N = 1 and N = 5 to count a frame's
//! instructions on lavapipe, free of timing noise).
//! `cargo run --release --example gpu_frames -- LEVEL WIDTH HEIGHT N`

use std::path::PathBuf;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let level = scene::Level::load(&PathBuf::from(&args[1])).unwrap_or_else(|e| panic!("{e}"));
    let (w, h, n): (u32, u32, usize) = (
        args[2].parse().unwrap(),
        args[3].parse().unwrap(),
        args[4].parse().unwrap(),
    );
    let mut world = world::World::new(level);
    let settings = trace::RenderSettings {
        width: w,
        height: h,
        ..Default::default()
    };
    let frame = world
        .frame(&world.camera(), &settings)
        .unwrap_or_else(|e| panic!("{e}"));
    let accel = world.accel();
    let ctx = gpu::GpuContext::new(None).unwrap_or_else(|e| panic!("{e}"));
    let options = gpu::KernelOptions::for_scene(&accel.flat, frame.fog_per_hop);
    // RAYGATE_TRAVERSE=file.wgsl swaps in another traversal for experiments.
    let mut r = match std::env::var("RAYGATE_TRAVERSE") {
        Ok(path) => {
            let traverse = std::fs::read_to_string(path).unwrap();
            let source = gpu::shader::kernel_source_with(&[("traverse.wgsl", &traverse)])
                .unwrap_or_else(|e| panic!("{e}"));
            gpu::Renderer::with_kernel(&ctx, &accel.flat, options, w, h, &source)
        }
        Err(_) => gpu::Renderer::new(&ctx, &accel.flat, options, w, h),
    }
    .unwrap_or_else(|e| panic!("{e}"));
    // RAYGATE_WORKGROUP=XxY picks another workgroup shape.
    if let Ok(shape) = std::env::var("RAYGATE_WORKGROUP") {
        let (x, y) = shape.split_once('x').unwrap();
        r.set_workgroup(x.parse().unwrap(), y.parse().unwrap())
            .unwrap();
    }
    let mut times: Vec<f64> = (0..n)
        .map(|_| {
            let o = r.render(&frame).unwrap();
            o.gpu_ms.unwrap_or(o.wall_ms)
        })
        .collect();
    times.sort_by(f64::total_cmp);
    println!("{} frames, median {:.2} ms", n, times[n / 2]);
    // RAYGATE_PARITY=1 also lists the pixels where the CPU reference differs.
    if std::env::var_os("RAYGATE_PARITY").is_some() {
        let gpu_image = r.render(&frame).unwrap().image;
        let cpu_image = trace::render(&accel.flat, &frame).0;
        for (x, y, p) in gpu_image.enumerate_pixels() {
            let q = cpu_image.get_pixel(x, y);
            if (0..3).any(|c| p[c].abs_diff(q[c]) > 2) {
                println!("({x}, {y}): GPU {:?} CPU {:?}", p.0, q.0);
            }
        }
    }
}
