//! The render traces its coherent rays in packets (camera rays in blocks,
//! the first segment past a portal or mirror, shadow rays towards each
//! direct light) and changes no pixel by it: every pixel's f32 sum of
//! samples equals the sum of its samples traced one ray at a time
//! (`trace::render::pixel_lit`, which traces no packet), bit for bit, with
//! the same ray and portal-pixel counts, on every shipped text level but
//! the large one from its start camera (portals, rims, light through
//! portals, fog; and each with the seed's lighting, which shades its
//! plain surfaces four at a time), a mirror scene, an area light over
//! several samples and bounces.

mod common;

use accel::FlatScene;
use accel::layout::Frame;
use common::*;
use trace::LightPaths;
use trace::render::{RenderStats, Sums, pixel_lit};

/// What a view exercised: pixels whose first sample entered a portal or
/// mirror, and light paths through portals.
struct Exercised {
    portal_pixels: u64,
    paths_through_portals: usize,
}

/// Panics at the first pixel whose packet-traced sum differs from the
/// single-ray one.
fn check(name: &str, scene: &FlatScene, frame: &Frame) -> Exercised {
    let n = frame.samples_per_pixel.max(1);
    let mut sums = Sums::default();
    let mut stats = RenderStats::default();
    for k in 0..n {
        let s = sums.add_sample(scene, frame, k);
        stats.rays += s.rays;
        if k == 0 {
            stats.portal_pixels = s.portal_pixels;
        }
    }
    let lights = LightPaths::new(scene, frame);
    let mut alone = RenderStats::default();
    for y in 0..frame.height {
        for x in 0..frame.width {
            let (colour, rays, portal) = pixel_lit(scene, frame, &lights, x, y);
            let packed = sums.sums()[(y * frame.width + x) as usize] / n as f32;
            assert_eq!(
                packed.to_array().map(f32::to_bits),
                colour.to_array().map(f32::to_bits),
                "{name}: pixel ({x}, {y}) traced in packets {packed} vs alone {colour}"
            );
            alone.rays += rays;
            alone.portal_pixels += portal as u64;
        }
    }
    assert_eq!(stats, alone, "{name}: rays and portal pixels");
    let (image, render_stats) = trace::render(scene, frame);
    assert_eq!(image, sums.image(), "{name}: render's image");
    assert_eq!(render_stats, stats, "{name}: render's counts");
    Exercised {
        portal_pixels: stats.portal_pixels,
        paths_through_portals: lights.paths.iter().filter(|p| p.hops > 0).count(),
    }
}

/// A shipped level from its start camera, `samples` per pixel.
fn shipped(name: &str, width: u32, height: u32, samples: u32) -> Exercised {
    let mut world = world::World::new(level(name));
    let s = trace::RenderSettings {
        samples_per_pixel: samples,
        ..settings(width, height)
    };
    let frame = world.frame(&world.camera(), &s).unwrap();
    let seed = trace::light::seed_lighting(&frame);
    check(
        &format!("{name} with the seed's lighting"),
        world.flat(),
        &seed,
    );
    check(name, world.flat(), &frame)
}

#[test]
fn shipped_levels_render_as_their_pixels_traced_alone() {
    let mut portal_levels = 0;
    let mut light_through_portals = 0;
    for name in [
        "scene0.txt",
        "scene0-colour.txt",
        "corridor.txt",
        "dark-room.txt",
        "gun-portals.txt",
        "gun-room.txt",
        "bunny-portal.txt",
        "bunny-igea.txt",
        "bunny-closeup.txt",
    ] {
        // Sizes that are not multiples of the blocks or tiles.
        let seen = shipped(name, 75, 42, 1);
        portal_levels += (seen.portal_pixels > 0) as u32;
        light_through_portals += (seen.paths_through_portals > 0) as u32;
    }
    assert!(
        portal_levels >= 5,
        "{portal_levels} views look through portals"
    );
    assert!(
        light_through_portals >= 2,
        "{light_through_portals} levels light through portals"
    );
}

#[test]
fn several_samples_render_as_their_pixels_traced_alone() {
    shipped("dark-room.txt", 33, 21, 3);
    shipped("scene0-colour.txt", 30, 17, 2);
}

/// Objects before a half mirror and a full one under one area light, and
/// the same with bounces, several samples a pixel.
#[test]
fn mirrors_area_lights_and_bounces_render_as_their_pixels_traced_alone() {
    let objects = "% Light: 0.5 3 2 1 1 1 0.4\n% Light: -2 2 3 0.3 0.3 0.5\n\
        % Ambient: 0.15\n\
        cube 1 0 3 0 0 0 0.5 0.5 0.5 albedo=0.9,0.3,0.1\n\
        sphere -1 0.5 4 0 0 0 0.7 0.7 0.7 albedo=0.1,0.6,0.9\n\
        planeup 0 -1 5 0 0 0 4 1 5 albedo=0.7,0.7,0.7\n\
        planeback 0 1 10 0 0 0 20 20 1 albedo=0.8,0.8,0.6\n\
        planeforward -1.5 0 0 0 0 0 3 2 1 albedo=0.5,0.5,0.5 mirror=1\n\
        planeforward 1.5 0 0 0 0 0 3 2 1 albedo=0.5,0.5,0.5 mirror=0.6\n";
    for (extra, samples) in [("", 2), ("% Bounces: 2\n", 2)] {
        let level = level_from_text(&format!("{extra}{objects}"));
        let accel = accel::SceneAccel::build(&level, accel::BuildQuality::default());
        let s = trace::RenderSettings {
            samples_per_pixel: samples,
            ..settings(50, 31)
        };
        let cam = camera([0.3, 0.5, 6.0], [0.0, 0.0, 0.0], 70.0);
        let frame = world::frame(&level, &cam, &s, accel.origin());
        let seen = check(&format!("mirrors {extra:?}"), &accel.flat, &frame);
        assert!(seen.portal_pixels > 100, "the view shows the mirrors");
    }
}
