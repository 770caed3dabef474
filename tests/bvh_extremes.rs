//! Levels whose top level the old builder could not build (or built deeper
//! than the traversal stack) render, on the CPU reference and on the kernel,
//! the image of the few instances the camera can see.

mod common;

use common::*;
use image::RgbaImage;
use scene::Level;

const SIZE: u32 = 32;
const N: usize = 100_000;

/// Unit cubes at `positions` (level coordinates) under one fixed light, so
/// a subset of the cubes is lit exactly as the whole level.
fn cubes(positions: impl Iterator<Item = [f64; 3]>) -> Level {
    let mut text = String::from("% Light: 0 40 -20 1 1 1\n");
    for [x, y, z] in positions {
        text.push_str(&format!("cube {x} {y} {z} 0 0 0 1 1 1\n"));
    }
    level_from_text(&text)
}

/// Renders as `raygate render` does: camera-relative, after the depth check.
fn render_level(backend: Backend, level: &Level, cam: &world::Camera) -> RgbaImage {
    let mut world = world::World::new(level.clone());
    let frame = world
        .frame(cam, &settings(SIZE, SIZE))
        .unwrap_or_else(|e| panic!("{e}"));
    backend(world.flat(), &frame)
}

/// Pixels that show a cube rather than the (black) background.
fn covered(img: &RgbaImage) -> usize {
    img.pixels().filter(|p| p.0 != [0, 0, 0, 255]).count()
}

/// `all` renders as `visible`, the instances the camera can see. Tolerance:
/// 1% of the pixels, for rays through a cube edge where two faces tie in t
/// and the tree decides which is found first; a missing or misplaced cube
/// costs far more.
fn assert_same_view(all: &Level, visible: &Level, cam: &world::Camera) {
    let got = render_level(&mut cpu, all, cam);
    let expected = render_level(&mut cpu, visible, cam);
    assert!(
        covered(&expected) > (SIZE * SIZE / 10) as usize,
        "the camera sees too little"
    );
    let d = trace::diff::diff(&got, &expected, trace::diff::PARITY_THRESHOLD);
    assert!(d.within(0.01), "{d:?}");
}

#[test]
fn a_hundred_thousand_cubes_in_a_row_render_the_first_few() {
    let row = |n: usize| cubes((0..n).map(|i| [3.0 * i as f64, 0.0, 0.0]));
    // At this distance and field of view only cubes left of x = 30 are in view.
    let cam = camera([4.5, 0.5, -10.0], [4.5, 0.0, 0.0], 40.0);
    assert_same_view(&row(N), &row(10), &cam);
}

#[test]
fn a_hundred_thousand_cubes_on_a_grid_render_the_ones_below_the_camera() {
    let side = 317;
    let at = |i: usize| [3.0 * (i % side) as f64, 0.0, 3.0 * (i / side) as f64];
    let near = |p: &[f64; 3]| (p[0] - 30.0).abs() <= 15.0 && (p[2] - 30.0).abs() <= 15.0;
    let cam = camera([30.0, 12.0, 30.0], [31.0, 0.0, 31.0], 40.0);
    assert_same_view(
        &cubes((0..N).map(at)),
        &cubes((0..N).map(at).filter(near)),
        &cam,
    );
}

#[test]
fn a_hundred_thousand_coincident_cubes_render_as_one() {
    let cam = camera([2.0, 3.0, -5.0], [0.0, 0.0, 0.0], 40.0);
    let got = render_level(&mut cpu, &cubes(std::iter::repeat_n([0.0; 3], N)), &cam);
    let one = render_level(&mut cpu, &cubes(std::iter::once([0.0; 3])), &cam);
    // Exact: every copy is the same surface, and the first one hit wins.
    assert_eq!(got, one);
}

/// The kernel shares one stack between the levels: 64 coincident cubes
/// already overflowed it, and nearly coincident ones (apart by less than f32
/// resolves, so no copy is dropped) still build a top level of median splits.
#[test]
fn coincident_cubes_render_on_the_gpu_as_on_the_cpu() {
    let cam = camera([2.0, 3.0, -5.0], [0.0, 0.0, 0.0], 40.0);
    let mut g = GpuBackend::new();
    for level in [
        cubes(std::iter::repeat_n([0.0; 3], 65)),
        cubes((0..1000).map(|i| [i as f64 * 1e-9, 0.0, 0.0])),
    ] {
        let on_gpu = render_level(&mut |s, f| g.render(s, f), &level, &cam);
        let on_cpu = render_level(&mut cpu, &level, &cam);
        let d = trace::diff::diff(&on_gpu, &on_cpu, trace::diff::PARITY_THRESHOLD);
        assert!(d.within(trace::diff::PARITY_FRACTION), "{d:?}");
        assert_eq!(g.unwritten, 0, "the kernel left pixels unwritten");
        assert!(covered(&on_cpu) > (SIZE * SIZE / 10) as usize);
    }
}
