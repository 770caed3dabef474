//! The per-frame parameters (`accel::layout::Frame`) both tracers render.

use accel::layout::{Frame, Light, MAX_LIGHTS, MAX_SAMPLES_PER_PIXEL};
use glam::DVec3;
use scene::Level;
use trace::RenderSettings;

use crate::Camera;

/// The frame both tracers render. World coordinates are taken relative to
/// `origin` (the flat scene's origin), in f64, before rounding to f32.
/// The sample count is clamped into 1..=[`MAX_SAMPLES_PER_PIXEL`] and the
/// hop limit to [`trace::limits::MAX_HOPS`], so both tracers get the same
/// bounded frame; callers that take them from a user reject values outside
/// those ranges first.
pub fn frame(level: &Level, camera: &Camera, settings: &RenderSettings, origin: DVec3) -> Frame {
    let f32x3 = |v: DVec3| v.as_vec3().to_array();
    let (right, up) = camera.basis();
    let half_height = (camera.fov_deg.to_radians() * 0.5).tan();
    let aspect = settings.width as f64 / settings.height.max(1) as f64;
    let mut lights = [Light::default(); MAX_LIGHTS];
    for (dst, src) in lights.iter_mut().zip(&level.lights) {
        dst.position = f32x3(src.position - origin);
        dst.colour = src.colour.to_array();
        dst.radius = src.radius;
    }
    Frame {
        eye: f32x3(camera.eye - origin),
        max_hops: trace::limits::bounded_hops(settings.max_hops),
        forward: f32x3(camera.forward),
        width: settings.width,
        right: f32x3(right * half_height * aspect),
        height: settings.height,
        up: f32x3(up * half_height),
        light_count: light_count(level),
        fog_colour: level.fog.colour.to_array(),
        fog_per_hop: level.fog.per_hop,
        terminal_colour: level.terminal.to_array(),
        ambient: level.ambient,
        t_min_relative: settings.t_min_relative,
        t_min_absolute: settings.t_min_absolute,
        samples_per_pixel: settings.samples_per_pixel.clamp(1, MAX_SAMPLES_PER_PIXEL),
        edge_tolerance: settings.edge_tolerance,
        shadows: level.shadows as u32,
        light_hops: level.light_hops.min(scene::limits::MAX_LIGHT_HOPS),
        bounces: level.bounces.min(scene::limits::MAX_BOUNCES),
        _pad: 0,
        lights,
    }
}

/// The level's light count: never past [`MAX_LIGHTS`], which every loader
/// refuses; a level built by hand with more is a bug, not a smaller image.
fn light_count(level: &Level) -> u32 {
    assert!(
        level.lights.len() <= MAX_LIGHTS,
        "a level holds at most {MAX_LIGHTS} lights, this one {}",
        level.lights.len()
    );
    level.lights.len() as u32
}
