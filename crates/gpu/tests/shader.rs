//! The composed kernel parses and validates with naga under a default
//! wgpu device's capabilities, so a broken shader fails `cargo test`
//! without a GPU.

#[test]
fn kernel_validates_with_naga() {
    if let Err(e) = gpu::shader::validate() {
        panic!("the WGSL kernel does not validate:\n{e}");
    }
}

#[test]
fn kernel_is_the_seven_files_in_order() {
    let src = gpu::shader::kernel_source();
    let order: Vec<&str> = src
        .lines()
        .filter_map(|l| l.strip_prefix("// ---- wgsl/"))
        .map(|l| l.trim_end_matches(" ----"))
        .collect();
    assert_eq!(
        order,
        [
            "layout.wgsl",
            "camera.wgsl",
            "intersect.wgsl",
            "traverse.wgsl",
            "shade.wgsl",
            "portal.wgsl",
            "main.wgsl"
        ]
    );
}

#[test]
fn kernel_bindings_are_the_documented_ones() {
    let module = gpu::shader::validate().expect("validates");
    let mut bindings: Vec<(u32, String)> = module
        .global_variables
        .iter()
        .filter_map(|(_, g)| {
            let b = g.binding.as_ref()?;
            assert_eq!(b.group, 0, "{:?} is not in group 0", g.name);
            Some((b.binding, g.name.clone().unwrap_or_default()))
        })
        .collect();
    bindings.sort();
    let names: Vec<(u32, &str)> = bindings.iter().map(|(b, n)| (*b, n.as_str())).collect();
    assert_eq!(
        names,
        [
            (0, "frame"),
            (1, "tlas_nodes"),
            (2, "blas_nodes"),
            (3, "triangles"),
            (4, "normals"),
            (5, "instances"),
            (6, "links"),
            (7, "output"),
            (8, "stats"),
            (9, "pass_range"),
            (10, "accum"),
        ]
    );
}

#[test]
fn a_broken_kernel_is_reported_with_its_file() {
    let src = gpu::shader::kernel_source().replace("fn primary_ray(", "fn primary_ray(((");
    let err = gpu::shader::validate_source(&src).unwrap_err();
    assert!(err.contains("wgsl/camera.wgsl:"), "{err}");
}

/// Mesa's CPU drivers inline the values of small uniform buffers into the
/// shader and compile (and keep) a variant per new value: a per-pass or
/// per-frame uniform recompiles the kernel every dispatch and grows memory
/// without bound. The kernel therefore binds no uniform buffers.
#[test]
fn kernel_binds_no_uniform_buffers() {
    let module = gpu::shader::validate().expect("validates");
    let uniforms: Vec<String> = module
        .global_variables
        .iter()
        .filter(|(_, g)| g.space == naga::AddressSpace::Uniform)
        .map(|(_, g)| g.name.clone().unwrap_or_default())
        .collect();
    assert!(uniforms.is_empty(), "uniform bindings: {uniforms:?}");
}
