//! glTF levels read into `Level`: meshes (indexed, non-indexed, strips,
//! fans; points and lines skipped), shared meshes, the node hierarchy,
//! materials, lights, the camera and raygate's extras.

mod support;

use glam::{DAffine3, DMat3, DQuat, DVec3, Vec3};
use serde_json::json;
use support::{Doc, QUAD};

use scene::level::MAX_LIGHTS;
use scene::mesh::smooth_vertex_normals;
use scene::{LevelFrame, LinkMapping};

#[test]
fn a_mesh_used_by_several_nodes_is_one_mesh_with_named_instances() {
    let mut d = Doc::new();
    let m = d.quad();
    d.node(
        json!({ "name": "left", "mesh": m, "translation": [-2, 0, 0] }),
        true,
    );
    d.node(
        json!({ "name": "right", "mesh": m, "translation": [2, 0, 0] }),
        true,
    );
    let level = d.load().unwrap();
    assert_eq!(level.frame, LevelFrame::Gltf);
    assert_eq!(level.meshes.len(), 1);
    assert_eq!(level.instances.len(), 2);
    let names: Vec<_> = level.instances.iter().map(|i| i.name.as_deref()).collect();
    assert_eq!(names, [Some("left"), Some("right")]);
    assert_eq!(
        level.instances[1].world_from_object.translation,
        DVec3::new(2.0, 0.0, 0.0)
    );
}

#[test]
fn trs_and_matrix_transforms_compose_exactly_parent_first() {
    let mut d = Doc::new();
    let m = d.quad();
    let q = DQuat::from_rotation_y(0.7) * DQuat::from_rotation_x(-0.3);
    let child_m = DAffine3::from_scale_rotation_translation(
        DVec3::new(1.0, 3.0, 0.5),
        DQuat::from_rotation_z(1.1),
        DVec3::new(0.25, -4.0, 9.0),
    );
    let child = d.node(
        json!({ "mesh": m, "matrix": glam::DMat4::from(child_m).to_cols_array() }),
        false,
    );
    d.node(
        json!({
            "translation": [1.0, 2.0, 3.0], "rotation": q.to_array(), "scale": [2.0, 2.0, -1.0],
            "children": [child],
        }),
        true,
    );
    let level = d.load().unwrap();
    let parent = DAffine3::from_mat3_translation(
        DMat3::from_quat(q / q.length()) * DMat3::from_diagonal(DVec3::new(2.0, 2.0, -1.0)),
        DVec3::new(1.0, 2.0, 3.0),
    );
    assert_eq!(level.instances[0].world_from_object, parent * child_m);
}

#[test]
fn strips_and_fans_are_unrolled_points_and_lines_skipped() {
    let mut d = Doc::new();
    let p = d.positions(&QUAD);
    let strip = d.indices(&[0, 1, 3, 2]);
    let primitives = json!([
        { "attributes": { "POSITION": p }, "indices": strip, "mode": 5 },
        { "attributes": { "POSITION": p }, "mode": 6 },
        { "attributes": { "POSITION": p }, "mode": 1 },
        { "attributes": { "POSITION": p }, "mode": 0 },
        { "attributes": { "POSITION": p } },
    ]);
    d.json["meshes"] = json!([{ "name": "mixed", "primitives": primitives }]);
    d.node(json!({ "mesh": 0 }), true);
    let level = d.load().unwrap();
    let mesh = &level.meshes[0];
    // Strip of 4: 2 triangles; fan of 4: 2; non-indexed list of 4: 1.
    assert_eq!(mesh.triangles.len(), 5);
    assert_eq!(mesh.positions.len(), 12);
    assert_eq!(
        mesh.triangles[1],
        [3, 1, 2],
        "the strip's second triangle keeps its winding"
    );
    assert_eq!(
        mesh.triangles[3],
        [4, 6, 7],
        "fans share their first vertex"
    );
    assert_eq!(level.mesh_names, ["mixed"]);
}

#[test]
fn normals_are_computed_as_for_ply_and_obj_when_absent_and_kept_when_given() {
    let mut d = Doc::new();
    let bent = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 1.0],
    ];
    let p = d.positions(&bent);
    let i = d.indices(&[0, 1, 2, 1, 3, 2]);
    let n = d.positions(&[[0.0, 1.0, 0.0]; 4]);
    d.mesh(json!({ "attributes": { "POSITION": p }, "indices": i }));
    d.mesh(json!({ "attributes": { "POSITION": p, "NORMAL": n }, "indices": i }));
    d.node(json!({ "mesh": 0 }), true);
    d.node(json!({ "mesh": 1 }), true);
    let level = d.load().unwrap();
    let computed = &level.meshes[0];
    let positions: Vec<Vec3> = bent.iter().map(|&p| Vec3::from_array(p)).collect();
    assert_eq!(
        computed.normals,
        smooth_vertex_normals(&positions, &computed.triangles)
    );
    assert_eq!(level.meshes[1].normals, vec![Vec3::Y; 4]);
}

#[test]
fn base_colour_factor_is_the_albedo_and_a_texture_does_not_stop_the_load() {
    let mut d = Doc::new();
    let p = d.positions(&QUAD);
    let i = d.indices(&[0, 1, 2, 0, 2, 3]);
    d.json["materials"] = json!([
        { "pbrMetallicRoughness": { "baseColorFactor": [0.25, 0.5, 0.75, 1.0] } },
        { "pbrMetallicRoughness": { "baseColorFactor": [0.5, 0.5, 0.5, 1.0], "baseColorTexture": { "index": 0 } } },
    ]);
    d.mesh(json!({ "attributes": { "POSITION": p }, "indices": i, "material": 0 }));
    d.mesh(json!({ "attributes": { "POSITION": p }, "indices": i, "material": 1 }));
    d.node(json!({ "mesh": 0 }), true);
    d.node(json!({ "mesh": 1 }), true);
    let level = d.load().unwrap();
    assert_eq!(level.instances[0].albedo, Vec3::new(0.25, 0.5, 0.75));
    assert_eq!(level.instances[1].albedo, Vec3::splat(0.5));
    // Same geometry, two colours: one mesh.
    assert_eq!(level.meshes.len(), 1);
}

fn light_doc(lights: serde_json::Value) -> Doc {
    let mut d = Doc::new();
    let m = d.quad();
    d.node(json!({ "mesh": m, "translation": [0, 0, -5] }), true);
    let count = lights.as_array().unwrap().len();
    d.json["extensions"] = json!({ "KHR_lights_punctual": { "lights": lights } });
    for i in 0..count {
        let node = json!({
            "translation": [i as f64, 3.0, 1.0],
            "extensions": { "KHR_lights_punctual": { "light": i } },
        });
        d.node(node, true);
    }
    d
}

#[test]
fn point_lights_shine_colour_times_intensity_spots_are_refused() {
    let d = light_doc(json!([
        { "type": "point", "color": [1.0, 0.5, 0.25], "intensity": 2.0 },
        { "type": "spot", "spot": {} },
        { "type": "point", "range": 4.0 },
        { "type": "directional" },
    ]));
    let level = d.load().unwrap();
    assert_eq!(level.lights.len(), 2);
    assert_eq!(level.lights[0].colour, Vec3::new(2.0, 1.0, 0.5));
    assert_eq!(level.lights[0].position, DVec3::new(0.0, 3.0, 1.0));
    assert_eq!(level.lights[1].position, DVec3::new(2.0, 3.0, 1.0));
}

#[test]
fn lights_past_the_engine_count_are_refused_not_fatal() {
    let lights: Vec<_> = (0..MAX_LIGHTS + 2)
        .map(|_| json!({ "type": "point" }))
        .collect();
    let level = light_doc(json!(lights)).load().unwrap();
    assert_eq!(level.lights.len(), MAX_LIGHTS);
    assert_eq!(
        level.lights[MAX_LIGHTS - 1].position.x,
        (MAX_LIGHTS - 1) as f64
    );
}

#[test]
fn the_first_camera_looks_down_its_nodes_minus_z() {
    let mut d = Doc::new();
    let m = d.quad();
    d.node(json!({ "mesh": m }), true);
    d.json["cameras"] = json!([
        { "type": "perspective", "perspective": { "yfov": 0.5, "znear": 0.1 } },
        { "type": "perspective", "perspective": { "yfov": 1.0, "znear": 0.1 } },
    ]);
    let q = DQuat::from_rotation_y(std::f64::consts::FRAC_PI_2);
    d.node(
        json!({ "camera": 0, "translation": [1, 2, 3], "rotation": q.to_array() }),
        true,
    );
    d.node(json!({ "camera": 1 }), true);
    let camera = d.load().unwrap().camera.unwrap();
    assert!((camera.fov_deg - 0.5f64.to_degrees()).abs() < 1e-12);
    assert!((camera.eye - DVec3::new(1.0, 2.0, 3.0)).length() < 1e-12);
    // A quarter turn about +Y takes −Z to −X.
    let forward = (camera.target - camera.eye).normalize();
    assert!((forward - DVec3::NEG_X).length() < 1e-12, "{forward:?}");
    assert!((camera.up - DVec3::Y).length() < 1e-12);
}

fn portal_doc(a_extras: serde_json::Value, b_extras: serde_json::Value) -> Doc {
    let mut d = Doc::new();
    let m = d.quad();
    d.node(
        json!({ "mesh": m, "translation": [0, 0, -10], "scale": [20, 20, 1] }),
        true,
    );
    d.node(
        json!({ "name": "A", "mesh": m, "translation": [-3, 0, 0], "extras": a_extras }),
        true,
    );
    d.node(
        json!({ "name": "B", "mesh": m, "translation": [3, 0, 0], "extras": b_extras }),
        true,
    );
    d
}

#[test]
fn extras_make_portals_links_tints_and_mirrors() {
    let d = portal_doc(
        json!({ "portal": true, "link": "B", "mapping": "0,90,0", "tint": 0.25 }),
        json!({ "portal": 1, "link": "A", "unknown_key": 3 }),
    );
    let level = d.load().unwrap();
    assert_eq!(level.links.len(), 1);
    let link = &level.links[0];
    assert_eq!((link.a, link.b), (1, 2));
    // A quarter turn about glTF's +Y: the text format's −90 (Unity's
    // frame is mirrored), the same rotation in the engine.
    assert_eq!(link.mapping, LinkMapping::Euler([0.0, -90.0, 0.0]));
    let quarter = glam::DMat3::from_rotation_y(std::f64::consts::FRAC_PI_2);
    assert!(
        link.rotation.abs_diff_eq(quarter, 1e-12),
        "{:?}",
        link.rotation
    );
    assert!(level.instances[1].is_portal && level.instances[2].is_portal);
    assert_eq!(level.instances[1].tint, 0.25);

    let mut d = portal_doc(json!({ "mirror": 0.75 }), json!({}));
    d.json["scenes"][0]["extras"] = json!({
        "ambient": 0.3, "fog": [0.1, 0.2, 0.3, 0.5], "terminal": "1,0,0", "shadows": false,
        "light_hops": 1, "bounces": 2, "portal_size": [1.5, 2.5],
    });
    let level = d.load().unwrap();
    assert_eq!(level.instances[1].mirror, 0.75);
    assert!(level.links.is_empty());
    assert_eq!(level.ambient, 0.3);
    assert_eq!(level.fog.colour, Vec3::new(0.1, 0.2, 0.3));
    assert_eq!(level.fog.per_hop, 0.5);
    assert_eq!(level.terminal, Vec3::X);
    assert!(!level.shadows);
    assert_eq!((level.light_hops, level.bounces), (1, 2));
    assert_eq!(level.portal_size, Some([1.5, 2.5]));
}

#[test]
fn bad_extras_values_name_the_node_and_the_key() {
    portal_doc(json!({ "tint": 2.0 }), json!({}))
        .refused("nodes[1] \"A\"", "tint=t with t in 0..1");
    portal_doc(json!({ "portal": "yes" }), json!({}))
        .refused("nodes[1].extras.portal", "true, false, 1 or 0");
    portal_doc(
        json!({ "portal": true, "link": "C" }),
        json!({ "portal": true }),
    )
    .refused(
        "nodes[1] \"A\".extras.link",
        "no node with a mesh is named \"C\"",
    );
    portal_doc(
        json!({ "portal": true, "mirror": 0.5 }),
        json!({ "portal": true }),
    )
    .refused(
        "nodes[1] \"A\"",
        "mirror= on a surface that is not a portal",
    );
    let mut d = portal_doc(json!({}), json!({}));
    d.json["scenes"][0]["extras"] = json!({ "ambient": 3.0 });
    d.refused("scenes[0].extras.ambient", "Ambient a");
    let d = portal_doc(json!({ "portal": true }), json!({}));
    d.refused("nodes[1] \"A\"", "has no partner");
}

#[test]
fn external_buffers_are_read_from_the_levels_folder() {
    let dir = std::env::temp_dir().join(format!("raygate-gltf-ext-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut d = Doc::new();
    let m = d.quad();
    d.node(json!({ "mesh": m }), true);
    std::fs::write(dir.join("quad data.bin"), &d.bin).unwrap();
    d.json["buffers"] = json!([{ "byteLength": d.bin.len(), "uri": "quad%20data.bin" }]);
    let path = dir.join("level.gltf");
    std::fs::write(&path, serde_json::to_vec(&d.json).unwrap()).unwrap();
    let level = scene::Level::load(&path).unwrap();
    assert_eq!(level.meshes[0].triangles.len(), 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_blender_authored_level_keeps_its_portals_lights_and_camera() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../levels/blender-gallery.glb");
    let level = scene::Level::load(&path).unwrap();
    assert_eq!(level.name, "blender-gallery");
    let named = |n: &str| {
        level
            .instances
            .iter()
            .position(|i| i.name.as_deref() == Some(n))
            .unwrap()
    };
    let (a, b) = (named("PortalA"), named("PortalB"));
    assert_eq!(level.links.len(), 1);
    assert_eq!((level.links[0].a, level.links[0].b), (a, b));
    assert_eq!(level.links[0].mapping, LinkMapping::Doorway);
    // Linked duplicates in Blender: one mesh, two instances.
    assert_eq!(level.instances[a].mesh, level.instances[b].mesh);
    assert_eq!(level.instances[named("Mirror")].mirror, 0.85);
    // Blender's Z-up turned into glTF's Y-up: portal A's front (its −Z)
    // faces +X, into the room, from the left wall.
    let x = level.instances[a].world_from_object;
    assert!(
        (x.translation - DVec3::new(-5.95, 1.5, 0.0)).length() < 1e-5,
        "{x:?}"
    );
    assert!((x.transform_vector3(DVec3::NEG_Z).normalize() - DVec3::X).length() < 1e-5);
    // Lighting Mode: Raw keeps the 1 W lamp white.
    assert_eq!(level.lights.len(), 2);
    assert!((level.lights[0].colour - Vec3::ONE).abs().max_element() < 1e-6);
    assert!((level.lights[0].position - DVec3::new(0.0, 3.5, 0.0)).length() < 1e-5);
    let camera = level.camera.unwrap();
    assert!((camera.fov_deg - 60.0).abs() < 1e-3, "{camera:?}");
    assert_eq!((level.ambient, level.light_hops), (0.12, 1));
}
