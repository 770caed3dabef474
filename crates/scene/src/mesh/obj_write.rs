//! A mesh written as Wavefront OBJ: positions, normals and triangles, each
//! number in its shortest text that reads back to the same `f32`, so the
//! OBJ loader gives the same geometry and normals back.

use std::fmt::Write as _;

use super::common::Mesh;

/// The mesh as OBJ text (`v`, `vn`, `f a//a b//b c//c`).
pub fn obj_text(mesh: &Mesh) -> String {
    let mut out = String::from("# written by raygate\n");
    // `write!` to a String cannot fail.
    for p in &mesh.positions {
        let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
    }
    for n in &mesh.normals {
        let _ = writeln!(out, "vn {} {} {}", n.x, n.y, n.z);
    }
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| i + 1);
        let _ = writeln!(out, "f {a}//{a} {b}//{b} {c}//{c}");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn obj_text_reads_back_to_the_same_mesh() {
        let mesh = Mesh {
            positions: vec![
                Vec3::ZERO,
                Vec3::new(0.1, 0.0, 1e-7),
                Vec3::new(0.0, 1.0 / 3.0, 0.0),
            ],
            normals: vec![Vec3::Z, Vec3::new(0.6, 0.0, 0.8), Vec3::Z],
            triangles: vec![[0, 1, 2]],
        };
        let (back, _) = Mesh::read_obj(obj_text(&mesh).as_bytes(), "t.obj").unwrap();
        assert_eq!(back, mesh);
    }
}
