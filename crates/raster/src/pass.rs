//! What every pass of a frame binds and draws, lent by the renderer to the
//! encoders of its methods (texture, stencil, the hybrid's first hits):
//! they read it and never the renderer that calls them.

use crate::meshes::DrawInstance;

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

    /// Group 1 at view `id`'s record.
    pub(crate) fn bind_view(&self, pass: &mut wgpu::RenderPass<'_>, id: usize) {
        pass.set_bind_group(1, self.views, &[(id as u64 * self.view_stride) as u32]);
    }
}
