//! The tree of views one raster frame draws: the camera's, and for every
//! portal a view can see (up to `max_hops` deep) the view through its link.
//! Both raster methods walk the same tree; they differ only in how a view
//! reaches the pixels of the portal that shows it.

use accel::FlatScene;
use accel::layout::Frame;
use glam::{DMat4, DVec4};

use crate::RasterError;
use crate::meshes::{DrawInstance, link_matrix};
use crate::view::{Camera, Rect, clip_from_world, facing_away, screen_rect};

/// The most views one frame may draw; a deeper or wider portal tree is
/// refused (the stencil and render-texture methods both cost a pass of the
/// scene per view).
pub const MAX_VIEWS: usize = 4096;

/// `View::skip` of a view that skips nothing.
pub const NO_SKIP: u32 = u32::MAX;

#[derive(Clone, Debug)]
pub struct View {
    /// Portals crossed to reach this view (the root is 0).
    pub level: u32,
    pub camera: Camera,
    pub clip_from_world: DMat4,
    /// The world plane in front of which this view draws (the exit
    /// portal's), or none.
    pub plane: Option<DVec4>,
    /// The exit portal this view looks out of: not drawn in it, as the
    /// tracer ignores it for the first segment.
    pub skip: u32,
    /// Where the view can show on screen.
    pub rect: Rect,
    /// `(index into the draw list of the portal, child view)`.
    pub children: Vec<(usize, usize)>,
    /// Position among its parent's children (render-texture slot).
    pub slot: usize,
}

/// Options that change which views exist.
#[derive(Clone, Copy, Debug)]
pub struct PlanOptions {
    pub max_hops: u32,
    pub oblique: bool,
}

/// The near distance of views without an oblique plane: tiny against the
/// scene (reversed float depth keeps its precision at any distance).
pub fn near_distance(draws: &[DrawInstance]) -> f64 {
    let extent = draws
        .iter()
        .map(|d| (d.max - d.min).max_element())
        .fold(0.0f64, f64::max);
    1e-6 * extent.max(1e-3)
}

/// The frame's own camera view: the root of every plan, and the hybrid
/// renderer's one rasterised view.
pub fn root_view(frame: &Frame, draws: &[DrawInstance]) -> View {
    let camera = Camera::from_frame(frame);
    View {
        level: 0,
        camera,
        clip_from_world: clip_from_world(&camera, near_distance(draws), None),
        plane: None,
        skip: NO_SKIP,
        rect: Rect::FULL,
        children: Vec::new(),
        slot: 0,
    }
}

/// Every view of the frame in pre-order (the root first; a view's children
/// after it, each with its subtree).
pub fn plan(
    scene: &FlatScene,
    frame: &Frame,
    draws: &[DrawInstance],
    options: PlanOptions,
) -> Result<Vec<View>, RasterError> {
    let mut views = vec![root_view(frame, draws)];
    expand(scene, draws, options, near_distance(draws), 0, &mut views)?;
    Ok(views)
}

fn expand(
    scene: &FlatScene,
    draws: &[DrawInstance],
    options: PlanOptions,
    near: f64,
    parent: usize,
    views: &mut Vec<View>,
) -> Result<(), RasterError> {
    if views[parent].level >= options.max_hops {
        return Ok(());
    }
    for (index, draw) in draws.iter().enumerate() {
        if !draw.portal || draw.instance == views[parent].skip {
            continue;
        }
        let Some((m, exit)) = link_matrix(scene, draw.instance) else {
            continue;
        };
        let p = &views[parent];
        let Some(rect) = screen_rect(&p.clip_from_world, p.plane, draw.min, draw.max, &p.rect)
        else {
            continue;
        };
        let camera = p.camera.through(&m);
        let exit_draw = draws.iter().find(|d| d.instance == exit);
        let plane = exit_draw
            .filter(|_| options.oblique)
            .and_then(|d| Some((d.plane?, (d.max - d.min).max_element())))
            .and_then(|(plane, scale)| facing_away(plane, camera.eye, scale));
        if views.len() >= MAX_VIEWS {
            return Err(RasterError::TooManyViews {
                max: MAX_VIEWS,
                max_hops: options.max_hops,
            });
        }
        let child = View {
            level: p.level + 1,
            camera,
            clip_from_world: clip_from_world(&camera, near, plane),
            plane,
            skip: exit,
            rect,
            children: Vec::new(),
            slot: p.children.len(),
        };
        let id = views.len();
        views.push(child);
        views[parent].children.push((index, id));
        expand(scene, draws, options, near, id, views)?;
    }
    Ok(())
}
