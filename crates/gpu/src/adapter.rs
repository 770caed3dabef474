//! Which tracer a machine should use, decided from the adapter the kernel
//! would run on, without opening a device.
//!
//! The rule: an adapter is a CPU adapter when wgpu reports its device type
//! as `Cpu` (lavapipe/llvmpipe, SwiftShader, WARP report it so), or when it
//! reports `Other` and its name or driver names a known software
//! rasteriser ([`SOFTWARE_RASTERISERS`]); some drivers leave the type
//! unknown. On a CPU adapter the kernel competes with the CPU tracer for
//! the same cores and loses, so the CPU tracer is the default there; on
//! any other adapter the kernel is.

use wgpu::{AdapterInfo, DeviceType};

#[cfg(not(target_arch = "wasm32"))]
use crate::context::{choose, new_instance, requested_backends};
use crate::error::GpuError;

/// Lower-case fragments of the names of software rasterisers, for drivers
/// that report the device type as `Other`. WARP's adapter name is
/// "Microsoft Basic Render Driver" (it never says "WARP").
pub const SOFTWARE_RASTERISERS: [&str; 6] = [
    "llvmpipe",
    "lavapipe",
    "softpipe",
    "swiftshader",
    "microsoft basic render driver",
    "mesa offscreen",
];

/// Whether `info` describes a CPU adapter (the rule in the module docs).
pub fn is_cpu_adapter(info: &AdapterInfo) -> bool {
    match info.device_type {
        DeviceType::Cpu => true,
        DeviceType::Other => [&info.name, &info.driver].iter().any(|text| {
            let text = text.to_lowercase();
            SOFTWARE_RASTERISERS.iter().any(|s| text.contains(s))
        }),
        DeviceType::DiscreteGpu | DeviceType::IntegratedGpu | DeviceType::VirtualGpu => false,
    }
}

/// The adapter `GpuContext::new(backend)` would open, by enumeration only
/// (no device is created), or why there is none.
#[cfg(not(target_arch = "wasm32"))]
pub fn best_adapter(backend: Option<&str>) -> Result<AdapterInfo, GpuError> {
    let backends = requested_backends(backend)?;
    let instance = new_instance(backends, None);
    let adapters = pollster::block_on(instance.enumerate_adapters(backends));
    Ok(choose(adapters, backends)?.get_info())
}

/// The two tracers `raygate render` can use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tracer {
    /// The CPU reference tracer.
    Cpu,
    /// The WGSL kernel on a wgpu adapter.
    Kernel,
}

/// A tracer and why it was picked, for the render summary.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TracerChoice {
    pub tracer: Tracer,
    pub why: String,
}

/// The tracer to use when neither `--cpu` nor `--gpu` is given, from what
/// [`best_adapter`] found: the kernel on a GPU, the CPU tracer on a CPU
/// adapter or when no adapter can run the kernel. Any other error (an
/// unknown backend name) is passed on.
pub fn default_tracer(best: Result<AdapterInfo, GpuError>) -> Result<TracerChoice, GpuError> {
    let (tracer, why) = match best {
        Ok(info) if is_cpu_adapter(&info) => (
            Tracer::Cpu,
            format!("adapter {} is a CPU adapter; --gpu to use it", info.name),
        ),
        Ok(info) => (
            Tracer::Kernel,
            format!(
                "adapter {} is a GPU; --cpu for the reference tracer",
                info.name
            ),
        ),
        Err(e @ (GpuError::NoAdapter { .. } | GpuError::NoSuitableAdapter { .. })) => {
            (Tracer::Cpu, format!("{e}; --gpu makes this an error"))
        }
        Err(e) => return Err(e),
    };
    Ok(TracerChoice { tracer, why })
}
