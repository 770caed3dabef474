//! Which tracer draws: `--cpu` or `--gpu` where given (clap refuses both),
//! else the one the adapter calls for (`gpu::adapter::default_tracer`).
//! `render` and `play` decide by this one rule and name the result alike.

use gpu::adapter::{Tracer, TracerChoice};

/// The tracer for `--cpu`/`--gpu`, else the default for the adapter
/// `adapter` finds (called only when neither flag is given).
pub fn choose(
    (cpu, gpu): (bool, bool),
    adapter: impl FnOnce() -> Result<gpu::wgpu::AdapterInfo, gpu::GpuError>,
) -> anyhow::Result<TracerChoice> {
    let forced = |tracer, flag: &str| TracerChoice {
        tracer,
        why: flag.to_string(),
    };
    Ok(match (cpu, gpu) {
        (true, _) => forced(Tracer::Cpu, "--cpu"),
        (_, true) => forced(Tracer::Kernel, "--gpu"),
        _ => gpu::adapter::default_tracer(adapter())?,
    })
}

/// The tracer's name in summaries, the HUD and the window title.
pub fn name(tracer: Tracer) -> &'static str {
    match tracer {
        Tracer::Cpu => "cpu tracer",
        Tracer::Kernel => "gpu kernel",
    }
}

/// `cpu tracer (why)`: the tracer and why it was picked.
pub fn line(choice: &TracerChoice) -> String {
    format!("{} ({})", name(choice.tracer), choice.why)
}
