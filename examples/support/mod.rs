//! Shared by the kernel examples and the kernel benches (`benches/kernel.rs`,
//! `benches/merge.rs`): the views, the naive kernel's host and the benches'
//! knobs.
#![allow(dead_code)]

pub mod counts;
pub mod naive;
pub mod view;
pub mod wide;

/// A dispatch's time: GPU timestamps on a real GPU, submit to finished
/// wait on a CPU adapter (lavapipe's timestamps come back near zero for
/// most dispatches).
pub fn pick_ms(ctx: &gpu::GpuContext, gpu_ms: Option<f64>, wall_ms: f64) -> f64 {
    match gpu_ms {
        Some(ms) if ctx.info.device_type != gpu::wgpu::DeviceType::Cpu => ms,
        _ => wall_ms,
    }
}

/// The frame time of the shipped kernel's `render`: its passes' times by
/// [`pick_ms`] (the readback excluded, as for the naive kernel).
pub fn shipped_ms(ctx: &gpu::GpuContext, out: &gpu::RenderOutput) -> f64 {
    out.passes
        .iter()
        .map(|p| pick_ms(ctx, p.gpu_ms, p.wall_ms))
        .sum()
}

/// The middle of `v` once sorted (the upper middle for an even count).
pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// `RAYGATE_BENCH_SIZE=WxH`, else 1280×720.
pub fn size() -> (u32, u32) {
    std::env::var("RAYGATE_BENCH_SIZE")
        .ok()
        .and_then(|s| {
            let (w, h) = s.split_once('x')?;
            Some((w.parse().ok()?, h.parse().ok()?))
        })
        .unwrap_or((1280, 720))
}

/// `RAYGATE_BENCH_RUNS`, else 5; at least 1.
pub fn runs() -> usize {
    std::env::var("RAYGATE_BENCH_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(5)
        .max(1)
}
