//! Every shipped level written as glTF (`.glb` and `.gltf`) reads back to
//! the same level: same meshes (each once), instances, transforms, links,
//! lights, camera and `%` keys.

use std::path::{Path, PathBuf};

use glam::DVec3;
use scene::gltf::{NoFiles, parse_bytes, to_glb, to_gltf};
use scene::{Level, LevelFrame};

fn levels() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../levels");
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "txt"))
        .collect();
    out.sort();
    assert!(out.len() >= 5, "{out:?}");
    out
}

fn same_level(a: &Level, b: &Level, what: &str) {
    assert_eq!(b.frame, LevelFrame::Gltf, "{what}");
    assert_eq!(a.name, b.name, "{what}");
    assert_eq!(a.meshes.len(), b.meshes.len(), "{what}: meshes");
    for (m, n) in a.meshes.iter().zip(&b.meshes) {
        assert_eq!(m, n, "{what}: mesh data");
    }
    assert_eq!(a.mesh_names, b.mesh_names, "{what}");
    assert_eq!(a.instances.len(), b.instances.len(), "{what}");
    for (i, (x, y)) in a.instances.iter().zip(&b.instances).enumerate() {
        assert_eq!(x.mesh, y.mesh, "{what}: instance {i}");
        assert!(
            x.world_from_object.abs_diff_eq(
                y.world_from_object,
                1e-12 * (1.0 + x.world_from_object.translation.length())
            ),
            "{what}: instance {i}: {:?} vs {:?}",
            x.world_from_object,
            y.world_from_object
        );
        assert_eq!(x.albedo, y.albedo, "{what}: instance {i}");
        assert_eq!(x.tint, y.tint, "{what}: instance {i}");
        assert_eq!(x.mirror, y.mirror, "{what}: instance {i}");
        let linked = |l: &Level| l.links.iter().any(|k| k.a == i || k.b == i);
        assert_eq!(
            x.is_portal && linked(a),
            y.is_portal,
            "{what}: instance {i}"
        );
    }
    // Euler mappings travel as glTF-frame angles: the same rotation, to
    // rounding.
    let pairs = |l: &Level| -> Vec<(usize, usize, glam::DMat3)> {
        let mut v: Vec<_> = l.links.iter().map(|k| (k.a, k.b, k.rotation)).collect();
        v.sort_by_key(|k| (k.0, k.1));
        v
    };
    let (pa, pb) = (pairs(a), pairs(b));
    assert_eq!(pa.len(), pb.len(), "{what}: links");
    for ((a0, b0, r0), (a1, b1, r1)) in pa.iter().zip(&pb) {
        assert_eq!((a0, b0), (a1, b1), "{what}: links");
        assert!(
            r0.abs_diff_eq(*r1, 1e-12),
            "{what}: link rotation {r0:?} vs {r1:?}"
        );
    }
    assert_eq!(a.lights.len(), b.lights.len(), "{what}");
    for (l, m) in a.lights.iter().zip(&b.lights) {
        assert_eq!(l.position, m.position, "{what}");
        assert!(
            (l.colour - m.colour).abs().max_element() <= 1e-6 * l.colour.max_element(),
            "{what}"
        );
        assert_eq!(l.radius, m.radius, "{what}");
    }
    assert_eq!(
        (a.ambient, a.fog, a.terminal),
        (b.ambient, b.fog, b.terminal),
        "{what}"
    );
    assert_eq!(
        (a.shadows, a.light_hops, a.bounces),
        (b.shadows, b.light_hops, b.bounces),
        "{what}"
    );
    assert_eq!(a.portal_size, b.portal_size, "{what}");
    match (&a.camera, &b.camera) {
        (None, None) => {}
        (Some(c), Some(d)) => {
            assert!((c.eye - d.eye).length() < 1e-9, "{what}: eye");
            let f = |c: &scene::CameraSpec| (c.target - c.eye).normalize();
            assert!(
                (f(c) - f(d)).length() < 1e-9,
                "{what}: forward {:?} {:?}",
                f(c),
                f(d)
            );
            assert!((c.fov_deg - d.fov_deg).abs() < 1e-9, "{what}: fov");
            // The glTF camera's up is the true up: orthogonal to the view.
            let side = |c: &scene::CameraSpec| f(c).cross(c.up).normalize();
            assert!((side(c) - side(d)).length() < 1e-9, "{what}: up");
        }
        _ => panic!("{what}: camera {:?} vs {:?}", a.camera, b.camera),
    }
    let _ = DVec3::ZERO;
}

#[test]
fn shipped_levels_survive_glb_and_gltf() {
    for path in levels() {
        let text = Level::load(&path).unwrap();
        let what = path.display().to_string();
        let glb = to_glb(&text).unwrap();
        let back =
            parse_bytes(&glb, "t.glb", &mut NoFiles).unwrap_or_else(|e| panic!("{what}: {e}"));
        same_level(&text, &back, &what);
        let gltf = to_gltf(&text).unwrap();
        let back = parse_bytes(gltf.as_bytes(), "t.gltf", &mut NoFiles).unwrap();
        same_level(&text, &back, &what);
    }
}
