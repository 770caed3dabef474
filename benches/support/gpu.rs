//! The GPU side of the benches: one context, a renderer per scene, and
//! frame timings from GPU timestamps where the adapter has them.

use accel::FlatScene;
use accel::layout::Frame;

pub struct GpuTimer {
    pub ctx: gpu::GpuContext,
}

pub struct GpuFrame {
    pub ms: f64,
    pub rays: u64,
    pub portal_pixels: u64,
}

impl GpuTimer {
    /// `None` (with the reason printed) where no adapter exists: the
    /// benches then report the CPU reference alone.
    pub fn new() -> Option<GpuTimer> {
        match gpu::GpuContext::new(None) {
            Ok(ctx) => Some(GpuTimer { ctx }),
            Err(e) => {
                eprintln!("no GPU timings: {e}");
                None
            }
        }
    }

    pub fn adapter(&self) -> String {
        self.ctx.adapter_description()
    }

    pub fn renderer(&self, scene: &FlatScene, frame: &Frame) -> gpu::Renderer {
        let options = gpu::KernelOptions::for_scene(scene, frame.fog_per_hop);
        gpu::Renderer::new(&self.ctx, scene, options, frame.width, frame.height)
            .unwrap_or_else(|e| panic!("{e}"))
    }

    /// Median frame time of `runs` frames after one warm-up frame (which
    /// pays for pipeline compilation). GPU timestamps where available.
    pub fn time(renderer: &mut gpu::Renderer, frame: &Frame, runs: usize) -> GpuFrame {
        renderer.render(frame).unwrap();
        let mut times = Vec::new();
        let mut last = None;
        for _ in 0..runs.max(1) {
            let out = renderer.render(frame).unwrap();
            times.push(out.gpu_ms.unwrap_or(out.wall_ms));
            crate::progress::tick();
            last = Some(out);
        }
        let last = last.unwrap();
        GpuFrame {
            ms: super::median(&mut times),
            rays: last.rays,
            portal_pixels: last.portal_pixels,
        }
    }
}

/// Median frame time of each renderer over `runs` interleaved rounds of the
/// same frame (after one warm-up frame each), so drift in the machine's
/// load hits every variant alike. GPU timestamps where available.
pub fn interleaved_medians(
    renderers: &mut [gpu::Renderer],
    frame: &Frame,
    runs: usize,
) -> Vec<f64> {
    for r in renderers.iter_mut() {
        r.render(frame).unwrap();
    }
    let mut times = vec![Vec::new(); renderers.len()];
    for _ in 0..runs.max(1) {
        for (r, t) in renderers.iter_mut().zip(&mut times) {
            let out = r.render(frame).unwrap();
            t.push(out.gpu_ms.unwrap_or(out.wall_ms));
            crate::progress::tick();
        }
    }
    times.iter_mut().map(|t| super::median(t)).collect()
}
