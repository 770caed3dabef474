//! The two glTF containers: a `.gltf` file is the JSON itself; a `.glb`
//! is a 12-byte header and chunks, the JSON first and an optional binary
//! buffer after it. Every length read from the header is checked against
//! the bytes the file really has.

use super::error::GltfError;

const MAGIC: &[u8; 4] = b"glTF";
const JSON_CHUNK: u32 = 0x4E4F_534A;
const BIN_CHUNK: u32 = 0x004E_4942;

/// The JSON text and the GLB binary chunk, if any.
pub(super) struct Container<'a> {
    pub json: &'a [u8],
    pub bin: Option<&'a [u8]>,
}

pub(super) fn split(bytes: &[u8]) -> Result<Container<'_>, GltfError> {
    if !bytes.starts_with(MAGIC) {
        return Ok(Container {
            json: bytes,
            bin: None,
        });
    }
    let header = |message: String| GltfError::At {
        path: "the GLB header".into(),
        message,
    };
    let word = |at: usize| -> Option<u32> {
        let b = bytes.get(at..at.checked_add(4)?)?;
        Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    let (Some(version), Some(length)) = (word(4), word(8)) else {
        return Err(header(
            "shorter than 12 bytes: expected a GLB header".into(),
        ));
    };
    if version != 2 {
        return Err(header(format!("version {version}: expected glTF 2")));
    }
    if length as usize > bytes.len() {
        return Err(header(format!(
            "declares {length} bytes but the file has {}: expected the whole file",
            bytes.len()
        )));
    }
    let body = &bytes[..length as usize];
    let (json, next) = chunk(body, 12, JSON_CHUNK).map_err(header)?;
    let bin = if next < body.len() {
        Some(chunk(body, next, BIN_CHUNK).map_err(header)?.0)
    } else {
        None
    };
    Ok(Container { json, bin })
}

/// The chunk of `kind` at `at`, and where the next one starts.
fn chunk(body: &[u8], at: usize, kind: u32) -> Result<(&[u8], usize), String> {
    let word = |at: usize| -> Option<u32> {
        let b = body.get(at..at.checked_add(4)?)?;
        Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    let name = if kind == JSON_CHUNK { "JSON" } else { "BIN" };
    let (Some(length), Some(found)) = (word(at), word(at + 4)) else {
        return Err(format!("ends inside the {name} chunk's header"));
    };
    if found != kind {
        return Err(format!("chunk type {found:#x}: expected the {name} chunk"));
    }
    let start = at + 8;
    let end = start
        .checked_add(length as usize)
        .filter(|&end| end <= body.len())
        .ok_or_else(|| {
            format!(
                "{name} chunk of {length} bytes runs past the end of the file ({} bytes)",
                body.len()
            )
        })?;
    Ok((&body[start..end], end))
}
