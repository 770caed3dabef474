//! The raster renderers (crates/raster) against the CPU reference tracer:
//! the same scene drawn with render pipelines must give the traced image
//! within a stated tolerance, and the comparator must see a wrong one.

mod common;

use accel::layout::Frame;
use accel::{BuildQuality, FlatScene, SceneAccel};
use common::{camera, level, level_from_text, settings};
use image::RgbaImage;
use raster::{Method, RasterOptions, RasterRenderer};
use trace::diff::{PARITY_THRESHOLD, diff};

/// Share of pixels that may differ by more than 2/255 between a raster
/// image and the traced one: silhouette pixels, where rasterisation's
/// coverage rule and the tracer's edge-tolerant hit test can pick
/// different triangles at a shared edge or a silhouette.
const RASTER_FRACTION: f64 = 0.01;

struct Raster {
    ctx: gpu::GpuContext,
    device: wgpu::Device,
    queue: wgpu::Queue,
}

impl Raster {
    fn new() -> Raster {
        let ctx = gpu::GpuContext::new(None).unwrap_or_else(|e| {
            panic!("raster tests need an adapter (they fail rather than skip): {e}")
        });
        let (device, queue) = raster::open_device(&ctx).unwrap_or_else(|e| panic!("{e}"));
        Raster { ctx, device, queue }
    }

    fn render(&self, scene: &FlatScene, frame: &Frame, options: RasterOptions) -> RgbaImage {
        let mut r = RasterRenderer::new(
            self.device.clone(),
            self.queue.clone(),
            self.ctx.adapter_description(),
            scene,
        )
        .unwrap_or_else(|e| panic!("{e}"));
        r.render(scene, frame, options)
            .unwrap_or_else(|e| panic!("{e}"))
            .image
    }
}

fn frame_of(level: &scene::Level, cam: &world::Camera, w: u32, h: u32, hops: u32) -> (SceneAccel, Frame) {
    let accel = SceneAccel::build(level, BuildQuality::default());
    let s = trace::RenderSettings {
        max_hops: hops,
        ..settings(w, h)
    };
    let frame = world::frame(level, cam, &s, accel.origin());
    (accel, frame)
}

fn report(name: &str, a: &RgbaImage, b: &RgbaImage) -> f64 {
    let d = diff(a, b, PARITY_THRESHOLD);
    eprintln!(
        "{name}: {:.4}% of pixels > {PARITY_THRESHOLD}/255 off (max {})",
        100.0 * d.differing_fraction(),
        d.max_delta
    );
    d.differing_fraction()
}

#[test]
fn corridor_matches_the_tracer() {
    let r = Raster::new();
    let lvl = level("corridor.txt");
    let cam = camera([0.0, 0.0, 1.5], [0.0, 0.0, 10.0], 60.0);
    let (accel, frame) = frame_of(&lvl, &cam, 160, 120, 4);
    let cpu = trace::render(&accel.flat, &frame).0;
    for method in [Method::Texture, Method::Stencil] {
        let img = r.render(&accel.flat, &frame, RasterOptions::new(method));
        img.save(format!("/tmp/raster-corridor-{method:?}.png")).ok();
        let f = report(&format!("corridor {method:?}"), &img, &cpu);
        assert!(f <= RASTER_FRACTION, "{method:?}: {f}");
    }
    cpu.save("/tmp/raster-corridor-cpu.png").ok();
}
