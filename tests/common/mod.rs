//! Scenes and checks shared by the CPU and GPU test suites: every portal
//! semantics check runs against a `Backend`, so both tracers face the same
//! assertions.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use accel::layout::Frame;
use accel::{BuildQuality, FlatScene, SceneAccel};
use glam::{DVec3, Vec3};
use image::RgbaImage;
use scene::Level;
use trace::RenderSettings;
use world::Camera;

/// scene0-colour's start view (what `raygate render` shows by default) at
/// `width`×`height` with `samples` per pixel, and the scene it frames.
pub fn start_view(width: u32, height: u32, samples: u32) -> (SceneAccel, Frame) {
    let mut world = world::World::new(level("scene0-colour.txt"));
    let s = RenderSettings {
        samples_per_pixel: samples,
        ..settings(width, height)
    };
    let frame = world
        .frame(&world.camera(), &s)
        .unwrap_or_else(|e| panic!("{e}"));
    (world.accel().clone(), frame)
}

/// Renders a frame of a flattened scene: the CPU reference or the GPU.
pub type Backend<'a> = &'a mut dyn FnMut(&FlatScene, &Frame) -> RgbaImage;

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn level(name: &str) -> Level {
    let path = repo().join("levels").join(name);
    Level::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// Parses level text whose models come from `levels/models`.
pub fn level_from_text(text: &str) -> Level {
    Level::parse(text, "test-level", &repo().join("levels/models"))
        .unwrap_or_else(|e| panic!("{e}"))
}

pub fn cpu(scene: &FlatScene, frame: &Frame) -> RgbaImage {
    trace::render(scene, frame).0
}

/// The CPU reference with the seed's lighting (no shadows, light hops or
/// bounces): what the raster renderers draw.
#[allow(dead_code)]
pub fn cpu_seed_lighting(scene: &FlatScene, frame: &Frame) -> RgbaImage {
    trace::render(scene, &trace::light::seed_lighting(frame)).0
}

/// A camera given in level (Unity) coordinates.
pub fn camera(eye: [f64; 3], target: [f64; 3], fov: f64) -> Camera {
    Camera::look_at(scene::unity::point(eye), scene::unity::point(target), fov)
}

pub fn settings(width: u32, height: u32) -> RenderSettings {
    RenderSettings {
        width,
        height,
        ..RenderSettings::default()
    }
}

pub fn render(
    backend: Backend,
    level: &Level,
    accel: &SceneAccel,
    cam: &Camera,
    s: &RenderSettings,
) -> RgbaImage {
    backend(&accel.flat, &world::frame(level, cam, s, accel.origin()))
}

pub fn rgba(c: Vec3) -> [u8; 4] {
    trace::render::to_rgba8(c)
}

/// A colour no lit surface of the test scenes has.
pub const SENTINEL: Vec3 = Vec3::new(1.0, 0.0, 1.0);

pub fn count_colour(img: &RgbaImage, c: [u8; 4]) -> usize {
    img.pixels().filter(|p| p.0 == c).count()
}

/// Orange as the pyramid is lit in scene0-colour: red well above blue.
pub fn is_orange(p: &image::Rgba<u8>) -> bool {
    p[0] > 120 && p[0] as i32 - p[2] as i32 > 80 && p[1] > 30
}

// ---------------------------------------------------------------------------
// Scenarios

/// Interior camera positions of scene0 (level coordinates), clear of the
/// objects and the divider.
pub fn scene0_interior_eyes() -> Vec<[f64; 3]> {
    let objects: [([f64; 3], f64); 5] = [
        ([-7.63, 0.0, 0.5], 1.0),
        ([1.05, -0.25, 0.0], 1.1),
        ([-4.14, -0.65, 5.58], 1.3),
        ([-7.27, 0.0, 8.49], 1.3),
        ([0.0, 0.0, 8.49], 1.3),
    ];
    let mut eyes = Vec::new();
    for x in [-9.5, -7.0, -5.0, -2.0, 0.5, 2.5] {
        for y in [-1.7, 0.0, 1.7] {
            for z in [-1.7, 1.0, 3.0, 5.5, 7.0, 9.7] {
                let p = [x, y, z];
                let inside_divider = (-4.2..=-2.8).contains(&x) && z < 4.2;
                let near_object = objects.iter().any(|(c, r)| {
                    let d: f64 = (0..3).map(|i| (p[i] - c[i]).powi(2)).sum();
                    d.sqrt() < *r
                });
                if !inside_divider && !near_object {
                    eyes.push(p);
                }
            }
        }
    }
    eyes
}

/// Renders a cube map (six 90° views) from every interior eye of scene0
/// with the fog colour set to [`SENTINEL`] and returns how many pixels
/// escaped the closed room (the seed's Figure 19 leak), and how many
/// pixels were traced.
pub fn closed_room_leaks(backend: Backend, size: u32, edge_tolerance: f32) -> (usize, usize) {
    let mut level = level("scene0.txt");
    level.fog.colour = SENTINEL;
    level.terminal = Vec3::new(0.0, 1.0, 0.0);
    let accel = SceneAccel::build(&level, BuildQuality::default());
    let s = RenderSettings {
        edge_tolerance,
        ..settings(size, size)
    };
    let dirs = [
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    let (mut leaks, mut total) = (0, 0);
    for eye in scene0_interior_eyes() {
        for d in dirs {
            let target = [eye[0] + d[0], eye[1] + d[1], eye[2] + d[2]];
            let img = render(backend, &level, &accel, &camera(eye, target, 90.0), &s);
            leaks += count_colour(&img, rgba(SENTINEL));
            total += (size * size) as usize;
        }
    }
    (leaks, total)
}

/// From the right half of scene0, where the divider hides the pyramid,
/// the right-hand portal sphere shows orange with the doorway mapping and
/// none with the window mapping. Returns (doorway, window) orange counts.
pub fn doorway_vs_window(backend: Backend) -> (usize, usize) {
    let level = level("scene0-colour.txt");
    let mut accel = SceneAccel::build(&level, BuildQuality::default());
    let cam = camera([0.0, 0.25, 2.5], [0.0, 0.0, 8.49], 40.0);
    let s = settings(160, 120);
    let doorway = render(backend, &level, &accel, &cam, &s);
    let pairs = level
        .links
        .iter()
        .map(|l| (l.a, l.b, glam::DMat3::IDENTITY))
        .collect();
    accel.relink(pairs);
    let window = render(backend, &level, &accel, &cam, &s);
    let orange = |img: &RgbaImage| img.pixels().filter(|p| is_orange(p)).count();
    (orange(&doorway), orange(&window))
}

/// Renders the portal view with and without a bright green box just behind
/// the exit portal (where a render-texture portal's camera would see it)
/// and returns how many pixels differ.
pub fn banana_juice(backend: Backend) -> (usize, usize) {
    let base = std::fs::read_to_string(repo().join("levels/scene0-colour.txt")).unwrap();
    let with_box = base.replace("% ModelCount: 16", "% ModelCount: 17")
        + "\ncube -7.27 0 9.75 0 0 0 0.2 0.2 0.2 albedo=0,1,0\n";
    let cam = camera([0.0, 0.25, 2.5], [0.0, 0.0, 8.49], 30.0);
    let s = settings(160, 120);
    let a = level_from_text(&base);
    let b = level_from_text(&with_box);
    let img_a = render(
        backend,
        &a,
        &SceneAccel::build(&a, BuildQuality::default()),
        &cam,
        &s,
    );
    let img_b = render(
        backend,
        &b,
        &SceneAccel::build(&b, BuildQuality::default()),
        &cam,
        &s,
    );
    let differing = img_a
        .pixels()
        .zip(img_b.pixels())
        .filter(|(p, q)| p != q)
        .count();
    let green = img_b
        .pixels()
        .filter(|p| p[1] > 150 && p[0] < 80 && p[2] < 80)
        .count();
    (differing, green)
}

/// Looks straight down the corridor of two facing portals with a distinct
/// terminal colour. Returns the image, the terminal colour and the hop limit.
pub fn corridor(backend: Backend, max_hops: u32) -> (RgbaImage, [u8; 4]) {
    let mut level = level("corridor.txt");
    level.terminal = SENTINEL;
    let accel = SceneAccel::build(&level, BuildQuality::default());
    let cam = camera([0.0, 0.0, 5.0], [0.0, 0.0, 10.0], 60.0);
    let s = RenderSettings {
        max_hops,
        ..settings(121, 81)
    };
    (render(backend, &level, &accel, &cam, &s), rgba(SENTINEL))
}

/// A flat portal pair in an open scene: entering `a` continues from `b`.
/// Returns the through-portal view, the direct view from the camera moved
/// by M with the pair removed, and the mask of pixels that entered a portal.
pub fn through_portal_equivalence(backend: Backend) -> (RgbaImage, RgbaImage, Vec<bool>) {
    // b is rotated and moved; objects stand in front of b only.
    let objects = "\
cube 6 0 -4 0 30 0 0.5 0.5 0.5 albedo=0.9,0.3,0.1
sphere 4 0.5 -5 0 0 0 0.7 0.7 0.7 albedo=0.1,0.6,0.9
pyramid5faces 7 -0.5 -6 0 0 0 0.6 0.6 0.6 albedo=0.3,0.9,0.3
planeup 5 -1.5 -5 0 0 0 4 1 4 albedo=0.7,0.7,0.7
";
    // Shadows on, light through portals off: the portal level's light
    // would also reach the objects through the pair, which the direct
    // level has no way to show.
    let lights = "% Light: 3 3 -2 1 1 1\n% Ambient: 0.15\n% LightHops: 0\n";
    let with_portals = format!(
        "{lights}% Link: a b doorway\n{objects}\
planeforward 0 0 3 0 0 0 1 1 1 portal=true name=a\n\
planeforward 5 0 -2 0 20 0 1 1 1 portal=true name=b\n"
    );
    let portal_level = level_from_text(&with_portals);
    let direct_level = level_from_text(&format!("{lights}{objects}"));
    let accel = SceneAccel::build(&portal_level, BuildQuality::default());
    let direct_accel = SceneAccel::build(&direct_level, BuildQuality::default());

    let cam = camera([0.3, 0.2, 0.0], [0.0, 0.0, 3.0], 50.0);
    let s = settings(160, 120);
    let through = render(backend, &portal_level, &accel, &cam, &s);

    // M for entering a: X_b · R · X_a⁻¹, from the level's own transforms.
    let link = &portal_level.links[0];
    let (a, b) = (link.a, link.b);
    let m = portal_level.instances[b].world_from_object
        * glam::DAffine3::from_mat3(link.rotation)
        * portal_level.instances[a].world_from_object.inverse();
    let moved = cam.transformed(&m);
    let direct = render(backend, &direct_level, &direct_accel, &moved, &s);

    // Which pixels entered the portal, from the CPU ray-query API.
    let frame = world::frame(&portal_level, &cam, &s, DVec3::ZERO);
    let mut mask = Vec::new();
    for y in 0..s.height {
        for x in 0..s.width {
            let (_, stats) = trace::trace_path(
                &accel.flat,
                &frame,
                trace::primary_ray(&frame, x, y, 0),
                |_| {},
            );
            mask.push(stats.hops > 0);
        }
    }
    (through, direct, mask)
}

pub fn load_png(path: &Path) -> RgbaImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgba8()
}

// ---------------------------------------------------------------------------
// The GPU as a Backend

/// Renders on the GPU kernel, keeping one renderer while the scene stays
/// the same (so a test's many frames compile the pipeline once). Every
/// frame starts from a poisoned texture; [`GpuBackend::unwritten`] counts
/// pixels the kernel never wrote.
pub struct GpuBackend {
    pub ctx: gpu::GpuContext,
    current: Option<(u64, gpu::Renderer)>,
    pub unwritten: usize,
    pub frames: usize,
}

fn scene_hash(scene: &FlatScene) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    bytemuck::cast_slice::<_, u8>(&scene.tlas_nodes).hash(&mut h);
    bytemuck::cast_slice::<_, u8>(&scene.blas_nodes).hash(&mut h);
    bytemuck::cast_slice::<_, u8>(&scene.triangles).hash(&mut h);
    bytemuck::cast_slice::<_, u8>(&scene.instances).hash(&mut h);
    bytemuck::cast_slice::<_, u8>(&scene.links).hash(&mut h);
    h.finish()
}

impl GpuBackend {
    /// Fails (never skips) when there is no adapter: CI has lavapipe.
    pub fn new() -> GpuBackend {
        let ctx = gpu::GpuContext::new(None).unwrap_or_else(|e| {
            panic!("GPU tests need an adapter (they fail rather than skip): {e}")
        });
        eprintln!("adapter: {}", ctx.adapter_description());
        GpuBackend {
            ctx,
            current: None,
            unwritten: 0,
            frames: 0,
        }
    }

    pub fn render(&mut self, scene: &FlatScene, frame: &Frame) -> RgbaImage {
        let hash = scene_hash(scene);
        if self.current.as_ref().is_none_or(|(h, _)| *h != hash) {
            let r = gpu::Renderer::new(
                &self.ctx,
                scene,
                gpu::KernelOptions::ALL,
                frame.width,
                frame.height,
            )
            .unwrap_or_else(|e| panic!("{e}"));
            self.current = Some((hash, r));
        }
        let renderer = &mut self.current.as_mut().unwrap().1;
        if renderer.size() != (frame.width, frame.height) {
            renderer.resize(frame.width, frame.height).unwrap();
        }
        renderer.poison = true;
        let out = renderer.render(frame).unwrap_or_else(|e| panic!("{e}"));
        self.unwritten += out
            .image
            .pixels()
            .filter(|p| p.0 == gpu::renderer::POISON_RGBA)
            .count();
        self.frames += 1;
        out.image
    }
}
