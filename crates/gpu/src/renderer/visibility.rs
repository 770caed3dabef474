//! The hybrid renderer's visibility buffer as the kernel binds it: the
//! texture a raster pass drew (`crates/raster`'s hybrid), or a 1x1
//! placeholder that the kernel, built without `HYBRID`, never reads.

use accel::layout::Frame;

use super::Renderer;
use crate::bindings::VISIBILITY_FORMAT;
use crate::error::GpuError;

pub(super) struct Visibility {
    placeholder: wgpu::TextureView,
    /// The bound buffer and its size.
    set: Option<(wgpu::TextureView, (u32, u32))>,
}

impl Visibility {
    pub(super) fn new(device: &wgpu::Device) -> Visibility {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("raygate visibility placeholder"),
            size: wgpu::Extent3d {
                width: 1,
                height: 1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: VISIBILITY_FORMAT,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        Visibility {
            placeholder: texture.create_view(&Default::default()),
            set: None,
        }
    }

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

impl Renderer {
    /// Binds a visibility buffer (a [`VISIBILITY_FORMAT`] texture of
    /// `size`, drawn before each frame on this renderer's queue): every
    /// frame then starts each pixel's path from its rasterised hit, and
    /// takes one sample per pixel. `None` goes back to tracing them.
    pub fn set_visibility(&mut self, buffer: Option<(wgpu::TextureView, (u32, u32))>) {
        self.visibility.set = buffer;
        self.rebind();
    }

    /// The bound visibility buffer and its size, if any.
    pub fn visibility(&self) -> Option<(&wgpu::TextureView, (u32, u32))> {
        self.visibility.set.as_ref().map(|(v, size)| (v, *size))
    }
}
