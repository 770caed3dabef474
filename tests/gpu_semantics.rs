//! The WGSL kernel against the CPU reference: pixel parity on scene0 from
//! several cameras and on the bunny/igea scene, then every portal semantics
//! check of `tests/cpu_semantics.rs` on the GPU. Runs on whatever adapter
//! wgpu finds (lavapipe in CI) and fails when there is none.

mod common;

use std::sync::{Mutex, MutexGuard, OnceLock};

use accel::{BuildQuality, SceneAccel};
use common::*;

/// One device for the whole binary; tests take turns (the CPU adapter has
/// few cores).
fn gpu() -> MutexGuard<'static, GpuBackend> {
    static GPU: OnceLock<Mutex<GpuBackend>> = OnceLock::new();
    GPU.get_or_init(|| Mutex::new(GpuBackend::new()))
        .lock()
        .unwrap_or_else(|p| p.into_inner())
}

fn assert_parity(level_name: &str, cam: world::Camera, width: u32, height: u32) {
    let level = level(level_name);
    let mut accel = SceneAccel::build(&level, BuildQuality::default());
    accel.set_origin(cam.eye);
    let s = settings(width, height);
    let mut g = gpu();
    let before = g.unwritten;
    let on_gpu = render(&mut |sc, f| g.render(sc, f), &level, &accel, &cam, &s);
    let on_cpu = render(&mut cpu, &level, &accel, &cam, &s);
    let d = trace::diff::diff(&on_gpu, &on_cpu, trace::diff::PARITY_THRESHOLD);
    println!(
        "{level_name} {cam:?}: {} of {} pixels differ by > 2/255 (max {})",
        d.differing, d.pixels, d.max_delta
    );
    assert_eq!(g.unwritten, before, "the kernel left pixels unwritten");
    assert!(
        d.within(trace::diff::PARITY_FRACTION),
        "{level_name}: GPU and CPU differ: {d:?}"
    );
}

#[test]
fn parity_scene0_start_camera() {
    let level = level("scene0-colour.txt");
    assert_parity(
        "scene0-colour.txt",
        world::Camera::from_spec(&level.start_camera()),
        320,
        180,
    );
}

#[test]
fn parity_scene0_default_camera() {
    let level = level("scene0.txt");
    assert_parity(
        "scene0.txt",
        world::Camera::from_spec(&level.start_camera()),
        320,
        180,
    );
}

#[test]
fn parity_scene0_through_both_portals() {
    assert_parity(
        "scene0-colour.txt",
        camera([-3.6, 0.9, 4.3], [-3.6, 0.0, 8.49], 70.0),
        320,
        180,
    );
}

#[test]
fn parity_scene0_left_half_and_up_close() {
    assert_parity(
        "scene0-colour.txt",
        camera([-8.5, -0.5, 3.0], [-7.27, 0.0, 8.49], 60.0),
        240,
        160,
    );
    // Nearly touching the right-hand sphere: most pixels hop, many twice.
    assert_parity(
        "scene0-colour.txt",
        camera([0.0, 0.1, 7.2], [0.0, 0.0, 8.49], 60.0),
        200,
        150,
    );
}

#[test]
fn parity_facing_portal_corridor() {
    assert_parity(
        "corridor.txt",
        camera([0.0, 0.0, 5.0], [0.0, 0.0, 10.0], 60.0),
        240,
        160,
    );
    assert_parity(
        "corridor.txt",
        camera([0.4, 0.3, 2.0], [0.0, 0.0, 10.0], 75.0),
        240,
        160,
    );
}

#[test]
fn parity_bunny_and_igea() {
    let level = level("bunny-igea.txt");
    assert_parity(
        "bunny-igea.txt",
        world::Camera::from_spec(&level.start_camera()),
        320,
        180,
    );
    assert_parity(
        "bunny-portal.txt",
        world::Camera::from_spec(&self::level("bunny-portal.txt").start_camera()),
        320,
        180,
    );
}

#[test]
fn gpu_closed_room_has_no_leaks() {
    let mut g = gpu();
    let (leaks, total) = closed_room_leaks(
        &mut |s, f| g.render(s, f),
        48,
        trace::RenderSettings::default().edge_tolerance,
    );
    println!("closed room on the GPU: {leaks} of {total} primary rays escaped");
    assert_eq!(leaks, 0);
}

#[test]
fn gpu_doorway_mapping_shows_the_pyramid_and_window_does_not() {
    let mut g = gpu();
    let (doorway, window) = doorway_vs_window(&mut |s, f| g.render(s, f));
    assert!(
        doorway > 50 && window == 0,
        "doorway {doorway}, window {window}"
    );
}

#[test]
fn gpu_objects_behind_the_exit_portal_never_show() {
    let mut g = gpu();
    let (differing, green) = banana_juice(&mut |s, f| g.render(s, f));
    assert_eq!((differing, green), (0, 0));
}

#[test]
fn gpu_facing_portals_end_in_the_terminal_colour_deterministically() {
    let mut g = gpu();
    let (img, terminal) = corridor(&mut |s, f| g.render(s, f), 8);
    let (w, h) = img.dimensions();
    assert_eq!(img.get_pixel(w / 2, h / 2).0, terminal);
    let (again, _) = corridor(&mut |s, f| g.render(s, f), 8);
    assert_eq!(img.as_raw(), again.as_raw());
    let (none, _) = corridor(&mut |s, f| g.render(s, f), 0);
    assert!(count_colour(&none, terminal) > count_colour(&img, terminal));
}

#[test]
fn gpu_view_through_a_portal_equals_the_direct_view_from_the_moved_camera() {
    let mut g = gpu();
    let (through, direct, mask) = through_portal_equivalence(&mut |s, f| g.render(s, f));
    let portal_pixels = mask.iter().filter(|&&m| m).count();
    let bad = mask
        .iter()
        .enumerate()
        .filter(|&(i, &m)| {
            let (x, y) = (i as u32 % through.width(), i as u32 / through.width());
            let (a, b) = (through.get_pixel(x, y), direct.get_pixel(x, y));
            m && (0..3).any(|c| a[c].abs_diff(b[c]) > 2)
        })
        .count();
    assert!(
        portal_pixels > 2000 && bad * 200 <= portal_pixels,
        "{bad} of {portal_pixels}"
    );
}

#[test]
fn feature_switches_follow_what_each_scene_needs() {
    let needs = |name: &str| {
        let level = level(name);
        let accel = SceneAccel::build(&level, BuildQuality::default());
        (
            gpu::KernelOptions::for_scene(&accel.flat, level.fog.per_hop),
            level,
            accel,
        )
    };
    let (bunny, level, accel) = needs("bunny-igea.txt");
    assert_eq!(
        bunny,
        gpu::KernelOptions {
            portals: false,
            fog: false,
            tint: false,
            smooth_normals: true,
            shadows: false,
            light_hops: false,
            mirrors: false,
            rims: false,
            bounces: false,
            merged: false,
            hybrid: false,
        }
    );
    let (scene0, _, _) = needs("scene0-colour.txt");
    assert!(scene0.portals && scene0.smooth_normals && !scene0.fog && !scene0.tint);
    assert!(
        scene0.merged,
        "scene0-colour's walls are merged: {scene0:?}"
    );
    let (corridor, _, _) = needs("corridor.txt");
    assert!(
        corridor.portals && !corridor.smooth_normals,
        "the corridor is flat-shaded: {corridor:?}"
    );
    // Rims belong to the gun's portals, which the world gives them: only a
    // level with such portals asks for RIMS.
    let rims = |name: &str| {
        let w = world::World::new(common::level(name));
        gpu::KernelOptions::for_scene(w.flat(), 0.0).rims
    };
    assert!(rims("gun-portals.txt") && !rims("scene0-colour.txt"));
    // The lean pipeline renders exactly what the full one does.
    let g = gpu();
    let cam = world::Camera::from_spec(&level.start_camera());
    let frame = world::frame(&level, &cam, &settings(160, 90), accel.origin());
    let mut lean = gpu::Renderer::new(&g.ctx, &accel.flat, bunny, 160, 90).unwrap();
    let mut full =
        gpu::Renderer::new(&g.ctx, &accel.flat, gpu::KernelOptions::ALL, 160, 90).unwrap();
    assert_eq!(
        lean.render(&frame).unwrap().image,
        full.render(&frame).unwrap().image
    );
}

#[test]
fn every_workgroup_shape_renders_the_same_image() {
    let level = level("scene0-colour.txt");
    let accel = SceneAccel::build(&level, BuildQuality::default());
    let cam = world::Camera::from_spec(&level.start_camera());
    // 150x90: not a multiple of any shape below, so edge groups are partial.
    let frame = world::frame(&level, &cam, &settings(150, 90), accel.origin());
    let g = gpu();
    let mut r = gpu::Renderer::new(&g.ctx, &accel.flat, gpu::KernelOptions::ALL, 150, 90).unwrap();
    let reference = r.render(&frame).unwrap().image;
    for (x, y) in [(16, 4), (8, 4), (32, 2), (16, 16)] {
        r.set_workgroup(x, y).unwrap();
        let out = r.render(&frame).unwrap();
        assert!(
            out.image
                .pixels()
                .all(|p| p.0 != gpu::renderer::POISON_RGBA),
            "{x}x{y} left pixels unwritten"
        );
        assert_eq!(out.image, reference, "{x}x{y} changed the image");
    }
    assert!(
        r.set_workgroup(4096, 4096).is_err(),
        "an impossible shape is refused"
    );
}

#[test]
fn gpu_start_views_leak_nothing() {
    // Rays that graze a top-level leaf's box without entering its mesh must
    // carry on in world space; a kernel that kept the mesh's object space
    // let rays through scene0's wall/ceiling corners here (caught by this
    // view at 320x180, not by the cube maps of the closed-room test).
    let mut level = level("scene0-colour.txt");
    level.fog.colour = SENTINEL;
    let accel = SceneAccel::build(&level, BuildQuality::default());
    let mut g = gpu();
    for cam in [
        world::Camera::from_spec(&level.start_camera()),
        camera([-3.6, 0.9, 4.3], [-3.6, 0.0, 8.49], 70.0),
    ] {
        let img = render(
            &mut |s, f| g.render(s, f),
            &level,
            &accel,
            &cam,
            &settings(320, 180),
        );
        assert_eq!(
            count_colour(&img, rgba(SENTINEL)),
            0,
            "rays escaped the room from {cam:?}"
        );
    }
}
