//! What the browser tests share: the shipped levels compiled in, read
//! through `web::files` as dropped files are, and frames built as `raygate
//! render` builds them.
#![allow(dead_code)]

use accel::layout::Frame;
use gpu::{GpuContext, KernelOptions, Renderer};
use scene::Level;
use trace::RenderSettings;
use web::files::Files;
use world::{Camera, World};

macro_rules! files {
    ($($file:literal),* $(,)?) => {{
        let mut files = Files::new();
        $(files.insert($file, &include_bytes!(concat!("../../../../levels/", $file))[..]);)*
        files
    }};
}

/// The levels the tests render and every model they name.
pub fn files() -> Files {
    files!(
        "scene0.txt",
        "scene0-colour.txt",
        "corridor.txt",
        "dark-room.txt",
        "models/cube.obj",
        "models/planeback.obj",
        "models/planeforward.obj",
        "models/planeleft.obj",
        "models/planeright.obj",
        "models/planeup.obj",
        "models/plannedown.obj",
        "models/portalsphere.obj",
        "models/pyramid5faces.obj",
        "models/sphere.obj",
    )
}

/// `name` (a file of `levels/`), parsed from the compiled-in files.
pub fn level(name: &str) -> Level {
    files().level(name).unwrap_or_else(|e| panic!("{e}"))
}

/// The browser's WebGPU device.
pub async fn context() -> GpuContext {
    GpuContext::request(None)
        .await
        .unwrap_or_else(|e| panic!("the browser gave no WebGPU adapter: {e}"))
}

/// `level` framed as `raygate render` frames it: the level's start camera,
/// the default settings but for the size and samples, the frame
/// re-origined at the eye.
pub fn start_frame(level: Level, width: u32, height: u32, samples: u32) -> (World, Frame) {
    let camera = Camera::from_spec(&level.start_camera());
    let settings = RenderSettings {
        width,
        height,
        samples_per_pixel: samples,
        ..RenderSettings::default()
    };
    let mut world = World::new(level);
    let frame = world
        .frame(&camera, &settings)
        .unwrap_or_else(|e| panic!("{e}"));
    (world, frame)
}

/// A renderer of `world`'s scene with the pipeline `raygate render` picks
/// for `frame`.
pub fn renderer(ctx: &GpuContext, world: &World, frame: &Frame) -> Renderer {
    let options = KernelOptions::for_scene_and_frame(
        KernelOptions::for_scene(world.flat(), frame.fog_per_hop),
        frame,
    );
    Renderer::new(ctx, world.flat(), options, frame.width, frame.height)
        .unwrap_or_else(|e| panic!("{e}"))
}
