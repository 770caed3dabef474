//! The raster shader is the kernel's layout, traversal types and shading
//! functions (the text gpu::shader::KERNEL_FILES holds) plus raster.wgsl:
//! it must validate as the kernel does, so a change to a shared function's
//! signature breaks this test, not a frame; its `View` must be the host's.

#[test]
fn the_raster_shader_validates_with_the_kernels_shading_functions() {
    let source = raster::shader::source();
    let (module, _) = gpu::shader::validate_source(&source).unwrap_or_else(|e| panic!("{e}"));
    for entry in [
        "vs_mesh",
        "fs_surface",
        "fs_terminal",
        "fs_portal_texture",
        "fs_portal_scale",
        "fs_portal_add",
        "fs_mark",
        "vs_screen",
        "fs_fog",
        "fs_resolve",
    ] {
        assert!(
            module.entry_points.iter().any(|e| e.name == entry),
            "entry point {entry} missing"
        );
    }
    // The shading formula comes from the kernel's file, not a copy.
    let shade = gpu::shader::kernel_file("shade.wgsl").unwrap().text;
    assert!(source.contains(shade));
    assert!(!raster::shader::RASTER_WGSL.contains("fn irradiance"));
    assert!(!raster::shader::RASTER_WGSL.contains("fn shading_normal"));
}

#[test]
fn the_view_struct_matches_the_host_record() {
    let (module, _) = gpu::shader::validate_source(&raster::shader::source()).unwrap();
    let view = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some("View"))
        .map(|(_, t)| t.inner.clone())
        .expect("raster.wgsl declares View");
    let naga::TypeInner::Struct { span, .. } = view else {
        panic!("View is a struct")
    };
    assert_eq!(span as usize, raster::VIEW_BYTES);
}

/// The raster shader composes kernel modules under their contracts: what
/// they take from their entry (`frame`), raster.wgsl provides, and no
/// stand-in declarations are needed.
#[test]
fn the_raster_composition_keeps_the_module_contracts() {
    let errors = gpu::shader::contract::check(&raster::shader::modules());
    assert!(errors.is_empty(), "{errors:#?}");
}
