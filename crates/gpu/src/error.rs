//! Everything the GPU path can fail with, as messages a user can act on.

/// How to get an adapter when there is none; part of [`GpuError::NoAdapter`].
pub const NO_ADAPTER_HELP: &str = "no GPU adapter found; on Linux without a GPU install Mesa's \
     software Vulkan driver: `sudo apt-get install mesa-vulkan-drivers`, or try WGPU_BACKEND=gl";

#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// No adapter at all on the requested backends.
    #[error("{NO_ADAPTER_HELP} (backends tried: {backends})")]
    NoAdapter { backends: String },

    /// Adapters exist but none can run the kernel.
    #[error("no usable GPU adapter: {reasons}; {NO_ADAPTER_HELP}")]
    NoSuitableAdapter { reasons: String },

    #[error("unknown backend {0:?}: expected one of vulkan, gl, metal, dx12 (comma-separated)")]
    UnknownBackend(String),

    #[error("could not create the GPU device on {adapter}: {source}")]
    RequestDevice {
        adapter: String,
        #[source]
        source: wgpu::RequestDeviceError,
    },

    #[error("could not create a window surface: {0}")]
    CreateSurface(#[from] wgpu::CreateSurfaceError),

    /// One of the scene's arrays does not fit a device limit. Checked before
    /// any buffer is created.
    #[error(
        "scene too large for this GPU: the {array} array is {size} bytes but the device's \
         {limit} is {limit_value} bytes"
    )]
    SceneTooLarge {
        array: &'static str,
        size: u64,
        limit: &'static str,
        limit_value: u64,
    },

    #[error(
        "BVH too deep for the kernel's traversal stack: top-level depth {tlas_depth} plus \
         bottom-level depth {blas_depth} exceeds STACK_SIZE {stack_size} (one stack serves \
         both levels); accel's builder keeps the two within it, so this is a builder bug: \
         please report it with the level file"
    )]
    BvhTooDeep {
        tlas_depth: u32,
        blas_depth: u32,
        stack_size: u32,
    },

    #[error(
        "image size {width}x{height} is not supported: each side must be 1 to {max} \
         (the device's max_texture_dimension_2d)"
    )]
    BadImageSize { width: u32, height: u32, max: u32 },

    #[error("the WGSL kernel failed to compile: {0}")]
    Shader(String),

    /// A wgpu validation or out-of-memory error caught by an error scope.
    #[error("GPU error while {during}: {message}")]
    Wgpu {
        during: &'static str,
        message: String,
    },

    #[error("the GPU device was lost: {0}")]
    DeviceLost(String),

    #[error("could not read back GPU results: {0}")]
    Map(String),
}
