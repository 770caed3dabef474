//! Shadows on the CPU reference: an occluder between a point
//! light and the floor darkens exactly the region the geometry predicts,
//! area lights give a penumbra, and `% Shadows: off` is the seed's image
//! bit for bit.

mod common;

use accel::{BuildQuality, Merge, SceneAccel};
use common::*;
use glam::{DVec3, Vec3};
use image::RgbaImage;
use scene::Level;

/// A floor at y = 0 (x, z in -10..10), a square occluder at y = 2 (x, z
/// in -0.5..0.5) and a light 4 above the floor's centre.
fn occluder_level(extra: &str, light_radius: f32) -> Level {
    level_from_text(&format!(
        "% Ambient: 0.1\n% Light: 0 4 0 0.7 0.7 0.7 {light_radius}\n{extra}\
         planeup 0 0 0 0 0 0 10 1 10 albedo=0.8,0.8,0.8\n\
         planeup 0 2 0 0 0 0 0.5 1 0.5 albedo=0.2,0.9,0.2\n"
    ))
}

const EYE: [f64; 3] = [2.5, 1.5, 0.5];
const SIZE: (u32, u32) = (96, 64);

fn render_with(level: &Level, samples: u32) -> (RgbaImage, accel::layout::Frame) {
    let accel = SceneAccel::build(level, BuildQuality::default());
    assert_eq!(accel.origin(), DVec3::ZERO);
    let s = trace::RenderSettings {
        samples_per_pixel: samples,
        ..settings(SIZE.0, SIZE.1)
    };
    let frame = world::frame(level, &camera(EYE, [0.0, 0.0, 0.0], 90.0), &s, DVec3::ZERO);
    (trace::render(&accel.flat, &frame).0, frame)
}

/// Where pixel (x, y)'s centre ray meets the floor, if it looks down and
/// lands on it.
fn floor_point(frame: &accel::layout::Frame, x: u32, y: u32) -> Option<Vec3> {
    let ray = trace::primary_ray(frame, x, y, 0);
    if ray.dir.y >= -1e-3 {
        return None;
    }
    let t = -ray.origin.y / ray.dir.y;
    let p = ray.origin + ray.dir * t;
    (p.x.abs() < 9.5 && p.z.abs() < 9.5).then_some(p)
}

#[test]
fn an_occluder_darkens_exactly_its_projected_square() {
    let (img, frame) = render_with(&occluder_level("", 0.0), 1);
    let light = Vec3::new(0.0, 4.0, 0.0);
    let (mut shadowed, mut lit, mut checked) = (0, 0, 0);
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let Some(p) = floor_point(&frame, x, y) else {
                continue;
            };
            // The segment p → light crosses y = 2 halfway, at p / 2 across
            // (the light is above the origin): the occluder hides it when
            // |p.x| and |p.z| are within 1.
            let edge = p.x.abs().max(p.z.abs());
            if (edge - 1.0).abs() < 1e-3 {
                continue;
            }
            let in_shadow = edge < 1.0;
            let cos = (light - p).normalize().y;
            let expected = 0.8 * if in_shadow { 0.1 } else { 0.1 + 0.7 * cos };
            let want = rgba(Vec3::splat(expected));
            let got = img.get_pixel(x, y).0;
            let close = (0..3).all(|c| got[c].abs_diff(want[c]) <= 1);
            assert!(close, "pixel ({x}, {y}) at {p}: {got:?}, expected {want:?}");
            checked += 1;
            shadowed += in_shadow as u32;
            lit += !in_shadow as u32;
        }
    }
    assert!(
        shadowed > 50 && lit > 500,
        "{shadowed} shadowed, {lit} lit of {checked}"
    );
}

#[test]
fn an_area_light_softens_the_edge_only() {
    let (img, frame) = render_with(&occluder_level("", 0.5), 16);
    // The point light at the same samples: what a fully lit pixel shows
    // but for the disk's points seeing the floor at slightly other angles.
    let (hard, _) = render_with(&occluder_level("", 0.0), 16);
    let ambient = rgba(Vec3::splat(0.08));
    let full = |x: u32, y: u32| hard.get_pixel(x, y).0;
    let mut penumbra = 0;
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let Some(p) = floor_point(&frame, x, y) else {
                continue;
            };
            let got = img.get_pixel(x, y).0;
            let edge = p.x.abs().max(p.z.abs());
            // A disk of radius 0.5 at height 4 seen past an edge at height
            // 2: the umbra ends about 0.5 inside the hard edge, the
            // penumbra about 0.5 outside it (similar triangles, halfway
            // down; more near the corners, where the disk is tilted).
            if edge < 0.45 {
                assert_eq!(got, ambient, "umbra pixel ({x}, {y}) at {p}");
            } else if (2.2..3.0).contains(&edge) {
                let want = full(x, y);
                let near = (0..3).all(|c| got[c].abs_diff(want[c]) <= 3);
                assert!(near, "lit pixel ({x}, {y}) at {p}: {got:?} vs {want:?}");
            } else if (0.9..1.1).contains(&edge) {
                let strictly_between = got[0] > ambient[0] + 2 && got[0] + 2 < full(x, y)[0];
                penumbra += strictly_between as u32;
            }
        }
    }
    assert!(
        penumbra > 10,
        "{penumbra} penumbra pixels between dark and lit"
    );
}

#[test]
fn shadows_off_is_the_seed_image_bit_for_bit() {
    let text = std::fs::read_to_string(repo().join("levels/scene0-colour.txt")).unwrap();
    let off = level_from_text(&format!("% Shadows: off\n{text}"));
    let on = level_from_text(&text);
    // The start view's golden image as the seed's shading drew it, before
    // shadows (kept beside the goldens, not in their list).
    let golden = load_png(&repo().join("tests/golden/scene0-colour-start-unshadowed.png"));
    // Unmerged, as the golden was drawn: merged trees hold the triangles in
    // world space, which rounds a few pixels differently (within parity,
    // crates/world/tests/merge.rs), and this comparison is bit for bit.
    let view = |level: &Level| {
        let accel = SceneAccel::build_with(level, BuildQuality::default(), Merge::None);
        let cam = world::Camera::from_spec(&level.start_camera());
        render(&mut cpu, level, &accel, &cam, &settings(320, 180))
    };
    assert!(
        view(&off) == golden,
        "shadows off differs from the seed's image"
    );
    let d = trace::diff::diff(&view(&on), &golden, trace::diff::PARITY_THRESHOLD);
    assert!(d.differing > 1000, "shadows on should darken scene0: {d:?}");
    // And an unshadowed occluder level lights the floor under it.
    let (img, frame) = render_with(&occluder_level("% Shadows: off\n", 0.0), 1);
    let centre = (0..SIZE.1)
        .flat_map(|y| (0..SIZE.0).map(move |x| (x, y)))
        .find(|&(x, y)| floor_point(&frame, x, y).is_some_and(|p| p.length() < 0.5))
        .expect("a pixel sees the floor's centre");
    assert!(img.get_pixel(centre.0, centre.1).0[0] > 100);
}
