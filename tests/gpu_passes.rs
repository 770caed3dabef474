//! Frames that used to be one long dispatch: the GPU renders them in short
//! passes and still matches the CPU reference within the project's parity
//! tolerance (at most 0.1% of pixels differ by more than 2/255,
//! `trace::diff`). Also the counts that used to overflow or get cut short:
//! many samples of one pixel, a ray counter past 32 bits, and sample
//! counts outside the bound. Fails when there is no adapter (CI has lavapipe).

mod common;

use std::sync::{Mutex, MutexGuard, OnceLock};

use accel::SceneAccel;
use accel::layout::{Frame, MAX_SAMPLES_PER_PIXEL};
use common::*;
use gpu::renderer::Fault;
use trace::diff::{PARITY_FRACTION, PARITY_THRESHOLD, diff};

fn context() -> MutexGuard<'static, gpu::GpuContext> {
    static CTX: OnceLock<Mutex<gpu::GpuContext>> = OnceLock::new();
    CTX.get_or_init(|| {
        Mutex::new(gpu::GpuContext::new(None).unwrap_or_else(|e| {
            panic!("GPU tests need an adapter (they fail rather than skip): {e}")
        }))
    })
    .lock()
    .unwrap_or_else(|p| p.into_inner())
}

fn renderer(ctx: &gpu::GpuContext, accel: &SceneAccel, frame: &Frame) -> gpu::Renderer {
    let options = gpu::KernelOptions::for_scene(&accel.flat, frame.fog_per_hop);
    gpu::Renderer::new(ctx, &accel.flat, options, frame.width, frame.height)
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The issue's case: `render levels/scene0-colour.txt --width 160
/// --height 90` at 576 samples per pixel (the old `--samples 24`), once a
/// dispatch of seconds that left 5% of the pixels wrong.
#[test]
fn the_issues_long_frame_matches_the_cpu() {
    let (accel, frame) = start_view(160, 90, 576);
    let ctx = context();
    let mut r = renderer(&ctx, &accel, &frame);
    let out = r.render(&frame).unwrap_or_else(|e| panic!("{e}"));
    // Without light through portals, which the kernel does not trace yet.
    let (reference, stats) = trace::render(&accel.flat, &frame);
    let d = diff(&out.image, &reference, PARITY_THRESHOLD);
    println!(
        "{} passes, longest {:.1} ms; {} of {} pixels differ by > 2/255 (max {})",
        out.passes.len(),
        out.longest_pass_ms(),
        d.differing,
        d.pixels,
        d.max_delta
    );
    assert!(d.within(PARITY_FRACTION), "GPU and CPU differ: {d:?}");
    assert_eq!(out.rays, stats.rays);
    assert_eq!(out.portal_pixels, stats.portal_pixels);
    // The first pass is far smaller than the frame on any adapter.
    assert!(out.passes.len() > 1, "{:?}", out.passes);
}

/// 1024 samples of one pixel: an invocation that took them all in one
/// dispatch ran into llvmpipe's loop limiter after a few hundred and stored
/// a dark pixel. In passes the GPU's mean equals the CPU's.
#[test]
fn many_samples_of_one_pixel_match_the_cpu() {
    let (accel, mut frame) = start_view(160, 90, 1024);
    // One pixel of the view: a 1x1 frame through the same camera centre.
    frame.width = 1;
    frame.height = 1;
    frame.right = frame.right.map(|v| v / 160.0);
    frame.up = frame.up.map(|v| v / 90.0);
    let ctx = context();
    let mut r = renderer(&ctx, &accel, &frame);
    let out = r.render(&frame).unwrap_or_else(|e| panic!("{e}"));
    let (colour, rays, _) = trace::render::pixel(&accel.flat, &frame, 0, 0);
    let expected = trace::render::to_rgba8(colour);
    let got = out.image.get_pixel(0, 0).0;
    println!("GPU {got:?}, CPU {expected:?}, {rays} rays");
    assert!((0..3).all(|c| got[c].abs_diff(expected[c]) <= PARITY_THRESHOLD));
    assert_eq!(out.rays, rays);
}

/// The kernel's ray counter is 64 bits wide: started just below 2^32 it
/// carries instead of wrapping.
#[test]
fn the_ray_counter_carries_past_32_bits() {
    let (accel, frame) = start_view(64, 36, 4);
    let ctx = context();
    let mut r = renderer(&ctx, &accel, &frame);
    let plain = r.render(&frame).unwrap_or_else(|e| panic!("{e}")).rays;
    let start = u64::from(u32::MAX) - 100;
    r.set_fault(Fault::RayCounterStart(start));
    let seeded = r.render(&frame).unwrap_or_else(|e| panic!("{e}")).rays;
    assert!(plain > 100, "{plain}");
    assert_eq!(seeded, start + plain);
}

#[test]
fn sample_counts_outside_the_bound_are_errors() {
    let (accel, mut frame) = start_view(8, 8, 1);
    let ctx = context();
    let mut r = renderer(&ctx, &accel, &frame);
    for samples in [0, MAX_SAMPLES_PER_PIXEL + 1, u32::MAX] {
        frame.samples_per_pixel = samples;
        match r.render(&frame) {
            Err(e @ gpu::GpuError::BadSampleCount { .. }) => {
                let msg = e.to_string();
                assert!(msg.contains("1 to 65536"), "{msg}");
            }
            other => panic!("{samples} samples: {other:?}"),
        }
    }
    // The renderer is still usable afterwards.
    frame.samples_per_pixel = 2;
    r.render(&frame).unwrap_or_else(|e| panic!("{e}"));
}

/// A sample the driver cut short (the kernel's `loops_cut`, set where a
/// loop that only ends by returning ended anyway) fails the frame instead
/// of darkening a pixel. Simulated by a kernel whose flag starts set.
#[test]
fn samples_cut_short_by_the_driver_fail_the_frame() {
    let (accel, frame) = start_view(32, 18, 2);
    let declaration = "var<private> loops_cut: bool = false;";
    let source = gpu::shader::kernel_source();
    assert!(source.contains(declaration));
    let cut = source.replace(declaration, "var<private> loops_cut: bool = true;");
    let ctx = context();
    let options = gpu::KernelOptions::for_scene(&accel.flat, frame.fog_per_hop);
    let mut r = gpu::Renderer::with_kernel(&ctx, &accel.flat, options, 32, 18, &cut)
        .unwrap_or_else(|e| panic!("{e}"));
    match r.render(&frame) {
        Err(e @ gpu::GpuError::SamplesDropped { .. }) => {
            assert!(e.to_string().contains("no image was produced"), "{e}");
        }
        other => panic!("expected SamplesDropped, got {other:?}"),
    }
}
