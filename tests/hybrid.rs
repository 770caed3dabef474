//! The hybrid renderer (`raster::HybridRenderer`: rasterised first hits,
//! the kernel's hop loop beyond them) against the CPU reference tracer:
//! its image is the tracer's within the GPU parity tolerance
//! (`trace::diff::matches`) on every shipped level from its own camera,
//! curved portals, mirrors, shadows, light through portals and portal rims
//! included; and the comparator sees a wrong hybrid image.

mod common;

use std::sync::{Mutex, MutexGuard, OnceLock};

use accel::FlatScene;
use accel::layout::Frame;
use common::{camera, level_from_text, repo, settings};
use image::RgbaImage;
use trace::diff::{PARITY_FRACTION, PARITY_THRESHOLD, diff};

fn ctx() -> MutexGuard<'static, gpu::GpuContext> {
    static CTX: OnceLock<Mutex<gpu::GpuContext>> = OnceLock::new();
    CTX.get_or_init(|| {
        Mutex::new(gpu::GpuContext::new(None).unwrap_or_else(|e| {
            panic!("hybrid tests need an adapter (they fail rather than skip): {e}")
        }))
    })
    .lock()
    .unwrap_or_else(|p| p.into_inner())
}

/// One hybrid frame of `scene`, with the kernel built for what the scene
/// and frame need; asserts that the kernel did start from the raster.
fn hybrid(scene: &FlatScene, frame: &Frame) -> RgbaImage {
    hybrid_and_proxies(scene, frame).0
}

/// [`hybrid`] and how many dense meshes stood in as their boxes.
fn hybrid_and_proxies(scene: &FlatScene, frame: &Frame) -> (RgbaImage, usize) {
    let ctx = ctx();
    let options = gpu::KernelOptions::for_scene_and_frame(
        gpu::KernelOptions::for_scene(scene, frame.fog_per_hop),
        frame,
    );
    let mut r = raster::HybridRenderer::new(&ctx, scene, options, frame.width, frame.height)
        .unwrap_or_else(|e| panic!("{e}"));
    let out = r.render(frame).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        r.tracer().options().hybrid,
        "the kernel traced its first hits"
    );
    (out.image, r.proxied())
}

/// The share of pixels over the parity threshold, printed.
fn off(name: &str, a: &RgbaImage, b: &RgbaImage) -> f64 {
    let d = diff(a, b, PARITY_THRESHOLD);
    println!(
        "{name}: {} of {} pixels > {PARITY_THRESHOLD}/255 off ({:.4}%, max {})",
        d.differing,
        d.pixels,
        100.0 * d.differing_fraction(),
        d.max_delta
    );
    d.differing_fraction()
}

/// The kernel's own image of the frame (`rt`), for the figures.
fn traced(scene: &FlatScene, frame: &Frame) -> RgbaImage {
    let ctx = ctx();
    let options = gpu::KernelOptions::for_scene_and_frame(
        gpu::KernelOptions::for_scene(scene, frame.fog_per_hop),
        frame,
    );
    let mut r = gpu::Renderer::new(&ctx, scene, options, frame.width, frame.height)
        .unwrap_or_else(|e| panic!("{e}"));
    r.render(frame).unwrap_or_else(|e| panic!("{e}")).image
}

/// Asserts the hybrid's image matches the CPU reference; returns how many
/// meshes it drew as boxes.
fn assert_parity(name: &str, scene: &FlatScene, frame: &Frame) -> usize {
    let (image, proxied) = hybrid_and_proxies(scene, frame);
    let reference = trace::render(scene, frame).0;
    off(&format!("{name} (rt)"), &traced(scene, frame), &reference);
    let fraction = off(name, &image, &reference);
    assert!(
        trace::diff::matches(&image, &reference),
        "{name}: the hybrid image is {:.4}% off the tracer's (at most {:.4}%)",
        100.0 * fraction,
        100.0 * PARITY_FRACTION
    );
    proxied
}

/// Every `levels/*.txt` from its own camera at 160x90: scene0's sphere
/// portals, the bunny portal, the corridor's chain, the dark room's light
/// through portals, the gun's rims and the large level's rooms.
#[test]
fn every_shipped_level_matches_the_tracer() {
    let mut files: Vec<_> = std::fs::read_dir(repo().join("levels"))
        .expect("levels/")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "txt"))
        .collect();
    files.sort();
    assert!(files.len() >= 10, "the shipped levels: {files:?}");
    for path in files {
        let mut world = world::World::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let cam = world.camera();
        let frame = world
            .frame(&cam, &settings(160, 90))
            .unwrap_or_else(|e| panic!("{e}"));
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let proxied = assert_parity(&name, world.flat(), &frame);
        println!("{name}: {proxied} dense meshes drawn as their boxes");
        // The close-up's meshes have more triangles than pixels: their
        // pixels are traced behind their boxes, and still match.
        if name == "bunny-closeup.txt" {
            assert!(proxied > 0, "no proxy in the close-up");
        }
    }
}

/// A lit room with shadows, a mirror and a portal pair seen in it.
const LIT: &str = "% Light: 0.5 3 2 1 1 1\n% Ambient: 0.15\n\
cube 1 0 3 0 0 0 0.5 0.5 0.5 albedo=0.9,0.3,0.1\n\
sphere -1 0.5 4 0 0 0 0.7 0.7 0.7 albedo=0.1,0.6,0.9\n\
planeup 0 -1 5 0 0 0 4 1 5 albedo=0.7,0.7,0.7\n\
planeback 0 1 10 0 0 0 20 20 1 albedo=0.8,0.8,0.6\n";

fn frame_of(text: &str, eye: [f64; 3], target: [f64; 3]) -> (accel::SceneAccel, Frame) {
    let level = level_from_text(text);
    let accel = accel::SceneAccel::build(&level, accel::BuildQuality::default());
    let frame = world::frame(
        &level,
        &camera(eye, target, 70.0),
        &settings(160, 90),
        accel.origin(),
    );
    (accel, frame)
}

/// Full and half mirrors (the mirror's own shading and what it reflects),
/// with the shadows the reflected points cast.
#[test]
fn mirrors_and_shadows_match_the_tracer() {
    for r in ["1", "0.6"] {
        let text = format!("{LIT}planeforward 0 0 0 0 0 0 3 2 1 albedo=0.5,0.5,0.5 mirror={r}\n");
        let (accel, frame) = frame_of(&text, [0.3, 0.5, 6.0], [0.0, 0.0, 0.0]);
        assert_parity(&format!("mirror={r}"), &accel.flat, &frame);
    }
}

/// Facing mirrors run into the hop limit: the terminal colour past it.
#[test]
fn facing_mirrors_match_the_tracer_at_the_hop_limit() {
    let text = "% Light: 0.5 3 2 1 1 1\n\
        planeforward 0 0 0 0 0 0 5 5 1 albedo=0.5,0.5,0.5 mirror=1\n\
        planeback 0 0 4 0 0 0 5 5 1 albedo=0.5,0.5,0.5 mirror=0.8\n";
    let (accel, frame) = frame_of(text, [0.3, 0.2, 2.0], [0.1, 0.0, 0.0]);
    assert_parity("facing mirrors", &accel.flat, &frame);
}

/// Light through a portal pair lights the far room's floor (the dark room
/// with the lamp seen lighting through), and a frame without light hops
/// is no stand-in for it: the comparator rejects that hybrid image.
#[test]
fn light_through_portals_matches_and_a_wrong_image_is_rejected() {
    let path = repo().join("levels/dark-room.txt");
    let mut world = world::World::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let cam = world.camera();
    let frame = world
        .frame(&cam, &settings(160, 90))
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(frame.light_hops > 0 && frame.shadows != 0);
    let reference = trace::render(world.flat(), &frame).0;
    let image = hybrid(world.flat(), &frame);
    off("dark room", &image, &reference);
    assert!(trace::diff::matches(&image, &reference));
    let unlit = Frame {
        light_hops: 0,
        ..frame
    };
    let wrong = hybrid(world.flat(), &unlit);
    let fraction = off("dark room without light hops", &wrong, &reference);
    assert!(
        !trace::diff::matches(&wrong, &reference),
        "the comparator took a hybrid image without light through portals ({fraction})"
    );
}

/// The gun's portals have rims, opaque bands the tracer shades as
/// surfaces: the hybrid draws them, and the same view without them is
/// rejected.
#[test]
fn portal_rims_match_and_their_absence_is_rejected() {
    let path = repo().join("levels/gun-portals.txt");
    let render = |rims: bool| {
        let mut world = world::World::load(&path).unwrap_or_else(|e| panic!("{e}"));
        if !rims {
            for i in 0..world.level().instances.len() {
                world.clear_rim(i);
            }
        }
        let cam = world.camera();
        let frame = world
            .frame(&cam, &settings(160, 90))
            .unwrap_or_else(|e| panic!("{e}"));
        (
            hybrid(world.flat(), &frame),
            trace::render(world.flat(), &frame).0,
        )
    };
    let (with, reference) = render(true);
    off("gun portals", &with, &reference);
    assert!(trace::diff::matches(&with, &reference));
    let (without, _) = render(false);
    let fraction = off("gun portals without rims", &without, &reference);
    assert!(
        !trace::diff::matches(&without, &reference),
        "the comparator took a hybrid image without rims ({fraction})"
    );
}

/// Fog per hop and a tinted portal (the hop's own shading), with shadows
/// seen through the pair.
#[test]
fn fog_and_tint_through_a_portal_match_the_tracer() {
    let text = format!(
        "% Fog: 0.2 0.25 0.4 0.1\n% Link: a b doorway\n{LIT}\
         planeforward 0 0 3 0 0 0 1 1 1 portal=true name=a tint=0.3\n\
         planeforward 5 0 -2 0 20 0 1 1 1 portal=true name=b\n"
    );
    let (accel, frame) = frame_of(&text, [0.3, 0.2, 0.0], [0.0, 0.0, 3.0]);
    assert!(frame.fog_per_hop > 0.0);
    assert_parity("fog and tint", &accel.flat, &frame);
}

/// Diffuse bounces start from the rasterised hit as from the traced one.
#[test]
fn bounces_match_the_tracer() {
    let text = format!(
        "% Bounces: 3\n{LIT}planeforward 0 0 0 0 0 0 3 2 1 albedo=0.5,0.5,0.5 mirror=0.5\n"
    );
    let (accel, frame) = frame_of(&text, [0.3, 0.5, 6.0], [0.0, 0.0, 0.0]);
    assert!(frame.bounces > 0);
    assert_parity("bounces", &accel.flat, &frame);
}

/// One sample per pixel: the raster has one first hit per pixel centre.
#[test]
fn more_samples_are_refused() {
    let (accel, frame) = frame_of(LIT, [0.3, 0.5, 6.0], [0.0, 0.0, 0.0]);
    let ctx = ctx();
    let options = gpu::KernelOptions::for_scene(&accel.flat, 0.0);
    let mut r = raster::HybridRenderer::new(&ctx, &accel.flat, options, 160, 90)
        .unwrap_or_else(|e| panic!("{e}"));
    let four = Frame {
        samples_per_pixel: 4,
        ..frame
    };
    let e = r.render(&four).expect_err("four samples");
    assert!(e.to_string().contains("--samples 1"), "{e}");
}

/// A lost device is an error, never an image: the raster pass and the
/// kernel's frame share the device, and the kernel's checks see the loss.
#[test]
fn a_lost_device_is_an_error_not_an_image() {
    // A context of its own: the loss is real (`Device::destroy`).
    let ctx = gpu::GpuContext::new(None).unwrap_or_else(|e| panic!("{e}"));
    let (accel, frame) = frame_of(LIT, [0.3, 0.5, 6.0], [0.0, 0.0, 0.0]);
    let options = gpu::KernelOptions::for_scene_and_frame(
        gpu::KernelOptions::for_scene(&accel.flat, 0.0),
        &frame,
    );
    let mut r = raster::HybridRenderer::new(&ctx, &accel.flat, options, 160, 90)
        .unwrap_or_else(|e| panic!("{e}"));
    r.render(&frame).unwrap_or_else(|e| panic!("{e}"));
    ctx.device.destroy();
    match r.render(&frame) {
        Err(e) => println!("lost: {e}"),
        Ok(out) => panic!(
            "a lost device returned an image ({} passes)",
            out.passes.len()
        ),
    }
}

/// A hybrid frame's GPU time covers its raster pass and the kernel's
/// passes, timed by timestamps as `rt`'s are, with the poison clear apart.
#[test]
fn the_raster_pass_is_in_the_frames_gpu_time() {
    let (accel, frame) = frame_of(LIT, [0.3, 0.5, 6.0], [0.0, 0.0, 0.0]);
    let ctx = ctx();
    let options = gpu::KernelOptions::for_scene_and_frame(
        gpu::KernelOptions::for_scene(&accel.flat, 0.0),
        &frame,
    );
    let mut r = raster::HybridRenderer::new(&ctx, &accel.flat, options, 160, 90)
        .unwrap_or_else(|e| panic!("{e}"));
    let out = r.render(&frame).unwrap_or_else(|e| panic!("{e}"));
    if !ctx.has_timestamps() {
        assert!(out.gpu_ms.is_none() && r.visibility_gpu_ms().is_none());
        return;
    }
    let raster = r
        .visibility_gpu_ms()
        .expect("timestamps, yet no raster time");
    let kernel: f64 = out.passes.iter().filter_map(|p| p.gpu_ms).sum();
    let total = out.gpu_ms.expect("timestamps, yet no frame time");
    assert!(raster > 0.0, "raster pass {raster} ms");
    assert!(
        (total - (raster + kernel)).abs() < 1e-9,
        "frame {total} ms against raster {raster} + kernel {kernel}"
    );
    assert!(out.poison_gpu_ms.is_some(), "the clear is timed on its own");
}
