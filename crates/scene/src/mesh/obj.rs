//! Wavefront OBJ through tobj: every object and group merged into one mesh.

use std::collections::HashMap;
use std::fs::File;
use std::io::{self, BufRead, BufReader, Read};
use std::path::Path;

use glam::Vec3;
use tobj::LoadError;

use super::{Mesh, MeshError, MeshStats, finish, io_error, parse_error, valid_position};

pub(super) fn load(path: &Path) -> Result<(Mesh, MeshStats), MeshError> {
    let file = File::open(path).map_err(|e| io_error(path, &e))?;
    let mut reader = LineCounter {
        inner: BufReader::new(file),
        lines: 0,
    };
    // Triangulated, one index for position and normal, and no points or
    // lines (they would only be degenerate triangles).
    let options = tobj::GPU_LOAD_OPTIONS;
    // Materials do not matter for geometry, so no .mtl file is opened.
    let loaded = tobj::load_obj_buf(&mut reader, &options, |_| Err(LoadError::OpenFileFailed));
    let (models, _) = loaded.map_err(|e| tobj_error(path, e, reader.lines))?;

    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut all_normals = true;
    let mut triangles = Vec::new();
    for model in &models {
        let m = &model.mesh;
        let base = positions.len();
        let count = m.positions.len() / 3;
        if base + count > u32::MAX as usize {
            return Err(parse_error(path, 0, "more than 2^32 vertices"));
        }
        positions.extend(m.positions.chunks_exact(3).map(Vec3::from_slice));
        if m.normals.len() == m.positions.len() {
            normals.extend(m.normals.chunks_exact(3).map(Vec3::from_slice));
        } else {
            all_normals = false;
        }
        for t in m.indices.chunks_exact(3) {
            if t.iter().any(|&i| i as usize >= count) {
                return Err(parse_error(path, 0, "tobj produced an out-of-range index"));
            }
            triangles.push([0, 1, 2].map(|k| t[k] + base as u32));
        }
    }

    if !positions.iter().all(|&p| valid_position(p)) {
        let line = find_line(path, bad_vertex_line);
        return Err(parse_error(
            path,
            line,
            "vertex coordinate is not finite or exceeds 1e30",
        ));
    }

    let file_normals = if all_normals {
        Some(normals)
    } else {
        // Without normals, tobj's per-texcoord vertex copies only split the
        // smooth shading at UV seams, so weld them.
        positions = weld(positions, &mut triangles);
        None
    };
    Ok(finish(path, positions, triangles, file_normals))
}

/// Counts the lines tobj reads, so its errors can name one.
struct LineCounter<R> {
    inner: R,
    lines: usize,
}

impl<R: Read> Read for LineCounter<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        self.inner.read(buf)
    }
}

impl<R: BufRead> BufRead for LineCounter<R> {
    fn fill_buf(&mut self) -> io::Result<&[u8]> {
        self.inner.fill_buf()
    }

    fn consume(&mut self, amt: usize) {
        self.inner.consume(amt);
    }

    // tobj reads through `lines()`, which calls this once per line.
    fn read_line(&mut self, buf: &mut String) -> io::Result<usize> {
        let n = self.inner.read_line(buf)?;
        if n > 0 {
            self.lines += 1;
        }
        Ok(n)
    }
}

fn tobj_error(path: &Path, err: LoadError, lines_read: usize) -> MeshError {
    let message = err.to_string();
    let line = match err {
        // Raised once a whole object is exported, not at the face's line.
        LoadError::FaceVertexOutOfBounds => find_line(path, |t| bad_index_line(t, 0)),
        LoadError::FaceTexCoordOutOfBounds => find_line(path, |t| bad_index_line(t, 1)),
        LoadError::FaceNormalOutOfBounds => find_line(path, |t| bad_index_line(t, 2)),
        LoadError::FaceColorOutOfBounds => 0,
        // The failing line could not be read, so it is the next one.
        LoadError::ReadError => lines_read + 1,
        _ => lines_read,
    };
    parse_error(path, line, message)
}

/// Rereads the file (on the error path only) for `search`; 0 if unknown.
fn find_line(path: &Path, search: fn(&str) -> Option<usize>) -> usize {
    let Ok(bytes) = std::fs::read(path) else {
        return 0;
    };
    search(&String::from_utf8_lossy(&bytes)).unwrap_or(0)
}

/// Numbered lines with their first word split off.
fn statements(text: &str) -> impl Iterator<Item = (usize, &str, std::str::SplitWhitespace<'_>)> {
    text.lines().enumerate().filter_map(|(i, l)| {
        let mut words = l.split_whitespace();
        words.next().map(|w| (i + 1, w, words))
    })
}

/// The first `v` line whose coordinates (after tobj's `w` division) are
/// unusable.
fn bad_vertex_line(text: &str) -> Option<usize> {
    statements(text).find_map(|(line, word, words)| {
        if word != "v" {
            return None;
        }
        let vals: Vec<f32> = words.map_while(|w| w.parse().ok()).collect();
        let mut p = Vec3::from_slice(vals.get(..3)?);
        if vals.len() == 4 {
            p /= vals[3];
        }
        (!valid_position(p)).then_some(line)
    })
}

/// The first face line with an out-of-range index in slot `slot` of
/// `v/vt/vn`, resolving negative indices as tobj does.
fn bad_index_line(text: &str, slot: usize) -> Option<usize> {
    const KINDS: [&str; 3] = ["v", "vt", "vn"];
    let mut totals = [0usize; 3];
    for (_, word, _) in statements(text) {
        if let Some(k) = KINDS.iter().position(|&k| k == word) {
            totals[k] += 1;
        }
    }
    let mut seen = [0usize; 3];
    for (line, word, words) in statements(text) {
        if let Some(k) = KINDS.iter().position(|&k| k == word) {
            seen[k] += 1;
            continue;
        }
        let corners: Vec<&str> = words.collect();
        // Shorter ones are points and lines, which are ignored unchecked.
        if !(word == "f" || word == "l") || corners.len() < 3 {
            continue;
        }
        let bad = corners.iter().any(|c| {
            let Some(Ok(i)) = c
                .split('/')
                .nth(slot)
                .filter(|s| !s.is_empty())
                .map(str::parse::<i64>)
            else {
                return false;
            };
            let resolved = if i < 0 { seen[slot] as i64 + i } else { i - 1 };
            resolved < 0 || resolved >= totals[slot] as i64
        });
        if bad {
            return Some(line);
        }
    }
    None
}

/// Merges vertices with identical positions, rewriting `triangles`.
fn weld(positions: Vec<Vec3>, triangles: &mut [[u32; 3]]) -> Vec<Vec3> {
    let mut ids: HashMap<[u32; 3], u32> = HashMap::with_capacity(positions.len());
    let mut welded = Vec::with_capacity(positions.len());
    let remap: Vec<u32> = positions
        .into_iter()
        .map(|p| {
            // Adding zero turns -0.0 into 0.0 so both weld.
            let key = (p + Vec3::ZERO).to_array().map(f32::to_bits);
            *ids.entry(key).or_insert_with(|| {
                welded.push(p);
                (welded.len() - 1) as u32
            })
        })
        .collect();
    for i in triangles.iter_mut().flatten() {
        *i = remap[*i as usize];
    }
    welded
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_index_line_resolves_relative_and_zero() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf -1 -2 -3\nf -1 -2 -4\n";
        assert_eq!(bad_index_line(text, 0), Some(6));
        assert_eq!(bad_index_line("v 0 0 0\nf 0 1 1\n", 0), Some(2));
    }

    #[test]
    fn bad_vertex_line_applies_w() {
        assert_eq!(bad_vertex_line("v 1 2 3\nv 1 2 3 1e-38\n"), Some(2));
        assert_eq!(bad_vertex_line("v 1 2 nan\n"), Some(1));
        assert_eq!(bad_vertex_line("v 1 2 3\n"), None);
    }

    #[test]
    fn weld_merges_signed_zero() {
        let mut t = [[0, 1, 2], [3, 1, 2]];
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(-0.0, 0.0, 0.0)];
        let w = weld(p, &mut t);
        assert_eq!(w.len(), 3);
        assert_eq!(t, [[0, 1, 2], [0, 1, 2]]);
    }
}
