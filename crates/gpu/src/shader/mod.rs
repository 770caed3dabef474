//! The WGSL kernel: `wgsl/*.wgsl` concatenated in dependency order (the
//! [`KERNEL_FILES`] manifest, whose contracts [`contract`] checks), and its
//! validation with naga under the capabilities of a default wgpu device.

pub mod contract;

/// One WGSL module of a composed shader: its file, its text, and what it
/// takes from the entry module that composes it. Everything else it uses
/// must be declared by a module before it; [`contract::check`] holds both
/// rules against the text.
#[derive(Clone, Copy, Debug)]
pub struct Module {
    pub name: &'static str,
    pub text: &'static str,
    /// Declared by the entry module, each renderer its own way: the kernel
    /// copies `frame` from texels into a private, the raster shader binds
    /// it as storage.
    pub from_entry: &'static [&'static str],
}

const FRAME: &[&str] = &["frame"];

/// The kernel's modules, in the order they are concatenated; the last is
/// the entry point's.
pub const KERNEL_FILES: [Module; 10] = [
    module(
        "layout.wgsl",
        include_str!("../../../../wgsl/layout.wgsl"),
        &[],
    ),
    module(
        "camera.wgsl",
        include_str!("../../../../wgsl/camera.wgsl"),
        FRAME,
    ),
    module(
        "intersect.wgsl",
        include_str!("../../../../wgsl/intersect.wgsl"),
        &[],
    ),
    module(
        "traverse.wgsl",
        include_str!("../../../../wgsl/traverse.wgsl"),
        FRAME,
    ),
    module("hop.wgsl", include_str!("../../../../wgsl/hop.wgsl"), FRAME),
    module(
        "shade.wgsl",
        include_str!("../../../../wgsl/shade.wgsl"),
        FRAME,
    ),
    module(
        "light.wgsl",
        include_str!("../../../../wgsl/light.wgsl"),
        FRAME,
    ),
    module(
        "portal.wgsl",
        include_str!("../../../../wgsl/portal.wgsl"),
        FRAME,
    ),
    module(
        "hybrid.wgsl",
        include_str!("../../../../wgsl/hybrid.wgsl"),
        FRAME,
    ),
    module("main.wgsl", include_str!("../../../../wgsl/main.wgsl"), &[]),
];

const fn module(
    name: &'static str,
    text: &'static str,
    from_entry: &'static [&'static str],
) -> Module {
    Module {
        name,
        text,
        from_entry,
    }
}

/// The kernel module named `name`.
pub fn kernel_file(name: &str) -> Option<&'static Module> {
    KERNEL_FILES.iter().find(|m| m.name == name)
}

/// The compute entry point.
pub const ENTRY_POINT: &str = "main";

/// `@workgroup_size` of the entry point.
pub const WORKGROUP_SIZE: (u32, u32) = (8, 8);

/// Entries of the kernel's traversal stack, shared by the top level and
/// the bottom level in progress (`const STACK_SIZE` in traverse.wgsl; a
/// unit test checks the two agree).
pub const STACK_SIZE: u32 = accel::layout::STACK_SIZE;

/// The whole kernel. Each file is preceded by a comment naming it so naga's
/// error locations can be traced back.
pub fn kernel_source() -> String {
    kernel_source_with(&[]).expect("no module replaced")
}

/// [`kernel_source`] with the text of some modules replaced, by name
/// (experiments and benches try other versions of one module); an unknown
/// name is an error naming the modules there are.
pub fn kernel_source_with(replaced: &[(&str, &str)]) -> Result<String, String> {
    for (name, _) in replaced {
        if kernel_file(name).is_none() {
            let names: Vec<&str> = KERNEL_FILES.iter().map(|m| m.name).collect();
            return Err(format!(
                "no kernel module {name}: expected one of {}",
                names.join(", ")
            ));
        }
    }
    let mut out = String::new();
    for Module { name, text, .. } in KERNEL_FILES {
        let text = replaced
            .iter()
            .find(|(n, _)| *n == name)
            .map_or(text, |(_, t)| *t);
        out.push_str("// ---- wgsl/");
        out.push_str(name);
        out.push_str(" ----\n");
        out.push_str(text);
        if !text.ends_with('\n') {
            out.push('\n');
        }
    }
    Ok(out)
}

/// naga's `report` of an error at `location` in [`kernel_source`],
/// prefixed with the file and line it is in.
fn located(location: Option<naga::SourceLocation>, report: String) -> String {
    let at = location
        .map(|l| format!("{}: ", source_location(l.line_number as usize)))
        .unwrap_or_default();
    format!("{at}{report}")
}

/// Maps a line of [`kernel_source`] (1-based) back to `file:line`.
pub fn source_location(line: usize) -> String {
    let mut first = 1;
    for Module { name, text, .. } in KERNEL_FILES {
        // One header line, then the file's lines.
        let lines = text.lines().count();
        if line <= first + lines {
            return if line == first {
                format!("wgsl/{name} (header)")
            } else {
                format!("wgsl/{name}:{}", line - first)
            };
        }
        first += lines + 1;
    }
    format!("line {line} (past the end)")
}

/// naga capabilities of a wgpu device created with no optional features on
/// an adapter with the full set of downlevel flags (what wgpu-core grants
/// every compliant device): f16-in-f32 packing, multisampled shading and
/// cube array textures. The kernel must need nothing more.
pub fn default_capabilities() -> naga::valid::Capabilities {
    use naga::valid::Capabilities as C;
    C::SHADER_FLOAT16_IN_FLOAT32 | C::MULTISAMPLED_SHADING | C::CUBE_ARRAY_TEXTURES
}

/// Parses and validates the kernel as wgpu would. The error is naga's
/// report with source context, prefixed with the file the first error is in.
pub fn validate() -> Result<naga::Module, String> {
    validate_source(&kernel_source()).map(|(module, _)| module)
}

/// [`validate`] on any WGSL text; also returns the module info.
pub fn validate_source(source: &str) -> Result<(naga::Module, naga::valid::ModuleInfo), String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| {
        located(
            e.location(source),
            e.emit_to_string_with_path(source, "kernel.wgsl"),
        )
    })?;
    let mut validator =
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), default_capabilities());
    let info = validator.validate(&module).map_err(|e| {
        located(
            e.location(source),
            e.emit_to_string_with_path(source, "kernel.wgsl"),
        )
    })?;
    Ok((module, info))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_module_is_replaced_by_name_and_an_unknown_name_refused() {
        let mine = "// another traversal\n";
        let source = kernel_source_with(&[("traverse.wgsl", mine)]).unwrap();
        assert!(source.contains(mine));
        let traverse = kernel_file("traverse.wgsl").unwrap().text;
        assert!(!source.contains(traverse));
        assert_eq!(source.matches("// ---- wgsl/").count(), KERNEL_FILES.len());
        let e = kernel_source_with(&[("travers.wgsl", mine)]).unwrap_err();
        assert!(
            e.contains("travers.wgsl") && e.contains("traverse.wgsl"),
            "{e}"
        );
    }

    #[test]
    fn kernel_validates() {
        if let Err(e) = validate() {
            panic!("the WGSL kernel does not validate:\n{e}");
        }
    }

    #[test]
    fn kernel_has_the_entry_point_and_overrides() {
        let module = validate().expect("validates");
        let entry = module
            .entry_points
            .iter()
            .find(|e| e.name == ENTRY_POINT)
            .expect("entry point `main`");
        assert_eq!(entry.stage, naga::ShaderStage::Compute);
        // The workgroup shape is overridable; its defaults are WORKGROUP_SIZE.
        assert!(entry.workgroup_size_overrides.is_some());
        let default_of = |name: &str| {
            let (_, o) = module
                .overrides
                .iter()
                .find(|(_, o)| o.name.as_deref() == Some(name))
                .unwrap_or_else(|| panic!("override {name} missing"));
            o.init.map(|e| module.global_expressions[e].clone())
        };
        for (name, value) in [
            ("WORKGROUP_X", WORKGROUP_SIZE.0),
            ("WORKGROUP_Y", WORKGROUP_SIZE.1),
        ] {
            assert!(
                matches!(default_of(name), Some(naga::Expression::Literal(naga::Literal::U32(v))) if v == value),
                "{name} does not default to {value}"
            );
        }
        for name in [
            "PORTALS",
            "FOG",
            "TINT",
            "SMOOTH_NORMALS",
            "SHADOWS",
            "LIGHT_HOPS",
            "MIRRORS",
            "BOUNCES",
            "MERGED",
            "HYBRID",
        ] {
            default_of(name);
        }
    }

    #[test]
    fn constants_match_their_rust_twins() {
        let module = validate().expect("validates");
        for (name, value) in [
            ("STACK_SIZE", STACK_SIZE),
            ("MAX_BOUNCES", scene::limits::MAX_BOUNCES),
            ("MAX_LIGHT_HOPS", accel::layout::MAX_LIGHT_HOPS as u32),
            ("TEXEL_ROW", crate::bindings::TEXEL_ROW),
            ("MAX_LIGHTS", accel::layout::MAX_LIGHTS as u32),
            ("TRACE_FIRST_HIT", crate::bindings::TRACE_FIRST_HIT),
        ] {
            let (_, c) = module
                .constants
                .iter()
                .find(|(_, c)| c.name.as_deref() == Some(name))
                .unwrap_or_else(|| panic!("const {name} in the kernel"));
            match module.global_expressions[c.init] {
                naga::Expression::Literal(naga::Literal::U32(v)) => assert_eq!(v, value, "{name}"),
                ref other => panic!("{name} is not a u32 literal: {other:?}"),
            }
        }
    }

    #[test]
    fn source_locations_map_back_to_files() {
        let src = kernel_source();
        for (i, line) in src.lines().enumerate() {
            if let Some(name) = line.strip_prefix("// ---- wgsl/") {
                let name = name.trim_end_matches(" ----");
                assert_eq!(source_location(i + 1), format!("wgsl/{name} (header)"));
                assert_eq!(source_location(i + 2), format!("wgsl/{name}:1"));
            }
        }
    }
}
