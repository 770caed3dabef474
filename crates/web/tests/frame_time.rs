//! Frame times of the kernel in the browser at 1280×720 (`scripts/web
//! bench`; ignored by `scripts/web test`): the first frame (the renderer
//! built, the kernel compiled, the frame rendered and read back) and the
//! median of later frames of the same view, through `render_async`. On
//! headless Chromium's SwiftShader adapter, a CPU adapter; the native
//! counterpart on lavapipe is `tests/gpu_async.rs`'s ignored test.
#![cfg(target_arch = "wasm32")]

mod common;

use wasm_bindgen_test::{console_log, wasm_bindgen_test, wasm_bindgen_test_configure};

wasm_bindgen_test_configure!(run_in_browser);

const WARM_FRAMES: usize = 3;

async fn time(name: &str) {
    let ctx = common::context().await;
    let (world, frame) = common::start_frame(common::level(name), 1280, 720, 1);
    let start = js_sys::Date::now();
    let mut renderer = common::renderer(&ctx, &world, &frame);
    let first = renderer.render_async(&frame).await.expect("first frame");
    let first_ms = js_sys::Date::now() - start;
    let mut warm = Vec::new();
    for _ in 0..WARM_FRAMES {
        warm.push(renderer.render_async(&frame).await.expect("frame").wall_ms);
    }
    warm.sort_by(f64::total_cmp);
    console_log!(
        "frame time {name} 1280x720 on {}: first {first_ms:.0} ms ({} passes), then median {:.0} ms of {WARM_FRAMES} (min {:.0}, max {:.0})",
        ctx.adapter_description(),
        first.passes.len(),
        warm[WARM_FRAMES / 2],
        warm[0],
        warm[WARM_FRAMES - 1]
    );
}

#[wasm_bindgen_test]
#[ignore]
async fn frame_time_scene0_colour() {
    time("scene0-colour.txt").await;
}

#[wasm_bindgen_test]
#[ignore]
async fn frame_time_corridor() {
    time("corridor.txt").await;
}
