//! Hostile model files: counts the file cannot back, elements without
//! properties, endless lines, huge tokens, bytes that are not UTF-8. Each
//! must be refused quickly with a short message that says what and where,
//! without allocating by the file's say-so. The files are generated here
//! (huge ones sparse, so they cost no disk).

use std::path::PathBuf;

use scene::limits::{MAX_LINE_BYTES, MAX_TRIANGLES};
use scene::{Mesh, MeshError};

/// A fresh folder under the system temp dir, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Scratch {
        let dir =
            std::env::temp_dir().join(format!("raygate-hostile-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    fn file(&self, name: &str, bytes: &[u8]) -> PathBuf {
        let path = self.0.join(name);
        std::fs::write(&path, bytes).unwrap();
        path
    }

    /// `prefix` followed by zeros up to `len` bytes, as a sparse file.
    fn sparse(&self, name: &str, prefix: &[u8], len: u64) -> PathBuf {
        let path = self.file(name, prefix);
        std::fs::OpenOptions::new()
            .write(true)
            .open(&path)
            .unwrap()
            .set_len(len)
            .unwrap();
        path
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The error's message, which must be short whatever the file held.
fn refused(result: Result<Mesh, MeshError>) -> String {
    let message = result.expect_err("the file must be refused").to_string();
    assert!(message.len() < 1024, "message of {} bytes", message.len());
    message
}

const VERTICES: &str = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";

fn binary_ply(elements: &str, payload: &[u8]) -> Vec<u8> {
    let mut bytes =
        format!("ply\nformat binary_little_endian 1.0\n{elements}end_header\n").into_bytes();
    bytes.extend_from_slice(payload);
    bytes
}

fn triangle_payload() -> Vec<u8> {
    let mut payload = Vec::new();
    for v in [[0f32, 0., 0.], [1., 0., 0.], [0., 1., 0.]] {
        for c in v {
            payload.extend_from_slice(&c.to_le_bytes());
        }
    }
    payload
}

#[test]
fn ply_element_without_properties_is_refused_before_reading_it() {
    // Before the fix ply-rs kept one row per declared item of this element,
    // reading no bytes for any of them: billions of rows from a small file
    // until the process ran out of memory.
    let tmp = Scratch::new("noprops");
    let bytes = binary_ply(
        &format!("{VERTICES}element junk 4000000000\n"),
        &triangle_payload(),
    );
    assert!(bytes.len() < 200);
    let path = tmp.file("noprops.ply", &bytes);
    let message = refused(Mesh::load(&path));
    assert!(
        message.contains("noprops.ply") && message.contains("\"junk\" has no properties"),
        "{message}"
    );
    // The pure entry point says the same.
    let (name, bytes) = ("mem.ply", &bytes);
    let message = refused(Mesh::read_ply(bytes, name).map(|(m, _)| m));
    assert!(message.starts_with("mem.ply:"), "{message}");
}

#[test]
fn ply_counts_beyond_the_file_size_are_refused() {
    let tmp = Scratch::new("counts");
    // Binary: 3e7 vertices of 12 bytes each need 360 MB; the file has 36.
    let header = "element vertex 30000000\nproperty float x\nproperty float y\nproperty float z\n";
    let path = tmp.file("binary.ply", &binary_ply(header, &triangle_payload()));
    let message = refused(Mesh::load(&path));
    assert!(
        message.contains("30000000 items of at least 12 bytes") && message.contains("36 bytes"),
        "{message}"
    );
    // ASCII: every item needs at least two bytes per property.
    let text = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
                property float z\nelement face 4000000\nproperty list uchar int vertex_indices\n\
                end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    let message = refused(Mesh::load(&tmp.file("ascii.ply", text.as_bytes())));
    assert!(
        message.contains("4000000 items of at least 2 bytes"),
        "{message}"
    );
    // A file whose counts match still loads (the last newline may be missing).
    let fine = text.replace("face 4000000", "face 1");
    let (mesh, _) = Mesh::read_ply(fine.trim_end().as_bytes(), "fine.ply").unwrap();
    assert_eq!(mesh.triangles.len(), 1);
}

#[test]
fn ply_face_count_past_the_triangle_cap_is_refused() {
    let faces = MAX_TRIANGLES + 1;
    let header =
        format!("{VERTICES}element face {faces}\nproperty list uchar int vertex_indices\n");
    let bytes = binary_ply(&header, &triangle_payload());
    let message = refused(Mesh::read_ply(&bytes, "cap.ply").map(|(m, _)| m));
    assert!(
        message.contains(&format!("at most {MAX_TRIANGLES}")) && message.contains("triangles"),
        "{message}"
    );
}

#[test]
fn endless_header_line_is_refused_without_reading_it_whole() {
    // A PLY header line of many megabytes (no newline): before the fix it
    // was read whole into memory, and ply-rs quoted it in its error.
    let tmp = Scratch::new("header");
    let mut bytes = b"ply\nformat ascii 1.0\ncomment ".to_vec();
    bytes.resize(8 << 20, b'x');
    let message = refused(Mesh::load(&tmp.file("long.ply", &bytes)));
    assert!(
        message.contains("long.ply:3:")
            && message.contains(&format!("longer than {MAX_LINE_BYTES} bytes")),
        "{message}"
    );
}

#[test]
fn two_gigabytes_of_junk_are_refused_at_the_first_line() {
    // Sparse files: zeros with no newline anywhere. Before the fix both
    // readers read the first "line", all 2 GB of it, into one string.
    let tmp = Scratch::new("junk");
    for name in ["junk.ply", "junk.obj"] {
        let path = tmp.sparse(name, b"", 2 << 30);
        let message = refused(Mesh::load(&path));
        assert!(
            message.contains(&format!("{name}:1:")) && message.contains("longer than"),
            "{message}"
        );
    }
}

#[test]
fn ten_megabyte_token_gives_a_short_message() {
    let tmp = Scratch::new("token");
    let token = "9".repeat(10 << 20);
    // OBJ: the line is refused before tobj sees it.
    let obj = format!("v 0 0 0\nv {token} 0 0\n");
    let message = refused(Mesh::load(&tmp.file("token.obj", obj.as_bytes())));
    assert!(message.contains("token.obj:2:"), "{message}");
    // PLY ASCII payload: a token just under the line cap is quoted, cut.
    let token = "x".repeat(MAX_LINE_BYTES - 100);
    let ply = format!("ply\nformat ascii 1.0\n{VERTICES}end_header\n0 0 0\n1 {token} 0\n0 1 0\n");
    let message = refused(Mesh::read_ply(ply.as_bytes(), "token.ply").map(|(m, _)| m));
    assert!(message.starts_with("token.ply:"), "{message}");
}

#[test]
fn non_utf8_obj_says_what_and_where() {
    let tmp = Scratch::new("utf8");
    let path = tmp.file("latin1.obj", b"v 0 0 0\nv 1 0 0\nv 0 1\xe9 0\nf 1 2 3\n");
    let message = refused(Mesh::load(&path));
    assert!(
        message.contains("latin1.obj:3:")
            && message.contains("UTF-8")
            && message.contains("0xe9 at column 6")
            && message.contains("byte offset 21"),
        "{message}"
    );
    let err = Mesh::load(&path).unwrap_err();
    assert!(matches!(err, MeshError::Parse { line: 3, .. }), "{err:?}");
}

#[test]
fn pure_entry_points_read_from_bytes() {
    let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    let (mesh, stats) = Mesh::read_obj(obj, "mem.obj").unwrap();
    assert_eq!((mesh.triangles.len(), stats.source_triangles), (1, 1));
    let face = b"\x03\x00\x00\x00\x00\x01\x00\x00\x00\x02\x00\x00\x00";
    let mut payload = triangle_payload();
    payload.extend_from_slice(face);
    let header = format!("{VERTICES}element face 1\nproperty list uchar int vertex_indices\n");
    let (mesh, _) = Mesh::read_ply(&binary_ply(&header, &payload), "mem.ply").unwrap();
    assert_eq!(mesh.triangles, [[0, 1, 2]]);
    let err = Mesh::read_obj(b"v 0 0 0\nf 1 2 3\n", "bad.obj").unwrap_err();
    assert!(err.to_string().starts_with("bad.obj:"), "{err}");
}

#[test]
fn coordinates_at_the_limit_load() {
    // 1e30 rounds to an f32 a little above the f64 1e30; it is still in.
    let obj = b"v 1e30 0 0\nv -1e30 1 0\nv 0 0 1e30\nf 1 2 3\n";
    assert!(Mesh::read_obj(obj, "limit.obj").is_ok());
    let over = b"v 1.1e30 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n";
    assert!(Mesh::read_obj(over, "over.obj").is_err());
}

/// tobj turns a relative index before the first element into a wrapped
/// `usize` and scales it unchecked (an overflow panic wherever overflow
/// checks are on; found by `scripts/fuzz obj`, reproducer in
/// fuzz/regressions/obj/). The reader refuses such faces at their line.
#[test]
fn obj_indices_that_would_wrap_are_refused_at_their_line() {
    let cases: [(&[u8], &str); 3] = [
        (
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//-9\n",
            "relative vn index -9",
        ),
        (
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2/-2 3\n",
            "relative vt index -2",
        ),
        (
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 6148914691236517206\n",
            "v index 6148914691236517206",
        ),
    ];
    for (text, says) in cases {
        let message = refused(Mesh::read_obj(text, "wrap.obj").map(|(m, _)| m));
        assert!(
            message.contains("wrap.obj:") && message.contains(says),
            "{message}"
        );
        let err = Mesh::read_obj(text, "wrap.obj").unwrap_err();
        let line = text
            .split(|&b| b == b'\n')
            .position(|l| l.starts_with(b"f "))
            .unwrap()
            + 1;
        assert!(
            matches!(err, MeshError::Parse { line: l, .. } if l == line),
            "{err:?}"
        );
    }
}
