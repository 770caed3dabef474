//! `raygate info`'s report: every adapter on the requested backends, the
//! one raygate would choose, its key limits and features.

use std::fmt::Write as _;

use wgpu::{Features, Limits};

use crate::context::{
    adapter_line, backend_names, device_request, new_instance, rank, requested_backends,
    unsuitable_reason,
};
use crate::error::NO_ADAPTER_HELP;

const KEY_FEATURES: [(Features, &str); 6] = [
    (Features::TIMESTAMP_QUERY, "TIMESTAMP_QUERY"),
    (
        Features::TIMESTAMP_QUERY_INSIDE_ENCODERS,
        "TIMESTAMP_QUERY_INSIDE_ENCODERS",
    ),
    (
        Features::TIMESTAMP_QUERY_INSIDE_PASSES,
        "TIMESTAMP_QUERY_INSIDE_PASSES",
    ),
    (Features::SHADER_F16, "SHADER_F16"),
    (Features::SUBGROUP, "SUBGROUP"),
    (Features::EXPERIMENTAL_RAY_QUERY, "EXPERIMENTAL_RAY_QUERY"),
];

fn describe_limits(out: &mut String, limits: &Limits) {
    let rows: [(&str, u64); 8] = [
        (
            "max_storage_buffer_binding_size",
            limits.max_storage_buffer_binding_size,
        ),
        ("max_buffer_size", limits.max_buffer_size),
        (
            "max_storage_buffers_per_shader_stage",
            limits.max_storage_buffers_per_shader_stage.into(),
        ),
        (
            "max_compute_workgroup_size_x",
            limits.max_compute_workgroup_size_x.into(),
        ),
        (
            "max_compute_workgroup_size_y",
            limits.max_compute_workgroup_size_y.into(),
        ),
        (
            "max_compute_invocations_per_workgroup",
            limits.max_compute_invocations_per_workgroup.into(),
        ),
        (
            "max_texture_dimension_2d",
            limits.max_texture_dimension_2d.into(),
        ),
        (
            "max_uniform_buffer_binding_size",
            limits.max_uniform_buffer_binding_size,
        ),
    ];
    for (name, value) in rows {
        let _ = write!(out, "    {name:<40} {value}");
        if value >= 1 << 20 {
            let _ = write!(out, " ({:.1} MiB)", value as f64 / (1u64 << 20) as f64);
        }
        out.push('\n');
    }
}

/// The report `raygate info` prints: every adapter on the requested
/// backends, the one raygate would choose, its key limits and features.
pub fn describe_adapters(backend: Option<&str>) -> String {
    let mut out = String::new();
    let backends = match requested_backends(backend) {
        Ok(b) => b,
        Err(e) => return format!("{e}\n"),
    };
    let _ = writeln!(
        out,
        "backends requested: {} (compiled in: {})",
        backend_names(backends),
        backend_names(wgpu::Instance::enabled_backend_features())
    );
    let instance = new_instance(backends, None);
    let mut adapters = pollster::block_on(instance.enumerate_adapters(backends));
    if adapters.is_empty() {
        let _ = writeln!(out, "{NO_ADAPTER_HELP}");
        return out;
    }
    rank(&mut adapters);
    let _ = writeln!(out, "adapters (best first):");
    for (i, a) in adapters.iter().enumerate() {
        let _ = write!(out, "  [{i}] {}", adapter_line(&a.get_info()));
        if let Some(r) = unsuitable_reason(a) {
            let _ = write!(out, " -- unusable: {r}");
        }
        out.push('\n');
    }
    let Some(chosen) = adapters.iter().find(|a| unsuitable_reason(a).is_none()) else {
        let _ = writeln!(out, "no adapter can run the kernel; {NO_ADAPTER_HELP}");
        return out;
    };
    let _ = writeln!(out, "chosen: {}", adapter_line(&chosen.get_info()));
    let _ = writeln!(out, "  limits:");
    describe_limits(&mut out, &chosen.limits());
    let features = chosen.features();
    let _ = writeln!(out, "  features:");
    for (f, name) in KEY_FEATURES {
        let _ = writeln!(
            out,
            "    {name:<40} {}",
            if features.contains(f) { "yes" } else { "no" }
        );
    }
    let _ = writeln!(out, "    all: {features:?}");
    let (requested, _) = device_request(chosen);
    let _ = writeln!(
        out,
        "  GPU timing: {}",
        if requested.contains(Features::TIMESTAMP_QUERY) {
            "timestamp queries around the dispatch"
        } else {
            "wall clock only (no TIMESTAMP_QUERY)"
        }
    );
    out
}
