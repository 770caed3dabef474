//! Every struct the kernel shares with the host, reflected from the composed
//! WGSL with naga, must have exactly the size, member names, member offsets
//! and member sizes of its `#[repr(C)]` twin in `accel::layout` (or, for
//! the pass uniform only the host writes, `gpu::PassRange`).

use std::mem::{offset_of, size_of, size_of_val};

use accel::layout::{
    Frame, Instance, Light, LightPath, LightPathsHeader, Link, Node, Triangle, TriangleNormals,
};
use bytemuck::Zeroable;
use naga::proc::Layouter;

struct Reflected {
    size: u32,
    /// (name, offset, size) in declaration order.
    members: Vec<(String, u32, u32)>,
}

fn reflect(module: &naga::Module, layouter: &Layouter, name: &str) -> Reflected {
    let (handle, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("struct {name} is not declared in the kernel"));
    let naga::TypeInner::Struct { members, span } = &ty.inner else {
        panic!("{name} is not a struct in the kernel");
    };
    assert_eq!(
        *span, layouter[handle].size,
        "{name}: naga's span and layout size disagree"
    );
    Reflected {
        size: layouter[handle].size,
        members: members
            .iter()
            .map(|m| {
                (
                    m.name.clone().unwrap_or_default(),
                    m.offset,
                    layouter[m.ty].size,
                )
            })
            .collect(),
    }
}

/// `(field, offset_of!, size of the field)` for each field of a Rust struct.
macro_rules! fields {
    ($t:ty { $($f:ident),* $(,)? }) => {{
        let zero = <$t>::zeroed();
        vec![$((stringify!($f), offset_of!($t, $f), size_of_val(&zero.$f))),*]
    }};
}

fn check(
    module: &naga::Module,
    layouter: &Layouter,
    name: &str,
    rust_size: usize,
    fields: Vec<(&str, usize, usize)>,
) -> Vec<String> {
    let wgsl = reflect(module, layouter, name);
    let mut errors = Vec::new();
    if wgsl.size as usize != rust_size {
        errors.push(format!(
            "{name}: WGSL size {} but Rust size_of {rust_size}",
            wgsl.size
        ));
    }
    let wgsl_names: Vec<&str> = wgsl.members.iter().map(|m| m.0.as_str()).collect();
    let rust_names: Vec<&str> = fields.iter().map(|f| f.0).collect();
    if wgsl_names != rust_names {
        errors.push(format!(
            "{name}: WGSL members {wgsl_names:?} but Rust fields {rust_names:?}"
        ));
    }
    for (field, offset, size) in fields {
        let Some((_, w_offset, w_size)) = wgsl.members.iter().find(|m| m.0 == field) else {
            continue;
        };
        if *w_offset as usize != offset {
            errors.push(format!(
                "{name}.{field}: WGSL offset {w_offset} but Rust offset_of {offset}"
            ));
        }
        if *w_size as usize != size {
            errors.push(format!(
                "{name}.{field}: WGSL size {w_size} but Rust size {size}"
            ));
        }
    }
    errors
}

#[test]
fn every_shared_struct_matches_its_rust_twin() {
    let module =
        gpu::shader::validate().unwrap_or_else(|e| panic!("kernel does not validate:\n{e}"));
    let mut layouter = Layouter::default();
    layouter
        .update(module.to_ctx())
        .expect("naga lays out every type");

    let mut errors = Vec::new();
    errors.extend(check(
        &module,
        &layouter,
        "Node",
        size_of::<Node>(),
        fields!(Node {
            min,
            first,
            max,
            count
        }),
    ));
    errors.extend(check(
        &module,
        &layouter,
        "Triangle",
        size_of::<Triangle>(),
        fields!(Triangle { v0, v1, v2 }),
    ));
    errors.extend(check(
        &module,
        &layouter,
        "TriangleNormals",
        size_of::<TriangleNormals>(),
        fields!(TriangleNormals { n0, n1, n2 }),
    ));
    errors.extend(check(
        &module,
        &layouter,
        "Instance",
        size_of::<Instance>(),
        fields!(Instance {
            world_from_object,
            object_from_world,
            albedo,
            blas_root,
            link,
            mirror,
            rim_colour,
            rim_width
        }),
    ));
    errors.extend(check(
        &module,
        &layouter,
        "Link",
        size_of::<Link>(),
        fields!(Link {
            exit_from_entry,
            exit_instance,
            tint,
            _pad
        }),
    ));
    errors.extend(check(
        &module,
        &layouter,
        "PassRange",
        size_of::<gpu::PassRange>(),
        fields!(gpu::PassRange {
            row_begin,
            row_end,
            sample_begin,
            sample_end,
            store_mean,
            portal_sample
        }),
    ));
    errors.extend(check(
        &module,
        &layouter,
        "Light",
        size_of::<Light>(),
        fields!(Light {
            position,
            radius,
            colour,
            _pad1
        }),
    ));
    errors.extend(check(
        &module,
        &layouter,
        "LightPath",
        size_of::<LightPath>(),
        fields!(LightPath {
            position,
            radius,
            colour,
            hops,
            entries,
            light_from_virtual
        }),
    ));
    errors.extend(light_paths_header(&module, &layouter));
    errors.extend(check(
        &module,
        &layouter,
        "Frame",
        size_of::<Frame>(),
        fields!(Frame {
            eye,
            max_hops,
            forward,
            width,
            right,
            height,
            up,
            light_count,
            fog_colour,
            fog_per_hop,
            terminal_colour,
            ambient,
            t_min_relative,
            t_min_absolute,
            samples_per_pixel,
            edge_tolerance,
            shadows,
            light_hops,
            bounces,
            _pad,
            lights,
        }),
    ));
    assert!(
        errors.is_empty(),
        "WGSL and Rust layouts differ:\n  {}",
        errors.join("\n  ")
    );
}

/// Storage arrays of these structs are indexed with the struct's size as
/// the stride, so an array element must not be padded beyond size_of.
#[test]
fn array_strides_match_rust_sizes() {
    let module = gpu::shader::validate().expect("validates");
    let mut layouter = Layouter::default();
    layouter.update(module.to_ctx()).expect("layout");
    for (_, ty) in module.types.iter() {
        if let naga::TypeInner::Array { base, stride, .. } = ty.inner {
            let elem = module.types[base].name.as_deref().unwrap_or("");
            let rust = match elem {
                "Node" => size_of::<Node>(),
                "Triangle" => size_of::<Triangle>(),
                "TriangleNormals" => size_of::<TriangleNormals>(),
                "Instance" => size_of::<Instance>(),
                "Link" => size_of::<Link>(),
                "Light" => size_of::<Light>(),
                _ => continue,
            };
            assert_eq!(stride as usize, rust, "array<{elem}> stride");
        }
    }
}

/// The uniform fits the WebGPU default (and every downlevel) limit.
#[test]
fn frame_fits_a_uniform_buffer() {
    assert!(size_of::<Frame>() <= 16384);
    assert_eq!(size_of::<Frame>() % 16, 0);
}

/// The light-path buffer's WGSL struct is the Rust header followed by a
/// runtime array of `LightPath` where the header ends.
fn light_paths_header(module: &naga::Module, layouter: &Layouter) -> Vec<String> {
    let wgsl = reflect(module, layouter, "LightPaths");
    let header = fields!(LightPathsHeader { count, _pad });
    let mut errors = Vec::new();
    let names: Vec<&str> = wgsl.members.iter().map(|m| m.0.as_str()).collect();
    if names != ["count", "_pad", "paths"] {
        errors.push(format!("LightPaths: WGSL members {names:?}"));
        return errors;
    }
    for ((name, offset, size), (w_name, w_offset, w_size)) in header.iter().zip(&wgsl.members) {
        if (*offset, *size) != (*w_offset as usize, *w_size as usize) {
            errors.push(format!(
                "LightPaths.{w_name}: WGSL offset {w_offset} size {w_size}, Rust {name} offset {offset} size {size}"
            ));
        }
    }
    if wgsl.members[2].1 as usize != size_of::<LightPathsHeader>() {
        errors.push(format!(
            "LightPaths.paths starts at {} but the Rust header is {} bytes",
            wgsl.members[2].1,
            size_of::<LightPathsHeader>()
        ));
    }
    errors
}
