//! The WGSL kernel on glTF levels: every shipped level written as `.glb`
//! and read back, and that written back as text, renders on the kernel
//! exactly as its text version does (0 pixels over the parity threshold),
//! and within the GPU parity tolerance of the CPU tracer's image of the
//! text level.

mod common;

use accel::{BuildQuality, SceneAccel};
use image::RgbaImage;
use scene::Level;
use scene::gltf::{NoFiles, parse_bytes, to_glb};
use trace::diff::{PARITY_THRESHOLD, diff, matches};
use world::Camera;

fn render(backend: common::Backend, level: &Level) -> RgbaImage {
    let camera = Camera::from_spec(&level.start_camera());
    let accel = SceneAccel::build(level, BuildQuality::default());
    common::render(backend, level, &accel, &camera, &common::settings(160, 90))
}

#[test]
fn shipped_levels_render_identically_as_glb_on_the_kernel() {
    let mut gpu = common::GpuBackend::new();
    let mut kernel = |s: &accel::FlatScene, f: &accel::layout::Frame| gpu.render(s, f);
    let mut levels: Vec<_> = std::fs::read_dir(common::repo().join("levels"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "txt"))
        .collect();
    levels.sort();
    for path in levels {
        let text = Level::load(&path).unwrap();
        let glb = parse_bytes(&to_glb(&text).unwrap(), "t.glb", &mut NoFiles).unwrap();
        // And back to text: its models are the shipped ones, by name.
        let models = common::repo().join("levels/models");
        let back = Level::parse(&world::level_text(&glb), "back.txt", &models).unwrap();
        let a = render(&mut kernel, &text);
        for other in [&glb, &back] {
            let d = diff(&a, &render(&mut kernel, other), PARITY_THRESHOLD);
            assert_eq!(d.differing, 0, "{}: {d:?}", path.display());
        }
        let b = render(&mut kernel, &glb);
        let cpu = render(&mut common::cpu, &text);
        assert!(
            matches(&b, &cpu),
            "{}: {:?}",
            path.display(),
            diff(&b, &cpu, PARITY_THRESHOLD)
        );
    }
    assert_eq!(gpu.unwritten, 0);
}
