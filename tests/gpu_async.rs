//! `Renderer::render_async` (the browser's offscreen render) against the
//! blocking `render`: natively both drive the same passes, so the image
//! and counters agree bit for bit, across pass splits and sample sums.
//! Needs a GPU adapter (lavapipe in CI) and fails without one.

mod common;

use gpu::{GpuContext, KernelOptions, Renderer};

#[test]
fn render_async_gives_renders_image_bit_for_bit() {
    let ctx = GpuContext::new(None).unwrap_or_else(|e| panic!("needs a GPU adapter: {e}"));
    // Several samples, so the accumulator's sums and several passes count.
    let (accel, frame) = common::start_view(160, 90, 6);
    let options = KernelOptions::for_scene_and_frame(
        KernelOptions::for_scene(&accel.flat, frame.fog_per_hop),
        &frame,
    );
    let mut blocking = Renderer::new(&ctx, &accel.flat, options, 160, 90).expect("renderer");
    let want = blocking.render(&frame).expect("render");
    let mut awaiting = Renderer::new(&ctx, &accel.flat, options, 160, 90).expect("renderer");
    for round in 0..2 {
        let got = pollster::block_on(awaiting.render_async(&frame)).expect("render_async");
        assert!(got.image == want.image, "round {round}: the images differ");
        assert_eq!(got.rays, want.rays, "round {round}: rays");
        assert_eq!(got.portal_pixels, want.portal_pixels, "round {round}");
        assert!(got.portal_pixels > 0, "the view looks through a portal");
    }
    assert!(
        want.passes.len() > 1,
        "one pass: the sums were not split {:?}",
        want.passes.len()
    );
}

/// The native side of `scripts/web bench`: the same first and warm frames
/// as the browser's `crates/web/tests/frame_time.rs`, at 1280×720 on the
/// adapter wgpu picks (lavapipe, a CPU adapter, on machines without a
/// GPU). Ignored: a measurement, not a check.
#[test]
#[ignore]
fn frame_times_1280x720() {
    const WARM_FRAMES: usize = 3;
    let ctx = GpuContext::new(None).unwrap_or_else(|e| panic!("needs a GPU adapter: {e}"));
    for name in ["scene0-colour.txt", "corridor.txt"] {
        let level = common::level(name);
        let camera = world::Camera::from_spec(&level.start_camera());
        let mut world = world::World::new(level);
        let frame = world
            .frame(&camera, &common::settings(1280, 720))
            .expect("frame");
        let start = std::time::Instant::now();
        let options = KernelOptions::for_scene_and_frame(
            KernelOptions::for_scene(world.flat(), frame.fog_per_hop),
            &frame,
        );
        let mut renderer = Renderer::new(&ctx, world.flat(), options, 1280, 720).expect("renderer");
        let first = renderer.render(&frame).expect("first frame");
        let first_ms = start.elapsed().as_secs_f64() * 1e3;
        let mut warm: Vec<f64> = (0..WARM_FRAMES)
            .map(|_| renderer.render(&frame).expect("frame").wall_ms)
            .collect();
        warm.sort_by(f64::total_cmp);
        println!(
            "frame time {name} 1280x720 on {}: first {first_ms:.0} ms ({} passes), then median {:.0} ms of {WARM_FRAMES} (min {:.0}, max {:.0})",
            ctx.adapter_description(),
            first.passes.len(),
            warm[WARM_FRAMES / 2],
            warm[0],
            warm[WARM_FRAMES - 1]
        );
    }
}
