//! The ray query follows the tracer's own path: for every pixel of a view
//! through both portals of scene0-colour, the query of that pixel's primary
//! ray ends where the tracer's pixel does.
//!
//! "Agrees" means, per pixel (one sample): the query has as many segments as
//! the tracer traced rays; a path ending in a miss has the fog colour, one at
//! the hop limit the terminal colour, both exactly; a path ending on a surface
//! has the colour the tracer's shading gives the query's last hit (its
//! instance's albedo times the light at its point and normal), within one
//! 8-bit step per channel (the point and normal pass through f64 level
//! coordinates and back, which can move the last bit).

use std::collections::HashSet;
use std::path::Path;

use accel::{BuildQuality, SceneAccel};
use glam::Vec3;
use scene::Level;
use trace::light::{LightPaths, SampleId, lit};
use trace::query::{LevelCoords, PathEnd, query_flat};
use trace::render::{pixel, to_rgba8};
use trace::{RenderSettings, primary_ray};
use world::Camera;

fn level(name: &str) -> Level {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("levels")
        .join(name);
    Level::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn query_ends_where_the_traced_pixel_ends_through_both_portals() {
    let level = level("scene0-colour.txt");
    let mut accel = SceneAccel::build(&level, BuildQuality::default());
    let eye = scene::unity::point([-3.5, 1.2, 4.5]);
    let camera = Camera::look_at(eye, scene::unity::point([-3.5, 0.0, 9.0]), 90.0);
    accel.set_origin(eye);
    let coords = LevelCoords {
        origin: accel.origin(),
        frame: scene::LevelFrame::Unity,
    };
    let portals: HashSet<u32> = (0..level.instances.len() as u32)
        .filter(|&i| level.instances[i as usize].is_portal)
        .collect();
    let mut ends = HashSet::new();
    let mut entered = HashSet::new();
    for max_hops in [0, 1, 16] {
        let settings = RenderSettings {
            width: 48,
            height: 32,
            max_hops,
            ..RenderSettings::default()
        };
        let frame = world::frame(&level, &camera, &settings, accel.origin());
        for y in 0..frame.height {
            for x in 0..frame.width {
                let (colour, rays, _) = pixel(&accel.flat, &frame, x, y);
                let ray = primary_ray(&frame, x, y, 0);
                let path = query_flat(&accel.flat, &frame, coords, ray, max_hops);
                let at = format!("pixel ({x}, {y}), max_hops {max_hops}");
                assert_eq!(path.segments.len() as u64, rays, "{at}: segment count");
                let last = path.segments.last().expect("a path has a segment");
                let expected = match path.end {
                    PathEnd::Miss => Vec3::from(frame.fog_colour),
                    PathEnd::HopLimit => Vec3::from(frame.terminal_colour),
                    PathEnd::Surface => {
                        let hit = last.hit.expect("a surface end has a hit");
                        assert!(!hit.portal, "{at}: ends on a portal");
                        let albedo = Vec3::from(accel.flat.instances[hit.instance as usize].albedo);
                        let point = coords.point_to_flat(hit.point);
                        let normal = coords.direction_to_flat(hit.normal);
                        let lights = LightPaths::new(&accel.flat, &frame);
                        albedo
                            * lit(
                                &accel.flat,
                                &frame,
                                &lights,
                                point,
                                normal,
                                SampleId::SINGLE,
                            )
                    }
                };
                let (got, want) = (to_rgba8(colour), to_rgba8(expected));
                for c in 0..3 {
                    assert!(
                        got[c].abs_diff(want[c]) <= 1,
                        "{at}: tracer {got:?}, query's end {want:?} ({:?})",
                        path.end
                    );
                }
                ends.insert(path.end.as_str());
                for s in &path.segments {
                    if let Some(h) = s.hit.filter(|h| h.portal) {
                        assert!(portals.contains(&h.instance), "{at}");
                        entered.insert(h.instance);
                    }
                }
            }
        }
    }
    assert!(
        ends.contains("surface") && ends.contains("hop-limit"),
        "{ends:?}"
    );
    assert_eq!(entered, portals, "the view enters both portals");
}

/// The render origin is only a change of coordinates: the same ray queried
/// from a flat scene centred at the eye and from one centred far away gives
/// the same path in level coordinates (within f32 rounding at that distance).
#[test]
fn the_render_origin_does_not_change_the_path() {
    let level = level("scene0-colour.txt");
    let eye = glam::DVec3::new(0.0, 0.3, 2.5);
    let dir = glam::DVec3::new(0.05, -0.02, 1.0);
    let paths: Vec<_> = [
        scene::unity::point(eye.to_array()),
        glam::DVec3::new(40.0, -3.0, 25.0),
    ]
    .into_iter()
    .map(|origin| {
        let mut accel = SceneAccel::build(&level, BuildQuality::default());
        accel.set_origin(origin);
        let camera = Camera::look_at(origin, origin + glam::DVec3::NEG_Z, 60.0);
        let frame = world::frame(&level, &camera, &RenderSettings::default(), origin);
        let coords = LevelCoords {
            origin,
            frame: scene::LevelFrame::Unity,
        };
        trace::query::query(&accel.flat, &frame, coords, eye, dir, 16)
    })
    .collect();
    let (a, b) = (&paths[0], &paths[1]);
    assert_eq!(a.end, b.end);
    assert_eq!(a.segments.len(), 2, "{a:?}");
    assert_eq!(a.segments.len(), b.segments.len());
    for (s, t) in a.segments.iter().zip(&b.segments) {
        let (hs, ht) = (s.hit.unwrap(), t.hit.unwrap());
        assert_eq!(hs.instance, ht.instance);
        assert!(
            (s.origin - t.origin).abs().max_element() < 1e-4,
            "{s:?} {t:?}"
        );
        assert!(
            (hs.point - ht.point).abs().max_element() < 1e-4,
            "{s:?} {t:?}"
        );
    }
    assert!((a.segments[0].origin - eye).length() < 1e-6);
}
