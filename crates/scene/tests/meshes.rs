//! The OBJ and PLY loaders on the real models in `levels/models/` and on
//! small files written here for the cases those do not cover.

use std::path::{Path, PathBuf};

use glam::Vec3;
use scene::mesh::MeshStats;
use scene::{Mesh, MeshError};

fn model(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../levels/models")
        .join(name)
}

fn load(path: &Path) -> (Mesh, MeshStats) {
    Mesh::load_with_stats(path).unwrap_or_else(|e| panic!("{e}"))
}

/// The invariants every loader promises.
fn check(mesh: &Mesh) {
    assert_eq!(mesh.normals.len(), mesh.positions.len());
    assert!(mesh.positions.iter().all(|p| p.is_finite()));
    for n in &mesh.normals {
        assert!(
            n.is_finite() && (n.length() - 1.0).abs() < 1e-5,
            "normal {n}"
        );
    }
    let count = mesh.positions.len() as u32;
    for t in &mesh.triangles {
        assert!(t.iter().all(|&i| i < count), "index out of range in {t:?}");
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        let n = (b - a).cross(c - a);
        assert!(n.is_finite() && n != Vec3::ZERO, "degenerate {t:?}");
    }
}

/// Triangles an OBJ's `f` lines describe once fanned: corners - 2 per face.
fn obj_face_triangles(path: &Path) -> (usize, usize, usize) {
    let text = std::fs::read_to_string(path).unwrap();
    let (mut faces, mut quads, mut triangles) = (0, 0, 0);
    for line in text.lines() {
        let mut words = line.split_whitespace();
        if words.next() == Some("f") {
            let corners = words.count();
            faces += 1;
            quads += usize::from(corners == 4);
            triangles += corners - 2;
        }
    }
    (faces, quads, triangles)
}

fn check_obj(name: &str, expected_faces: usize) -> (Mesh, MeshStats) {
    let path = model(name);
    let (faces, _, file_triangles) = obj_face_triangles(&path);
    assert_eq!(faces, expected_faces, "{name}: faces in the file");
    let (mesh, stats) = load(&path);
    check(&mesh);
    assert_eq!(stats.source_triangles, file_triangles, "{name}");
    assert_eq!(
        mesh.triangles.len(),
        file_triangles - stats.dropped_degenerate
    );
    (mesh, stats)
}

#[test]
fn bunny_loads_every_face() {
    let (mesh, stats) = check_obj("stanford-bunny.obj", 69451);
    assert_eq!(stats.dropped_degenerate, 0);
    assert_eq!(mesh.triangles.len(), 69451);
    // tobj keeps only the vertices faces use; the bunny has a few spare.
    assert!(mesh.positions.len() <= 35947);
}

#[test]
fn suzanne_quads_are_triangulated() {
    let path = model("suzanne.obj");
    let (faces, quads, _) = obj_face_triangles(&path);
    let (mesh, _) = check_obj("suzanne.obj", 500);
    assert!(quads > 0);
    assert_eq!(mesh.triangles.len(), quads * 2 + (faces - quads));
}

#[test]
fn teapot_loads_every_face() {
    let (mesh, _) = check_obj("teapot.obj", 6320);
    assert_eq!(mesh.triangles.len(), 6320);
}

#[test]
fn spot_loads_every_face() {
    let (mesh, _) = check_obj("spot.obj", 5856);
    assert_eq!(mesh.triangles.len(), 5856);
    // Texture-coordinate splits are welded back: one vertex per `v` line.
    assert_eq!(mesh.positions.len(), 2930);
}

/// Decodes igea.ply by hand: binary little endian, float x y z, then one
/// `tristrips` row of `list int int` with -1 restarts.
#[test]
fn igea_strips_decode() {
    let bytes = std::fs::read(model("igea.ply")).unwrap();
    let end = b"end_header\n";
    let body = bytes.windows(end.len()).position(|w| w == end).unwrap() + end.len();
    let header = std::str::from_utf8(&bytes[..body]).unwrap();
    assert!(header.contains("format binary_little_endian 1.0"));
    assert!(header.contains("element vertex 134345"));
    assert!(header.contains("element tristrips 1\nproperty list int int vertex_indices"));
    let mut words = bytes[body..]
        .chunks_exact(4)
        .map(|c| <[u8; 4]>::try_from(c).unwrap());
    let positions: Vec<Vec3> = (0..134345)
        .map(|_| Vec3::from_array([0; 3].map(|_| f32::from_le_bytes(words.next().unwrap()))))
        .collect();
    let len = i32::from_le_bytes(words.next().unwrap()) as usize;
    let strip: Vec<i32> = words.map(i32::from_le_bytes).collect();
    assert_eq!(strip.len(), len);

    let (mut stitches, mut zero_area, mut kept) = (0, 0, 0);
    assert!(strip.contains(&-1), "igea restarts its strips");
    for run in strip.split(|&v| v == -1) {
        for w in run.windows(3) {
            if w[0] == w[1] || w[1] == w[2] || w[0] == w[2] {
                stitches += 1;
                continue;
            }
            let [a, b, c] = [0, 1, 2].map(|k| positions[w[k] as usize]);
            let n = (b - a).cross(c - a);
            if n.is_finite() && n != Vec3::ZERO {
                kept += 1;
            } else {
                zero_area += 1;
            }
        }
    }
    println!("igea: {kept} kept, {zero_area} zero-area, {stitches} with a repeated index");

    let (mesh, stats) = load(&model("igea.ply"));
    check(&mesh);
    assert_eq!(mesh.positions.len(), 134345);
    assert_eq!(stats.source_triangles, kept + zero_area);
    assert_eq!(stats.dropped_degenerate, zero_area);
    assert_eq!(mesh.triangles.len(), kept);
}

// ---- small files written here ----

/// A per-test folder under the system temp dir, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(test: &str) -> Scratch {
        let dir =
            std::env::temp_dir().join(format!("raygate-meshes-{}-{test}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    fn file(&self, name: &str, bytes: &[u8]) -> PathBuf {
        let path = self.0.join(name);
        std::fs::write(&path, bytes).unwrap();
        path
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn parse_line(result: Result<Mesh, MeshError>) -> (usize, String) {
    match result {
        Err(MeshError::Parse { line, message, .. }) => (line, message),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

fn face_normal(mesh: &Mesh, t: [u32; 3]) -> Vec3 {
    let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
    (b - a).cross(c - a).normalize()
}

const QUAD_PLY: &str = "ply
format ascii 1.0
comment a unit quad and a triangle
element vertex 5
property float x
property float y
property float z
element face 2
property list uchar int vertex_indices
end_header
0 0 0
1 0 0
1 1 0
0 1 0
2 0 0
4 0 1 2 3
3 1 4 2
";

#[test]
fn ascii_ply_quad_is_fanned() {
    let tmp = Scratch::new("ascii_ply_quad_is_fanned");
    let (mesh, stats) = load(&tmp.file("quad.ply", QUAD_PLY.as_bytes()));
    check(&mesh);
    assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3], [1, 4, 2]]);
    assert_eq!(stats.dropped_degenerate, 0);
    assert!(mesh.normals.iter().all(|&n| n == Vec3::Z));
}

#[test]
fn ascii_ply_strips_restart_and_keep_winding() {
    let tmp = Scratch::new("ascii_ply_strips_restart_and_keep_winding");
    let text = "ply
format ascii 1.0
element vertex 8
property float x
property float y
property float z
element tristrips 1
property list int int vertex_indices
end_header
0 0 0
0 1 0
1 0 0
1 1 0
2 0 0
5 0 0
5 1 0
6 0 0
9 0 1 2 3 4 -1 5 6 7
";
    let (mesh, stats) = load(&tmp.file("strips.ply", text.as_bytes()));
    check(&mesh);
    assert_eq!(mesh.triangles.len(), 4);
    assert_eq!(stats.source_triangles, 4);
    assert_eq!(mesh.triangles[1], [2, 1, 3]);
    // Alternating the order keeps every triangle of a strip facing one way.
    for &t in &mesh.triangles {
        assert_eq!(face_normal(&mesh, t), -Vec3::Z, "{t:?}");
    }
}

#[test]
fn strip_stitches_are_skipped_silently() {
    let tmp = Scratch::new("strip_stitches_are_skipped_silently");
    let text = "ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
element tristrips 1
property list int int vertex_indices
end_header
0 0 0
0 1 0
1 0 0
1 1 0
6 0 1 2 2 3 3
";
    let (mesh, stats) = load(&tmp.file("stitch.ply", text.as_bytes()));
    assert_eq!(mesh.triangles, vec![[0, 1, 2]]);
    assert_eq!(stats.dropped_degenerate, 0);
}

/// A binary PLY: double x y z, a face list with an int count, and an
/// element the loader does not know (which must still be skipped correctly).
fn binary_ply(big_endian: bool) -> Vec<u8> {
    let format = if big_endian {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    let mut out = format!(
        "ply\nformat {format} 1.0\nelement vertex 4\nproperty double x\nproperty double y\n\
         property double z\nproperty uchar red\nelement edge 1\nproperty int vertex1\n\
         property int vertex2\nelement face 2\nproperty list int uint vertex_indices\nend_header\n"
    )
    .into_bytes();
    let f64b = |v: f64| {
        if big_endian {
            v.to_be_bytes()
        } else {
            v.to_le_bytes()
        }
    };
    let i32b = |v: u32| {
        if big_endian {
            v.to_be_bytes()
        } else {
            v.to_le_bytes()
        }
    };
    for p in [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ] {
        for c in p {
            out.extend(f64b(c));
        }
        out.push(200);
    }
    out.extend(i32b(0));
    out.extend(i32b(1));
    for face in [[0, 1, 2], [0, 3, 1]] {
        out.extend(i32b(3));
        for i in face {
            out.extend(i32b(i));
        }
    }
    out
}

#[test]
fn binary_ply_both_endians() {
    let tmp = Scratch::new("binary_ply_both_endians");
    for big in [true, false] {
        let (mesh, _) = load(&tmp.file(&format!("bin-{big}.ply"), &binary_ply(big)));
        check(&mesh);
        assert_eq!(mesh.positions[3], Vec3::Z, "big endian: {big}");
        assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 3, 1]]);
    }
}

#[test]
fn truncated_binary_ply_is_an_error_not_a_panic() {
    let tmp = Scratch::new("truncated_binary_ply_is_an_error_not_a_panic");
    let full = binary_ply(true);
    for len in 0..full.len() {
        let path = tmp.file("truncated.ply", &full[..len]);
        assert!(Mesh::load(&path).is_err(), "prefix of {len} bytes loaded");
    }
}

#[test]
fn ply_normals_are_used_verbatim_unless_invalid() {
    let tmp = Scratch::new("ply_normals_are_used_verbatim_unless_invalid");
    let text = "ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
property float nx
property float ny
property float nz
element face 2
property list uchar int vertex_index
end_header
0 0 0 0 0.6 0.8
1 0 0 0.6 0 0.8
0 1 0 0 0 0
1 1 0 0 1e39 0
3 0 1 2
3 1 3 2
";
    let (mesh, _) = load(&tmp.file("normals.ply", text.as_bytes()));
    check(&mesh);
    assert_eq!(mesh.normals[0], Vec3::new(0.0, 0.6, 0.8));
    assert_eq!(mesh.normals[1], Vec3::new(0.6, 0.0, 0.8));
    // Zero and infinite normals fall back to computed ones.
    assert_eq!(mesh.normals[2], Vec3::Z);
    assert_eq!(mesh.normals[3], Vec3::Z);
}

#[test]
fn obj_normals_are_used_and_objects_merged() {
    let tmp = Scratch::new("obj_normals_are_used_and_objects_merged");
    let text = "mtllib missing.mtl
o first
v 0 0 0
v 1 0 0
v 0 1 0
vn 0 0 -1
usemtl nothing
f 1//1 2//1 3//1
o second
v 5 0 0
v 6 0 0
v 5 1 0
f -3//1 -2//1 -1//1
";
    let (mesh, _) = load(&tmp.file("two.obj", text.as_bytes()));
    check(&mesh);
    assert_eq!(mesh.triangles.len(), 2);
    assert!(mesh.normals.iter().all(|&n| n == -Vec3::Z));
    let second = mesh.triangles[1].map(|i| mesh.positions[i as usize]);
    assert_eq!(
        second,
        [
            Vec3::new(5.0, 0.0, 0.0),
            Vec3::new(6.0, 0.0, 0.0),
            Vec3::Y + 5.0 * Vec3::X
        ]
    );
}

#[test]
fn obj_without_normals_gets_smooth_ones() {
    let tmp = Scratch::new("obj_without_normals_gets_smooth_ones");
    // A tent: each ridge vertex sums the (area-weighted) crosses of the
    // three triangles using it, two on one slope and one on the other.
    let text = "v 0 0 0\nv 0 0 1\nv 1 1 0\nv 1 1 1\nv 2 0 0\nv 2 0 1\nf 1 2 4 3\nf 3 4 6 5\n";
    let (mesh, _) = load(&tmp.file("tent.obj", text.as_bytes()));
    check(&mesh);
    assert_eq!(mesh.triangles.len(), 4);
    for (i, (&p, &n)) in mesh.positions.iter().zip(&mesh.normals).enumerate() {
        let sum: Vec3 = mesh
            .triangles
            .iter()
            .filter(|t| t.contains(&(i as u32)))
            .map(|t| {
                let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
                (b - a).cross(c - a)
            })
            .sum();
        assert!(
            (n - sum.normalize()).length() < 1e-6,
            "vertex {p}: {n} vs {sum}"
        );
        if p.y == 1.0 {
            assert!(n.y > 0.9 && n.x.abs() > 0.3, "ridge {p}: {n}");
        }
    }
}

#[test]
fn degenerate_triangles_are_dropped_and_counted() {
    let tmp = Scratch::new("degenerate_triangles_are_dropped_and_counted");
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\nf 1 1 2\n";
    let (mesh, stats) = load(&tmp.file("degenerate.obj", obj.as_bytes()));
    check(&mesh);
    assert_eq!(mesh.triangles.len(), 1);
    assert_eq!(
        stats,
        MeshStats {
            source_triangles: 3,
            dropped_degenerate: 2
        }
    );

    let ply = QUAD_PLY.replace("3 1 4 2", "3 0 1 4");
    let (mesh, stats) = load(&tmp.file("degenerate.ply", ply.as_bytes()));
    check(&mesh);
    assert_eq!(mesh.triangles.len(), 2);
    assert_eq!(stats.dropped_degenerate, 1);
}

#[test]
fn all_degenerate_or_empty_gives_an_empty_mesh() {
    let tmp = Scratch::new("all_degenerate_or_empty_gives_an_empty_mesh");
    let (mesh, stats) = load(&tmp.file("flat.obj", b"v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"));
    assert!(mesh.triangles.is_empty());
    assert_eq!(stats.dropped_degenerate, 1);
    check(&mesh);
    let (mesh, _) = load(&tmp.file("empty.obj", b""));
    assert_eq!(mesh, Mesh::default());
}

#[test]
fn bad_coordinates_are_rejected_with_their_line() {
    let tmp = Scratch::new("bad_coordinates_are_rejected_with_their_line");
    for bad in ["nan", "inf", "-1e31"] {
        let obj = format!("# c\nv 0 0 0\nv 1 0 {bad}\nv 0 1 0\nf 1 2 3\n");
        let (line, message) = parse_line(Mesh::load(&tmp.file("nan.obj", obj.as_bytes())));
        assert_eq!(line, 3, "{bad}: {message}");

        let ply = QUAD_PLY.replace("1 1 0", &format!("1 {bad} 0"));
        let (line, message) = parse_line(Mesh::load(&tmp.file("nan.ply", ply.as_bytes())));
        assert_eq!(line, 13, "{bad}: {message}");
    }
}

#[test]
fn binary_ply_bad_coordinate_names_the_vertex() {
    let tmp = Scratch::new("binary_ply_bad_coordinate_names_the_vertex");
    let mut bytes = binary_ply(false);
    let header = bytes.len() - (4 * 25 + 8 + 2 * 16);
    // Vertex 3's z: three doubles and a uchar per vertex before it.
    let z = header + 3 * 25 + 16;
    bytes[z..z + 8].copy_from_slice(&f64::NAN.to_le_bytes());
    let (line, message) = parse_line(Mesh::load(&tmp.file("nanbin.ply", &bytes)));
    assert_eq!(line, 0);
    assert!(message.contains("vertex 3"), "{message}");
}

#[test]
fn indices_out_of_range_are_rejected_with_their_line() {
    let tmp = Scratch::new("indices_out_of_range_are_rejected_with_their_line");
    for face in ["f 1 2 9", "f 1 2 -9", "f 0 1 2", "f 1/1 2/2 3/7"] {
        let obj = format!("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1 2 3\n{face}\no next\nf 1 2 3\n");
        let (line, message) = parse_line(Mesh::load(&tmp.file("range.obj", obj.as_bytes())));
        assert_eq!(line, 6, "{face}: {message}");
    }
    for face in ["3 1 5 2", "3 1 -1 2"] {
        let ply = QUAD_PLY.replace("3 1 4 2", face);
        let (line, message) = parse_line(Mesh::load(&tmp.file("range.ply", ply.as_bytes())));
        assert_eq!(line, 17, "{face}: {message}");
        assert!(message.contains("out of range"), "{message}");
    }
}

#[test]
fn errors_name_the_file() {
    let tmp = Scratch::new("errors_name_the_file");
    let path = tmp.file(
        "broken-header.ply",
        b"ply\nformat ascii 1.0\nelement vertex x\nend_header\n",
    );
    let err = Mesh::load(&path).unwrap_err();
    assert!(matches!(err, MeshError::Parse { line: 3, .. }), "{err:?}");
    assert!(err.to_string().contains("broken-header.ply"), "{err}");

    let err = Mesh::load(&path.with_file_name("no-such-file.obj")).unwrap_err();
    assert!(matches!(err, MeshError::Io { .. }), "{err:?}");
    assert!(err.to_string().contains("no-such-file.obj"), "{err}");

    let (line, _) = parse_line(Mesh::load(&tmp.file("word.obj", b"v 0 0 0\nv 1 zero 0\n")));
    assert_eq!(line, 2);
}

#[test]
fn hostile_inputs_do_not_panic() {
    let tmp = Scratch::new("hostile_inputs_do_not_panic");
    let empty_ply = tmp.file("empty.ply", b"");
    assert!(Mesh::load(&empty_ply).is_err());
    let no_vertices = "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n3 0 1 2\n";
    assert!(Mesh::load(&tmp.file("nov.ply", no_vertices.as_bytes())).is_err());
    let float_list = QUAD_PLY.replace("list uchar int", "list uchar float");
    assert!(Mesh::load(&tmp.file("float.ply", float_list.as_bytes())).is_err());
    let bad_list = QUAD_PLY.replace("4 0 1 2 3", "4000000000 0 1 2 3");
    assert!(Mesh::load(&tmp.file("list.ply", bad_list.as_bytes())).is_err());

    // Byte-level mutations of valid files: any result is fine, a panic is not.
    let seeds: [(&str, Vec<u8>); 3] = [
        ("fuzz.ply", QUAD_PLY.as_bytes().to_vec()),
        ("fuzzbin.ply", binary_ply(false)),
        (
            "fuzz.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf -1 -2 -3\n".to_vec(),
        ),
    ];
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for (name, seed) in &seeds {
        for _ in 0..300 {
            let mut bytes = seed.clone();
            for _ in 0..1 + next() % 4 {
                let at = (next() as usize) % bytes.len();
                bytes[at] =
                    b"0123456789-. \n/e"[(next() % 16) as usize] ^ (next() % 2 * 0x80) as u8;
            }
            let _ = Mesh::load(&tmp.file(name, &bytes));
        }
    }
}

#[test]
fn unknown_extensions_are_unsupported() {
    let tmp = Scratch::new("unknown_extensions_are_unsupported");
    for name in ["model.stl", "model", "model.obj.gz"] {
        let err = Mesh::load(&tmp.file(name, b"solid x\n")).unwrap_err();
        assert!(
            matches!(err, MeshError::UnsupportedFormat { .. }),
            "{name}: {err:?}"
        );
        assert!(err.to_string().contains(name), "{err}");
    }
    // Extensions are matched without regard to case.
    assert!(Mesh::load(&tmp.file("upper.OBJ", b"v 0 0 0\n")).is_ok());
}
