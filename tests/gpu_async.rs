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
