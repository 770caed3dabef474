//! Shared by the kernel examples and `benches/kernel.rs`: the views and the
//! naive kernel's host.
#![allow(dead_code)]

pub mod counts;
pub mod naive;
pub mod view;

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
