//! Buffers and buffer views: the bytes behind the accessors. A buffer is
//! the GLB's binary chunk, a base64 data URI, or a file beside the level
//! (refused when its URI would leave the level's folder, like a model
//! path). Every declared length is checked against the bytes that are
//! really there before anything reads them.

use std::borrow::Cow;
use std::io::Read;
use std::path::Path;

use base64::Engine as _;

use super::error::GltfError;
use super::json::At;
use crate::limits::MAX_GLTF_BYTES;

/// Where a glTF level's external files come from.
pub trait ResourceSource {
    /// At most `max` bytes of the file at `uri` (a relative path already
    /// checked to stay within the level's folder), or why not.
    fn read(&mut self, uri: &str, max: u64) -> Result<Vec<u8>, String>;
}

/// Files in the level's own folder.
pub struct Folder<'a> {
    pub dir: &'a Path,
}

impl ResourceSource for Folder<'_> {
    fn read(&mut self, uri: &str, max: u64) -> Result<Vec<u8>, String> {
        let path = self.dir.join(uri);
        let shown = |e: std::io::Error| format!("{}: {e}", path.display());
        // Before opening: a FIFO would block the open, a device never end.
        crate::files::regular_or_absent(&path).map_err(shown)?;
        let file = std::fs::File::open(&path).map_err(shown)?;
        let mut bytes = Vec::new();
        file.take(max)
            .read_to_end(&mut bytes)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(bytes)
    }
}

/// No external files at all (fuzzing, levels read from memory).
pub struct NoFiles;

impl ResourceSource for NoFiles {
    fn read(&mut self, uri: &str, _max: u64) -> Result<Vec<u8>, String> {
        Err(format!("{uri}: external files are not available here"))
    }
}

/// A relative URI made a path within the level's folder, or why it is
/// refused: absolute paths, schemes, drive letters, backslashes and `..`
/// could all reach files the level does not own.
pub(super) fn local_path(uri: &str) -> Result<String, String> {
    let path = percent_decode(uri).ok_or("expected a valid percent-encoded URI")?;
    let leaves = path.starts_with('/')
        || path.contains(['\\', ':', '\0'])
        || path.split('/').any(|part| part == ".." || part.is_empty());
    if leaves {
        return Err(format!(
            "URI {} leaves the level's folder: expected a relative path inside it",
            crate::limits::quote(uri)
        ));
    }
    Ok(path)
}

fn percent_decode(uri: &str) -> Option<String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// Every buffer's bytes, each at least its declared `byteLength`.
pub(super) fn load<'a>(
    root: &At,
    bin: Option<&'a [u8]>,
    files: &mut dyn ResourceSource,
) -> Result<Vec<Cow<'a, [u8]>>, GltfError> {
    let Some(buffers) = root.get("buffers")? else {
        return Ok(Vec::new());
    };
    // Several buffers may name one file: their sum is capped, not each,
    // before any is read.
    let mut total: u64 = 0;
    for buffer in buffers.items()? {
        let declared = buffer.need("byteLength")?;
        total = total.saturating_add(declared.whole()? as u64);
        if total > MAX_GLTF_BYTES {
            return Err(declared.err(format!(
                "buffers of more than {MAX_GLTF_BYTES} bytes together: expected fewer"
            )));
        }
    }
    let mut out = Vec::new();
    for (i, buffer) in buffers.items()?.enumerate() {
        let declared = buffer.need("byteLength")?;
        let length = declared.whole()?;
        let bytes: Cow<'a, [u8]> = match buffer.get("uri")? {
            None if i == 0 && bin.is_some() => Cow::Borrowed(bin.unwrap_or_default()),
            None => {
                return Err(
                    buffer.err("has no uri: expected one (only a GLB's first buffer may omit it)")
                );
            }
            Some(uri) => Cow::Owned(resolve(&uri, length, files)?),
        };
        if bytes.len() < length {
            return Err(declared.err(format!(
                "declares {length} bytes but the buffer has {}: expected the whole buffer",
                bytes.len()
            )));
        }
        out.push(bytes);
    }
    Ok(out)
}

/// A buffer URI's bytes: a base64 data URI, or a file in the level's folder.
fn resolve(uri: &At, length: usize, files: &mut dyn ResourceSource) -> Result<Vec<u8>, GltfError> {
    let text = uri.string()?;
    if let Some(rest) = text.strip_prefix("data:") {
        let Some((_, data)) = rest.split_once(";base64,") else {
            return Err(uri.err("expected a base64 data URI (data:...;base64,...)"));
        };
        return base64::engine::general_purpose::STANDARD
            .decode(data)
            .map_err(|e| uri.err(format!("bad base64 data: {e}")));
    }
    let path = local_path(text).map_err(|m| uri.err(m))?;
    files
        .read(&path, length as u64)
        .map_err(|m| uri.err(format!("cannot read buffer: {m}")))
}

/// A buffer view's bytes and stride.
pub(super) struct View<'b> {
    pub bytes: &'b [u8],
    pub stride: Option<usize>,
}

pub(super) fn view<'b>(
    root: &At,
    buffers: &'b [Cow<'_, [u8]>],
    index: usize,
) -> Result<View<'b>, GltfError> {
    let view = root.need("bufferViews")?.index(index)?;
    let buffer = view.need("buffer")?;
    let bytes = buffers
        .get(buffer.whole()?)
        .ok_or_else(|| buffer.err(format!("no such buffer: there are {}", buffers.len())))?;
    let offset = view.whole_or("byteOffset", 0)?;
    let length = view.need("byteLength")?.whole()?;
    let end = offset
        .checked_add(length)
        .filter(|&end| end <= bytes.len())
        .ok_or_else(|| {
            view.err(format!(
                "bytes {offset}..{offset}+{length} run past the end of its buffer ({} bytes)",
                bytes.len()
            ))
        })?;
    let stride = match view.get("byteStride")? {
        None => None,
        Some(s) => {
            let stride = s.whole()?;
            if !(4..=252).contains(&stride) || !stride.is_multiple_of(4) {
                return Err(s.err("expected a multiple of 4 from 4 to 252"));
            }
            Some(stride)
        }
    };
    Ok(View {
        bytes: &bytes[offset..end],
        stride,
    })
}
