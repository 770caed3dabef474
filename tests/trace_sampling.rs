//! The sample set (`trace::camera::sample_offset`, twin of wgsl/camera.wgsl):
//! stratified, inside the pixel, the pixel centre for one sample, and a
//! per-pixel count that nothing overflows up to `MAX_SAMPLES_PER_PIXEL`.

use std::collections::HashSet;
use std::path::Path;

use accel::layout::MAX_SAMPLES_PER_PIXEL;
use accel::{BuildQuality, SceneAccel};
use trace::camera::sample_offset;

/// For a power-of-two n, each of n equal strips along x, and each along y,
/// holds exactly one of the n samples.
#[test]
fn power_of_two_counts_put_one_sample_in_each_strip() {
    let mut n = 1;
    while n <= MAX_SAMPLES_PER_PIXEL {
        let mut columns = HashSet::new();
        let mut rows = HashSet::new();
        for k in 0..n {
            let (sx, sy) = sample_offset(k, n);
            assert!(
                (0.0..1.0).contains(&sx) && (0.0..1.0).contains(&sy),
                "{n}: {k}"
            );
            columns.insert((sx * n as f32) as u32);
            rows.insert((sy * n as f32) as u32);
        }
        assert_eq!(columns.len() as u32, n, "{n} samples: x strips");
        assert_eq!(rows.len() as u32, n, "{n} samples: y strips");
        n *= 2;
    }
}

/// Any count: strictly inside the pixel, one sample per x strip.
#[test]
fn every_count_stays_inside_the_pixel() {
    for n in [3, 5, 7, 24, 576, 1000, MAX_SAMPLES_PER_PIXEL - 1] {
        let mut columns = HashSet::new();
        for k in 0..n {
            let (sx, sy) = sample_offset(k, n);
            assert!(
                (0.0..1.0).contains(&sx) && (0.0..1.0).contains(&sy),
                "{n}: {k}"
            );
            columns.insert((sx * n as f32) as u32);
        }
        assert_eq!(columns.len() as u32, n, "{n} samples: x strips");
    }
}

/// One sample is the pixel centre, so 1-spp images (the goldens) are
/// unchanged.
#[test]
fn one_sample_is_the_pixel_centre() {
    assert_eq!(sample_offset(0, 1), (0.5, 0.5));
}

/// The old per-axis count squared (`n * n`) wrapped to 0 in u32 at
/// n = 65536; a per-pixel count at the bound is an ordinary mean, and the
/// frame clamps counts into the bound.
#[test]
fn the_largest_sample_count_is_an_ordinary_mean() {
    let levels = Path::new(env!("CARGO_MANIFEST_DIR")).join("levels");
    let level = scene::Level::load(&levels.join("scene0-colour.txt")).unwrap();
    let start = level.start_camera();
    let camera = world::Camera::look_at(start.eye, start.target, start.fov_deg);
    let mut accel = SceneAccel::build(&level, BuildQuality::default());
    accel.set_origin(camera.eye);
    let settings = |samples_per_pixel| trace::RenderSettings {
        width: 16,
        height: 9,
        samples_per_pixel,
        ..Default::default()
    };
    let frame = |s| world::frame(&level, &camera, &settings(s), accel.origin());
    assert_eq!(frame(0).samples_per_pixel, 1);
    assert_eq!(frame(u32::MAX).samples_per_pixel, MAX_SAMPLES_PER_PIXEL);

    let many = frame(MAX_SAMPLES_PER_PIXEL);
    let (colour, rays, _) = trace::render::pixel(&accel.flat, &many, 8, 4);
    let (fewer, _, _) = trace::render::pixel(&accel.flat, &frame(4096), 8, 4);
    println!("{colour} over {rays} rays; {fewer} at 4096 samples");
    assert!(colour.is_finite());
    assert!(rays >= u64::from(MAX_SAMPLES_PER_PIXEL), "{rays}");
    // Stratified means converge: 4096 samples are within 1/255 of 65536.
    let (a, b) = (
        trace::render::to_rgba8(colour),
        trace::render::to_rgba8(fewer),
    );
    assert!((0..3).all(|c| a[c].abs_diff(b[c]) <= 1), "{a:?} vs {b:?}");
}
