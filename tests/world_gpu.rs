//! A live world on the GPU: after each kind of edit the renderer rewrites
//! only the buffers the world's dirty set names, keeps its pipeline, and
//! draws what the CPU reference draws of the same flat scene (parity
//! tolerance: `trace::diff::PARITY_THRESHOLD` per channel on at most
//! `PARITY_FRACTION` of the pixels).

mod common;

use scene::{LinkMapping, Placement};
use trace::RenderSettings;
use trace::diff::{PARITY_FRACTION, PARITY_THRESHOLD, diff};
use world::World;

type Edit = (&'static str, fn(&mut World));

const EDITS: [Edit; 5] = [
    ("move the sphere", |w| {
        let p = w.level().instances[2].placement;
        let moved = Placement {
            position: [p.position[0] + 1.0, p.position[1] + 0.4, p.position[2]],
            ..p
        };
        w.move_instance(2, moved).unwrap();
    }),
    ("move a portal", |w| {
        let p = w.level().instances[15].placement;
        let moved = Placement {
            rotation_deg: [0.0, 30.0, 0.0],
            ..p
        };
        w.move_instance(15, moved).unwrap();
    }),
    ("relink as a window", |w| {
        w.link(14, 15, LinkMapping::Window).unwrap();
    }),
    ("add a cube", |w| {
        let mut cube = w.level().instances[1].clone();
        cube.placement.position = [-1.0, -1.0, 6.5];
        w.add_instance(cube).unwrap();
    }),
    ("remove the sphere", |w| {
        w.remove_instance(2).unwrap();
    }),
];

#[test]
fn every_edit_reaches_the_gpu_through_the_dirty_set_alone() {
    let mut world = World::new(common::level("scene0-colour.txt"));
    let camera = world.camera();
    let s = RenderSettings {
        width: 96,
        height: 54,
        ..RenderSettings::default()
    };
    let frame = world.frame(&camera, &s).unwrap();
    world.take_dirty();
    let ctx = gpu::GpuContext::new(None).unwrap_or_else(|e| panic!("{e}"));
    // What the scene and the frame need: the edits keep to it.
    let options = gpu::KernelOptions::for_scene_and_frame(
        gpu::KernelOptions::for_scene(world.flat(), frame.fog_per_hop),
        &frame,
    );
    let mut renderer = gpu::Renderer::new(&ctx, world.flat(), options, s.width, s.height)
        .unwrap_or_else(|e| panic!("{e}"));
    let mut previous = renderer.render(&frame).unwrap().image;
    for (what, edit) in EDITS {
        edit(&mut world);
        let frame = world.frame(&camera, &s).unwrap();
        let dirty = world.take_dirty();
        assert!(!dirty.is_empty(), "{what}: an edit dirties something");
        renderer.update(world.flat(), dirty).unwrap();
        let on_gpu = renderer.render(&frame).unwrap().image;
        // Without light through portals, which the kernel does not trace yet.
        let on_cpu = trace::render(world.flat(), &frame).0;
        let d = diff(&on_gpu, &on_cpu, PARITY_THRESHOLD);
        assert!(
            d.within(PARITY_FRACTION),
            "{what}: GPU and CPU differ: {d:?}"
        );
        assert_ne!(on_gpu, previous, "{what}: the edit shows");
        assert_eq!(renderer.pipelines_built(), 1, "{what}: no new pipeline");
        previous = on_gpu;
    }
}
