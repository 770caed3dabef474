//! Dense meshes in the hybrid's visibility pass: a mesh with more triangles
//! than it can cover pixels costs the rasteriser more than tracing its
//! pixels would (llvmpipe shades three vertices per triangle of the flat
//! triangle soup), so it is drawn as its world box instead, whose pixels
//! say "trace the first hit" (`TRACE_FIRST_HIT`). Whatever stands in front
//! of the box stands in front of the mesh, so the image stays the tracer's;
//! the box is grown a little so that it, not a surface it touches, wins a
//! depth tie.

use glam::DVec3;
use gpu::bindings::VISIBILITY_FORMAT;

use crate::meshes::DrawInstance;
use crate::pipelines::DEPTH_FORMAT;
use crate::plan::View;
use crate::renderer::RasterRenderer;
use crate::view::{Rect, screen_rect};

/// How far from the eye the near plane's rectangle reaches: its corners
/// are `near · (forward ± right ± up)` from the eye (`view::Camera`'s
/// units), twice that for margin.
pub(crate) fn near_reach(frame: &accel::layout::Frame, near: f64) -> f64 {
    let length = |v: [f32; 3]| glam::Vec3::from(v).as_dvec3().length();
    2.0 * near * (length(frame.forward) + length(frame.right) + length(frame.up))
}

/// A mesh is drawn as its box when it has more triangles than pixels its
/// box can cover: the break-even measured on llvmpipe, where rasterising
/// one of a dense mesh's triangles costs about what reconstructing one of
/// its box's pixels saves against tracing it (`cargo bench --bench
/// raster_vs_rt -- crossover`, the close-up's raster pass and hybrid
/// frame with the bunny drawn and as its box). A GPU's rasteriser would
/// move it far up.
pub const TRIANGLES_PER_TRACED_PIXEL: f64 = 1.0;

/// How much a proxy box grows, relative to its extent.
const GROWTH: f64 = 1e-4;

/// The box's 12 triangles as corner indices (bit 0: x, 1: y, 2: z).
const BOX_TRIANGLES: [[usize; 3]; 12] = [
    [0, 1, 3],
    [0, 3, 2],
    [4, 6, 7],
    [4, 7, 5],
    [0, 4, 5],
    [0, 5, 1],
    [2, 3, 7],
    [2, 7, 6],
    [0, 2, 6],
    [0, 6, 4],
    [1, 5, 7],
    [1, 7, 3],
];

/// The proxies' pipeline and their vertices.
pub(crate) struct Proxies {
    pipeline: wgpu::RenderPipeline,
    buffer: Option<wgpu::Buffer>,
    vertices: u32,
}

/// `d`'s box grown by [`GROWTH`], or `None` where `d` is drawn as it is:
/// out of view (nothing to draw), sparse enough, or its box holds the eye
/// or comes within `reach` of it, the farthest the near plane's rectangle
/// gets from the eye (a box seen from inside, or cut open by the near
/// plane, shows its far side, behind what the mesh hides).
pub(crate) fn proxy_box(
    d: &DrawInstance,
    view: &View,
    size: (u32, u32),
    reach: f64,
) -> Option<[DVec3; 2]> {
    let grow = DVec3::splat(GROWTH * (d.max - d.min).max_element().max(f64::MIN_POSITIVE));
    let (min, max) = (d.min - grow, d.max + grow);
    let (eye, margin) = (view.camera.eye, grow + DVec3::splat(reach));
    if eye.cmpge(min - margin).all() && eye.cmple(max + margin).all() {
        return None;
    }
    let rect = screen_rect(&view.clip_from_world, None, min, max, &Rect::FULL)?;
    let pixels = (rect.max[0] - rect.min[0])
        * (rect.max[1] - rect.min[1])
        * 0.25
        * f64::from(size.0)
        * f64::from(size.1);
    (f64::from(d.end - d.first) > TRIANGLES_PER_TRACED_PIXEL * pixels.max(1.0))
        .then_some([min, max])
}

impl Proxies {
    pub(crate) fn new(r: &RasterRenderer) -> Proxies {
        let layout = r
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("hybrid proxies"),
                bind_group_layouts: &[Some(&r.layouts.scene), Some(&r.layouts.view)],
                immediate_size: 0,
            });
        let pipeline = r
            .device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("hybrid proxies"),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &r.module,
                    entry_point: Some("vs_box"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: 12,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &wgpu::vertex_attr_array![0 => Float32x3],
                    })],
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Greater),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                }),
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &r.module,
                    entry_point: Some("fs_trace_first_hit"),
                    compilation_options: Default::default(),
                    targets: &[Some(VISIBILITY_FORMAT.into())],
                }),
                multiview_mask: None,
                cache: None,
            });
        Proxies {
            pipeline,
            buffer: None,
            vertices: 0,
        }
    }

    /// Uploads the boxes' triangles for this frame.
    pub(crate) fn write(&mut self, r: &RasterRenderer, boxes: &[[DVec3; 2]]) {
        let mut data: Vec<[f32; 3]> = Vec::with_capacity(36 * boxes.len());
        for [min, max] in boxes {
            let corner = |i: usize| {
                DVec3::new(
                    if i & 1 == 0 { min.x } else { max.x },
                    if i & 2 == 0 { min.y } else { max.y },
                    if i & 4 == 0 { min.z } else { max.z },
                )
                .as_vec3()
                .to_array()
            };
            data.extend(BOX_TRIANGLES.iter().flatten().map(|&i| corner(i)));
        }
        self.vertices = data.len() as u32;
        let bytes: &[u8] = bytemuck::cast_slice(&data);
        if bytes.is_empty() {
            return;
        }
        if self
            .buffer
            .as_ref()
            .is_none_or(|b| b.size() < bytes.len() as u64)
        {
            self.buffer = Some(r.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("hybrid proxy boxes"),
                size: (bytes.len() as u64).next_power_of_two(),
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
        }
        let buffer = self.buffer.as_ref().expect("just made");
        r.queue.write_buffer(buffer, 0, bytes);
    }

    /// Draws the boxes written last (the pass's groups 0 and 1 are bound).
    pub(crate) fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        if let (Some(buffer), true) = (&self.buffer, self.vertices > 0) {
            pass.set_pipeline(&self.pipeline);
            pass.set_vertex_buffer(0, buffer.slice(..));
            pass.draw(0..self.vertices, 0..1);
        }
    }
}
