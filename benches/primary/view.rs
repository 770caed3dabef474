//! The views the primary-ray bench traces: the Stanford bunny alone at the
//! origin (issue 11's view) and scene0 from its own camera.

use std::path::PathBuf;

use accel::FlatScene;
use accel::layout::Frame;
use glam::{DVec3, Vec3};
use trace::{Ray, RenderSettings};
use world::{Camera, World};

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

fn levels() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("levels")
}

/// The bunny alone at the origin, the eye 1.6 × its box's half-diagonal in
/// front of the box centre (+Z, looking down -Z), 45° vertical field of view.
pub fn bunny() -> View {
    let text = "# Scene Name: bunny-alone\nstanford-bunny 0 0 0 0 0 0 1 1 1\n";
    let level = scene::Level::parse(text, "bunny-alone", &levels().join("models"))
        .unwrap_or_else(|e| panic!("{e}"));
    let (lo, hi) = level.bounds();
    let centre = (lo + hi) * 0.5;
    let half_diagonal = (hi - lo).length() * 0.5;
    let eye = centre + DVec3::Z * (1.6 * half_diagonal);
    view(level, Camera::look_at(eye, centre, 45.0))
}

/// scene0 from its start camera.
pub fn scene0() -> View {
    let level = scene::Level::load(&levels().join("scene0.txt")).unwrap_or_else(|e| panic!("{e}"));
    let camera = Camera::from_spec(&level.start_camera());
    view(level, camera)
}

fn view(level: scene::Level, camera: Camera) -> View {
    let name = level.name.clone();
    let mut world = World::new(level);
    let settings = RenderSettings {
        width: WIDTH,
        height: HEIGHT,
        ..RenderSettings::default()
    };
    let frame = world
        .frame(&camera, &settings)
        .unwrap_or_else(|e| panic!("{e}"));
    let origin = world.accel().origin();
    let level = world.level();
    let mut world_triangles = Vec::new();
    for inst in &level.instances {
        let mut to_world = inst.world_from_object;
        to_world.translation -= origin;
        let mesh = &level.meshes[inst.mesh];
        let p = |i: u32| {
            to_world
                .transform_point3(mesh.positions[i as usize].as_dvec3())
                .as_vec3()
        };
        world_triangles.extend(mesh.triangles.iter().map(|t| [p(t[0]), p(t[1]), p(t[2])]));
    }
    let rays = tile_order(WIDTH, HEIGHT)
        .map(|(x, y)| trace::primary_ray(&frame, x, y, 0))
        .collect();
    View {
        name,
        flat: world.flat().clone(),
        frame,
        rays,
        world_triangles,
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
