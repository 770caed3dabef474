//! Adapter choice and device creation.
//!
//! The backend comes from `--backend` (passed in), else the `WGPU_BACKEND`
//! environment variable, else every backend compiled in. Among the adapters
//! that can run the kernel the best kind wins: discrete > integrated >
//! virtual > CPU > other, ties broken by backend (Vulkan, Metal, DX12, GL).

use std::fmt::{Debug, Write as _};
use std::sync::{Arc, Mutex};

use wgpu::rwh::{HasDisplayHandle, HasWindowHandle};
use wgpu::{Adapter, Backends, DeviceType, Features, Limits};

pub use crate::bindings::{KERNEL_SAMPLED_TEXTURES, KERNEL_STORAGE_BUFFERS};
use crate::error::GpuError;
use crate::readback::DeviceLoss;
pub use crate::requirements::unsuitable_reason;

/// A device ready to run the kernel. Cloning shares the device.
#[derive(Clone)]
pub struct GpuContext {
    pub instance: wgpu::Instance,
    pub adapter: Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    lost: DeviceLoss,
    uncaptured: Arc<Mutex<Vec<String>>>,
}

impl std::fmt::Debug for GpuContext {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GpuContext")
            .field("adapter", &adapter_line(&self.info))
            .finish()
    }
}

/// Parses a comma-separated backend list (`vulkan`, `gl`, `metal`, `dx12`
/// and wgpu's aliases `vk`, `gles`, `opengl`, `mtl`, `d3d12`).
pub fn parse_backends(list: &str) -> Result<Backends, GpuError> {
    let mut backends = Backends::empty();
    for name in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        backends |= match name.to_ascii_lowercase().as_str() {
            "vulkan" | "vk" => Backends::VULKAN,
            "gl" | "gles" | "opengl" => Backends::GL,
            "metal" | "mtl" => Backends::METAL,
            "dx12" | "d3d12" => Backends::DX12,
            _ => return Err(GpuError::UnknownBackend(name.to_string())),
        };
    }
    if backends.is_empty() {
        return Err(GpuError::UnknownBackend(list.to_string()));
    }
    Ok(backends)
}

/// The backends to try: `flag` (from `--backend`) wins over `WGPU_BACKEND`;
/// neither means all.
pub fn requested_backends(flag: Option<&str>) -> Result<Backends, GpuError> {
    if let Some(flag) = flag {
        return parse_backends(flag);
    }
    match std::env::var("WGPU_BACKEND") {
        Ok(env) if !env.trim().is_empty() => parse_backends(&env),
        _ => Ok(Backends::all()),
    }
}

pub(crate) fn backend_names(backends: Backends) -> String {
    if backends == Backends::all() {
        return "all".to_string();
    }
    let mut names = Vec::new();
    for (b, n) in [
        (Backends::VULKAN, "vulkan"),
        (Backends::GL, "gl"),
        (Backends::METAL, "metal"),
        (Backends::DX12, "dx12"),
        (Backends::BROWSER_WEBGPU, "webgpu"),
    ] {
        if backends.contains(b) {
            names.push(n);
        }
    }
    if names.is_empty() {
        "none".to_string()
    } else {
        names.join(", ")
    }
}

pub(crate) fn new_instance(
    backends: Backends,
    display: Option<Box<dyn wgpu::wgt::WgpuHasDisplayHandle>>,
) -> wgpu::Instance {
    wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends,
        flags: wgpu::InstanceFlags::from_build_config().with_env(),
        memory_budget_thresholds: Default::default(),
        backend_options: wgpu::BackendOptions::from_env_or_default(),
        display,
    })
}

fn type_rank(t: DeviceType) -> u32 {
    match t {
        DeviceType::DiscreteGpu => 0,
        DeviceType::IntegratedGpu => 1,
        DeviceType::VirtualGpu => 2,
        DeviceType::Cpu => 3,
        DeviceType::Other => 4,
    }
}

fn backend_rank(b: wgpu::Backend) -> u32 {
    match b {
        wgpu::Backend::Vulkan => 0,
        wgpu::Backend::Metal => 1,
        wgpu::Backend::Dx12 => 2,
        wgpu::Backend::Gl => 3,
        _ => 4,
    }
}

/// Orders adapters best first (stable: enumeration order breaks ties).
pub(crate) fn rank(adapters: &mut [Adapter]) {
    adapters.sort_by_key(|a| {
        let info = a.get_info();
        (type_rank(info.device_type), backend_rank(info.backend))
    });
}

/// The best suitable adapter, or why there is none.
pub(crate) fn choose(adapters: Vec<Adapter>, backends: Backends) -> Result<Adapter, GpuError> {
    if adapters.is_empty() {
        return Err(GpuError::NoAdapter {
            backends: backend_names(backends),
        });
    }
    let mut adapters = adapters;
    rank(&mut adapters);
    let mut reasons = Vec::new();
    for adapter in adapters {
        match unsuitable_reason(&adapter) {
            None => return Ok(adapter),
            Some(r) => reasons.push(format!("{}: {r}", adapter_line(&adapter.get_info()))),
        }
    }
    Err(GpuError::NoSuitableAdapter {
        reasons: reasons.join("; "),
    })
}

pub(crate) fn adapter_line(info: &wgpu::AdapterInfo) -> String {
    // A browser may keep its adapter's name to itself.
    let name = if info.name.is_empty() {
        "unnamed adapter"
    } else {
        &info.name
    };
    let mut s = format!("{name} ({:?}, {:?}", info.backend, info.device_type);
    if !info.driver.is_empty() {
        let _ = write!(s, ", {}", info.driver);
        if !info.driver_info.is_empty() {
            let _ = write!(s, " {}", info.driver_info);
        }
    }
    s.push(')');
    s
}

/// What the device asks for: TIMESTAMP_QUERY where available,
/// DEPTH32FLOAT_STENCIL8 where available (the window's raster-stencil
/// renderer draws on this device; never required), and the adapter's own
/// limits (so storage buffers may be as large as it allows).
pub(crate) fn device_request(adapter: &Adapter) -> (Features, Limits) {
    let wanted = Features::TIMESTAMP_QUERY | Features::DEPTH32FLOAT_STENCIL8;
    (adapter.features() & wanted, adapter.limits())
}

/// What a surface can be made for and kept by the context: a window (or
/// the browser's canvas) whose handles stay valid as long as it is held.
pub trait PresentTarget: HasWindowHandle + HasDisplayHandle + Debug + Clone + Send + Sync {}

impl<W: HasWindowHandle + HasDisplayHandle + Debug + Clone + Send + Sync> PresentTarget for W {}

impl GpuContext {
    /// An offscreen context on the best adapter of the requested backends.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn new(backend: Option<&str>) -> Result<GpuContext, GpuError> {
        pollster::block_on(Self::request(backend))
    }

    /// [`GpuContext::new`] as a future: a browser hands out adapters and
    /// devices through promises, which the page must await.
    pub async fn request(backend: Option<&str>) -> Result<GpuContext, GpuError> {
        let backends = requested_backends(backend)?;
        let instance = new_instance(backends, None);
        let adapters = instance.enumerate_adapters(backends).await;
        let adapter = choose(adapters, backends)?;
        Self::open(instance, adapter).await
    }

    /// A context whose adapter can present to `window`, and the window's
    /// surface (not yet configured).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn with_window<W: PresentTarget + 'static>(
        backend: Option<&str>,
        window: W,
    ) -> Result<(GpuContext, wgpu::Surface<'static>), GpuError> {
        pollster::block_on(Self::request_with_window(backend, window))
    }

    /// [`GpuContext::with_window`] as a future, for the browser's canvas.
    pub async fn request_with_window<W: PresentTarget + 'static>(
        backend: Option<&str>,
        window: W,
    ) -> Result<(GpuContext, wgpu::Surface<'static>), GpuError> {
        let backends = requested_backends(backend)?;
        let instance = new_instance(backends, Some(Box::new(window.clone())));
        // No adapter at all is the how-to-get-one error, not a surface error.
        let adapters = instance.enumerate_adapters(backends).await;
        if adapters.is_empty() {
            return Err(GpuError::NoAdapter {
                backends: backend_names(backends),
            });
        }
        let surface = instance.create_surface(window)?;
        let presentable: Vec<Adapter> = adapters
            .into_iter()
            .filter(|a| a.is_surface_supported(&surface))
            .collect();
        if presentable.is_empty() {
            return Err(GpuError::NoSuitableAdapter {
                reasons: "no adapter can present to this window".to_string(),
            });
        }
        let adapter = choose(presentable, backends)?;
        Ok((Self::open(instance, adapter).await?, surface))
    }

    async fn open(instance: wgpu::Instance, adapter: Adapter) -> Result<GpuContext, GpuError> {
        let info = adapter.get_info();
        let (required_features, required_limits) = device_request(&adapter);
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("raygate"),
                required_features,
                required_limits,
                experimental_features: wgpu::ExperimentalFeatures::disabled(),
                memory_hints: wgpu::MemoryHints::Performance,
                trace: wgpu::Trace::Off,
            })
            .await
            .map_err(|source| GpuError::RequestDevice {
                adapter: adapter_line(&info),
                source,
            })?;

        let lost = DeviceLoss::watch(&device);
        // Errors outside an error scope are recorded, not panicked on; the
        // renderer scopes everything it does, so these are unexpected.
        let uncaptured = Arc::new(Mutex::new(Vec::new()));
        let uncaptured_cb = uncaptured.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            log::error!("uncaptured wgpu error: {e}");
            if let Ok(mut u) = uncaptured_cb.lock() {
                u.push(e.to_string());
            }
        }));
        log::info!("GPU adapter: {}", adapter_line(&info));
        Ok(GpuContext {
            instance,
            adapter,
            device,
            queue,
            info,
            lost,
            uncaptured,
        })
    }

    /// One line naming the adapter, its backend, kind and driver.
    pub fn adapter_description(&self) -> String {
        adapter_line(&self.info)
    }

    /// Whether the device has GPU timestamp queries.
    pub fn has_timestamps(&self) -> bool {
        self.device.features().contains(Features::TIMESTAMP_QUERY)
    }

    /// Why the device was lost, once it has been.
    pub fn lost(&self) -> Option<String> {
        self.lost.reason()
    }

    /// The watch on this device's loss, for renderers that share it.
    pub fn loss(&self) -> &DeviceLoss {
        &self.lost
    }

    /// Errors raised outside any error scope since the last call.
    pub fn take_uncaptured_errors(&self) -> Vec<String> {
        self.uncaptured
            .lock()
            .map(|mut u| std::mem::take(&mut *u))
            .unwrap_or_default()
    }

    /// `Err(DeviceLost)` once the device is gone. Polls first (without
    /// blocking): wgpu reports a loss from its maintenance, not at once.
    pub fn check_alive(&self) -> Result<(), GpuError> {
        self.lost.check(&self.device)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn backend_names_parse() {
        assert_eq!(parse_backends("vulkan").unwrap(), Backends::VULKAN);
        assert_eq!(parse_backends("GL").unwrap(), Backends::GL);
        assert_eq!(
            parse_backends("vulkan, gl").unwrap(),
            Backends::VULKAN | Backends::GL
        );
        assert_eq!(parse_backends("metal").unwrap(), Backends::METAL);
        assert_eq!(parse_backends("dx12").unwrap(), Backends::DX12);
        let e = parse_backends("directx9").unwrap_err().to_string();
        assert!(
            e.contains("directx9") && e.contains("vulkan, gl, metal, dx12"),
            "{e}"
        );
        assert!(parse_backends("").is_err());
    }

    #[test]
    fn flag_wins_over_env() {
        // Only the flag path: the environment is process-global.
        assert_eq!(requested_backends(Some("gl")).unwrap(), Backends::GL);
    }

    #[test]
    fn no_adapter_message_says_how_to_get_one() {
        let msg = choose(Vec::new(), Backends::VULKAN)
            .unwrap_err()
            .to_string();
        assert!(msg.starts_with("no GPU adapter found"), "{msg}");
        assert!(
            msg.contains("sudo apt-get install mesa-vulkan-drivers"),
            "{msg}"
        );
        assert!(msg.contains("WGPU_BACKEND=gl"), "{msg}");
    }
}
