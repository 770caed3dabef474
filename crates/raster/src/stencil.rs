//! The stencil method (Valve's Portal): one pass. A view at level L draws
//! where the stencil holds L; a portal it can see increments its pixels to
//! L + 1 (depth tested, no colour), the fog colour and the far depth are
//! written there, the portal's view is drawn at L + 1, and the portal is
//! drawn again over it: the hop's tint and fog multiply and add onto what
//! its view drew, its depth replaces the view's and the stencil goes back
//! to L.

use crate::pass::FrameDraw;
use crate::pipelines::StencilPipelines;

pub(crate) fn encode(
    job: &FrameDraw<'_>,
    p: &StencilPipelines,
    encoder: &mut wgpu::CommandEncoder,
) {
    let (t, frame) = (job.targets, job.frame);
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("raster-stencil frame"),
        color_attachments: &[Some(t.fog_cleared(&t.colour.view, frame.fog_colour))],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: match &t.msaa {
                Some(m) => m.depth_stencil.as_ref(),
                None => t.depth_stencil.as_ref(),
            }
            .expect("made for the stencil method"),
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(0.0),
                store: wgpu::StoreOp::Discard,
            }),
            stencil_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(0),
                store: wgpu::StoreOp::Discard,
            }),
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    job.inputs.bind_common(&mut pass);
    draw_view(job, p, &mut pass, 0);
}

/// Sets the scissor and view of view `id`; false when it covers no pixel.
fn enter(job: &FrameDraw<'_>, pass: &mut wgpu::RenderPass<'_>, id: usize) -> bool {
    let (x, y, w, h) = job.views[id]
        .rect
        .scissor(job.targets.width, job.targets.height);
    if w == 0 || h == 0 {
        return false;
    }
    pass.set_scissor_rect(x, y, w, h);
    job.inputs.bind_view(pass, id);
    true
}

fn draw_view(
    job: &FrameDraw<'_>,
    p: &StencilPipelines,
    pass: &mut wgpu::RenderPass<'_>,
    id: usize,
) {
    let (r, frame) = (&job.inputs, job.frame);
    let view = &job.views[id];
    let level = view.level;
    if !enter(job, pass, id) {
        return;
    }
    pass.set_stencil_reference(level);
    pass.set_pipeline(&p.surface);
    r.draw_surfaces(pass, view.skip);
    // Rims first, so that a portal's marking leaves them drawn.
    let rims = r.draws.iter().filter(|d| d.rim && d.instance != view.skip);
    pass.set_pipeline(&p.rim);
    for d in rims {
        pass.draw(3 * d.first..3 * d.end, d.instance..d.instance + 1);
    }
    for (index, d) in r.draws.iter().enumerate() {
        if !d.portal || d.instance == view.skip {
            continue;
        }
        let triangles = 3 * d.first..3 * d.end;
        let instance = d.instance..d.instance + 1;
        if level >= frame.max_hops {
            pass.set_stencil_reference(level);
            pass.set_pipeline(&p.terminal);
            pass.draw(triangles, instance);
            continue;
        }
        let Some(&(_, child)) = view.children.iter().find(|(i, _)| *i == index) else {
            continue;
        };
        pass.set_stencil_reference(level);
        pass.set_pipeline(&p.mark);
        pass.draw(triangles.clone(), instance.clone());
        pass.set_stencil_reference(level + 1);
        pass.set_pipeline(&p.fog);
        pass.draw(0..3, 0..1);
        draw_view(job, p, pass, child);
        enter(job, pass, id);
        pass.set_stencil_reference(level + 1);
        if frame.fog_per_hop > 0.0 {
            pass.set_pipeline(&p.scale_keep);
            pass.draw(triangles.clone(), instance.clone());
            pass.set_pipeline(&p.add_close);
        } else {
            pass.set_pipeline(&p.scale_close);
        }
        pass.draw(triangles, instance);
    }
}
