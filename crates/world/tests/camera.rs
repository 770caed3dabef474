//! The camera's up reference reaches the image: a camera whose up is its
//! unrolled right renders the unrolled image turned a quarter.

mod common;

use common::level;
use trace::RenderSettings;
use world::{Camera, World};

#[test]
fn an_up_along_the_right_turns_the_image_a_quarter() {
    let mut world = World::new(level("scene0-colour.txt"));
    let plain = world.camera();
    let rolled = Camera {
        up: plain.basis().0,
        ..plain
    };
    let s = RenderSettings {
        width: 48,
        height: 48,
        ..RenderSettings::default()
    };
    let frame = world.frame(&plain, &s).unwrap();
    let a = trace::render(world.flat(), &frame).0;
    let frame = world.frame(&rolled, &s).unwrap();
    let b = trace::render(world.flat(), &frame).0;
    assert_ne!(a, b);
    // Pixel (x, y) of the rolled view looks along the plain view's pixel
    // (w - 1 - y, x); f32 rounding of the two ray directions may differ
    // on a silhouette, so allow 2% of the pixels.
    let differ = (0..48)
        .flat_map(|y| (0..48).map(move |x| (x, y)))
        .filter(|&(x, y)| b.get_pixel(x, y) != a.get_pixel(47 - y, x))
        .count();
    assert!(differ * 50 <= 48 * 48, "{differ} pixels differ");
}

#[test]
fn a_level_camera_up_is_the_camera_up() {
    let mut text = World::new(level("corridor.txt")).to_level_text();
    text = text.replace(
        "% Camera: 0 0 1.5 0 0 10 60",
        "% Camera: 0 0 1.5 0 0 10 60 1 1 0",
    );
    let world = World::new(common::parse(&text));
    assert_eq!(world.camera().up, glam::DVec3::new(1.0, 1.0, 0.0));
}
