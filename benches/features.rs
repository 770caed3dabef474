//! Model only what a scene requires: what each optional kernel feature
//! costs a scene that does not use it. The kernel's features are
//! pipeline-overridable constants, so a lean pipeline has the feature's code
//! folded away; the portal row also compares with a kernel whose source has
//! no portal loop at all. `cargo bench --bench features`.

#[path = "support/progress.rs"]
mod progress;
use progress::say;

mod support;

use support::gpu::{GpuTimer, interleaved_medians};
use support::*;

/// portal.wgsl without the hop loop: one closest hit, then shade (the
/// shadow rays' `continue_through` stays: light.wgsl calls it).
const NO_PORTAL_CODE: &str = "
struct Path { colour: vec3<f32>, rays: u32, hops: u32, }
fn continue_through(m: array<vec4<f32>, 3>, point: vec3<f32>, dir: vec3<f32>) -> Ray {
    let origin = transform_point(m, point);
    let t_min = frame.t_min_absolute + frame.t_min_relative * max_abs_component(origin);
    return Ray(origin, normalize(transform_vector(m, dir)), t_min, F32_MAX);
}
struct FirstHit { hit: Hit, known: bool, }
fn trace_path_from(primary: Ray, first: FirstHit, sample: SampleId) -> Path {
    var hit = first.hit;
    if !first.known {
        hit = closest_hit(primary, NO_INSTANCE);
    }
    if hit.instance == NO_INSTANCE {
        return Path(frame.fog_colour, 1u, 0u);
    }
    return Path(surface_lit(hit, primary, sample), 1u, 0u);
}
";

fn main() {
    let _bar = progress::shown();
    let runs = runs(9);
    let Some(gpu) = GpuTimer::new() else { return };
    say!("# Cost of unused kernel features\n");
    say!(
        "Machine: {}. GPU adapter: {}. 640x360, median of {runs} frames (GPU timestamps).\n",
        machine(),
        gpu.adapter()
    );
    say!("| scene | pipeline | GPU ms/frame | vs lean |");
    say!("|---|---|---|---|");
    for name in ["bunny-igea.txt", "scene0-colour.txt", "corridor.txt"] {
        let (_, accel, frame) = start_view(name, 640, 360);
        let lean = ::gpu::KernelOptions::for_scene(&accel.flat, frame.fog_per_hop);
        let mut variants: Vec<(String, ::gpu::KernelOptions, Option<String>)> = vec![
            (format!("lean {lean:?}"), lean, None),
            ("all features on".into(), ::gpu::KernelOptions::ALL, None),
        ];
        if !lean.portals {
            let src = ::gpu::shader::kernel_source_with(&[("portal.wgsl", NO_PORTAL_CODE)])
                .expect("portal.wgsl is a kernel module");
            variants.push(("no portal code in the source".into(), lean, Some(src)));
        }
        if !lean.fog {
            variants.push((
                "+ FOG".into(),
                ::gpu::KernelOptions { fog: true, ..lean },
                None,
            ));
        }
        if !lean.tint && lean.portals {
            variants.push((
                "+ TINT".into(),
                ::gpu::KernelOptions { tint: true, ..lean },
                None,
            ));
        }
        if lean.smooth_normals {
            variants.push((
                "- SMOOTH_NORMALS (face normals; image differs)".into(),
                ::gpu::KernelOptions {
                    smooth_normals: false,
                    ..lean
                },
                None,
            ));
        } else {
            variants.push((
                "+ SMOOTH_NORMALS".into(),
                ::gpu::KernelOptions {
                    smooth_normals: true,
                    ..lean
                },
                None,
            ));
        }
        if !lean.merged {
            variants.push((
                "+ MERGED".into(),
                ::gpu::KernelOptions {
                    merged: true,
                    ..lean
                },
                None,
            ));
        }
        let mut renderers: Vec<::gpu::Renderer> = variants
            .iter()
            .map(|(_, options, source)| match source {
                Some(src) => {
                    ::gpu::Renderer::with_kernel(&gpu.ctx, &accel.flat, *options, 640, 360, src)
                        .unwrap()
                }
                None => ::gpu::Renderer::new(&gpu.ctx, &accel.flat, *options, 640, 360).unwrap(),
            })
            .collect();
        let medians = interleaved_medians(&mut renderers, &frame, runs);
        let base = medians[0];
        let rows: Vec<(String, f64)> = variants.into_iter().map(|v| v.0).zip(medians).collect();
        for (what, ms) in rows {
            say!(
                "| {name} | {what} | {ms:.1} | {:+.1}% |",
                100.0 * (ms / base - 1.0)
            );
        }
    }
    say!();
}
