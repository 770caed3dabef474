//! The raster camera against the tracer's primary-ray convention
//! (accel::layout::Frame): a point on the ray through a pixel's centre
//! projects onto that centre, and the oblique near plane clips exactly at
//! the exit portal's plane. Positions agree to 1e-4 pixel (the frame's
//! axes are f32, so they are orthogonal only to rounding).

use accel::layout::Frame;
use glam::{DAffine3, DMat3, DVec3, DVec4, Vec3};
use raster::view::{Camera, clip_from_world, facing_away};

fn frame(width: u32, height: u32) -> Frame {
    // A camera looking along a skewed direction, 50° vertical fov.
    let forward = Vec3::new(0.3, -0.2, 1.0).normalize();
    let right = forward.cross(Vec3::Y).normalize() * -1.0;
    let up = right.cross(forward).normalize();
    let tan = (25.0f32).to_radians().tan();
    let aspect = width as f32 / height as f32;
    Frame {
        eye: [1.0, 2.0, -3.0],
        forward: forward.into(),
        right: (right * tan * aspect).into(),
        up: (up * tan).into(),
        width,
        height,
        samples_per_pixel: 1,
        ..Frame::default()
    }
}

/// Pixel coordinates (y down) of a clip-space point.
fn pixel(clip: DVec4, width: u32, height: u32) -> (f64, f64) {
    let (x, y) = (clip.x / clip.w, clip.y / clip.w);
    (
        (x + 1.0) * 0.5 * width as f64,
        (1.0 - y) * 0.5 * height as f64,
    )
}

/// The tracer's ray direction through pixel (x, y)'s centre.
fn ray(f: &Frame, x: u32, y: u32) -> DVec3 {
    let u = 2.0 * (x as f64 + 0.5) / f.width as f64 - 1.0;
    let v = 1.0 - 2.0 * (y as f64 + 0.5) / f.height as f64;
    let d = |a: [f32; 3]| DVec3::from(a.map(f64::from));
    (d(f.forward) + d(f.right) * u + d(f.up) * v).normalize()
}

#[test]
fn points_on_a_pixels_ray_project_onto_its_centre() {
    let f = frame(160, 90);
    let cam = Camera::from_frame(&f);
    let clip = clip_from_world(&cam, 1e-4, None);
    for (x, y) in [(0, 0), (159, 89), (80, 45), (13, 71)] {
        for t in [0.5, 3.0, 100.0] {
            let p = cam.eye + ray(&f, x, y) * t;
            let c = clip * p.extend(1.0);
            let (px, py) = pixel(c, f.width, f.height);
            assert!((px - (x as f64 + 0.5)).abs() < 1e-4, "x {x} t {t}: {px}");
            assert!((py - (y as f64 + 0.5)).abs() < 1e-4, "y {y} t {t}: {py}");
            let depth = c.z / c.w;
            assert!(
                depth > 0.0 && depth < 1.0,
                "reversed depth in (0, 1): {depth}"
            );
        }
    }
}

#[test]
fn a_virtual_camera_sees_the_continued_ray_at_the_same_pixel() {
    let f = frame(64, 48);
    let cam = Camera::from_frame(&f);
    let m = DAffine3::from_mat3_translation(
        DMat3::from_rotation_y(2.0) * 1.5,
        DVec3::new(10.0, -1.0, 4.0),
    );
    let virtual_cam = cam.through(&m);
    let clip = clip_from_world(&virtual_cam, 1e-4, None);
    let (x, y) = (40, 11);
    // The continued ray: from M · point along M · dir.
    let point = cam.eye + ray(&f, x, y) * 2.0;
    let beyond = m.transform_point3(point) + m.transform_vector3(ray(&f, x, y)) * 5.0;
    let (px, py) = pixel(clip * beyond.extend(1.0), f.width, f.height);
    assert!(
        (px - 40.5).abs() < 1e-4 && (py - 11.5).abs() < 1e-4,
        "({px}, {py})"
    );
}

#[test]
fn the_oblique_near_plane_clips_at_the_plane_and_keeps_depth_ordered() {
    let f = frame(64, 48);
    let cam = Camera::from_frame(&f);
    let dir = ray(&f, 30, 20);
    // A plane across the view 4 units out, tilted.
    let normal = (dir + DVec3::new(0.3, 0.1, 0.0)).normalize();
    let on_plane = cam.eye + dir * 4.0;
    let plane = facing_away(normal.extend(-normal.dot(on_plane)), cam.eye, 1.0).unwrap();
    assert!(
        plane.truncate().dot(cam.eye) + plane.w < 0.0,
        "the eye is on the clipped side"
    );
    let clip = clip_from_world(&cam, 1e-4, Some(plane));
    let depth = |t: f64| {
        let c = clip * (cam.eye + dir * t).extend(1.0);
        c.z / c.w
    };
    let t_plane = 4.0;
    assert!(
        (depth(t_plane) - 1.0).abs() < 1e-9,
        "the plane is the near plane: {}",
        depth(t_plane)
    );
    assert!(
        depth(t_plane * 0.9) > 1.0,
        "in front of the plane is clipped"
    );
    let (a, b, c) = (depth(4.5), depth(8.0), depth(1e6));
    assert!(
        1.0 > a && a > b && b > c && c >= 0.0,
        "depth decreases along the ray: {a} {b} {c}"
    );
}
