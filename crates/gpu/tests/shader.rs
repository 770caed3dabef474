//! The composed kernel parses and validates with naga under a default
//! wgpu device's capabilities, so a broken shader fails `cargo test`
//! without a GPU.

#[test]
fn kernel_validates_with_naga() {
    if let Err(e) = gpu::shader::validate() {
        panic!("the WGSL kernel does not validate:\n{e}");
    }
}

/// The composed source is the manifest's modules in its order, and the
/// manifest is every file in wgsl/: the kernel's WGSL has one home.
#[test]
fn kernel_is_the_manifests_files_in_order() {
    let src = gpu::shader::kernel_source();
    let order: Vec<&str> = src
        .lines()
        .filter_map(|l| l.strip_prefix("// ---- wgsl/"))
        .map(|l| l.trim_end_matches(" ----"))
        .collect();
    let manifest: Vec<&str> = gpu::shader::KERNEL_FILES.iter().map(|m| m.name).collect();
    assert_eq!(order, manifest);
    assert_eq!(manifest.last(), Some(&"main.wgsl"), "the entry comes last");
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../wgsl");
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".wgsl"))
        .collect();
    files.sort();
    let mut listed: Vec<String> = manifest.iter().map(|s| s.to_string()).collect();
    listed.sort();
    assert_eq!(
        files, listed,
        "wgsl/ holds the kernel's modules and nothing else"
    );
}

#[test]
fn kernel_bindings_are_the_binding_table() {
    use gpu::bindings::{BINDINGS, BindingKind};
    let module = gpu::shader::validate().expect("validates");
    let mut bindings: Vec<(u32, String, BindingKind)> = module
        .global_variables
        .iter()
        .filter_map(|(_, g)| {
            let b = g.binding.as_ref()?;
            assert_eq!(b.group, 0, "{:?} is not in group 0", g.name);
            let kind = match g.space {
                naga::AddressSpace::Storage { access }
                    if access.contains(naga::StorageAccess::STORE) =>
                {
                    BindingKind::ReadWriteStorage
                }
                naga::AddressSpace::Storage { .. } => BindingKind::ReadStorage,
                naga::AddressSpace::Handle => match module.types[g.ty].inner {
                    naga::TypeInner::Image {
                        class: naga::ImageClass::Storage { access, .. },
                        ..
                    } if !access.contains(naga::StorageAccess::LOAD) => BindingKind::WriteTexture,
                    naga::TypeInner::Image {
                        dim: naga::ImageDimension::D2,
                        arrayed: false,
                        class:
                            naga::ImageClass::Sampled {
                                kind: naga::ScalarKind::Uint,
                                multi: false,
                            },
                    } => BindingKind::ReadTexels,
                    ref other => panic!("{:?}: unexpected handle {other:?}", g.name),
                },
                other => panic!("{:?}: unexpected address space {other:?}", g.name),
            };
            Some((b.binding, g.name.clone().unwrap_or_default(), kind))
        })
        .collect();
    bindings.sort_by_key(|b| b.0);
    let table: Vec<(u32, String, BindingKind)> = BINDINGS
        .iter()
        .map(|b| (b.number, b.name.to_string(), b.kind))
        .collect();
    assert_eq!(bindings, table);
}

/// The table's texture has the format the host creates it with.
#[test]
fn output_texture_format_is_the_hosts() {
    let module = gpu::shader::validate().expect("validates");
    let output = module
        .global_variables
        .iter()
        .find(|(_, g)| g.name.as_deref() == Some("output"))
        .expect("output binding")
        .1;
    match module.types[output.ty].inner {
        naga::TypeInner::Image {
            class: naga::ImageClass::Storage { format, .. },
            ..
        } => assert_eq!(format, naga::StorageFormat::Rgba8Unorm),
        ref other => panic!("output is {other:?}"),
    }
    assert_eq!(gpu::OUTPUT_FORMAT, gpu::wgpu::TextureFormat::Rgba8Unorm);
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

/// Each kernel module uses only what modules before it declare and the
/// `from_entry` names main.wgsl provides (`gpu::shader::contract`).
#[test]
fn the_kernel_modules_keep_their_contracts() {
    let errors = gpu::shader::contract::check(&gpu::shader::KERNEL_FILES);
    assert!(errors.is_empty(), "{errors:#?}");
}
