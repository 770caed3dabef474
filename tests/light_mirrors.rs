//! Mirrors in the hop loop: the image in a flat mirror equals the
//! render of the scene without it from the camera reflected through the
//! mirror's plane (which is the mirrored scene seen from the camera, itself
//! mirrored), and facing mirrors end in the terminal colour at the hop
//! limit.
//! Tolerance: the parity comparator's threshold (2/255) on at most 0.5% of
//! the mirror's pixels (object edges can round to the neighbouring
//! triangle), as for the through-portal equivalence.

mod common;

use accel::layout::Frame;
use accel::{BuildQuality, SceneAccel};
use common::*;
use glam::{DVec3, Vec3};
use image::{Rgba, RgbaImage};
use scene::Level;

/// Objects in front of (Unity z > 0) the plane z = 0, on a floor, and a
/// wall behind the camera for the mirror to show.
const OBJECTS: &str = "% Light: 0.5 3 2 1 1 1\n% Ambient: 0.15\n\
cube 1 0 3 0 0 0 0.5 0.5 0.5 albedo=0.9,0.3,0.1\n\
sphere -1 0.5 4 0 0 0 0.7 0.7 0.7 albedo=0.1,0.6,0.9\n\
pyramid5faces 0 -0.4 1.8 0 0 0 0.6 0.6 0.6 albedo=0.3,0.9,0.3\n\
planeup 0 -1 5 0 0 0 4 1 5 albedo=0.7,0.7,0.7\n\
planeback 0 1 10 0 0 0 20 20 1 albedo=0.8,0.8,0.6\n";

fn frame_of(level: &Level, accel: &SceneAccel) -> Frame {
    let cam = camera([0.5, 0.8, 7.5], [0.0, 0.0, 0.0], 60.0);
    assert_eq!(accel.origin(), DVec3::ZERO);
    world::frame(level, &cam, &settings(160, 120), DVec3::ZERO)
}

#[test]
fn a_flat_mirror_shows_the_mirrored_scene_from_the_reflected_camera() {
    let mirror = "planeforward 0 0 0 0 0 0 20 20 1 mirror=1 albedo=0.5,0.5,0.5\n";
    let with_mirror = level_from_text(&format!("{OBJECTS}{mirror}"));
    let accel = SceneAccel::build(&with_mirror, BuildQuality::default());
    let frame = frame_of(&with_mirror, &accel);
    let seen = trace::render(&accel.flat, &frame).0;

    // The camera reflected through the plane z = 0 (the same plane in
    // engine coordinates), looking at the scene without the mirror: its
    // rays cross the empty far side of the plane, then run on as the
    // reflected rays do.
    let mirrored = level_from_text(OBJECTS);
    let mirrored_accel = SceneAccel::build(&mirrored, BuildQuality::default());
    let flip = |v: [f32; 3]| [v[0], v[1], -v[2]];
    let reflected = Frame {
        eye: flip(frame.eye),
        forward: flip(frame.forward),
        right: flip(frame.right),
        up: flip(frame.up),
        ..world::frame(
            &mirrored,
            &world::Camera::from_spec(&mirrored.start_camera()),
            &settings(160, 120),
            DVec3::ZERO,
        )
    };
    let direct = trace::render(&mirrored_accel.flat, &reflected).0;

    // Pixels whose primary ray hits the mirror first.
    let mirror_index = with_mirror.instances.len() as u32 - 1;
    let blank = Rgba([0, 0, 0, 255]);
    let (mut a, mut b) = (seen.clone(), direct.clone());
    let mut mirror_pixels = 0u64;
    for y in 0..frame.height {
        for x in 0..frame.width {
            let ray = trace::primary_ray(&frame, x, y, 0);
            let hit =
                trace::closest_hit(&accel.flat, &ray, trace::NO_INSTANCE, frame.edge_tolerance);
            if hit.is_some_and(|h| h.instance == mirror_index) {
                mirror_pixels += 1;
            } else {
                a.put_pixel(x, y, blank);
                b.put_pixel(x, y, blank);
            }
        }
    }
    assert!(
        mirror_pixels > 8000,
        "the mirror covers only {mirror_pixels} pixels"
    );
    let d = trace::diff::diff(&a, &b, trace::diff::PARITY_THRESHOLD);
    assert!(
        d.differing * 200 <= mirror_pixels,
        "{d:?} over {mirror_pixels} mirror pixels"
    );
    // Most of the mirror shows the objects and the floor, not the sky.
    let sky = (a.pixels().filter(|p| p.0 == blank.0).count() as u64)
        - (frame.width * frame.height) as u64
        + mirror_pixels;
    assert!(
        sky * 2 < mirror_pixels,
        "{sky} of {mirror_pixels} mirror pixels show the sky"
    );
    // The reflection shows the objects, not the mirror's own grey.
    let grey = rgba(Vec3::splat(0.5 * 0.15));
    assert!(count_colour(&a, grey) < 100);
    // And a mirror that reflects nothing is a plain grey wall.
    let wall = level_from_text(&format!(
        "{OBJECTS}{}",
        mirror.replace("mirror=1", "mirror=0")
    ));
    let wall_accel = SceneAccel::build(&wall, BuildQuality::default());
    let plain = trace::render(&wall_accel.flat, &frame_of(&wall, &wall_accel)).0;
    assert!(!trace::diff::matches(&plain, &seen));
}

#[test]
fn facing_mirrors_end_in_the_terminal_colour_at_the_hop_limit() {
    let level = level_from_text(
        "% Terminal: 1 0 1\n% Light: 0 0 2 1 1 1\n\
         planeforward 0 0 0 0 0 0 1000 1000 1 mirror=1\n\
         planeforward 0 0 4 0 0 0 1000 1000 1 mirror=1\n",
    );
    let accel = SceneAccel::build(&level, BuildQuality::default());
    let cam = camera([0.0, 0.0, 2.0], [0.0, 0.0, 0.0], 60.0);
    for max_hops in [0, 1, 7] {
        let s = trace::RenderSettings {
            max_hops,
            ..settings(32, 24)
        };
        let img: RgbaImage = render(&mut cpu, &level, &accel, &cam, &s);
        let magenta = rgba(Vec3::new(1.0, 0.0, 1.0));
        assert_eq!(count_colour(&img, magenta), 32 * 24, "max_hops {max_hops}");
        // Each hop is one more segment.
        let frame = world::frame(&level, &cam, &s, DVec3::ZERO);
        let (_, stats) = trace::trace_path(
            &accel.flat,
            &frame,
            trace::primary_ray(&frame, 16, 12, 0),
            |_| {},
        );
        assert_eq!((stats.hops, stats.rays), (max_hops, max_hops + 1));
    }
}

#[test]
fn a_half_mirror_mixes_its_own_shading_with_the_reflection() {
    let level = |r: &str| {
        level_from_text(&format!(
            "{OBJECTS}planeforward 0 0 0 0 0 0 20 20 1 mirror={r} albedo=0.5,0.5,0.5\n"
        ))
    };
    let render_r = |r: &str| {
        let l = level(r);
        let accel = SceneAccel::build(&l, BuildQuality::default());
        let frame = frame_of(&l, &accel);
        let lights = trace::LightPaths::new(&accel.flat, &frame);
        trace::render::pixel_lit(&accel.flat, &frame, &lights, 80, 20).0
    };
    let (full, none, half) = (render_r("1"), render_r("0"), render_r("0.5"));
    assert!(
        (half - (full * 0.5 + none * 0.5)).abs().max_element() < 1e-5,
        "{half} vs {full}, {none}"
    );
}
