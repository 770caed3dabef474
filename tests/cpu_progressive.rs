//! The CPU tracer's progressive sums (`trace::render::Sums`), what the
//! window shows on the CPU path: samples added one at a time give, after
//! all `n` of a frame's set, `trace::render`'s image of the frame bit for
//! bit with the same ray and portal counts; after `k < n` the mean of the
//! first `k` samples of that set, pixel by pixel.

use std::path::Path;

use accel::layout::Frame;
use glam::Vec3;
use scene::Level;
use trace::RenderSettings;
use trace::render::Sums;
use world::{Camera, World};

/// scene0-colour's start view (it looks through a portal) at `size`,
/// `samples` a pixel.
fn view((width, height): (u32, u32), samples: u32) -> (World, Frame) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("levels/scene0-colour.txt");
    let level = Level::load(&path).unwrap();
    let camera = Camera::from_spec(&level.start_camera());
    let mut world = World::new(level);
    let settings = RenderSettings {
        width,
        height,
        samples_per_pixel: samples,
        ..RenderSettings::default()
    };
    let frame = world.frame(&camera, &settings).unwrap();
    (world, frame)
}

/// The mean of samples `0..k` of pixel (x, y), one sample at a time.
fn first_samples(world: &World, frame: &Frame, (x, y): (u32, u32), k: u32) -> [u8; 4] {
    let lights = trace::LightPaths::new(world.flat(), frame);
    let mut sum = Vec3::ZERO;
    for index in 0..k {
        let sample = trace::SampleId {
            pixel: [x, y],
            index,
            count: frame.samples_per_pixel,
        };
        let ray = trace::primary_ray(frame, x, y, index);
        sum += trace::trace_sample(world.flat(), frame, &lights, ray, sample, |_| {}).0;
    }
    trace::render::to_rgba8(sum / k as f32)
}

#[test]
fn samples_added_one_at_a_time_end_at_the_render_bit_for_bit() {
    for (size, n) in [((37, 13), 1), ((21, 30), 3), ((16, 8), 4)] {
        let (world, frame) = view(size, n);
        let (image, stats) = trace::render(world.flat(), &frame);
        let mut sums = Sums::default();
        let mut rays = 0;
        for k in 0..n {
            let counted = sums.add_sample(world.flat(), &frame, k);
            rays += counted.rays;
            if k == 0 {
                assert_eq!(counted.portal_pixels, stats.portal_pixels, "{size:?}");
            }
        }
        assert_eq!(sums.count(), n);
        assert!(sums.image() == image, "{size:?}, {n} samples");
        assert_eq!(rays, stats.rays, "{size:?}");
        assert!(stats.portal_pixels > 0, "the view looks through a portal");
    }
}

#[test]
fn part_of_the_set_shows_the_mean_of_its_first_samples() {
    let (n, size) = (4, (19, 11));
    let (world, frame) = view(size, n);
    let mut sums = Sums::default();
    for k in 0..2 {
        sums.add_sample(world.flat(), &frame, k);
    }
    let shown = sums.image();
    for (x, y, p) in shown.enumerate_pixels() {
        assert_eq!(p.0, first_samples(&world, &frame, (x, y), 2), "({x}, {y})");
    }
    assert!(
        shown != trace::render(world.flat(), &frame).0,
        "2 of 4 is not all 4"
    );
}

#[test]
fn sample_zero_or_a_new_size_starts_anew() {
    let (world, frame) = view((12, 10), 2);
    let mut sums = Sums::default();
    sums.add_sample(world.flat(), &frame, 0);
    sums.add_sample(world.flat(), &frame, 1);
    // A new view at sample 0: the old sums are gone.
    sums.add_sample(world.flat(), &frame, 0);
    assert_eq!(sums.count(), 1);
    let (world, smaller) = view((9, 7), 1);
    sums.add_sample(world.flat(), &smaller, 0);
    assert_eq!(sums.count(), 1);
    assert!(sums.image() == trace::render(world.flat(), &smaller).0);
}

#[test]
#[should_panic(expected = "sample 2 after 1 summed")]
fn a_sample_out_of_order_is_refused() {
    let (world, frame) = view((8, 8), 4);
    let mut sums = Sums::default();
    sums.add_sample(world.flat(), &frame, 0);
    sums.add_sample(world.flat(), &frame, 2);
}
