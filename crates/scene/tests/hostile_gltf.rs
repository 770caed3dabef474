//! Hostile and broken glTF files: every one is refused with the file and
//! the JSON path of the problem, without a panic and without allocating
//! for what the file only claims to have.

mod support;

use serde_json::json;
use support::{Doc, QUAD};

use scene::LevelError;
use scene::gltf::{NoFiles, parse_bytes};

fn quad_doc() -> Doc {
    let mut d = Doc::new();
    let m = d.quad();
    d.node(json!({ "name": "quad", "mesh": m }), true);
    d
}

#[test]
fn accessor_count_or_offset_past_its_view_is_refused() {
    let mut d = quad_doc();
    d.json["accessors"][0]["count"] = json!(5);
    d.refused(
        "accessors[0].count",
        "run past the end of its buffer view (48 bytes)",
    );
    let mut d = quad_doc();
    d.json["accessors"][0]["byteOffset"] = json!(4);
    d.refused("accessors[0].count", "from byte 4 run past the end");
    let mut d = quad_doc();
    d.json["accessors"][0]["byteOffset"] = json!(u64::MAX);
    d.refused("accessors[0].count", "run past the end");
}

#[test]
fn a_view_past_its_buffer_and_a_buffer_shorter_than_declared_are_refused() {
    let mut d = quad_doc();
    d.json["bufferViews"][1]["byteLength"] = json!(1000);
    d.refused("bufferViews[1]", "run past the end of its buffer");
    let mut d = quad_doc();
    let real = d.bin.len();
    d.json["buffers"] = json!([{ "byteLength": real + 100 }]);
    let e = parse_bytes(&d.glb(), "t.glb", &mut NoFiles)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("t.glb: buffers[0].byteLength: declares"),
        "{e}"
    );
}

#[test]
fn uris_that_leave_the_levels_folder_are_refused() {
    for uri in [
        "../secret.bin",
        "/etc/passwd",
        "C:/x.bin",
        "a/../../b.bin",
        "..%2Fx.bin",
        "a\\b.bin",
    ] {
        let mut d = quad_doc();
        d.json["buffers"] = json!([{ "byteLength": d.bin.len(), "uri": uri }]);
        let e = parse_bytes(&d.glb(), "t.gltf", &mut NoFiles)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("buffers[0].uri") && e.contains("leaves the level's folder"),
            "{uri}: {e}"
        );
        let mut d = quad_doc();
        d.json["images"] = json!([{ "uri": uri }]);
        d.refused("images[0].uri", "leaves the level's folder");
    }
}

#[test]
fn node_cycles_and_shared_children_are_refused() {
    let mut d = quad_doc();
    d.node(json!({ "children": [2] }), true);
    d.node(json!({ "children": [1] }), false);
    d.refused("nodes[2].children[0]", "reached twice");
    let mut d = quad_doc();
    d.json["nodes"][0]["children"] = json!([0]);
    d.refused("nodes[0].children[0]", "reached twice");
    let mut d = quad_doc();
    d.json["nodes"][0]["children"] = json!([7]);
    d.refused("nodes[0].children[0]", "no such node");
}

#[test]
fn a_hundred_thousand_deep_hierarchy_loads_without_recursion() {
    let depth = 100_000;
    let mut d = Doc::new();
    let m = d.quad();
    let nodes: Vec<_> = (0..depth)
        .map(|i| {
            if i + 1 < depth {
                json!({ "translation": [0.0, 0.0, -1.0], "children": [i + 1] })
            } else {
                json!({ "mesh": m, "translation": [0.0, 0.0, -1.0] })
            }
        })
        .collect();
    d.json["nodes"] = json!(nodes);
    d.json["scenes"][0]["nodes"] = json!([0]);
    let level = d.load().unwrap();
    assert_eq!(
        level.instances[0].world_from_object.translation.z,
        -(depth as f64)
    );
}

#[test]
fn deeply_nested_json_is_refused_not_overflowed() {
    let text = format!("{}{}", "[".repeat(200_000), "]".repeat(200_000));
    let e = parse_bytes(text.as_bytes(), "t.gltf", &mut NoFiles)
        .unwrap_err()
        .to_string();
    assert!(e.contains("the JSON") && e.contains("recursion"), "{e}");
}

#[test]
fn a_tiny_file_declaring_two_billion_vertices_is_refused_at_once() {
    let text = r#"{"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"accessors":[{"bufferView":0,"componentType":5126,"count":2147483648,"type":"VEC3"}],"bufferViews":[{"buffer":0,"byteLength":12}],"buffers":[{"byteLength":12,"uri":"data:;base64,AAAAAAAAAAAAAAAA"}]}"#;
    assert!(text.len() < 400);
    let start = std::time::Instant::now();
    let e = parse_bytes(text.as_bytes(), "t.gltf", &mut NoFiles)
        .unwrap_err()
        .to_string();
    assert!(e.contains("accessors[0].count: 2147483648 elements"), "{e}");
    assert!(start.elapsed().as_secs_f64() < 1.0);
    // Without data to back them, counts never reach an allocation either.
    let mut d = quad_doc();
    d.json["accessors"][1]["count"] = json!(1u64 << 40);
    d.refused("accessors[1].count", "run past the end");
}

#[test]
fn sparse_accessors_and_accessors_without_views_are_refused() {
    let mut d = quad_doc();
    d.json["accessors"][0]["sparse"] = json!({ "count": 1, "indices": {}, "values": {} });
    d.refused("accessors[0]", "sparse accessors are not supported");
    let mut d = quad_doc();
    d.json["accessors"][0]
        .as_object_mut()
        .unwrap()
        .remove("bufferView");
    d.refused("accessors[0]", "has no bufferView");
}

#[test]
fn non_finite_and_overflowing_transforms_are_refused() {
    let mut d = quad_doc();
    d.json["nodes"][0]["matrix"] =
        json!([1e300, 0, 0, 0, 0, 1e300, 0, 0, 0, 0, 1e300, 0, 0, 0, 0, 1]);
    d.refused("nodes[0]", "not finite or exceeds");
    // JSON has no infinity: a number past f64 is a JSON error.
    let mut text = serde_json::to_string(&quad_doc().json).unwrap();
    text = text.replace("\"mesh\":0", "\"mesh\":0,\"translation\":[1e999,0,0]");
    let e = parse_bytes(text.as_bytes(), "t.gltf", &mut NoFiles).unwrap_err();
    assert!(
        matches!(e, LevelError::Gltf { ref at, .. } if at == "the JSON"),
        "{e}"
    );
    let mut d = quad_doc();
    d.json["nodes"][0]["matrix"] = json!([1, 0, 0, 5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
    d.refused("nodes[0].matrix", "affine");
    let mut d = quad_doc();
    d.json["nodes"][0]["scale"] = json!([0, 1, 1]);
    d.refused("nodes[0] \"quad\"", "zero scale");
    let mut d = quad_doc();
    d.json["nodes"][0]["rotation"] = json!([0, 0, 0, 0]);
    d.refused("nodes[0].rotation", "unit quaternion");
}

#[test]
fn unknown_required_extensions_are_refused_by_name() {
    let mut d = quad_doc();
    d.json["extensionsRequired"] = json!([
        "KHR_lights_punctual",
        "KHR_draco_mesh_compression",
        "EXT_meshopt_compression"
    ]);
    d.refused(
        "extensionsRequired",
        "requires \"KHR_draco_mesh_compression\", \"EXT_meshopt_compression\"",
    );
}

#[test]
fn bad_indices_types_and_references_are_refused() {
    let mut d = quad_doc();
    let bad = d.indices(&[0, 1, 9]);
    d.json["meshes"][0]["primitives"][0]["indices"] = json!(bad);
    d.refused("meshes[0].primitives[0].indices", "index 9 is out of range");
    let mut d = quad_doc();
    d.json["accessors"][0]["componentType"] = json!(5121);
    d.refused("accessors[0].componentType", "expected one of");
    let mut d = quad_doc();
    d.json["accessors"][0]["type"] = json!("VEC2");
    d.refused("accessors[0].type", "expected VEC3");
    let mut d = quad_doc();
    d.json["nodes"][0]["mesh"] = json!(4);
    d.refused("meshes", "index 4 is out of range");
    let mut d = quad_doc();
    d.json["asset"]["version"] = json!("1.0");
    d.refused("asset.version", "version 2");
    let mut d = quad_doc();
    d.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(-1);
    d.refused(
        "meshes[0].primitives[0].attributes.POSITION",
        "whole number",
    );
    let mut d = quad_doc();
    d.positions(&QUAD);
    let nan = d.positions(&[[f32::NAN, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    d.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(nan);
    d.json["meshes"][0]["primitives"][0]
        .as_object_mut()
        .unwrap()
        .remove("indices");
    d.refused(
        "meshes[0].primitives[0].attributes.POSITION",
        "vertex 0 is not finite",
    );
}

#[test]
fn broken_glb_containers_are_refused() {
    let glb = quad_doc().glb();
    for (cut, needle) in [
        (8, "shorter than 12 bytes"),
        (30, "declares"),
        (glb.len() - 1, "declares"),
    ] {
        let e = parse_bytes(&glb[..cut], "t.glb", &mut NoFiles)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("t.glb: the GLB header: ") && e.contains(needle),
            "{e}"
        );
    }
    let mut lying = glb.clone();
    lying[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
    let e = parse_bytes(&lying, "t.glb", &mut NoFiles)
        .unwrap_err()
        .to_string();
    assert!(e.contains("runs past the end of the file"), "{e}");
}

#[test]
fn mangled_files_never_panic() {
    // A deterministic walk over byte flips and cuts of a valid file.
    let seeds = [quad_doc().glb(), quad_doc().gltf()];
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for seed in &seeds {
        for _ in 0..3000 {
            let mut bytes = seed.clone();
            for _ in 0..1 + next() % 4 {
                let at = (next() % bytes.len() as u64) as usize;
                bytes[at] = next() as u8;
            }
            bytes.truncate(bytes.len() - (next() % 3) as usize);
            if let Err(e) = parse_bytes(&bytes, "t.glb", &mut NoFiles) {
                assert!(e.to_string().len() < 2048);
            }
        }
    }
}

/// Answers every read with a panic: a test's file must be refused first.
struct NeverRead;

impl scene::gltf::ResourceSource for NeverRead {
    fn read(&mut self, uri: &str, max: u64) -> Result<Vec<u8>, String> {
        panic!("read {uri} ({max} bytes) although the buffers' sum is past the cap");
    }
}

#[test]
fn buffers_naming_one_big_file_are_capped_together_before_reading() {
    let mut d = quad_doc();
    let big = scene::limits::MAX_GLTF_BYTES / 2 + 1;
    d.json["buffers"] = json!([
        { "byteLength": big, "uri": "big.bin" },
        { "byteLength": big, "uri": "big.bin" },
    ]);
    let text = serde_json::to_vec(&d.json).unwrap();
    let e = parse_bytes(&text, "t.gltf", &mut NeverRead)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("buffers[1].byteLength: buffers of more than"),
        "{e}"
    );
}

#[test]
fn a_json_part_past_its_cap_is_refused_before_parsing() {
    let cap = scene::limits::MAX_GLTF_JSON_BYTES as usize;
    let mut text = serde_json::to_vec(&quad_doc().json).unwrap();
    text.resize(cap + 1, b' ');
    let e = parse_bytes(&text, "t.gltf", &mut NoFiles)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("the JSON") && e.contains("expected at most"),
        "{e}"
    );
}

#[test]
fn a_scene_listing_one_node_millions_of_times_is_refused_at_the_second() {
    let mut d = quad_doc();
    d.json["scenes"][0]["nodes"] = json!(vec![0; 2_000_000]);
    let start = std::time::Instant::now();
    d.refused("scenes[0].nodes[1]", "reached twice");
    assert!(start.elapsed().as_secs_f64() < 5.0);
}
