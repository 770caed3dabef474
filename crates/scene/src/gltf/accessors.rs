//! Accessors read by hand: the element size, stride and count are checked
//! against the buffer view's real bytes with checked arithmetic before a
//! single element is read or anything is allocated for them, so a tiny
//! file declaring billions of vertices is refused at once. Sparse
//! accessors and accessors without a buffer view are refused.

use std::borrow::Cow;

use glam::Vec3;

use super::buffers::view;
use super::error::GltfError;
use super::json::At;

const FLOAT: usize = 5126;
const UNSIGNED_BYTE: usize = 5121;
const UNSIGNED_SHORT: usize = 5123;
const UNSIGNED_INT: usize = 5125;

/// An accessor's checked layout over its view's bytes.
struct Layout<'b> {
    bytes: &'b [u8],
    offset: usize,
    stride: usize,
    count: usize,
    component: usize,
}

impl Layout<'_> {
    /// Bytes of element `i` (in range by construction).
    fn element(&self, i: usize) -> &[u8] {
        let start = self.offset + i * self.stride;
        &self.bytes[start..]
    }
}

fn component_size(kind: usize) -> Option<usize> {
    match kind {
        5120 | 5121 => Some(1),
        5122 | 5123 => Some(2),
        5125 | 5126 => Some(4),
        _ => None,
    }
}

fn components(kind: &str) -> Option<usize> {
    Some(match kind {
        "SCALAR" => 1,
        "VEC2" => 2,
        "VEC3" => 3,
        "VEC4" | "MAT2" => 4,
        "MAT3" => 9,
        "MAT4" => 16,
        _ => return None,
    })
}

/// Accessor `index`, which must be of `kind` (`VEC3`, `SCALAR`) with one of
/// the `allowed` component types.
fn layout<'b>(
    root: &At,
    buffers: &'b [Cow<'_, [u8]>],
    index: usize,
    kind: &str,
    allowed: &[usize],
) -> Result<Layout<'b>, GltfError> {
    let accessor = root.need("accessors")?.index(index)?;
    if accessor.get("sparse")?.is_some() {
        return Err(accessor.err("is sparse: sparse accessors are not supported"));
    }
    let type_at = accessor.need("type")?;
    let found = type_at.string()?;
    let n = components(found).ok_or_else(|| type_at.err("expected an accessor type"))?;
    if found != kind {
        return Err(type_at.err(format!("is {found}: expected {kind}")));
    }
    let ct = accessor.need("componentType")?;
    let component = ct.whole()?;
    let size = component_size(component)
        .filter(|_| allowed.contains(&component))
        .ok_or_else(|| ct.err(format!("{component}: expected one of {allowed:?}")))?;
    let Some(view_at) = accessor.get("bufferView")? else {
        return Err(accessor.err("has no bufferView: expected one"));
    };
    let v = view(root, buffers, view_at.whole()?)?;
    let offset = accessor.whole_or("byteOffset", 0)?;
    let count_at = accessor.need("count")?;
    let count = count_at.whole()?;
    let element = n * size;
    let stride = v.stride.unwrap_or(element);
    if stride < element {
        return Err(accessor.err(format!(
            "elements of {element} bytes in a view of stride {stride}: expected a stride of at least {element}"
        )));
    }
    // The last element must end within the view: offset + stride·(count−1) + element.
    let end = count
        .checked_sub(1)
        .and_then(|last| last.checked_mul(stride))
        .and_then(|b| b.checked_add(offset))
        .and_then(|b| b.checked_add(element));
    match end {
        Some(end) if end <= v.bytes.len() => Ok(Layout {
            bytes: v.bytes,
            offset,
            stride,
            count,
            component,
        }),
        _ if count == 0 => Err(count_at.err("0: expected at least one element")),
        _ => Err(count_at.err(format!(
            "{count} elements of {element} bytes (stride {stride}) from byte {offset} run past the end of its buffer view ({} bytes)",
            v.bytes.len()
        ))),
    }
}

fn f32_at(b: &[u8], k: usize) -> f32 {
    f32::from_le_bytes([b[4 * k], b[4 * k + 1], b[4 * k + 2], b[4 * k + 3]])
}

/// A float VEC3 accessor (positions, normals).
pub(super) fn vec3s(
    root: &At,
    buffers: &[Cow<'_, [u8]>],
    index: usize,
) -> Result<Vec<Vec3>, GltfError> {
    let l = layout(root, buffers, index, "VEC3", &[FLOAT])?;
    Ok((0..l.count)
        .map(|i| {
            let b = l.element(i);
            Vec3::new(f32_at(b, 0), f32_at(b, 1), f32_at(b, 2))
        })
        .collect())
}

/// An unsigned SCALAR index accessor.
pub(super) fn indices(
    root: &At,
    buffers: &[Cow<'_, [u8]>],
    index: usize,
) -> Result<Vec<u32>, GltfError> {
    let allowed = [UNSIGNED_BYTE, UNSIGNED_SHORT, UNSIGNED_INT];
    let l = layout(root, buffers, index, "SCALAR", &allowed)?;
    Ok((0..l.count)
        .map(|i| {
            let b = l.element(i);
            match l.component {
                UNSIGNED_BYTE => u32::from(b[0]),
                UNSIGNED_SHORT => u32::from(u16::from_le_bytes([b[0], b[1]])),
                _ => u32::from_le_bytes([b[0], b[1], b[2], b[3]]),
            }
        })
        .collect())
}
