//! The WGSL kernel in a real browser: levels rendered through WebGPU
//! (`Renderer::render_async`) and read back, against the native CPU
//! reference's images with the one parity comparator (`trace::diff`) at
//! the native GPU tests' tolerance.
//!
//! The references are `raygate render LEVEL --cpu` PNGs that `scripts/web
//! test` renders natively before building this test, at the sizes, views
//! and sample counts of `views.txt`, into the folder `RAYGATE_WEB_REFS`
//! names; they are compiled in, so the browser compares against the
//! native tracer's own output, not a wasm build of it. Levels and models
//! are compiled in too, and read through `web::files` as dropped files
//! are.
#![cfg(target_arch = "wasm32")]

mod common;

use gpu::{GpuError, KernelOptions, Renderer};
use image::RgbaImage;
use scene::Level;
use trace::diff::{ImageDiff, PARITY_FRACTION, PARITY_THRESHOLD};
use wasm_bindgen_test::{console_log, wasm_bindgen_test, wasm_bindgen_test_configure};

wasm_bindgen_test_configure!(run_in_browser);

/// One view of `views.txt`, the table `scripts/web` renders the
/// references from, and its reference image.
struct View {
    name: &'static str,
    level: String,
    width: u32,
    height: u32,
    samples: u32,
    reference: &'static [u8],
}

const VIEWS: &str = include_str!("views.txt");

macro_rules! view {
    ($name:literal) => {
        view(
            $name,
            include_bytes!(concat!(
                env!(
                    "RAYGATE_WEB_REFS",
                    "the native references' folder: run scripts/web test, which renders them"
                ),
                "/",
                $name,
                ".png"
            )),
        )
    };
}

/// The line of `views.txt` that names `name`.
fn view(name: &'static str, reference: &'static [u8]) -> View {
    let line = VIEWS
        .lines()
        .find(|l| l.split_whitespace().next() == Some(name))
        .unwrap_or_else(|| panic!("views.txt has no view {name}"));
    let fields: Vec<&str> = line.split_whitespace().collect();
    let number = |i: usize| -> u32 {
        fields
            .get(i)
            .and_then(|f| f.parse().ok())
            .unwrap_or_else(|| panic!("views.txt: {line:?}: field {} is not a number", i + 1))
    };
    View {
        name,
        level: fields[1].to_string(),
        width: number(2),
        height: number(3),
        samples: number(4),
        reference,
    }
}

fn level(view: &View) -> Level {
    common::level(&view.level)
}

/// `view` of `level` rendered through WebGPU, framed as `raygate render`
/// frames it.
async fn render(view: &View, level: Level) -> RgbaImage {
    let ctx = common::context().await;
    console_log!("{}: adapter {}", view.name, ctx.adapter_description());
    let (world, frame) = common::start_frame(level, view.width, view.height, view.samples);
    let mut renderer = common::renderer(&ctx, &world, &frame);
    let out = renderer
        .render_async(&frame)
        .await
        .unwrap_or_else(|e| panic!("{}: {e}", view.name));
    console_log!(
        "{}: {} passes, {:.1} ms wall, {} rays",
        view.name,
        out.passes.len(),
        out.wall_ms,
        out.rays
    );
    out.image
}

fn reference(view: &View) -> RgbaImage {
    image::load_from_memory_with_format(view.reference, image::ImageFormat::Png)
        .unwrap_or_else(|e| panic!("{}'s reference: {e}", view.name))
        .to_rgba8()
}

/// The browser's image of `view` against its native reference.
async fn compare(view: &View, level: Level) -> ImageDiff {
    let image = render(view, level).await;
    let reference = reference(view);
    assert_eq!(
        reference.dimensions(),
        (view.width, view.height),
        "{}: the reference was rendered at another size",
        view.name
    );
    trace::diff::diff(&image, &reference, PARITY_THRESHOLD)
}

async fn assert_parity(view: &View) {
    let d = compare(view, level(view)).await;
    // The figure the closing summary quotes, in the runner's output.
    console_log!(
        "parity {}: {} of {} pixels differ by more than {PARITY_THRESHOLD}/255 (max {})",
        view.name,
        d.differing,
        d.pixels,
        d.max_delta
    );
    assert!(
        d.within(PARITY_FRACTION),
        "{}: WebGPU and the native CPU reference differ: {d:?}",
        view.name
    );
}

#[wasm_bindgen_test]
async fn scene0_matches_the_native_cpu_reference() {
    assert_parity(&view!("scene0")).await;
}

#[wasm_bindgen_test]
async fn the_corridor_matches_the_native_cpu_reference() {
    assert_parity(&view!("corridor")).await;
}

#[wasm_bindgen_test]
async fn the_dark_room_matches_the_native_cpu_reference() {
    assert_parity(&view!("dark-room")).await;
}

#[wasm_bindgen_test]
async fn a_sphere_portal_view_matches_the_native_cpu_reference() {
    assert_parity(&view!("sphere-portal")).await;
}

/// The comparator can fail here: the sphere view with its portals
/// unlinked (the spheres shaded as walls) is rejected.
#[wasm_bindgen_test]
async fn the_comparator_rejects_the_view_without_its_portals() {
    let sphere = view!("sphere-portal");
    let mut unlinked = level(&sphere);
    assert!(!unlinked.links.is_empty(), "the view should have portals");
    unlinked.links.clear();
    let d = compare(&sphere, unlinked).await;
    console_log!(
        "without portals: {} of {} pixels differ",
        d.differing,
        d.pixels
    );
    assert!(
        !d.within(PARITY_FRACTION),
        "a render without portals passed as the sphere-portal view: {d:?}"
    );
}

/// What the browser refuses while the renderer is built (unscoped there)
/// surfaces from the frame as an error naming it, never as an image: the
/// kernel with a float literal Chromium's WGSL compiler rejects (naga
/// accepts it).
#[wasm_bindgen_test]
async fn a_kernel_the_browser_refuses_is_an_error_not_an_image() {
    let ctx = common::context().await;
    let (world, frame) = common::start_frame(common::level("corridor.txt"), 16, 16, 1);
    let kernel = gpu::shader::kernel_source();
    let refused = kernel.replace("0x1.fffffep+127f", "3.40282347e38");
    assert_ne!(kernel, refused, "the kernel's F32_MAX literal moved");
    let err = match Renderer::with_kernel(&ctx, world.flat(), KernelOptions::ALL, 16, 16, &refused)
    {
        Err(e) => e,
        Ok(mut renderer) => renderer
            .render_async(&frame)
            .await
            .expect_err("a kernel that failed to compile gave an image"),
    };
    console_log!("refused kernel: {err}");
    assert!(err.to_string().contains("cannot be represented"), "{err}");
}

/// A device lost before or during a frame makes the frame an error.
#[wasm_bindgen_test]
async fn a_lost_device_is_an_error_not_an_image() {
    let ctx = common::context().await;
    let (world, frame) = common::start_frame(common::level("corridor.txt"), 16, 16, 1);
    let mut renderer = common::renderer(&ctx, &world, &frame);
    renderer.render_async(&frame).await.expect("a first frame");
    ctx.device.destroy();
    let err = renderer
        .render_async(&frame)
        .await
        .expect_err("a destroyed device gave an image");
    console_log!("lost device: {err}");
    // The loss is seen, or the map it failed is.
    assert!(
        matches!(err, GpuError::DeviceLost(_) | GpuError::Map(_)),
        "{err}"
    );
}
