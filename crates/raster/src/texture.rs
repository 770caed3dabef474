//! The render-texture method: every view is its own pass into its own
//! texture, children first (deepest level first), so a portal samples a
//! finished view of what lies beyond it at its own pixel.

use crate::pass::FrameDraw;
use crate::pipelines::TexturePipelines;

pub(crate) fn encode(
    job: &FrameDraw<'_>,
    p: &TexturePipelines,
    encoder: &mut wgpu::CommandEncoder,
) {
    encode_view(job, p, encoder, 0);
}

fn encode_view(
    job: &FrameDraw<'_>,
    p: &TexturePipelines,
    encoder: &mut wgpu::CommandEncoder,
    id: usize,
) {
    let (r, t, frame) = (&job.inputs, job.targets, job.frame);
    let view = &job.views[id];
    for &(_, child) in &view.children {
        encode_view(job, p, encoder, child);
    }
    let target = match view.level {
        0 => &t.colour.view,
        level => &t.pool[level as usize - 1][view.slot].view,
    };
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("raster-texture view"),
        color_attachments: &[Some(t.fog_cleared(target, frame.fog_colour))],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: t.msaa.as_ref().map_or(&t.depth, |m| &m.depth),
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(0.0),
                store: wgpu::StoreOp::Discard,
            }),
            stencil_ops: None,
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    let (x, y, w, h) = view.rect.scissor(t.width, t.height);
    if w == 0 || h == 0 {
        return;
    }
    pass.set_scissor_rect(x, y, w, h);
    r.bind_common(&mut pass);
    r.bind_view(&mut pass, id);
    pass.set_pipeline(&p.surface);
    r.draw_surfaces(&mut pass, view.skip);
    for (index, d) in r.draws.iter().enumerate() {
        if !d.portal || d.instance == view.skip {
            continue;
        }
        if view.level >= frame.max_hops {
            pass.set_pipeline(&p.terminal);
        } else if let Some(&(_, child)) = view.children.iter().find(|(i, _)| *i == index) {
            pass.set_pipeline(&p.portal);
            let slot = &t.pool[view.level as usize][job.views[child].slot];
            pass.set_bind_group(2, &slot.group, &[]);
        } else {
            // Out of this view: nothing of it can show.
            continue;
        }
        pass.draw(3 * d.first..3 * d.end, d.instance..d.instance + 1);
    }
}
