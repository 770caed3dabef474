//! What every pass of a frame binds and draws, lent by the renderer to the
//! encoders of its methods (texture, stencil, the hybrid's first hits):
//! they read it and never the renderer that calls them.

use accel::layout::Frame;

use crate::meshes::DrawInstance;
use crate::plan::View;
use crate::targets::Targets;

/// One frame's drawing as a method's encoder reads it: what its passes
/// bind and draw, the render targets, the planned views and the frame.
pub(crate) struct FrameDraw<'a> {
    pub(crate) inputs: PassInputs<'a>,
    pub(crate) targets: &'a Targets,
    pub(crate) views: &'a [View],
    pub(crate) frame: &'a Frame,
}

pub(crate) struct PassInputs<'a> {
    /// Group 0: the scene.
    pub(crate) scene: &'a wgpu::BindGroup,
    /// Group 2's placeholder texture, for passes that sample none.
    pub(crate) placeholder: &'a wgpu::BindGroup,
    /// Group 1: the views, one record per dynamic offset.
    pub(crate) views: &'a wgpu::BindGroup,
    pub(crate) view_stride: u64,
    pub(crate) draws: &'a [DrawInstance],
}

impl PassInputs<'_> {
    /// Group 0 (the scene) and group 2 (a placeholder texture) for a pass.
    pub(crate) fn bind_common(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_bind_group(0, self.scene, &[]);
        pass.set_bind_group(2, self.placeholder, &[]);
    }

    /// Every mesh that is not a portal, but instance `skip` (the exit a
    /// view looks out of, which its rays never hit).
    pub(crate) fn draw_surfaces(&self, pass: &mut wgpu::RenderPass<'_>, skip: u32) {
        for d in self
            .draws
            .iter()
            .filter(|d| !d.portal && d.instance != skip)
        {
            pass.draw(3 * d.first..3 * d.end, d.instance..d.instance + 1);
        }
    }

    /// Group 1 at view `id`'s record.
    pub(crate) fn bind_view(&self, pass: &mut wgpu::RenderPass<'_>, id: usize) {
        pass.set_bind_group(1, self.views, &[(id as u64 * self.view_stride) as u32]);
    }
}
