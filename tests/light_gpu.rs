//! The kernel against the CPU reference on the lighting scenes, with the
//! lighting features on: shadows from a point light and from an area light
//! (stratified over the pixel's samples), mirrors (full and half), and
//! diffuse bounces (a furnace room and a lit room with a divider).
//! Tolerance: the one parity comparator (`trace::diff`, 2/255 on at most
//! `PARITY_FRACTION` of the pixels).

mod common;

use std::sync::{Mutex, MutexGuard, OnceLock};

use accel::{BuildQuality, SceneAccel};
use common::*;
use glam::DVec3;
use scene::Level;

fn gpu() -> MutexGuard<'static, GpuBackend> {
    static GPU: OnceLock<Mutex<GpuBackend>> = OnceLock::new();
    GPU.get_or_init(|| Mutex::new(GpuBackend::new()))
        .lock()
        .unwrap_or_else(|p| p.into_inner())
}

/// Renders `text` from `eye` towards `target` on both tracers and compares.
fn assert_parity(name: &str, text: &str, eye: [f64; 3], target: [f64; 3], samples: u32) {
    let level: Level = level_from_text(text);
    let accel = SceneAccel::build(&level, BuildQuality::default());
    assert_eq!(accel.origin(), DVec3::ZERO);
    let s = trace::RenderSettings {
        samples_per_pixel: samples,
        ..settings(96, 64)
    };
    let frame = world::frame(&level, &camera(eye, target, 70.0), &s, DVec3::ZERO);
    let mut g = gpu();
    let before = g.unwritten;
    let on_gpu = g.render(&accel.flat, &frame);
    let on_cpu = trace::render(&accel.flat, &frame).0;
    let d = trace::diff::diff(&on_gpu, &on_cpu, trace::diff::PARITY_THRESHOLD);
    println!(
        "{name}: {} of {} pixels differ by > 2/255 (max {})",
        d.differing, d.pixels, d.max_delta
    );
    assert_eq!(
        g.unwritten, before,
        "{name}: the kernel left pixels unwritten"
    );
    assert!(
        d.within(trace::diff::PARITY_FRACTION),
        "{name}: GPU and CPU differ: {d:?}"
    );
}

/// A floor, a square occluder above it and a light above that.
fn occluder(radius: f32) -> String {
    format!(
        "% Ambient: 0.1\n% Light: 0 4 0 0.7 0.7 0.7 {radius}\n\
         planeup 0 0 0 0 0 0 10 1 10 albedo=0.8,0.8,0.8\n\
         planeup 0 2 0 0 0 0 0.5 1 0.5 albedo=0.2,0.9,0.2\n\
         sphere 2 0.5 1 0 0 0 0.5 0.5 0.5 albedo=0.9,0.4,0.2\n"
    )
}

#[test]
fn hard_shadows_match_the_reference() {
    assert_parity(
        "hard shadow",
        &occluder(0.0),
        [2.5, 1.5, 0.5],
        [0.0, 0.0, 0.0],
        1,
    );
}

#[test]
fn area_light_penumbrae_match_the_reference() {
    assert_parity(
        "area light",
        &occluder(0.8),
        [2.5, 1.5, 0.5],
        [0.0, 0.0, 0.0],
        8,
    );
}

const OBJECTS: &str = "% Light: 0.5 3 2 1 1 1\n% Ambient: 0.15\n\
cube 1 0 3 0 0 0 0.5 0.5 0.5 albedo=0.9,0.3,0.1\n\
sphere -1 0.5 4 0 0 0 0.7 0.7 0.7 albedo=0.1,0.6,0.9\n\
planeup 0 -1 5 0 0 0 4 1 5 albedo=0.7,0.7,0.7\n\
planeback 0 1 10 0 0 0 20 20 1 albedo=0.8,0.8,0.6\n";

#[test]
fn mirrors_match_the_reference() {
    for r in ["1", "0.6"] {
        let text =
            format!("{OBJECTS}planeforward 0 0 0 0 0 0 3 2 1 albedo=0.5,0.5,0.5 mirror={r}\n");
        assert_parity(
            &format!("mirror={r}"),
            &text,
            [0.5, 0.8, 7.5],
            [0.0, 0.0, 0.0],
            1,
        );
    }
}

#[test]
fn facing_mirrors_match_the_reference_at_the_hop_limit() {
    let text = "% Terminal: 1 0 1\n% Light: 0 0 2 1 1 1\n\
        planeforward 0 0 0 0 0 0 5 5 1 albedo=0.5,0.5,0.5 mirror=1\n\
        planeback 0 0 4 0 0 0 5 5 1 albedo=0.5,0.5,0.5 mirror=0.8\n";
    assert_parity("facing mirrors", text, [0.3, 0.2, 2.0], [0.1, 0.0, 0.0], 1);
}

#[test]
fn bounces_match_the_reference() {
    let furnace = "% Ambient: 0.2\n% Light: 0 0 0 0 0 0\n% Bounces: 3\n\
         cube 0 0 0 0 0 0 3 3 3 albedo=0.7,0.7,0.7\n";
    assert_parity("furnace", furnace, [0.5, -0.3, 0.2], [2.0, 1.0, 3.0], 4);
    let lit_room = "% Ambient: 0\n% Light: -2 1 0 1 1 1\n% Bounces: 2\n\
         cube 0 0 0 0 0 0 3 3 3 albedo=0.7,0.7,0.7\n\
         cube 0 0 0 0 0 0 0.1 3 2 albedo=0.7,0.7,0.7\n";
    assert_parity("lit room", lit_room, [2.0, 0.5, 0.5], [0.0, 0.0, 0.0], 4);
}

/// A scene and frame that use none of the lighting features get a pipeline
/// without them; each feature turns its own switch on, picked from the
/// scene (mirrors), the frame (shadows, bounces) or both (light hops), and
/// the lean image equals the all-features one.
#[test]
fn lighting_switches_follow_the_scene_and_frame() {
    let plain = "% Shadows: off\n% Light: 0 4 0 0.7 0.7 0.7\n\
         planeup 0 0 0 0 0 0 10 1 10 albedo=0.8,0.8,0.8\n";
    let pair = "% Link: a b doorway\n\
         planeforward -2 1 -2 0 0 0 1 1 1 portal=true name=a\n\
         planeforward 2 1 -2 0 0 0 1 1 1 portal=true name=b\n";
    let cases = [
        (plain.to_string(), [false, false, false, false]),
        (
            plain.replace("% Shadows: off\n", ""),
            [true, false, false, false],
        ),
        (
            format!("{plain}planeforward 0 1 -2 0 0 0 3 2 1 mirror=0.5\n"),
            [false, true, false, false],
        ),
        (
            format!("% Bounces: 1\n{plain}"),
            [false, false, true, false],
        ),
        // Light hops need shadows and portals for light to pass.
        (format!("{plain}{pair}"), [false, false, false, false]),
        (
            format!("{}{pair}", plain.replace("% Shadows: off\n", "")),
            [true, false, false, true],
        ),
        (
            format!(
                "% LightHops: 0\n{}{pair}",
                plain.replace("% Shadows: off\n", "")
            ),
            [true, false, false, false],
        ),
    ];
    let g = gpu();
    for (text, [shadows, mirrors, bounces, light_hops]) in cases {
        let level = level_from_text(&text);
        let accel = SceneAccel::build(&level, BuildQuality::default());
        let frame = world::frame(
            &level,
            &camera([2.5, 1.5, 0.5], [0.0, 0.0, 0.0], 70.0),
            &settings(48, 32),
            DVec3::ZERO,
        );
        let scene_needs = gpu::KernelOptions::for_scene(&accel.flat, frame.fog_per_hop);
        let mut lean = gpu::Renderer::new(&g.ctx, &accel.flat, scene_needs, 48, 32).unwrap();
        let image = lean.render(&frame).unwrap().image;
        let o = lean.options();
        assert_eq!(
            [o.shadows, o.mirrors, o.bounces, o.light_hops],
            [shadows, mirrors, bounces, light_hops],
            "{text}"
        );
        let mut full =
            gpu::Renderer::new(&g.ctx, &accel.flat, gpu::KernelOptions::ALL, 48, 32).unwrap();
        assert_eq!(image, full.render(&frame).unwrap().image, "{text}");
    }
}

/// The dark room (`levels/dark-room.txt`) with `from` replaced by `to`.
fn dark_room_with(changes: &[(&str, &str)]) -> String {
    let mut text = std::fs::read_to_string(repo().join("levels/dark-room.txt")).unwrap();
    for (from, to) in changes {
        assert!(text.contains(from), "{from} is not in the dark room");
        text = text.replace(from, to);
    }
    text
}

const QUAD_ENTRY: &str = "planeright -5 1.5 0 0 180 0 1 1 1 portal=true name=lamp-side";
const QUAD_EXIT: &str = "planeright 5 1.5 0 0 0 0 1 1 1 portal=true name=dark-side";
const DARK_VIEW: ([f64; 3], [f64; 3]) = ([9.8, 3.8, 0.0], [6.5, 0.0, 0.0]);

/// Light through a portal pair, on the dark room: quads, spheres, and a
/// 1.5× scaled exit with an area lamp (stratified over 4 samples). A
/// kernel that ignored the chains would leave the lit patch ambient.
#[test]
fn light_through_a_portal_pair_matches_the_reference() {
    let (eye, target) = DARK_VIEW;
    assert_parity("dark room, quads", &dark_room_with(&[]), eye, target, 1);
    let spheres = dark_room_with(&[
        (
            QUAD_ENTRY,
            "portalsphere -9 1 0 0 0 0 0.6 0.6 0.6 name=lamp-side",
        ),
        (
            QUAD_EXIT,
            "portalsphere 6 1 0 0 0 0 0.6 0.6 0.6 name=dark-side",
        ),
    ]);
    assert_parity("dark room, spheres", &spheres, eye, target, 1);
    let scaled = dark_room_with(&[
        (
            QUAD_EXIT,
            "planeright 5 2 0 0 0 0 1.5 1.5 1.5 portal=true name=dark-side",
        ),
        (
            "% Light: -8 2 0 0.8 0.8 0.8",
            "% Light: -8 2 0 0.8 0.8 0.8 0.4",
        ),
    ]);
    assert_parity("dark room, scaled exit, area lamp", &scaled, eye, target, 4);
}

/// Three closed rooms in a row (x = -7, 7, 21), the lamp in the first:
/// the third is lit only along chains of two links, through both pairs.
pub fn three_rooms(light_hops: u32) -> String {
    let mut text = format!(
        "% Light: -8 2 0 0.8 0.8 0.8\n% Ambient: 0.1\n% LightHops: {light_hops}\n\
         % Link: a1 b1 doorway\n% Link: a2 b2 doorway\n"
    );
    for x in [-7.0f32, 7.0, 21.0] {
        text += &format!(
            "planeup {x} 0 0 0 0 0 3 1 3 albedo=0.8,0.8,0.8\n\
             plannedown {x} 4 0 0 0 0 3 1 3 albedo=0.9,0.9,0.9\n\
             planeright {} 2 0 0 0 0 1 2 3 albedo=0.8,0.3,0.3\n\
             planeleft {} 2 0 0 0 0 1 2 3 albedo=0.3,0.3,0.8\n\
             planeforward {x} 2 -3 0 0 0 3 2 1 albedo=0.8,0.8,0.8\n\
             planeback {x} 2 3 0 0 0 3 2 1 albedo=0.8,0.8,0.8\n",
            x - 3.0,
            x + 3.0
        );
    }
    text += "planeright -5 1.5 0 0 180 0 1 1 1 portal=true name=a1\n\
             planeright 5 1.5 0 0 0 0 1 1 1 portal=true name=b1\n\
             planeright 9 1.5 0 0 180 0 1 1 1 portal=true name=a2\n\
             planeright 19 1.5 0 0 0 0 1 1 1 portal=true name=b2\n";
    text
}

/// Light along chains of two links (the third of three rooms, reached
/// through both pairs), on both tracers; with one light hop the third
/// room is ambient only, so the two-link chains are what lights it.
#[test]
fn light_through_a_chain_of_two_pairs_matches_the_reference() {
    let (eye, target) = ([23.8, 3.8, 0.0], [20.5, 0.0, 0.0]);
    for hops in [1, 2] {
        assert_parity(
            &format!("three rooms, LightHops {hops}"),
            &three_rooms(hops),
            eye,
            target,
            1,
        );
    }
    let render = |hops| {
        let level = level_from_text(&three_rooms(hops));
        let accel = SceneAccel::build(&level, BuildQuality::default());
        let frame = world::frame(
            &level,
            &camera(eye, target, 70.0),
            &settings(96, 64),
            DVec3::ZERO,
        );
        trace::render(&accel.flat, &frame).0
    };
    let d = trace::diff::diff(&render(1), &render(2), trace::diff::PARITY_THRESHOLD);
    assert!(
        d.differing > 200,
        "two-link chains light too little of the third room: {d:?}"
    );
}
