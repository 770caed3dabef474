//! Shared pieces of raygate's fuzz targets: the tiny model set levels may
//! name, resolved from memory, and the invariants
//! every successful load and flatten must uphold (a violated one panics,
//! which libFuzzer reports as a crash).

use std::sync::OnceLock;

use accel::SceneAccel;
use accel::layout::{NO_LINK, Node, STACK_SIZE, Triangle};
use scene::Mesh;
use scene::level::ModelError;

/// Models a fuzzed level may name: small, so a level that places many of
/// them stays cheap, and one PLY so both readers are reached.
const MODELS: [(&str, &str); 5] = [
    ("cube.obj", include_str!("../../levels/models/cube.obj")),
    (
        "pyramid5faces.obj",
        include_str!("../../levels/models/pyramid5faces.obj"),
    ),
    (
        "planeforward.obj",
        include_str!("../../levels/models/planeforward.obj"),
    ),
    // Named `portal…`, so instances of it are portals by default.
    (
        "portalquad.obj",
        include_str!("../../levels/models/planeforward.obj"),
    ),
    ("tri.ply", TRI_PLY),
];

const TRI_PLY: &str = "ply
format ascii 1.0
element vertex 3
property float x
property float y
property float z
element face 1
property list uchar int vertex_indices
end_header
0 0 0
1 0 0
0 1 0
3 0 1 2
";

/// The model set, loaded once from the texts above through the same
/// readers the fuzzed models go through.
fn models() -> &'static [(&'static str, Mesh)] {
    static MODELS_LOADED: OnceLock<Vec<(&'static str, Mesh)>> = OnceLock::new();
    MODELS_LOADED.get_or_init(|| {
        MODELS
            .iter()
            .map(|(file, text)| {
                let (name, ext) = file
                    .rsplit_once('.')
                    .expect("model file names have extensions");
                let read = if ext == "ply" {
                    Mesh::read_ply
                } else {
                    Mesh::read_obj
                };
                let (mesh, _) = read(text.as_bytes(), file).expect("the fuzz models load");
                (name, mesh)
            })
            .collect()
    })
}

/// Resolves a fuzzed level's model names from the fixed set, plus
/// `fuzzmodel` from `extra` (OBJ, or PLY when it starts with `ply`) when
/// given: no file system access, so every input costs the same.
pub fn model_source(extra: Option<&[u8]>) -> impl FnMut(&str) -> Result<Mesh, ModelError> + '_ {
    move |name: &str| {
        if let (Some(bytes), "fuzzmodel") = (extra, name) {
            let read = if bytes.starts_with(b"ply") {
                Mesh::read_ply
            } else {
                Mesh::read_obj
            };
            return read(bytes, "fuzzmodel")
                .map(|(mesh, _)| mesh)
                .map_err(ModelError::Mesh);
        }
        models()
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, mesh)| mesh.clone())
            .ok_or_else(|| ModelError::NotFound {
                tried: vec![format!("{name} (fuzz model set)")],
            })
    }
}

/// The invariants `Mesh` documents for every loader's output.
pub fn check_mesh(mesh: &Mesh) {
    assert_eq!(
        mesh.normals.len(),
        mesh.positions.len(),
        "one normal per vertex"
    );
    let n = mesh.positions.len();
    for t in &mesh.triangles {
        assert!(
            t.iter().all(|&i| (i as usize) < n),
            "index out of range: {t:?} of {n}"
        );
    }
    assert!(
        mesh.positions.iter().all(|p| p.is_finite()),
        "a position is not finite"
    );
    assert!(
        mesh.normals.iter().all(|v| v.is_finite()),
        "a normal is not finite"
    );
}

/// The invariants both tracers rely on when they walk the flat arrays:
/// every index a node, instance or link holds lands inside its array.
pub fn check_flat(accel: &SceneAccel) {
    let flat = &accel.flat;
    assert_eq!(
        flat.triangles.len(),
        flat.normals.len(),
        "one normals record per triangle"
    );
    for n in &flat.blas_nodes {
        check_node(n, flat.blas_nodes.len(), flat.triangles.len(), "bottom");
    }
    let empty = flat.tlas_nodes.len() == 1 && flat.tlas_nodes[0].min == [f32::MAX; 3];
    if !empty {
        for n in &flat.tlas_nodes {
            check_node(n, flat.tlas_nodes.len(), flat.instances.len(), "top");
            assert!(n.count <= 1, "a top-level leaf holds one instance");
        }
    }
    for (i, inst) in flat.instances.iter().enumerate() {
        if inst.link != NO_LINK {
            let link = flat
                .links
                .get(inst.link as usize)
                .unwrap_or_else(|| panic!("instance {i}: link {} out of range", inst.link));
            assert!(
                (link.exit_instance as usize) < flat.instances.len(),
                "link of instance {i}: exit instance out of range"
            );
        }
    }
    // Leaves of the top level name instances whose mesh has nodes.
    for n in flat.tlas_nodes.iter().filter(|n| n.count > 0 && !empty) {
        let inst = &flat.instances[n.first as usize];
        assert!(
            (inst.blas_root as usize) < flat.blas_nodes.len(),
            "instance {}: bottom-level root out of range",
            n.first
        );
    }
    assert!(
        flat.tlas_depth + flat.blas_depth <= STACK_SIZE,
        "top level {} + bottom level {} deeper than the kernel's stack of {STACK_SIZE}",
        flat.tlas_depth,
        flat.blas_depth
    );
    for n in flat.blas_nodes.iter().filter(|n| n.count > 0) {
        let range = n.first as usize..(n.first + n.count) as usize;
        for t in &flat.triangles[range] {
            assert!(
                contains(n, t),
                "a bottom-level leaf box misses its triangle: {n:?} {t:?}"
            );
        }
    }
    let finite = |v: &[f32; 4]| v.iter().all(|c| c.is_finite());
    assert!(
        flat.triangles
            .iter()
            .all(|t| finite(&t.v0) && finite(&t.v1) && finite(&t.v2)),
        "a flattened triangle is not finite"
    );
}

fn check_node(n: &Node, nodes: usize, prims: usize, level: &str) {
    assert!(
        !n.min.iter().chain(&n.max).any(|v| v.is_nan()),
        "{level}-level node box is NaN: {n:?}"
    );
    if n.count == 0 {
        assert!(
            (n.first as usize) + 1 < nodes,
            "{level}-level child out of range: {n:?}"
        );
    } else {
        assert!(
            (n.first as usize) + (n.count as usize) <= prims,
            "{level}-level leaf out of range: {n:?} of {prims}"
        );
    }
}

/// A loaded level's cross references resolve and its meshes are valid.
pub fn check_level(level: &scene::Level) {
    assert_eq!(
        level.meshes.len(),
        level.mesh_names.len(),
        "one name per mesh"
    );
    for (i, inst) in level.instances.iter().enumerate() {
        assert!(
            inst.mesh < level.meshes.len(),
            "instance {i}: mesh out of range"
        );
    }
    for link in &level.links {
        let n = level.instances.len();
        assert!(
            link.a < n && link.b < n,
            "link out of range: {link:?} of {n}"
        );
    }
    assert!(!level.lights.is_empty(), "a loaded level has a light");
    assert!(
        level.lights.len() <= scene::level::MAX_LIGHTS,
        "too many lights"
    );
    level.meshes.iter().for_each(check_mesh);
}

fn contains(n: &Node, t: &Triangle) -> bool {
    [t.v0, t.v1, t.v2]
        .iter()
        .all(|v| (0..3).all(|i| n.min[i] <= v[i] && v[i] <= n.max[i]))
}
