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

    #[error("{samples} samples per pixel is not supported: take 1 to {max} samples per pixel")]
    BadSampleCount { samples: u32, max: u32 },

    /// More than one sample per pixel keeps a running sum per pixel on the
    /// GPU; it must fit one storage buffer.
    #[error(
        "a {width}x{height} image at more than one sample per pixel needs a {bytes}-byte \
         accumulation buffer but the device's max_storage_buffer_binding_size is {limit} bytes; \
         render fewer pixels or one sample per pixel"
    )]
    AccumulatorTooLarge {
        width: u32,
        height: u32,
        bytes: u64,
        limit: u64,
    },

    #[error("the GPU device was lost: {0}; no image was produced")]
    DeviceLost(String),

    /// A submission did not complete in time: the device hangs, or a
    /// driver watchdog is resetting it.
    #[error(
        "the GPU did not finish {during} within {seconds} s (the device hangs or was reset); \
         no image was produced"
    )]
    Timeout { during: &'static str, seconds: f64 },

    /// The readback still holds the poison colour somewhere: the kernel
    /// did not write every pixel.
    #[error("the GPU left {unwritten} of {pixels} pixels unwritten; no image was produced")]
    Incomplete { unwritten: u64, pixels: u64 },

    /// A pass traced fewer samples than it was given: the driver cut the
    /// kernel's loops short (llvmpipe's loop limiter does, silently).
    #[error(
        "the GPU traced {traced} of the {expected} samples of a pass (the driver cut the \
         kernel's loops short); no image was produced"
    )]
    SamplesDropped { traced: u64, expected: u64 },

    /// The renderer refuses to render after a failure it cannot recover
    /// from (a timed-out submission may still be running).
    #[error("the GPU renderer is unusable after an earlier failure: {0}")]
    Unusable(String),

    /// `RAYGATE_FAULT` (a test hook) holds something it does not know.
    #[error("{0}")]
    BadFault(String),

    #[error("could not read back GPU results: {0}")]
    Map(String),

    /// The hybrid renderer's visibility buffer does not suit the frame.
    #[error(
        "the hybrid renderer rasterises one first hit per pixel: its visibility buffer is \
         {buffer:?} for a {width}x{height} frame at {samples} samples per pixel (it takes 1)"
    )]
    Visibility {
        buffer: (u32, u32),
        width: u32,
        height: u32,
        samples: u32,
    },
}
