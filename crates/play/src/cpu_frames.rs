//! The CPU tracer's side of the window: each frame adds one sample of the
//! frame's stratified set to running sums ([`trace::render::Sums`], the
//! order `render --cpu` sums in) and uploads their mean to a texture the
//! blit samples as it samples the kernel's output.

use accel::FlatScene;
use accel::layout::Frame;
use gpu::wgpu;
use gpu::{GpuContext, StatsSnapshot};

/// The window's texture of CPU-traced frames and the sums behind it.
pub struct CpuFrames {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    size: (u32, u32),
    /// Bumped whenever the texture is recreated (the blit rebinds).
    generation: u64,
    sums: trace::render::Sums,
    /// The mean's bytes, kept from frame to frame for the upload.
    bytes: Vec<u8>,
    /// The counters of the latest traced frame.
    latest: Option<StatsSnapshot>,
}

impl CpuFrames {
    pub fn new(ctx: &GpuContext, width: u32, height: u32) -> anyhow::Result<CpuFrames> {
        gpu::renderer::check_size(&ctx.device.limits(), width, height)?;
        let (texture, view) = texture(&ctx.device, (width, height));
        Ok(CpuFrames {
            texture,
            view,
            size: (width, height),
            generation: 0,
            sums: trace::render::Sums::default(),
            bytes: Vec::new(),
            latest: None,
        })
    }

    /// Recreates the texture at a new size (no-op if unchanged).
    pub fn resize(&mut self, ctx: &GpuContext, width: u32, height: u32) -> anyhow::Result<()> {
        if (width, height) == self.size {
            return Ok(());
        }
        gpu::renderer::check_size(&ctx.device.limits(), width, height)?;
        (self.texture, self.view) = texture(&ctx.device, (width, height));
        self.size = (width, height);
        self.generation += 1;
        Ok(())
    }

    /// Adds sample `sample` of `frame` to the sums (sample 0 starts them
    /// anew) and writes their mean to the texture through the queue, so it
    /// lands before the frame's blit is submitted.
    pub fn trace(&mut self, ctx: &GpuContext, scene: &FlatScene, frame: &Frame, sample: u32) {
        debug_assert_eq!((frame.width, frame.height), self.size);
        let counted = self.sums.add_sample(scene, frame, sample);
        self.sums.write_image(&mut self.bytes);
        let (w, h) = self.size;
        ctx.queue.write_texture(
            self.texture.as_image_copy(),
            &self.bytes,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * w),
                rows_per_image: Some(h),
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        self.latest = Some(StatsSnapshot {
            rays: counted.rays,
            portal_pixels: counted.portal_pixels,
            gpu_ms: None,
            traced: (w, h),
        });
    }

    pub fn view(&self) -> &wgpu::TextureView {
        &self.view
    }

    pub fn generation(&self) -> u64 {
        self.generation
    }

    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// The counters of the latest traced frame.
    pub fn latest(&self) -> Option<StatsSnapshot> {
        self.latest
    }

    /// The image last uploaded.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn image(&self) -> anyhow::Result<image::RgbaImage> {
        anyhow::ensure!(
            self.sums.count() > 0,
            "the CPU tracer has traced no frame yet"
        );
        Ok(self.sums.image())
    }
}

/// An 8-bit texture the blit can sample, written by the queue: the
/// kernel's output format, so the blit shows both alike.
fn texture(
    device: &wgpu::Device,
    (width, height): (u32, u32),
) -> (wgpu::Texture, wgpu::TextureView) {
    let texture = gpu::plain::texture_2d(
        device,
        "cpu frames",
        (width, height),
        gpu::OUTPUT_FORMAT,
        wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        1,
    );
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    (texture, view)
}
