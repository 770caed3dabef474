//! The views the primary-ray bench traces: the Stanford bunny alone at the
//! origin (the eye 1.6 × its box's half-diagonal in front of it), scene0 and the large level from their own
//! cameras.

use accel::FlatScene;
use accel::layout::Frame;
use glam::Vec3;
use trace::{Ray, RenderSettings};

pub const WIDTH: u32 = 1280;
pub const HEIGHT: u32 = 720;
/// Rays are handed out in square tiles of this many pixels a side, in tile
/// order, to every tracer alike.
pub const TILE: u32 = 8;

pub struct View {
    pub name: String,
    pub flat: FlatScene,
    pub frame: Frame,
    /// Primary rays in tile order (see [`TILE`]).
    pub rays: Vec<Ray>,
    /// Every instance's triangles in the flat scene's (camera-relative)
    /// world space, for the anchors that trace one world-space mesh.
    pub world_triangles: Vec<[Vec3; 3]>,
}

// The views themselves live once, beside the kernel probe and bench.
#[allow(dead_code)]
#[path = "../../examples/support/view.rs"]
mod shared;

fn settings() -> RenderSettings {
    RenderSettings {
        width: WIDTH,
        height: HEIGHT,
        ..RenderSettings::default()
    }
}

/// The bunny alone at the origin, the eye 1.6 × its box's half-diagonal in
/// front of the box centre (+Z, looking down -Z), 45° vertical field of view.
pub fn bunny() -> View {
    with_rays(shared::bunny(&settings()))
}

/// scene0 from its start camera.
pub fn scene0() -> View {
    with_rays(shared::scene0(&settings()))
}

/// The large level from its start camera.
pub fn large() -> View {
    with_rays(shared::large(&settings()))
}

fn with_rays(view: shared::View) -> View {
    let rays = tile_order(WIDTH, HEIGHT)
        .map(|(x, y)| trace::primary_ray(&view.frame, x, y, 0))
        .collect();
    View {
        name: view.name,
        flat: view.world.flat().clone(),
        // The seed's lighting (no shadow rays): the anchors trace primary
        // rays only, and "shading included" means that shading.
        frame: trace::light::seed_lighting(&view.frame),
        rays,
        world_triangles: view.world_triangles,
    }
}

/// Pixels tile by tile, each tile row by row.
pub fn tile_order(width: u32, height: u32) -> impl Iterator<Item = (u32, u32)> {
    let tiles_x = width.div_ceil(TILE);
    let tiles_y = height.div_ceil(TILE);
    (0..tiles_y).flat_map(move |ty| {
        (0..tiles_x).flat_map(move |tx| {
            (0..TILE * TILE)
                .map(move |i| (tx * TILE + i % TILE, ty * TILE + i / TILE))
                .filter(move |&(x, y)| x < width && y < height)
        })
    })
}
