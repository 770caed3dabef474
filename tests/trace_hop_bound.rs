//! The CPU tracer's hop loop is bounded by `trace::limits::MAX_HOPS`
//! whatever hop limit a hand-built frame asks for, and `world::frame` hands
//! both tracers a bounded limit: a ray down the axis of a corridor between
//! two facing portals never leaves, so without the bound
//! `max_hops = u32::MAX` would trace for hours.

use std::path::PathBuf;

use accel::{BuildQuality, SceneAccel};
use scene::Level;
use trace::RenderSettings;
use trace::limits::MAX_HOPS;
use world::Camera;

fn corridor() -> (Level, SceneAccel) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("levels/corridor.txt");
    let level = Level::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let accel = SceneAccel::build(&level, BuildQuality::default());
    (level, accel)
}

/// The corridor's start view as a 1x1 frame: its only ray is the view
/// axis, down the corridor's middle.
fn axis_frame(level: &Level, accel: &SceneAccel, max_hops: u32) -> accel::layout::Frame {
    let camera = Camera::from_spec(&level.start_camera());
    let settings = RenderSettings {
        width: 1,
        height: 1,
        max_hops,
        ..RenderSettings::default()
    };
    world::frame(level, &camera, &settings, accel.origin())
}

/// Hops taken by the corridor's on-axis ray in a hand-built frame whose hop
/// limit is `max_hops` (set after `world::frame`, which bounds it too).
fn corridor_axis_hops(max_hops: u32) -> u32 {
    let (level, accel) = corridor();
    let mut frame = axis_frame(&level, &accel, 0);
    frame.max_hops = max_hops;
    let ray = trace::primary_ray(&frame, 0, 0, 0);
    let (_, stats) = trace::trace_path(&accel.flat, &frame, ray, |_| {});
    stats.hops
}

#[test]
fn a_hop_limit_below_the_bound_is_honoured() {
    // The scenario loops: it reaches whatever limit it is given.
    assert_eq!(corridor_axis_hops(7), 7);
}

#[test]
fn the_hop_loop_stops_at_the_bound_whatever_the_frame_asks() {
    // Just over the bound first: without the clamp this fails fast (one
    // hop too many) instead of hanging on the u32::MAX case below.
    assert_eq!(corridor_axis_hops(MAX_HOPS + 1), MAX_HOPS);
    assert_eq!(corridor_axis_hops(u32::MAX), MAX_HOPS);
}

#[test]
fn frames_carry_a_bounded_hop_limit_to_both_tracers() {
    let (level, accel) = corridor();
    assert_eq!(axis_frame(&level, &accel, 7).max_hops, 7);
    assert_eq!(axis_frame(&level, &accel, u32::MAX).max_hops, MAX_HOPS);
}
