//! glTF meshes to raygate meshes: every triangle primitive of a mesh
//! merged into one [`Mesh`], strips and fans unrolled, points and lines
//! skipped with one warning naming the mesh. Normals come from the file
//! where every primitive has them, else they are computed as for PLY and
//! OBJ (the loaders' shared tail, `mesh::finish`).

use std::borrow::Cow;

use glam::Vec3;

use super::accessors::{indices, vec3s};
use super::error::GltfError;
use super::json::At;
use crate::limits::{MAX_COORD, MAX_TRIANGLES, MAX_VERTICES};
use crate::mesh::{Mesh, finish, valid_position};

const TRIANGLES: usize = 4;
const TRIANGLE_STRIP: usize = 5;
const TRIANGLE_FAN: usize = 6;

/// What makes two glTF meshes the same geometry: their primitives less
/// the materials, so that meshes differing only in colour (as an export
/// writes one level mesh of several albedos) share one raygate mesh.
pub(super) fn geometry_key(root: &At, index: usize) -> Result<String, GltfError> {
    let mesh = root.need("meshes")?.index(index)?;
    let mut primitives = mesh.need("primitives")?.value.clone();
    if let Some(list) = primitives.as_array_mut() {
        for p in list.iter_mut().filter_map(|p| p.as_object_mut()) {
            p.remove("material");
        }
    }
    Ok(primitives.to_string())
}

/// The material of the mesh's first triangle primitive.
pub(super) fn material(root: &At, index: usize) -> Result<Option<usize>, GltfError> {
    let mesh = root.need("meshes")?.index(index)?;
    for primitive in mesh.need("primitives")?.items()? {
        let mode = primitive.whole_or("mode", TRIANGLES)?;
        if matches!(mode, TRIANGLES | TRIANGLE_STRIP | TRIANGLE_FAN) {
            return primitive.get("material")?.map(|m| m.whole()).transpose();
        }
    }
    Ok(None)
}

/// The glTF mesh's name, or `mesh<index>`.
pub(super) fn mesh_name(root: &At, index: usize) -> Result<String, GltfError> {
    let mesh = root.need("meshes")?.index(index)?;
    Ok(match mesh.get("name")? {
        Some(n) => n.string()?.to_string(),
        None => format!("mesh{index}"),
    })
}

pub(super) fn convert(
    root: &At,
    buffers: &[Cow<'_, [u8]>],
    index: usize,
    file: &str,
) -> Result<Mesh, GltfError> {
    let mesh = root.need("meshes")?.index(index)?;
    let name = mesh_name(root, index)?;
    let mut positions: Vec<Vec3> = Vec::new();
    let mut normals: Option<Vec<Vec3>> = Some(Vec::new());
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    let mut skipped = 0;
    for primitive in mesh.need("primitives")?.items()? {
        let mode = primitive.whole_or("mode", TRIANGLES)?;
        if !matches!(mode, TRIANGLES | TRIANGLE_STRIP | TRIANGLE_FAN) {
            skipped += 1;
            continue;
        }
        let attributes = primitive.need("attributes")?;
        let position_at = attributes.need("POSITION")?;
        let points = vec3s(root, buffers, position_at.whole()?)?;
        if positions.len() + points.len() > MAX_VERTICES {
            return Err(position_at.err(format!(
                "more than {MAX_VERTICES} vertices in the mesh: expected fewer"
            )));
        }
        if let Some(bad) = points.iter().position(|&p| !valid_position(p)) {
            return Err(position_at.err(format!(
                "vertex {bad} is not finite or exceeds {MAX_COORD:e}"
            )));
        }
        let order = match primitive.get("indices")? {
            Some(at) => {
                let list = indices(root, buffers, at.whole()?)?;
                if let Some(&i) = list.iter().find(|&&i| i as usize >= points.len()) {
                    return Err(at.err(format!(
                        "index {i} is out of range: the primitive has {} vertices",
                        points.len()
                    )));
                }
                list
            }
            None => (0..points.len() as u32).collect(),
        };
        match (attributes.get("NORMAL")?, normals.as_mut()) {
            (Some(at), Some(list)) => {
                let n = vec3s(root, buffers, at.whole()?)?;
                if n.len() != points.len() {
                    return Err(at.err("expected as many normals as positions"));
                }
                list.extend(n);
            }
            _ => normals = None,
        }
        let base = positions.len() as u32;
        unroll(mode, &order, base, &mut triangles, MAX_TRIANGLES + 1);
        if triangles.len() > MAX_TRIANGLES {
            return Err(primitive.err(format!(
                "more than {MAX_TRIANGLES} triangles in the mesh: expected fewer"
            )));
        }
        positions.extend(points);
    }
    if skipped > 0 {
        log::warn!(
            "{file}: mesh {} has {skipped} point or line primitive(s): skipped (raygate traces triangles only)",
            crate::limits::quote(&name)
        );
    }
    let label = format!("{file} mesh {}", crate::limits::quote(&name));
    Ok(finish(&label, positions, triangles, normals).0)
}

/// Appends the triangles of a primitive of `mode` over `order`, offset by
/// `base`, stopping once `out` holds `cap` (the caller refuses that).
fn unroll(mode: usize, order: &[u32], base: u32, out: &mut Vec<[u32; 3]>, cap: usize) {
    let room = cap.saturating_sub(out.len());
    let at = |i: usize| order[i] + base;
    match mode {
        TRIANGLE_STRIP => {
            // Every other triangle of a strip is flipped back to the
            // strip's winding.
            let n = order.len().saturating_sub(2).min(room);
            out.extend((0..n).map(|i| {
                if i % 2 == 0 {
                    [at(i), at(i + 1), at(i + 2)]
                } else {
                    [at(i + 1), at(i), at(i + 2)]
                }
            }));
        }
        TRIANGLE_FAN => {
            let n = order.len().saturating_sub(2).min(room);
            out.extend((0..n).map(|i| [at(0), at(i + 1), at(i + 2)]));
        }
        _ => {
            let n = (order.len() / 3).min(room);
            out.extend((0..n).map(|i| [at(3 * i), at(3 * i + 1), at(3 * i + 2)]));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_keep_their_winding_and_fans_share_the_first_vertex() {
        let mut out = Vec::new();
        unroll(TRIANGLE_STRIP, &[0, 1, 2, 3, 4], 10, &mut out, 100);
        assert_eq!(out, vec![[10, 11, 12], [12, 11, 13], [12, 13, 14]]);
        out.clear();
        unroll(TRIANGLE_FAN, &[0, 1, 2, 3], 0, &mut out, 100);
        assert_eq!(out, vec![[0, 1, 2], [0, 2, 3]]);
        out.clear();
        unroll(TRIANGLES, &[0, 1, 2, 3, 4], 0, &mut out, 100);
        assert_eq!(out, vec![[0, 1, 2]]);
    }
}
