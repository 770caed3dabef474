//! The CPU tracer's hop loop is bounded by `trace::limits::MAX_HOPS`
//! whatever hop limit a hand-built frame asks for: a ray down the axis of a
//! corridor between two facing portals never leaves, so without the bound
//! `max_hops = u32::MAX` would trace for hours.

use std::path::PathBuf;

use accel::{BuildQuality, SceneAccel};
use scene::Level;
use trace::limits::MAX_HOPS;
use trace::{Camera, RenderSettings};

/// Hops taken by the corridor's on-axis ray under a frame hop limit.
fn corridor_axis_hops(max_hops: u32) -> u32 {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../levels/corridor.txt");
    let level = Level::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let accel = SceneAccel::build(&level, BuildQuality::default());
    let camera = Camera::from_spec(&level.start_camera());
    // A 1x1 frame's only ray is the view axis, down the corridor's middle.
    let settings = RenderSettings {
        width: 1,
        height: 1,
        max_hops,
        ..RenderSettings::default()
    };
    let frame = trace::frame(&level, &camera, &settings, accel.origin());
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
