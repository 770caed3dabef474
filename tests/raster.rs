//! The raster renderers (crates/raster) against the CPU reference tracer:
//! the same scene drawn with render pipelines must give the traced image
//! within a stated tolerance, and the comparator must see a wrong one.

mod common;

use accel::layout::Frame;
use accel::{BuildQuality, FlatScene, SceneAccel};
use common::{camera, level, level_from_text, settings};
use image::RgbaImage;
use raster::{Method, RasterOptions, RasterRenderer};
use trace::diff::{PARITY_THRESHOLD, diff};

/// The raster renderers' stated tolerance against the tracer.
const RASTER_FRACTION: f64 = raster::PARITY_FRACTION;

struct Raster {
    ctx: gpu::GpuContext,
    on: raster::RasterDevice,
}

impl Raster {
    fn new() -> Raster {
        let ctx = gpu::GpuContext::new(None).unwrap_or_else(|e| {
            panic!("raster tests need an adapter (they fail rather than skip): {e}")
        });
        let on = raster::open_device(&ctx).unwrap_or_else(|e| panic!("{e}"));
        Raster { ctx, on }
    }

    fn render(&self, scene: &FlatScene, frame: &Frame, options: RasterOptions) -> RgbaImage {
        let mut r = RasterRenderer::new(self.on.clone(), self.ctx.adapter_description(), scene)
            .unwrap_or_else(|e| panic!("{e}"));
        r.render(scene, frame, options)
            .unwrap_or_else(|e| panic!("{e}"))
            .image
    }
}

fn frame_of(
    level: &scene::Level,
    cam: &world::Camera,
    w: u32,
    h: u32,
    hops: u32,
) -> (SceneAccel, Frame) {
    let accel = SceneAccel::build(level, BuildQuality::default());
    let s = trace::RenderSettings {
        max_hops: hops,
        ..settings(w, h)
    };
    let frame = world::frame(level, cam, &s, accel.origin());
    (accel, frame)
}

fn report(name: &str, a: &RgbaImage, b: &RgbaImage) -> f64 {
    let d = diff(a, b, PARITY_THRESHOLD);
    eprintln!(
        "{name}: {:.4}% of pixels > {PARITY_THRESHOLD}/255 off (max {})",
        100.0 * d.differing_fraction(),
        d.max_delta
    );
    d.differing_fraction()
}

/// An open scene with a flat portal pair (b rotated and moved, objects in
/// front of b only), fog per hop and a tinted portal: tests/common's
/// through-portal scene with the hop's shading switched on, and a wall
/// behind a (which a stencil portal must clear before drawing its view,
/// where the view through b sees only fog).
const OBJECTS: &str = "\
cube 6 0 -4 0 30 0 0.5 0.5 0.5 albedo=0.9,0.3,0.1
sphere 4 0.5 -5 0 0 0 0.7 0.7 0.7 albedo=0.1,0.6,0.9
pyramid5faces 7 -0.5 -6 0 0 0 0.6 0.6 0.6 albedo=0.3,0.9,0.3
planeup 5 -1.5 -5 0 0 0 4 1 4 albedo=0.7,0.7,0.7
planeup 0 -1.5 3 0 0 0 3 1 3 albedo=0.5,0.5,0.4
planeforward 0 0 7 0 0 0 4 4 1 albedo=0.6,0.5,0.3
";
const LIGHTS: &str =
    "% Light: 3 3 -2 1 1 1\n% Light: 0 2 1 0.4 0.3 0.3\n% Ambient: 0.15\n% Fog: 0.2 0.25 0.4 0.1\n";
const PORTALS: &str = "% Link: a b doorway\n";
const PORTAL_QUADS: &str = "\
planeforward 0 0 3 0 0 0 1 1 1 portal=true name=a tint=0.3
planeforward 5 0 -2 0 20 0 1 1 1 portal=true name=b
";
/// A magenta box between b and the camera that looks out of b (placed by
/// mapping a point between the camera and a through the link): what a
/// render-texture portal's camera sees unless its near plane is b's plane.
fn behind_exit() -> String {
    let lvl = quad_level("");
    let link = &lvl.links[0];
    let m = lvl.instances[link.b].world_from_object
        * glam::DAffine3::from_mat3(link.rotation)
        * lvl.instances[link.a].world_from_object.inverse();
    let p = scene::unity::to_level(m.transform_point3(scene::unity::point([0.2, 0.1, 1.6])));
    format!(
        "cube {} {} {} 0 20 0 0.15 0.15 0.15 albedo=1,0,1\n",
        p.x, p.y, p.z
    )
}

fn quad_level(extra: &str) -> scene::Level {
    level_from_text(&format!("{LIGHTS}{PORTALS}{OBJECTS}{PORTAL_QUADS}{extra}"))
}

fn quad_camera() -> world::Camera {
    camera([0.3, 0.2, 0.0], [0.0, 0.0, 3.0], 50.0)
}

/// Pixels of the magenta box (no other surface has red and blue both well
/// above green).
fn magenta(img: &RgbaImage) -> usize {
    img.pixels()
        .filter(|p| p[0] as i32 > p[1] as i32 + 25 && p[2] as i32 > p[1] as i32 + 25)
        .count()
}

#[test]
fn portal_free_scene_matches_the_tracer_and_a_moved_light_does_not() {
    let r = Raster::new();
    let text = format!("{LIGHTS}{OBJECTS}");
    let lvl = level_from_text(&text);
    let cam = camera([2.0, 1.0, 2.0], [5.0, -0.5, -5.0], 60.0);
    let (accel, frame) = frame_of(&lvl, &cam, 160, 120, 4);
    let cpu = common::cpu_seed_lighting(&accel.flat, &frame);
    // The same in all three renderers: the kernel is held to the project's
    // parity rule, the raster methods to theirs.
    let kernel =
        common::GpuBackend::new().render(&accel.flat, &trace::light::seed_lighting(&frame));
    assert!(
        trace::diff::matches(&kernel, &cpu),
        "the kernel must match the CPU"
    );
    for method in [Method::Texture, Method::Stencil] {
        let img = r.render(&accel.flat, &frame, RasterOptions::new(method));
        let f = report(&format!("portal-free {method:?}"), &img, &cpu);
        assert!(f <= RASTER_FRACTION, "{method:?}: {f}");
        let f = report(&format!("portal-free {method:?} vs kernel"), &img, &kernel);
        assert!(f <= RASTER_FRACTION, "{method:?} vs kernel: {f}");
    }
    // The comparator sees a wrong image: the first light moved by 1.5.
    let moved = level_from_text(&text.replace("% Light: 3 3 -2", "% Light: 3 3 -0.5"));
    let (moved_accel, moved_frame) = frame_of(&moved, &cam, 160, 120, 4);
    let wrong = r.render(
        &moved_accel.flat,
        &moved_frame,
        RasterOptions::new(Method::Texture),
    );
    let f = report("portal-free, light moved", &wrong, &cpu);
    assert!(
        f > 10.0 * RASTER_FRACTION,
        "a moved light went unnoticed: {f}"
    );
}

#[test]
fn flat_portals_with_fog_and_tint_match_the_tracer_and_each_other() {
    let r = Raster::new();
    let lvl = quad_level("");
    let (accel, frame) = frame_of(&lvl, &quad_camera(), 160, 120, 4);
    let cpu = common::cpu_seed_lighting(&accel.flat, &frame);
    let texture = r.render(&accel.flat, &frame, RasterOptions::new(Method::Texture));
    let stencil = r.render(&accel.flat, &frame, RasterOptions::new(Method::Stencil));
    let portal_pixels = cpu
        .pixels()
        .zip(
            r.render(
                &quad_scene_without_portal_hits().0.flat,
                &frame,
                RasterOptions::new(Method::Texture),
            )
            .pixels(),
        )
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        portal_pixels > 1000,
        "the portal must fill part of the view: {portal_pixels}"
    );
    for (name, img) in [("texture", &texture), ("stencil", &stencil)] {
        let f = report(&format!("flat portals {name}"), img, &cpu);
        assert!(f <= RASTER_FRACTION, "{name}: {f}");
    }
    let f = report("flat portals texture vs stencil", &texture, &stencil);
    assert!(f <= RASTER_FRACTION, "texture vs stencil: {f}");
}

/// The quad level with the portals turned into plain surfaces.
fn quad_scene_without_portal_hits() -> (SceneAccel, scene::Level) {
    let text = format!(
        "{LIGHTS}{OBJECTS}{}",
        PORTAL_QUADS
            .replace("portal=true", "portal=false")
            .replace(" tint=0.3", "")
    );
    let lvl = level_from_text(&text);
    (SceneAccel::build(&lvl, BuildQuality::default()), lvl)
}

#[test]
fn oblique_near_plane_hides_what_stands_behind_the_exit_portal() {
    let r = Raster::new();
    let lvl = quad_level(&behind_exit());
    let (accel, frame) = frame_of(&lvl, &quad_camera(), 160, 120, 4);
    let cpu = common::cpu_seed_lighting(&accel.flat, &frame);
    assert_eq!(
        magenta(&cpu),
        0,
        "the tracer never sees behind the exit portal"
    );
    for method in [Method::Texture, Method::Stencil] {
        let clipped = r.render(&accel.flat, &frame, RasterOptions::new(method));
        assert_eq!(
            magenta(&clipped),
            0,
            "{method:?}: the oblique plane let the box through"
        );
        let f = report(
            &format!("box behind exit, clipped, {method:?}"),
            &clipped,
            &cpu,
        );
        assert!(f <= RASTER_FRACTION, "{method:?}: {f}");
        let unclipped = r.render(
            &accel.flat,
            &frame,
            RasterOptions {
                oblique: false,
                ..RasterOptions::new(method)
            },
        );
        let juice = magenta(&unclipped);
        eprintln!("{method:?} without the oblique plane: {juice} magenta pixels");
        assert!(
            juice > 100,
            "{method:?}: without the oblique plane the box shows: {juice}"
        );
    }
}

#[test]
fn corridor_recursion_matches_the_tracer_at_each_depth() {
    let r = Raster::new();
    let mut lvl = level("corridor.txt");
    lvl.terminal = common::SENTINEL;
    let cam = camera([0.0, 0.0, 5.0], [0.0, 0.0, 10.0], 60.0);
    for hops in [0, 1, 3, 6] {
        let (accel, frame) = frame_of(&lvl, &cam, 121, 81, hops);
        let cpu = common::cpu_seed_lighting(&accel.flat, &frame);
        let terminal = common::count_colour(&cpu, common::rgba(common::SENTINEL));
        assert!(terminal > 0, "the hop limit shows at {hops} hops");
        for method in [Method::Texture, Method::Stencil] {
            let img = r.render(&accel.flat, &frame, RasterOptions::new(method));
            let f = report(&format!("corridor {hops} hops {method:?}"), &img, &cpu);
            assert!(f <= RASTER_FRACTION, "{method:?} at {hops} hops: {f}");
        }
    }
}

/// The window's hook: `draw` without a readback, then `update` after an
/// edit. An instance moved in the scene shows only once the renderer has
/// taken the update, and then matches the tracer's image of the edited
/// scene.
#[test]
fn update_takes_a_moved_instance() {
    let r = Raster::new();
    let lvl = quad_level("");
    let (mut accel, frame) = frame_of(&lvl, &quad_camera(), 120, 90, 4);
    let mut renderer =
        RasterRenderer::new(r.on.clone(), r.ctx.adapter_description(), &accel.flat).unwrap();
    let options = RasterOptions::new(Method::Stencil);
    let stats = renderer.draw(&accel.flat, &frame, options).unwrap();
    assert_eq!(stats.views, 2, "the camera and the view through a");
    assert!(renderer.output_view().is_some());
    let before = renderer.render(&accel.flat, &frame, options).unwrap().image;
    // The orange cube (instance 0, seen through the portal) moves aside.
    let moved = glam::DAffine3::from_translation(glam::DVec3::new(0.0, 0.0, 1.5))
        * accel.world_from_object(0);
    accel.move_instance(0, moved);
    let cpu = common::cpu_seed_lighting(&accel.flat, &frame);
    assert!(
        report("stale", &before, &cpu) > RASTER_FRACTION,
        "the move shows in the traced view"
    );
    renderer.update(&accel.flat).unwrap();
    let after = renderer.render(&accel.flat, &frame, options).unwrap().image;
    let f = report("updated", &after, &cpu);
    assert!(f <= RASTER_FRACTION, "after update: {f}");
}

/// MSAA: four samples per pixel bring the raster image closer to the
/// tracer's four-sample image than one sample does (the sample positions
/// differ, so it is not equal: the hardware's pattern against the tracer's
/// Hammersley set, yet within the raster tolerance). Closeness is the share
/// of pixels more than 16/255 off, by the parity comparator: silhouette
/// pixels are what samples change.
#[test]
fn four_samples_per_pixel_approach_the_tracers_four() {
    let r = Raster::new();
    let lvl = quad_level("");
    let cam = quad_camera();
    let accel = SceneAccel::build(&lvl, BuildQuality::default());
    let s = trace::RenderSettings {
        samples_per_pixel: 4,
        ..settings(160, 120)
    };
    let frame = world::frame(&lvl, &cam, &s, accel.origin());
    let cpu4 = common::cpu_seed_lighting(&accel.flat, &frame);
    for method in [Method::Texture, Method::Stencil] {
        let one = r.render(&accel.flat, &frame, RasterOptions::new(method));
        let four = r.render(
            &accel.flat,
            &frame,
            RasterOptions {
                samples: 4,
                ..RasterOptions::new(method)
            },
        );
        for threshold in [2, 16, 48] {
            let d1 = diff(&one, &cpu4, threshold).differing_fraction();
            let d4 = diff(&four, &cpu4, threshold).differing_fraction();
            eprintln!(
                "{method:?} > {threshold}/255 off: 1 sample {:.3}%, 4 samples {:.3}%",
                100.0 * d1,
                100.0 * d4
            );
        }
        let d1 = diff(&one, &cpu4, 16).differing_fraction();
        let d4 = diff(&four, &cpu4, 16).differing_fraction();
        assert!(
            d4 < 0.5 * d1,
            "{method:?}: MSAA {d4} against one sample {d1}"
        );
    }
}

/// What the raster renderers cannot draw is an error that says so, never a
/// wrong image: a stencil deeper than 8 bits count, a sample count MSAA
/// does not offer.
#[test]
fn limits_are_errors() {
    let r = Raster::new();
    let lvl = level("corridor.txt");
    let cam = camera([0.0, 0.0, 5.0], [0.0, 0.0, 10.0], 60.0);
    let (accel, frame) = frame_of(&lvl, &cam, 32, 24, raster::MAX_STENCIL_HOPS + 1);
    let mut renderer =
        RasterRenderer::new(r.on.clone(), r.ctx.adapter_description(), &accel.flat).unwrap();
    let err = renderer
        .render(&accel.flat, &frame, RasterOptions::new(Method::Stencil))
        .unwrap_err();
    assert!(matches!(err, raster::RasterError::TooDeep { .. }), "{err}");
    assert!(err.to_string().contains("--max-hops 255"), "{err}");
    let three = RasterOptions {
        samples: 3,
        ..RasterOptions::new(Method::Texture)
    };
    let err = renderer.render(&accel.flat, &frame, three).unwrap_err();
    assert!(
        matches!(err, raster::RasterError::Samples { asked: 3 }),
        "{err}"
    );
    // The render-texture method has no stencil to overflow.
    let ok = renderer
        .render(&accel.flat, &frame, RasterOptions::new(Method::Texture))
        .unwrap();
    assert_eq!(ok.views, raster::MAX_STENCIL_HOPS as usize + 2);
}

/// The gun's portals' rims in both raster methods: drawn as the tracer
/// draws them (an opaque band of the rim's colour), within the raster
/// tolerance of the CPU reference with the seed's lighting; without the
/// rims the same view is over it, so the comparison sees them.
#[test]
fn portal_rims_match_the_tracer_in_both_methods() {
    let r = Raster::new();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("levels/gun-portals.txt");
    let render_all = |rims: bool| {
        let mut world = world::World::load(&path).expect("the level");
        if !rims {
            for i in 0..world.level().instances.len() {
                world.clear_rim(i);
            }
        }
        let cam = world.camera();
        let frame = world.frame(&cam, &settings(160, 90)).expect("a frame");
        let cpu = common::cpu_seed_lighting(world.flat(), &frame);
        let images: Vec<RgbaImage> = [Method::Texture, Method::Stencil]
            .into_iter()
            .map(|m| r.render(world.flat(), &frame, RasterOptions::new(m)))
            .collect();
        (cpu, images)
    };
    let (cpu, images) = render_all(true);
    for (method, img) in [Method::Texture, Method::Stencil].into_iter().zip(&images) {
        let f = report(&format!("rims {method:?}"), img, &cpu);
        assert!(f <= RASTER_FRACTION, "{method:?}: {f}");
    }
    // The rims are a thin band (about 1.7% of the pixels): without them
    // the image fails the tolerance the rims pass.
    let (_, without) = render_all(false);
    let f = report("rims left out", &without[0], &cpu);
    assert!(f > RASTER_FRACTION, "the rims went unnoticed: {f}");
}

/// The raster readback is the kernel's (`gpu::readback`), device-loss
/// check included: a frame on a lost device is an error, never an image.
#[test]
fn a_lost_device_is_an_error_not_an_image() {
    let r = Raster::new();
    let lvl = quad_level("");
    let (accel, frame) = frame_of(&lvl, &quad_camera(), 64, 48, 4);
    let on = raster::open_device(&r.ctx).unwrap_or_else(|e| panic!("{e}"));
    let mut renderer = RasterRenderer::new(on.clone(), r.ctx.adapter_description(), &accel.flat)
        .unwrap_or_else(|e| panic!("{e}"));
    let options = RasterOptions::new(Method::Texture);
    renderer
        .render(&accel.flat, &frame, options)
        .unwrap_or_else(|e| panic!("a frame before the loss: {e}"));
    on.device.destroy();
    let Err(err) = renderer.render(&accel.flat, &frame, options) else {
        panic!("no image from a lost device");
    };
    assert!(err.to_string().contains("lost"), "{err}");
}

/// A raster frame is timed as the kernel's are: by GPU timestamps around
/// its passes (not the readback) where the device has them, never longer
/// than the frame's wall time with its readback.
#[test]
fn raster_frames_carry_their_gpu_time() {
    let r = Raster::new();
    let lvl = quad_level("");
    let (accel, frame) = frame_of(&lvl, &quad_camera(), 64, 48, 4);
    let has_timestamps =
        r.on.device
            .features()
            .contains(wgpu::Features::TIMESTAMP_QUERY);
    for method in [Method::Texture, Method::Stencil] {
        let mut renderer =
            RasterRenderer::new(r.on.clone(), r.ctx.adapter_description(), &accel.flat)
                .unwrap_or_else(|e| panic!("{e}"));
        let out = renderer
            .render(&accel.flat, &frame, RasterOptions::new(method))
            .unwrap_or_else(|e| panic!("{e}"));
        match out.gpu_ms {
            Some(ms) => assert!(
                ms > 0.0 && ms <= out.wall_ms,
                "{method:?}: {ms} ms by timestamps, {} ms wall",
                out.wall_ms
            ),
            None => assert!(!has_timestamps, "{method:?}: timestamps went unread"),
        }
    }
}
