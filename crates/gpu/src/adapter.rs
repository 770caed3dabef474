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

use crate::context::{GpuContext, choose, new_instance, requested_backends};
use crate::error::GpuError;
use crate::shader::Walk;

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

/// Environment variable forcing the kernel's walk: `packet` or `per-ray`
/// (tests and benches run both; unset, [`walk_for`] decides).
pub const WALK_VAR: &str = "RAYGATE_WALK";

/// The walk the kernel uses on `ctx`: the per-ray walk unless
/// [`WALK_VAR`] asks for the packet walk and the device has subgroups.
///
/// The packet walk is not the default even on CPU adapters: on lavapipe
/// (Mesa 22.3) it costs more than the per-ray walk (BENCHMARKS.md section
/// 13), because llvmpipe still runs a storage load at a uniform address
/// lane by lane, predicates uniform branches and counts votes lane by
/// lane; it is kept for drivers that do better and as a cross-check.
pub fn walk_for(ctx: &GpuContext) -> Walk {
    let forced = std::env::var(WALK_VAR).ok();
    choose_walk(forced.as_deref(), ctx.subgroups().is_some())
}

/// [`walk_for`]'s rule on its inputs.
pub fn choose_walk(forced: Option<&str>, has_subgroups: bool) -> Walk {
    let wanted = match forced {
        Some("packet") => true,
        None | Some("per-ray") => false,
        Some(other) => {
            log::warn!("{WALK_VAR}={other} is neither `packet` nor `per-ray`; ignored");
            false
        }
    };
    if wanted && has_subgroups {
        Walk::Packet
    } else {
        Walk::PerRay
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_packet_walk_only_when_asked_and_possible() {
        assert_eq!(choose_walk(None, true), Walk::PerRay);
        assert_eq!(choose_walk(Some("per-ray"), true), Walk::PerRay);
        assert_eq!(choose_walk(Some("packet"), true), Walk::Packet);
        assert_eq!(choose_walk(Some("packet"), false), Walk::PerRay);
        assert_eq!(choose_walk(Some("fast"), true), Walk::PerRay);
    }
}
