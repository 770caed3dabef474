//! The subgroup packet walk (`wgsl/packet.wgsl`, opt-in with
//! `RAYGATE_WALK=packet`) picks the same hits as the per-ray walk: the
//! same image bit for bit on views with portals, instances and a dense
//! mesh, and the CPU's within the parity tolerance. Fails where the
//! adapter has no subgroups (lavapipe has them) rather than skipping.

mod common;

use accel::{BuildQuality, SceneAccel};
use common::*;
use gpu::shader::{Walk, kernel_source_for};

fn compare(level_name: &str, cam: world::Camera, width: u32, height: u32) {
    let ctx = gpu::GpuContext::new(None).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        ctx.subgroups().is_some(),
        "the packet walk needs subgroups; {} has none",
        ctx.adapter_description()
    );
    let level = level(level_name);
    let mut accel = SceneAccel::build(&level, BuildQuality::default());
    accel.set_origin(cam.eye);
    let s = settings(width, height);
    let frame = kernel_lighting(&world::frame(&level, &cam, &s, accel.origin()));
    let image = |walk| {
        let options = gpu::KernelOptions::for_scene(&accel.flat, frame.fog_per_hop)
            .union(gpu::KernelOptions::for_frame(&frame));
        let mut r = gpu::Renderer::with_kernel(
            &ctx,
            &accel.flat,
            options,
            width,
            height,
            &kernel_source_for(walk),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        // The first dispatch compiles the kernel, which takes long for the
        // packet walk (inlined at every closest-hit call) on a busy CPU.
        r.set_submission_timeout(std::time::Duration::from_secs(600));
        r.render(&frame).unwrap_or_else(|e| panic!("{e}")).image
    };
    let packet = image(Walk::Packet);
    let per_ray = image(Walk::PerRay);
    let d = trace::diff::diff(&packet, &per_ray, 0);
    assert_eq!(
        d.differing, 0,
        "{level_name}: the packet walk differs from the per-ray walk: {d:?}"
    );
    let on_cpu = cpu_kernel_lighting(&accel.flat, &frame);
    let d = trace::diff::diff(&packet, &on_cpu, trace::diff::PARITY_THRESHOLD);
    assert!(
        d.within(trace::diff::PARITY_FRACTION),
        "{level_name}: the packet walk and the CPU differ: {d:?}"
    );
}

#[test]
fn packet_walk_matches_the_per_ray_walk_through_portals() {
    let level = level("scene0-colour.txt");
    compare(
        "scene0-colour.txt",
        world::Camera::from_spec(&level.start_camera()),
        160,
        90,
    );
    compare(
        "scene0-colour.txt",
        camera([0.0, 0.1, 7.2], [0.0, 0.0, 8.49], 60.0),
        120,
        90,
    );
}

#[test]
fn packet_walk_matches_the_per_ray_walk_on_a_dense_mesh() {
    let level = level("bunny-igea.txt");
    compare(
        "bunny-igea.txt",
        world::Camera::from_spec(&level.start_camera()),
        160,
        90,
    );
}
