//! The kernel's one node array (top level first, bottom levels rebased
//! after the slots reserved for it, `crates/gpu/src/renderer/buffers.rs`):
//! a top level that outgrows its slots moves every bottom level, and the
//! renderer must rebase them and the instances' roots again. Starting from
//! one instance (one top-level slot), each added instance grows the top
//! level past its slots; after each edit the GPU draws what the CPU
//! reference draws (parity tolerance: `trace::diff::PARITY_THRESHOLD` per
//! channel on at most `PARITY_FRACTION` of the pixels).

mod common;

use trace::RenderSettings;
use trace::diff::{PARITY_FRACTION, PARITY_THRESHOLD, diff};
use world::World;

#[test]
fn a_top_level_that_outgrows_its_slots_still_matches_the_cpu() {
    let text = "% Camera: 0 0.5 -4 0 0 0 60\n\
                % Light: 0 3 -3 0.9 0.9 0.9\n\
                cube 0 0 0 0 0 0 1 1 1 albedo=0.9,0.3,0.2\n";
    let mut world = World::new(common::level_from_text(text));
    let camera = world.camera();
    let s = RenderSettings {
        width: 64,
        height: 48,
        ..RenderSettings::default()
    };
    let frame = world.frame(&camera, &s).unwrap();
    world.take_dirty();
    let ctx = gpu::GpuContext::new(None).unwrap_or_else(|e| panic!("{e}"));
    let mut renderer = gpu::Renderer::new(
        &ctx,
        world.flat(),
        gpu::KernelOptions::ALL,
        s.width,
        s.height,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut previous = renderer.render(&frame).unwrap().image;
    let template = world.level().instances[0].clone();
    for i in 0..6 {
        let mut sphere = template.clone();
        sphere.placement.position = [-1.5 + 0.6 * i as f64, 0.9, -0.8];
        sphere.placement.scale = [0.25; 3];
        world.add_instance(sphere).unwrap();
        let frame = world.frame(&camera, &s).unwrap();
        let dirty = world.take_dirty();
        renderer.update(world.flat(), dirty).unwrap();
        let on_gpu = renderer.render(&frame).unwrap().image;
        let on_cpu = common::cpu(world.flat(), &frame);
        let d = diff(&on_gpu, &on_cpu, PARITY_THRESHOLD);
        assert!(
            d.within(PARITY_FRACTION),
            "after adding instance {}: GPU and CPU differ: {d:?}",
            i + 1
        );
        assert_ne!(on_gpu, previous, "instance {} shows", i + 1);
        previous = on_gpu;
    }
}
