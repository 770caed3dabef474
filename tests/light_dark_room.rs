//! Light through portals: `levels/dark-room.txt`, a lamp in one
//! closed room and a portal pair into a second closed room with no light.
//! The second room's floor is lit exactly where the segment from the floor
//! point to the lamp's virtual image (`V = M · lamp`, computed here from
//! the level's own numbers) passes through the exit portal, and is ambient
//! everywhere else; with `% LightHops: 0` all of it is ambient. Flat quad
//! portals and sphere portals. Tolerance: 1/255 per channel, pixels whose
//! floor point lies within 0.02 of the predicted edge skipped.

mod common;

use accel::{BuildQuality, SceneAccel};
use common::*;
use glam::{DVec3, Vec3};
use image::RgbaImage;
use scene::Level;

/// The dark-room level without its cubes (they would shade the floor),
/// with `portals` in place of its quad portals and `extra` keys.
fn dark_room(portals: Option<&str>, extra: &str) -> Level {
    let text = std::fs::read_to_string(repo().join("levels/dark-room.txt")).unwrap();
    let mut kept: Vec<&str> = text
        .lines()
        .filter(|l| !l.starts_with("cube") && !l.starts_with("% ModelCount"))
        .filter(|l| extra.is_empty() || !l.starts_with("% LightHops"))
        .filter(|l| {
            portals.is_none()
                || !l.starts_with("planeright -5 1.5") && !l.starts_with("planeright 5 1.5")
        })
        .collect();
    if let Some(p) = portals {
        kept.extend(p.lines());
    }
    level_from_text(&format!("{extra}{}", kept.join("\n")))
}

const SPHERES: &str = "\
portalsphere -9 1 0 0 0 0 0.6 0.6 0.6 name=lamp-side
portalsphere 6 1 0 0 0 0 0.6 0.6 0.6 name=dark-side";

const SIZE: (u32, u32) = (120, 90);

fn render_room(level: &Level) -> (RgbaImage, accel::layout::Frame) {
    let accel = SceneAccel::build(level, BuildQuality::default());
    assert_eq!(accel.origin(), DVec3::ZERO);
    let cam = camera([9.8, 3.8, 0.0], [6.5, 0.0, 0.0], 80.0);
    let frame = world::frame(level, &cam, &settings(SIZE.0, SIZE.1), DVec3::ZERO);
    (trace::render(&accel.flat, &frame).0, frame)
}

/// Lit, dark, or too close to call, for a floor point of the dark room.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Light {
    Lit,
    Ambient,
    Edge,
}

/// Checks every pixel whose centre ray lands on the dark room's floor in
/// front of the exit portal against `predict`; returns (lit, ambient)
/// pixel counts. `lamp` is the virtual lamp, `colour` its colour.
fn check(
    img: &RgbaImage,
    frame: &accel::layout::Frame,
    (lamp, colour): (Vec3, f32),
    predict: impl Fn(Vec3) -> Light,
) -> (u32, u32) {
    let (mut lit, mut ambient) = (0, 0);
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let ray = trace::primary_ray(frame, x, y, 0);
            if ray.dir.y >= -1e-3 {
                continue;
            }
            let q = ray.origin + ray.dir * (-ray.origin.y / ray.dir.y);
            if !(5.02..9.98).contains(&q.x) || q.z.abs() > 2.98 {
                continue;
            }
            let expected = match predict(q) {
                Light::Edge => continue,
                Light::Lit => {
                    lit += 1;
                    0.8 * (0.1 + colour * (lamp - q).normalize().y)
                }
                Light::Ambient => {
                    ambient += 1;
                    0.8 * 0.1
                }
            };
            let want = rgba(Vec3::splat(expected));
            let got = img.get_pixel(x, y).0;
            let close = (0..3).all(|c| got[c].abs_diff(want[c]) <= 1);
            assert!(close, "pixel ({x}, {y}) at {q}: {got:?}, expected {want:?}");
        }
    }
    (lit, ambient)
}

#[test]
fn a_quad_portal_lights_the_dark_room_floor_in_front_of_it() {
    // The lamp (-8, 2, 0) is 3 in front of the entry quad (x = -5, facing
    // -x); the doorway puts its image 3 behind the exit quad (x = 5,
    // facing +x, y 0.5..2.5, z -1..1): V = (2, 2, 0).
    let lamp = Vec3::new(2.0, 2.0, 0.0);
    let predict = |q| through_quad(q, lamp, (0.5, 2.5), 1.0);
    let (img, frame) = render_room(&dark_room(None, ""));
    let (lit, ambient) = check(&img, &frame, (lamp, 0.8), predict);
    assert!(
        lit > 300 && ambient > 300,
        "{lit} lit, {ambient} ambient pixels"
    );
    let (img, frame) = render_room(&dark_room(None, "% LightHops: 0\n"));
    let (lit, _) = check(&img, &frame, (lamp, 0.8), |_| Light::Ambient);
    assert_eq!(lit, 0);
}

/// Whether the segment from `lamp` to floor point `q` crosses the exit
/// quad at x = 5 (heights `ys`, |z| up to `half_width`).
fn through_quad(q: Vec3, lamp: Vec3, ys: (f32, f32), half_width: f32) -> Light {
    let s = (5.0 - lamp.x) / (q.x - lamp.x);
    let (y, z) = (lamp.y + (q.y - lamp.y) * s, s * q.z);
    let inside = (ys.0 - y).max(z.abs() - half_width).max(y - ys.1);
    if inside.abs() < 0.02 {
        Light::Edge
    } else if inside < 0.0 {
        Light::Lit
    } else {
        Light::Ambient
    }
}

#[test]
fn a_scaled_link_lights_with_the_scaled_image_of_the_lamp() {
    // The exit quad scaled 1.5 at (5, 2, 0): the lamp's offset from the
    // entry, (-3, 0.5, 0), turned half about Y and scaled, puts its image at
    // (5, 2, 0) + (-4.5, 0.75, 0), and it keeps its colour: the floor
    // point gets what its image in the lamp's room gets (angles are kept).
    let exit = "planeright 5 2 0 0 0 0 1.5 1.5 1.5 portal=true name=dark-side\n\
                planeright -5 1.5 0 0 180 0 1 1 1 portal=true name=lamp-side";
    let lamp = Vec3::new(0.5, 2.75, 0.0);
    let (img, frame) = render_room(&dark_room(Some(exit), ""));
    let (lit, ambient) = check(&img, &frame, (lamp, 0.8), |q| {
        through_quad(q, lamp, (0.5, 3.5), 1.5)
    });
    assert!(
        lit > 300 && ambient > 100,
        "{lit} lit, {ambient} ambient pixels"
    );
}

#[test]
fn a_sphere_portal_lights_the_dark_room_floor_in_front_of_it() {
    // Doorway between spheres at (-9, 1, 0) and (6, 1, 0): the lamp's
    // image is at (6, 1, 0) + half turn of (1, 1, 0) = (5, 2, 0), and its
    // light leaves the exit sphere downwards, into the room.
    let lamp = Vec3::new(5.0, 2.0, 0.0);
    let (centre, radius) = (Vec3::new(6.0, 1.0, 0.0), 0.6);
    let predict = |q: Vec3| {
        // Distance from the sphere's centre to the segment q → V.
        let d = lamp - q;
        let s = ((centre - q).dot(d) / d.length_squared()).clamp(0.0, 1.0);
        let gap = (q + d * s - centre).length() - radius;
        if gap.abs() < 0.02 {
            Light::Edge
        } else if gap < 0.0 {
            Light::Lit
        } else {
            Light::Ambient
        }
    };
    // Pixels whose view passes the exit sphere itself are not floor.
    let (img, frame) = render_room(&dark_room(Some(SPHERES), ""));
    let eye = Vec3::from(frame.eye);
    let off_sphere = |q: Vec3| {
        let d = (q - eye).normalize();
        let s = (centre - eye).dot(d);
        (eye + d * s - centre).length() > radius + 0.02
    };
    let predict_floor = |q: Vec3| {
        if off_sphere(q) {
            predict(q)
        } else {
            Light::Edge
        }
    };
    let (lit, ambient) = check(&img, &frame, (lamp, 0.8), predict_floor);
    assert!(
        lit > 100 && ambient > 300,
        "{lit} lit, {ambient} ambient pixels"
    );
    let (img, frame) = render_room(&dark_room(Some(SPHERES), "% LightHops: 0\n"));
    let (lit, _) = check(&img, &frame, (lamp, 0.8), |q| {
        if off_sphere(q) {
            Light::Ambient
        } else {
            Light::Edge
        }
    });
    assert_eq!(lit, 0);
}
