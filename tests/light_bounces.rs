//! Diffuse bounces (`% Bounces:`): a furnace-style closed room
//! converges to its analytic value and never exceeds it, bounces spend no
//! portal hops, and more samples per pixel converge (`render --samples`).

mod common;

use accel::{BuildQuality, SceneAccel};
use common::*;
use glam::DVec3;
use image::RgbaImage;
use scene::Level;

/// The inside of a cube of albedo `a` (every wall), ambient `e`, a black
/// light, `bounces` bounces.
fn closed_room(a: f32, e: f32, bounces: u32) -> Level {
    level_from_text(&format!(
        "% Ambient: {e}\n% Light: 0 0 0 0 0 0\n% Bounces: {bounces}\n\
         cube 0 0 0 0 0 0 3 3 3 albedo={a},{a},{a}\n"
    ))
}

fn render_level(level: &Level, samples: u32, size: (u32, u32)) -> RgbaImage {
    let accel = SceneAccel::build(level, BuildQuality::default());
    let s = trace::RenderSettings {
        samples_per_pixel: samples,
        ..settings(size.0, size.1)
    };
    let cam = camera([0.5, -0.3, 0.2], [2.0, 1.0, 3.0], 90.0);
    let frame = world::frame(level, &cam, &s, DVec3::ZERO);
    trace::render(&accel.flat, &frame).0
}

#[test]
fn a_closed_room_converges_to_the_furnace_value_and_never_exceeds_it() {
    let (a, e) = (0.7f32, 0.2f32);
    for bounces in [0u32, 1, 3, 8] {
        // e · (a + a² + … + a^(N+1)): each hit adds a·e times the weight
        // so far, and each bounce multiplies the weight by a.
        let expected: f32 = (1..=bounces + 1).map(|k| e * a.powi(k as i32)).sum();
        let want = rgba(glam::Vec3::splat(expected))[0];
        let img = render_level(&closed_room(a, e, bounces), 4, (24, 16));
        for p in img.pixels() {
            // Tolerance: one 8-bit step (the estimator has no variance here:
            // every direction sees the same radiance).
            assert!(
                p[0].abs_diff(want) <= 1,
                "{bounces} bounces: {:?}, expected {want}",
                p.0
            );
            assert!(p[0] <= want + 1, "exceeds the analytic value");
        }
    }
}

/// A lit room with a divider: light reaches the far side only by bouncing.
fn lit_room(bounces: u32) -> Level {
    level_from_text(&format!(
        "% Ambient: 0\n% Light: -2 1 0 1 1 1\n% Bounces: {bounces}\n\
         cube 0 0 0 0 0 0 3 3 3 albedo=0.7,0.7,0.7\n\
         cube 0 0 0 0 0 0 0.1 3 2 albedo=0.7,0.7,0.7\n"
    ))
}

fn mean_abs_error(a: &RgbaImage, b: &RgbaImage) -> f64 {
    let sum: u64 = a
        .pixels()
        .zip(b.pixels())
        .map(|(p, q)| u64::from(p[0].abs_diff(q[0])))
        .sum();
    sum as f64 / a.pixels().len() as f64
}

#[test]
fn more_samples_converge_and_bounces_light_the_shadowed_side() {
    let size = (16, 12);
    let reference = render_level(&lit_room(2), 1024, size);
    let errors: Vec<f64> = [4u32, 64]
        .iter()
        .map(|&n| mean_abs_error(&render_level(&lit_room(2), n, size), &reference))
        .collect();
    // 1/√n predicts a quarter of the error at 16 times the samples; allow
    // half.
    assert!(
        errors[1] * 2.0 < errors[0],
        "errors at 4 and 64 samples: {errors:?}"
    );
    // Without bounces the far side of the divider is black (no ambient).
    let direct = render_level(&lit_room(0), 4, size);
    let dark = direct.pixels().filter(|p| p[0] == 0).count();
    let dark_lit = reference
        .pixels()
        .zip(direct.pixels())
        .filter(|(r, d)| d[0] == 0 && r[0] > 4)
        .count();
    assert!(
        dark > 20 && dark_lit * 10 > dark * 9,
        "{dark_lit} of {dark} dark pixels lit by bounces"
    );
}

#[test]
fn bounces_do_not_spend_portal_hops() {
    // The corridor of facing portals: with bounces on, the hop limit still
    // ends every portal pixel's path in the terminal colour at max_hops.
    let text = std::fs::read_to_string(repo().join("levels/corridor.txt")).unwrap();
    let plain = level_from_text(&format!("% Terminal: 1 0 1\n{text}"));
    let bounced = level_from_text(&format!("% Terminal: 1 0 1\n% Bounces: 2\n{text}"));
    let magenta = rgba(glam::Vec3::new(1.0, 0.0, 1.0));
    for max_hops in [0, 3] {
        let count = |level: &Level| {
            let accel = SceneAccel::build(level, BuildQuality::default());
            let cam = world::Camera::from_spec(&level.start_camera());
            let s = trace::RenderSettings {
                max_hops,
                ..settings(64, 48)
            };
            count_colour(&render(&mut cpu, level, &accel, &cam, &s), magenta)
        };
        assert_eq!(count(&plain), count(&bounced), "max_hops {max_hops}");
        assert!(count(&plain) > 0);
    }
}
