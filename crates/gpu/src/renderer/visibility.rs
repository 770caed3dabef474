//! The hybrid renderer's visibility buffer as the kernel binds it: the
//! texture a raster pass drew (`crates/raster`'s hybrid), or a 1x1
//! placeholder that the kernel, built without `HYBRID`, never reads.

use accel::layout::Frame;

use crate::bindings::VISIBILITY_FORMAT;
use crate::error::GpuError;

pub(super) struct Visibility {
    placeholder: wgpu::TextureView,
    /// The bound buffer and its size.
    set: Option<(wgpu::TextureView, (u32, u32))>,
}

impl Visibility {
    pub(super) fn new(device: &wgpu::Device) -> Visibility {
        let texture = crate::plain::texture_2d(
            device,
            "raygate visibility placeholder",
            (1, 1),
            VISIBILITY_FORMAT,
            wgpu::TextureUsages::TEXTURE_BINDING,
            1,
        );
        Visibility {
            placeholder: texture.create_view(&Default::default()),
            set: None,
        }
    }

    /// Binds `buffer` (and its size), or goes back to the placeholder.
    pub(super) fn set(&mut self, buffer: Option<(wgpu::TextureView, (u32, u32))>) {
        self.set = buffer;
    }

    /// The bound buffer and its size, if any.
    pub(super) fn buffer(&self) -> Option<(&wgpu::TextureView, (u32, u32))> {
        self.set.as_ref().map(|(v, size)| (v, *size))
    }

    /// What the kernel binds: the buffer, else the placeholder.
    pub(super) fn bound(&self) -> &wgpu::TextureView {
        self.set.as_ref().map_or(&self.placeholder, |(v, _)| v)
    }

    pub(super) fn is_set(&self) -> bool {
        self.set.is_some()
    }

    /// A bound buffer must be the frame's size, at one sample per pixel.
    pub(super) fn check(&self, frame: &Frame) -> Result<(), GpuError> {
        match &self.set {
            Some((_, size))
                if *size != (frame.width, frame.height) || frame.samples_per_pixel != 1 =>
            {
                Err(GpuError::Visibility {
                    buffer: *size,
                    width: frame.width,
                    height: frame.height,
                    samples: frame.samples_per_pixel,
                })
            }
            _ => Ok(()),
        }
    }
}
