//! Golden images of a few views, rendered by the CPU reference tracer and
//! compared with `tests/golden/*.png`: at most 0.1% of pixels may differ by
//! more than 2/255 (`trace::diff::matches`). `RAYGATE_BLESS=1 cargo test
//! --test golden` rewrites the references after an intended change.

mod common;

use accel::{BuildQuality, SceneAccel};
use common::*;
use image::RgbaImage;

struct View {
    name: &'static str,
    level: &'static str,
    camera: Option<([f64; 3], [f64; 3], f64)>,
}

const VIEWS: [View; 4] = [
    View {
        name: "scene0-colour-start",
        level: "scene0-colour.txt",
        camera: None,
    },
    View {
        name: "scene0-default",
        level: "scene0.txt",
        camera: None,
    },
    View {
        name: "scene0-both-portals",
        level: "scene0-colour.txt",
        camera: Some(([-3.6, 0.9, 4.3], [-3.6, 0.0, 8.49], 70.0)),
    },
    View {
        name: "corridor",
        level: "corridor.txt",
        camera: None,
    },
];

fn render_view(v: &View) -> RgbaImage {
    let level = level(v.level);
    let accel = SceneAccel::build(&level, BuildQuality::default());
    let cam = match v.camera {
        Some((eye, target, fov)) => camera(eye, target, fov),
        None => world::Camera::from_spec(&level.start_camera()),
    };
    render(&mut cpu, &level, &accel, &cam, &settings(320, 180))
}

#[test]
fn golden_views_match() {
    let bless = std::env::var_os("RAYGATE_BLESS").is_some();
    for v in &VIEWS {
        let img = render_view(v);
        let path = repo().join("tests/golden").join(format!("{}.png", v.name));
        if bless {
            img.save(&path).unwrap();
            continue;
        }
        let golden = load_png(&path);
        let d = trace::diff::diff(&img, &golden, trace::diff::PARITY_THRESHOLD);
        println!(
            "{}: {} of {} pixels differ by > 2/255 (max {})",
            v.name, d.differing, d.pixels, d.max_delta
        );
        assert!(
            d.within(trace::diff::PARITY_FRACTION),
            "{} differs from its golden image: {d:?}",
            v.name
        );
    }
}

#[test]
fn comparator_rejects_a_wrong_image() {
    let golden = load_png(&repo().join("tests/golden/scene0-colour-start.png"));
    // The same view with the window mapping instead of the doorway mapping.
    let level = level("scene0-colour.txt");
    let mut accel = SceneAccel::build(&level, BuildQuality::default());
    accel.relink(
        level
            .links
            .iter()
            .map(|l| (l.a, l.b, glam::DMat3::IDENTITY))
            .collect(),
    );
    let cam = world::Camera::from_spec(&level.start_camera());
    let wrong = render(&mut cpu, &level, &accel, &cam, &settings(320, 180));
    assert!(!trace::diff::matches(&wrong, &golden));
    // A one-pixel shift and a slight brightening are rejected too.
    let shifted = RgbaImage::from_fn(320, 180, |x, y| *golden.get_pixel((x + 1).min(319), y));
    assert!(!trace::diff::matches(&shifted, &golden));
    let brighter = RgbaImage::from_fn(320, 180, |x, y| {
        let p = golden.get_pixel(x, y);
        image::Rgba([
            p[0].saturating_add(3),
            p[1].saturating_add(3),
            p[2].saturating_add(3),
            255,
        ])
    });
    assert!(!trace::diff::matches(&brighter, &golden));
    assert!(trace::diff::matches(&golden, &golden));
}
