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

#[cfg(test)]
mod tests {
    use super::*;
    use gpu::wgpu::{AdapterInfo, Backend, DeviceType};

    fn adapter(device_type: DeviceType, name: &str) -> AdapterInfo {
        AdapterInfo {
            name: name.to_string(),
            ..AdapterInfo::new(device_type, Backend::Vulkan)
        }
    }

    #[test]
    fn a_flag_decides_without_asking_for_an_adapter() {
        let never = || -> Result<AdapterInfo, gpu::GpuError> { panic!("no adapter was needed") };
        let cpu = choose((true, false), never).unwrap();
        assert_eq!(
            (cpu.tracer, line(&cpu).as_str()),
            (Tracer::Cpu, "cpu tracer (--cpu)")
        );
        let kernel = choose((false, true), never).unwrap();
        assert_eq!(
            (kernel.tracer, line(&kernel).as_str()),
            (Tracer::Kernel, "gpu kernel (--gpu)")
        );
    }

    #[test]
    fn without_a_flag_the_adapter_decides_and_the_line_says_why() {
        let lavapipe = || Ok(adapter(DeviceType::Cpu, "llvmpipe"));
        let cpu = choose((false, false), lavapipe).unwrap();
        assert_eq!(
            line(&cpu),
            "cpu tracer (adapter llvmpipe is a CPU adapter; --gpu to use it)"
        );
        let gpu = || Ok(adapter(DeviceType::DiscreteGpu, "a GPU"));
        let kernel = choose((false, false), gpu).unwrap();
        assert_eq!(kernel.tracer, Tracer::Kernel);
        assert!(line(&kernel).starts_with("gpu kernel (adapter a GPU is a GPU"));
    }
}
