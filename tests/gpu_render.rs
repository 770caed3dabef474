//! The kernel on a real adapter against the CPU reference tracer.
//!
//! These tests need a GPU adapter and FAIL when there is none (CI has
//! Mesa's lavapipe): a missing driver must not look like a pass.

use std::sync::{Mutex, OnceLock};

use accel::layout::Frame;
use accel::{BuildQuality, FlatScene, Merge, SceneAccel};
use glam::{DAffine3, DMat3, DVec3, Vec3};
use gpu::renderer::{POISON_RGBA, check_scene};
use gpu::{GpuContext, GpuError, KernelOptions, Renderer};
use image::RgbaImage;
use scene::{Fog, Instance, Level, Mesh, PointLight, PortalLink};
use trace::RenderSettings;
use world::Camera;

/// One device for the whole test binary; tests take turns on it (the CPU
/// adapter has few cores and the parity checks time both tracers).
fn gpu() -> std::sync::MutexGuard<'static, GpuContext> {
    static CTX: OnceLock<Mutex<GpuContext>> = OnceLock::new();
    CTX.get_or_init(|| {
        let ctx = GpuContext::new(None).unwrap_or_else(|e| {
            panic!("GPU tests need an adapter (they fail rather than skip): {e}")
        });
        eprintln!("adapter: {}", ctx.adapter_description());
        Mutex::new(ctx)
    })
    .lock()
    .unwrap_or_else(|p| p.into_inner())
}

/// A unit cube with flat faces (24 vertices).
fn cube() -> Mesh {
    let mut m = Mesh::default();
    let faces: [(Vec3, Vec3, Vec3); 6] = [
        (Vec3::X, Vec3::Y, Vec3::Z),
        (Vec3::NEG_X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::Z, Vec3::X),
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::Y, Vec3::X),
    ];
    for (n, a, b) in faces {
        let base = m.positions.len() as u32;
        for (s, t) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            m.positions.push(0.5 * (n + a * s + b * t));
            m.normals.push(n);
        }
        // Counter-clockwise seen from outside.
        let (i0, i1, i2, i3) = (base, base + 1, base + 2, base + 3);
        if a.cross(b).dot(n) > 0.0 {
            m.triangles.push([i0, i1, i2]);
            m.triangles.push([i0, i2, i3]);
        } else {
            m.triangles.push([i0, i2, i1]);
            m.triangles.push([i0, i3, i2]);
        }
    }
    m
}

/// A unit quad in the XY plane facing +Z.
fn quad() -> Mesh {
    Mesh {
        positions: vec![
            Vec3::new(-0.5, -0.5, 0.0),
            Vec3::new(0.5, -0.5, 0.0),
            Vec3::new(0.5, 0.5, 0.0),
            Vec3::new(-0.5, 0.5, 0.0),
        ],
        normals: vec![Vec3::Z; 4],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
    }
}

fn place(mesh: usize, at: DVec3, yaw_deg: f64, scale: DVec3, albedo: Vec3) -> Instance {
    Instance {
        mesh,
        world_from_object: DAffine3::from_scale_rotation_translation(
            scale,
            glam::DQuat::from_rotation_y(yaw_deg.to_radians()),
            at,
        ),
        placement: scene::Placement {
            position: [at.x, at.y, -at.z],
            rotation_deg: [0.0, -yaw_deg, 0.0],
            scale: scale.to_array(),
        },
        albedo,
        is_portal: false,
        tint: 0.0,
        mirror: 0.0,
        name: None,
        line: 0,
    }
}

/// Floor, two cubes and a linked portal pair (one tinted), two lights and
/// per-hop fog: every feature the kernel has.
fn tiny_level(with_portals: bool) -> Level {
    let mut instances = vec![
        place(
            0,
            DVec3::new(0.0, -1.1, -5.0),
            0.0,
            DVec3::new(12.0, 0.2, 14.0),
            Vec3::splat(0.8),
        ),
        place(
            0,
            DVec3::new(-1.5, -0.5, -4.0),
            20.0,
            DVec3::splat(1.0),
            Vec3::new(0.9, 0.2, 0.1),
        ),
        place(
            0,
            DVec3::new(3.5, -0.4, -9.5),
            35.0,
            DVec3::splat(1.2),
            Vec3::new(0.1, 0.3, 0.9),
        ),
        place(
            0,
            DVec3::new(-3.0, 0.0, -11.0),
            0.0,
            DVec3::new(1.0, 2.0, 1.0),
            Vec3::new(0.2, 0.8, 0.2),
        ),
    ];
    let mut links = Vec::new();
    if with_portals {
        let mut a = place(
            1,
            DVec3::new(0.6, 0.0, -3.0),
            0.0,
            DVec3::new(1.4, 1.8, 1.0),
            Vec3::ONE,
        );
        a.is_portal = true;
        a.tint = 0.5;
        let mut b = place(
            1,
            DVec3::new(1.0, 0.0, -9.0),
            90.0,
            DVec3::new(1.4, 1.8, 1.0),
            Vec3::ONE,
        );
        b.is_portal = true;
        instances.push(a);
        instances.push(b);
        links.push(PortalLink {
            a: 4,
            b: 5,
            mapping: scene::LinkMapping::Doorway,
            rotation: PortalLink::doorway_rotation(),
        });
    }
    Level {
        name: "tiny".into(),
        meshes: vec![cube(), quad()],
        mesh_names: vec!["cube".into(), "quad".into()],
        instances,
        links,
        lights: vec![
            PointLight {
                position: DVec3::new(-2.0, 2.5, -2.0),
                colour: Vec3::new(0.9, 0.85, 0.8),
                radius: 0.0,
            },
            PointLight {
                position: DVec3::new(3.0, 1.5, -8.0),
                colour: Vec3::new(0.3, 0.3, 0.5),
                radius: 0.0,
            },
        ],
        ambient: 0.1,
        fog: Fog {
            colour: Vec3::new(0.3, 0.4, 0.5),
            per_hop: if with_portals { 0.1 } else { 0.0 },
        },
        terminal: Vec3::new(1.0, 1.0, 0.0),
        camera: None,
        portal_size: None,
        shadows: false,
        light_hops: 0,
        bounces: 0,
        portal_rim: None,
        frame: scene::LevelFrame::Unity,
    }
}

fn frame_for(level: &Level, accel: &SceneAccel, width: u32, height: u32) -> Frame {
    let camera = Camera::look_at(DVec3::new(0.3, 0.2, 1.5), DVec3::new(0.3, -0.3, -4.0), 60.0);
    let settings = RenderSettings {
        width,
        height,
        max_hops: 4,
        ..RenderSettings::default()
    };
    world::frame(level, &camera, &settings, accel.origin())
}

/// The project's parity rule (`trace::diff`): at most 0.1% of pixels
/// differ by more than 2/255.
fn assert_parity(gpu: &RgbaImage, cpu: &RgbaImage, what: &str) {
    let d = trace::diff::diff(gpu, cpu, trace::diff::PARITY_THRESHOLD);
    if !d.within(trace::diff::PARITY_FRACTION) {
        let dir = std::env::temp_dir();
        let _ = gpu.save(dir.join(format!("raygate-{what}-gpu.png")));
        let _ = cpu.save(dir.join(format!("raygate-{what}-cpu.png")));
        panic!(
            "{what}: {} of {} pixels differ by more than {}/255; images in {}",
            d.differing,
            d.pixels,
            trace::diff::PARITY_THRESHOLD,
            dir.display()
        );
    }
}

fn assert_all_written(image: &RgbaImage) {
    let unwritten = image
        .pixels()
        .filter(|p| p.0 == POISON_RGBA || p.0[3] != 255)
        .count();
    assert_eq!(
        unwritten, 0,
        "{unwritten} pixels were not written by the kernel"
    );
}

#[test]
fn gpu_matches_cpu_on_a_tiny_portal_scene() {
    let ctx = gpu();
    let level = tiny_level(true);
    let accel = SceneAccel::build(&level, BuildQuality::default());
    let frame = frame_for(&level, &accel, 96, 64);
    let options = KernelOptions::for_scene(&accel.flat, frame.fog_per_hop);
    // Portals, fog and tint, on flat-shaded meshes only, the touching
    // walls merged.
    assert_eq!(
        options,
        KernelOptions {
            portals: true,
            fog: true,
            tint: true,
            merged: true,
            ..KernelOptions::NONE
        }
    );
    let mut renderer = Renderer::new(&ctx, &accel.flat, options, 96, 64).expect("renderer");
    let out = renderer.render(&frame).expect("render");
    let (cpu, stats) = trace::render(&accel.flat, &frame);
    assert_all_written(&out.image);
    assert_parity(&out.image, &cpu, "tiny-portals");
    assert!(
        stats.portal_pixels > 0,
        "the view should look through the portal"
    );
    let close = |g: u64, c: u64| g.abs_diff(c) as f64 <= 0.002 * c as f64 + 2.0;
    assert!(
        close(out.rays, stats.rays),
        "rays: GPU {} CPU {}",
        out.rays,
        stats.rays
    );
    assert!(
        close(out.portal_pixels, stats.portal_pixels),
        "portal pixels: GPU {} CPU {}",
        out.portal_pixels,
        stats.portal_pixels
    );
    assert!(out.wall_ms > 0.0);
}

#[test]
fn gpu_matches_cpu_without_portals_and_features_off() {
    let ctx = gpu();
    let level = tiny_level(false);
    // Unmerged, so that every feature is off (merged, its touching boxes
    // would need MERGED).
    let accel = SceneAccel::build_with(&level, BuildQuality::default(), Merge::None);
    let frame = frame_for(&level, &accel, 64, 40);
    let options = KernelOptions::for_scene(&accel.flat, frame.fog_per_hop);
    assert_eq!(options, KernelOptions::NONE);
    let mut lean = Renderer::new(&ctx, &accel.flat, options, 64, 40).expect("renderer");
    let lean_out = lean.render(&frame).expect("render");
    let mut full = Renderer::new(&ctx, &accel.flat, KernelOptions::ALL, 64, 40).expect("renderer");
    let full_out = full.render(&frame).expect("render");
    let (cpu, stats) = trace::render(&accel.flat, &frame);
    assert_all_written(&lean_out.image);
    assert!(
        lean_out.image == full_out.image,
        "override constants changed the image"
    );
    assert_parity(&lean_out.image, &cpu, "tiny-plain");
    assert_eq!(lean_out.portal_pixels, 0);
    assert_eq!(stats.portal_pixels, 0);
}

#[test]
fn every_pixel_is_written_at_sizes_that_are_not_workgroup_multiples() {
    let ctx = gpu();
    let level = tiny_level(true);
    let accel = SceneAccel::build(&level, BuildQuality::default());
    let mut renderer =
        Renderer::new(&ctx, &accel.flat, KernelOptions::ALL, 37, 23).expect("renderer");
    for (w, h) in [(37, 23), (1, 1), (9, 17), (37, 23)] {
        let out = renderer
            .render(&frame_for(&level, &accel, w, h))
            .expect("render");
        assert_eq!(out.image.dimensions(), (w, h));
        assert_all_written(&out.image);
    }
    assert_eq!(
        renderer.output_generation(),
        3,
        "each size change recreates the texture once"
    );
}

#[test]
fn relinking_and_moving_rewrite_buffers_without_new_pipelines() {
    let ctx = gpu();
    let level = tiny_level(true);
    let mut accel = SceneAccel::build(&level, BuildQuality::default());
    let (w, h) = (64, 48);
    let mut renderer =
        Renderer::new(&ctx, &accel.flat, KernelOptions::ALL, w, h).expect("renderer");
    let before = renderer
        .render(&frame_for(&level, &accel, w, h))
        .expect("render");
    assert_eq!(renderer.pipelines_built(), 1);

    // Window mapping instead of the doorway.
    accel.relink(vec![(4, 5, DMat3::IDENTITY)]);
    renderer.update_links(&accel.flat).expect("update links");
    let frame = frame_for(&level, &accel, w, h);
    let relinked = renderer.render(&frame).expect("render");
    assert_eq!(
        renderer.pipelines_built(),
        1,
        "relinking rebuilt the pipeline"
    );
    assert!(relinked.image != before.image, "relinking changed nothing");
    assert_parity(
        &relinked.image,
        &trace::render(&accel.flat, &frame).0,
        "relinked",
    );

    // Move the red cube into view of the portal's far side.
    let moved = DAffine3::from_translation(DVec3::new(0.5, -0.5, -7.0));
    accel.move_instance(1, moved);
    renderer
        .update_instances(&accel.flat)
        .expect("update instances");
    renderer.update_tlas(&accel.flat).expect("update tlas");
    let frame = frame_for(&level, &accel, w, h);
    let after = renderer.render(&frame).expect("render");
    assert_eq!(renderer.pipelines_built(), 1);
    assert_parity(&after.image, &trace::render(&accel.flat, &frame).0, "moved");

    // Unlinking entirely also keeps the pipeline (PORTALS stays on).
    accel.relink(Vec::new());
    renderer.update_dynamic(&accel.flat).expect("update");
    let frame = frame_for(&level, &accel, w, h);
    let unlinked = renderer.render(&frame).expect("render");
    assert_eq!(renderer.pipelines_built(), 1);
    assert_eq!(unlinked.portal_pixels, 0);
    assert_parity(
        &unlinked.image,
        &trace::render(&accel.flat, &frame).0,
        "unlinked",
    );
}

#[test]
fn a_scene_that_needs_more_features_gets_a_covering_pipeline() {
    let ctx = gpu();
    let plain = tiny_level(false);
    let accel = SceneAccel::build(&plain, BuildQuality::default());
    let options = KernelOptions::for_scene(&accel.flat, 0.0);
    let mut renderer = Renderer::new(&ctx, &accel.flat, options, 48, 32).expect("renderer");
    // Now link two cubes: the lean pipeline would shade them as walls.
    let mut accel = accel;
    accel.relink(vec![(1, 2, PortalLink::doorway_rotation())]);
    renderer.update_links(&accel.flat).expect("update links");
    let frame = frame_for(&plain, &accel, 48, 32);
    let out = renderer.render(&frame).expect("render");
    assert!(renderer.options().portals);
    assert_parity(
        &out.image,
        &trace::render(&accel.flat, &frame).0,
        "late-portals",
    );
}

#[test]
fn an_empty_scene_renders_fog_everywhere() {
    let ctx = gpu();
    let mut level = tiny_level(false);
    level.instances.clear();
    let accel = SceneAccel::build(&level, BuildQuality::default());
    let frame = frame_for(&level, &accel, 16, 16);
    let fog = trace::render::to_rgba8(Vec3::from(frame.fog_colour));
    for flat in [accel.flat.clone(), FlatScene::default()] {
        let mut renderer =
            Renderer::new(&ctx, &flat, KernelOptions::ALL, 16, 16).expect("renderer");
        let out = renderer.render(&frame).expect("render");
        // The GPU's unorm store may round a .5 tie the other way.
        let near = |p: &image::Rgba<u8>| p.0.iter().zip(fog).all(|(a, b)| a.abs_diff(b) <= 1);
        assert!(
            out.image.pixels().all(near),
            "an empty scene is not all fog"
        );
        assert_eq!(out.rays, 256);
    }
}

#[test]
fn timestamps_are_reported_where_the_device_has_them() {
    let ctx = gpu();
    let level = tiny_level(true);
    let accel = SceneAccel::build(&level, BuildQuality::default());
    let mut renderer =
        Renderer::new(&ctx, &accel.flat, KernelOptions::ALL, 32, 32).expect("renderer");
    let out = renderer
        .render(&frame_for(&level, &accel, 32, 32))
        .expect("render");
    eprintln!(
        "{}: timestamps {}, gpu {:?} ms, wall {:.2} ms",
        ctx.adapter_description(),
        ctx.has_timestamps(),
        out.gpu_ms,
        out.wall_ms
    );
    if ctx.has_timestamps() {
        let ms = out.gpu_ms.expect("TIMESTAMP_QUERY but no GPU time");
        assert!(ms > 0.0 && ms < 60_000.0, "implausible GPU time {ms} ms");
    } else {
        assert!(out.gpu_ms.is_none());
    }
}

#[test]
fn the_poison_clear_is_timed_apart_from_the_dispatches() {
    let ctx = gpu();
    let level = tiny_level(true);
    let accel = SceneAccel::build(&level, BuildQuality::default());
    let frame = frame_for(&level, &accel, 32, 32);
    let mut renderer =
        Renderer::new(&ctx, &accel.flat, KernelOptions::ALL, 32, 32).expect("renderer");
    let poisoned = renderer.render(&frame).expect("render");
    renderer.poison = false;
    let clean = renderer.render(&frame).expect("render");
    assert!(
        clean.poison_gpu_ms.is_none(),
        "no clear, yet {:?}",
        clean.poison_gpu_ms
    );
    assert_eq!(clean.check_ms, 0.0, "no poison, nothing to scan for");
    if ctx.has_timestamps() {
        let ms = poisoned
            .poison_gpu_ms
            .expect("TIMESTAMP_QUERY but no clear time");
        assert!(ms > 0.0 && ms < 60_000.0, "implausible clear time {ms} ms");
        let dispatch = poisoned.gpu_ms.expect("TIMESTAMP_QUERY but no GPU time");
        assert!(dispatch > 0.0, "the dispatch's own time {dispatch} ms");
    } else {
        assert!(poisoned.poison_gpu_ms.is_none());
    }
}

#[test]
fn too_deep_bvh_is_rejected_before_upload() {
    let ctx = gpu();
    let level = tiny_level(false);
    let mut flat = SceneAccel::build(&level, BuildQuality::default()).flat;
    flat.blas_depth = gpu::shader::STACK_SIZE + 1;
    let err = Renderer::new(&ctx, &flat, KernelOptions::ALL, 8, 8).unwrap_err();
    assert!(matches!(err, GpuError::BvhTooDeep { .. }), "{err}");
    assert!(err.to_string().contains("exceeds STACK_SIZE 64"), "{err}");
    // Each level fits alone, but the shared stack holds both at once.
    let half = gpu::shader::STACK_SIZE / 2;
    flat.tlas_depth = half + 1;
    flat.blas_depth = half;
    let err = Renderer::new(&ctx, &flat, KernelOptions::ALL, 8, 8).unwrap_err();
    assert!(matches!(err, GpuError::BvhTooDeep { .. }), "{err}");
}

#[test]
fn bad_image_sizes_are_errors() {
    let ctx = gpu();
    let flat = FlatScene::default();
    let max = ctx.device.limits().max_texture_dimension_2d;
    for (w, h) in [(0, 8), (8, 0), (max + 1, 8)] {
        let err = Renderer::new(&ctx, &flat, KernelOptions::ALL, w, h).unwrap_err();
        assert!(matches!(err, GpuError::BadImageSize { .. }), "{err}");
    }
    let mut renderer = Renderer::new(&ctx, &flat, KernelOptions::ALL, 8, 8).expect("renderer");
    assert!(renderer.resize(0, 0).is_err());
    assert_eq!(renderer.size(), (8, 8));
}

/// Limits are checked on the CPU with the scene's real byte sizes, so an
/// oversized scene is a clear error naming the limit, never a wgpu panic.
/// Every scene array is a texture (`gpu::texels`): its rows are what a
/// device limits.
#[test]
fn oversized_scenes_name_the_limit_without_a_gpu() {
    let level = tiny_level(true);
    let flat = SceneAccel::build(&level, BuildQuality::default()).flat;
    // Texture arrays are rows of 4096 texels: 3000 triangles (9000 texels)
    // take three, one more than a device with 2-texel-high textures has.
    let mut many = flat.clone();
    many.triangles.resize(3000, Default::default());
    many.normals.resize(3000, Default::default());
    let limits = wgpu::Limits {
        max_texture_dimension_2d: 2,
        ..wgpu::Limits::default()
    };
    let err = check_scene(&limits, &many).unwrap_err().to_string();
    assert!(err.contains("triangles array is 144000 bytes"), "{err}");
    assert!(err.contains("max_texture_dimension_2d"), "{err}");
    assert!(err.contains("is 131072 bytes"), "two rows of 65536: {err}");

    assert!(check_scene(&wgpu::Limits::default(), &flat).is_ok());
}

#[test]
fn oversized_updates_are_errors_on_the_device() {
    let ctx = gpu();
    let level = tiny_level(true);
    let mut flat = SceneAccel::build(&level, BuildQuality::default()).flat;
    let mut renderer = Renderer::new(&ctx, &flat, KernelOptions::ALL, 8, 8).expect("renderer");
    // The instances are a texture of rows of 4096 texels of 16 bytes.
    let limit = u64::from(ctx.device.limits().max_texture_dimension_2d) * 4096 * 16;
    // One more instance than the texture can hold, where that is few
    // enough to build on the host: the update is refused before any
    // texture is made.
    let per = std::mem::size_of::<accel::layout::Instance>() as u64;
    if limit / per < 4_000_000 {
        flat.instances = vec![flat.instances[0]; (limit / per + 1) as usize];
        let err = renderer.update_instances(&flat).unwrap_err();
        assert!(
            matches!(
                err,
                GpuError::SceneTooLarge {
                    array: "instances",
                    ..
                }
            ),
            "{err}"
        );
    }
    // Growing within the limits recreates the texture and keeps rendering:
    // 600 instances take two rows where the level's took one.
    flat.instances = vec![flat.instances[0]; 600];
    renderer.update_instances(&flat).expect("grow");
}

/// A backend with no adapters (Metal and DX12 do not exist on Linux) gives
/// the how-to-get-an-adapter message.
#[cfg(target_os = "linux")]
#[test]
fn a_backend_without_adapters_says_how_to_get_one() {
    let err = GpuContext::new(Some("metal")).unwrap_err();
    assert!(matches!(err, GpuError::NoAdapter { .. }), "{err}");
    let msg = err.to_string();
    assert!(msg.starts_with("no GPU adapter found"), "{msg}");
    assert!(
        msg.contains("mesa-vulkan-drivers") && msg.contains("WGPU_BACKEND=gl"),
        "{msg}"
    );
    let report = gpu::describe_adapters(Some("metal"));
    assert!(report.contains("no GPU adapter found"), "{report}");
}

#[test]
fn info_report_names_the_chosen_adapter_and_its_limits() {
    let ctx = gpu();
    let report = gpu::describe_adapters(None);
    eprintln!("{report}");
    assert!(report.contains("chosen: "), "{report}");
    assert!(report.contains(&ctx.info.name), "{report}");
    for key in [
        "max_storage_buffer_binding_size",
        "max_storage_buffers_per_shader_stage",
        "max_buffer_size",
        "max_compute_workgroup_size_x",
        "max_compute_workgroup_size_y",
        "max_compute_invocations_per_workgroup",
        "TIMESTAMP_QUERY",
    ] {
        assert!(report.contains(key), "{key} missing from:\n{report}");
    }
}
