//! Wavefront OBJ through tobj: every object and group merged into one mesh.

use std::collections::HashMap;
use std::io::{self, BufRead, Read};

use glam::Vec3;
use tobj::LoadError;

use super::common::{
    Mesh, MeshError, MeshStats, check_triangles, finish, io_error, parse_error, valid_position,
};
use super::source::Source;
use crate::limits::{MAX_COORD, MAX_TRIANGLES, MAX_VERTICES};
use crate::text::LineReader;

pub(super) fn read(source: &Source) -> Result<(Mesh, MeshStats), MeshError> {
    let name = source.name();
    let (inner, _) = source.open().map_err(|e| io_error(&name, &e))?;
    let mut reader = Counted {
        lines: LineReader::new(inner),
        vertices: 0,
        texcoords: 0,
        normals: 0,
        triangles: 0,
    };
    // Triangulated, one index for position and normal, and no points or
    // lines (they would only be degenerate triangles).
    let options = tobj::GPU_LOAD_OPTIONS;
    // Materials do not matter for geometry, so no .mtl file is opened.
    let loaded = tobj::load_obj_buf(&mut reader, &options, |_| Err(LoadError::OpenFileFailed));
    let (models, _) = loaded.map_err(|e| tobj_error(source, e, &reader.lines))?;

    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut all_normals = true;
    let mut triangles = Vec::new();
    for model in &models {
        let m = &model.mesh;
        let base = positions.len();
        let count = m.positions.len() / 3;
        if base + count > u32::MAX as usize {
            return Err(parse_error(&name, 0, "more than 2^32 vertices"));
        }
        positions.extend(m.positions.chunks_exact(3).map(Vec3::from_slice));
        if m.normals.len() == m.positions.len() {
            normals.extend(m.normals.chunks_exact(3).map(Vec3::from_slice));
        } else {
            all_normals = false;
        }
        for t in m.indices.chunks_exact(3) {
            if t.iter().any(|&i| i as usize >= count) {
                return Err(parse_error(&name, 0, "tobj produced an out-of-range index"));
            }
            triangles.push([0, 1, 2].map(|k| t[k] + base as u32));
        }
    }
    check_triangles(&name, 0, triangles.len())?;

    if !positions.iter().all(|&p| valid_position(p)) {
        let line = find_line(source, bad_vertex_line);
        let msg = format!("vertex coordinate is not finite or exceeds {MAX_COORD:e}");
        return Err(parse_error(&name, line, msg));
    }

    let file_normals = if all_normals {
        Some(normals)
    } else {
        // Without normals, tobj's per-texcoord vertex copies only split the
        // smooth shading at UV seams, so weld them.
        positions = weld(positions, &mut triangles);
        None
    };
    Ok(finish(&name, positions, triangles, file_normals))
}

/// The lines tobj reads, bounded by [`LineReader`], with the vertices and
/// triangles they declare counted so that a file past the caps is refused
/// before tobj builds anything that large, and face indices checked before
/// tobj does arithmetic on them.
struct Counted<R> {
    lines: LineReader<R>,
    vertices: usize,
    texcoords: usize,
    normals: usize,
    triangles: usize,
}

impl<R: BufRead> Counted<R> {
    /// tobj resolves a relative index `-k` to `count - k` in `usize`, and
    /// scales every index by 2 or 3 unchecked: a relative index before the
    /// first element, or an index past any mesh this reader accepts, would
    /// wrap. Such a face is refused here, at its line.
    fn check_face(&mut self, words: std::str::SplitWhitespace<'_>) -> io::Result<()> {
        let kinds = [
            ("v", self.vertices),
            ("vt", self.texcoords),
            ("vn", self.normals),
        ];
        for word in words {
            for (slot, part) in word.split('/').enumerate().take(3) {
                let Ok(index) = part.parse::<i64>() else {
                    continue; // empty or not a number: tobj reports it
                };
                let (kind, so_far) = kinds[slot];
                let msg = if index.unsigned_abs() > MAX_VERTICES as u64 {
                    format!(
                        "{kind} index {index} is beyond any mesh of at most {MAX_VERTICES} vertices"
                    )
                } else if index < 0 && index.unsigned_abs() > so_far as u64 {
                    format!(
                        "relative {kind} index {index} points before the first {kind} \
                         ({so_far} declared so far)"
                    )
                } else {
                    continue;
                };
                return Err(self.lines.fail_last(msg));
            }
        }
        Ok(())
    }
}

impl<R: BufRead> Read for Counted<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        self.lines.read(buf)
    }
}

impl<R: BufRead> BufRead for Counted<R> {
    fn fill_buf(&mut self) -> io::Result<&[u8]> {
        self.lines.fill_buf()
    }

    fn consume(&mut self, amt: usize) {
        self.lines.consume(amt);
    }

    // tobj reads through `lines()`, which calls this once per line.
    fn read_line(&mut self, buf: &mut String) -> io::Result<usize> {
        let start = buf.len();
        let n = self.lines.read_line(buf)?;
        let line = buf[start..].to_owned();
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => self.vertices += 1,
            Some("vt") => self.texcoords += 1,
            Some("vn") => self.normals += 1,
            Some("f" | "l") => {
                self.triangles += words.clone().count().saturating_sub(2);
                self.check_face(words)?;
            }
            _ => {}
        }
        if self.vertices > MAX_VERTICES {
            let msg = format!("more than {MAX_VERTICES} vertices: expected a smaller mesh");
            return Err(self.lines.fail_last(msg));
        }
        if self.triangles > MAX_TRIANGLES {
            let msg = format!("more than {MAX_TRIANGLES} triangles: expected a smaller mesh");
            return Err(self.lines.fail_last(msg));
        }
        Ok(n)
    }
}

fn tobj_error<R: BufRead>(source: &Source, err: LoadError, lines: &LineReader<R>) -> MeshError {
    let name = source.name();
    if let (LoadError::ReadError, Some(failure)) = (&err, lines.failure()) {
        return parse_error(&name, failure.line, failure.message.clone());
    }
    let message = err.to_string();
    let line = match err {
        // Raised once a whole object is exported, not at the face's line.
        LoadError::FaceVertexOutOfBounds => find_line(source, |l| bad_index_line(l, 0)),
        LoadError::FaceTexCoordOutOfBounds => find_line(source, |l| bad_index_line(l, 1)),
        LoadError::FaceNormalOutOfBounds => find_line(source, |l| bad_index_line(l, 2)),
        LoadError::FaceColorOutOfBounds => 0,
        // The failing line could not be read, so it is the next one.
        LoadError::ReadError => lines.lines() + 1,
        _ => lines.lines(),
    };
    parse_error(&name, line, message)
}

/// Numbered lines of a fresh read of the file.
type Lines<'a> = Box<dyn FnMut() -> Box<dyn Iterator<Item = (usize, String)> + 'a> + 'a>;

/// Rereads the file (on the error path only, streaming) for `search`; 0 if
/// unknown.
fn find_line(source: &Source, search: fn(&mut Lines) -> Option<usize>) -> usize {
    let mut lines: Lines = Box::new(|| match source.open() {
        Ok((reader, _)) => Box::new(LineReader::new(reader).numbered()),
        Err(_) => Box::new(std::iter::empty()),
    });
    search(&mut lines).unwrap_or(0)
}

/// A line with its first word split off.
fn statement(line: &str) -> Option<(&str, std::str::SplitWhitespace<'_>)> {
    let mut words = line.split_whitespace();
    words.next().map(|w| (w, words))
}

/// The first `v` line whose coordinates (after tobj's `w` division) are
/// unusable.
fn bad_vertex_line(lines: &mut Lines) -> Option<usize> {
    lines().find_map(|(line, text)| {
        let (word, words) = statement(&text)?;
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
fn bad_index_line(lines: &mut Lines, slot: usize) -> Option<usize> {
    const KINDS: [&str; 3] = ["v", "vt", "vn"];
    let mut totals = [0usize; 3];
    for (_, text) in lines() {
        if let Some(k) = statement(&text).and_then(|(w, _)| KINDS.iter().position(|&k| k == w)) {
            totals[k] += 1;
        }
    }
    let mut seen = [0usize; 3];
    for (line, text) in lines() {
        let Some((word, words)) = statement(&text) else {
            continue;
        };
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

    fn lines_of(text: &'static str) -> Lines<'static> {
        Box::new(move || {
            Box::new(
                text.lines()
                    .map(String::from)
                    .enumerate()
                    .map(|(i, l)| (i + 1, l)),
            )
        })
    }

    #[test]
    fn bad_index_line_resolves_relative_and_zero() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf -1 -2 -3\nf -1 -2 -4\n";
        assert_eq!(bad_index_line(&mut lines_of(text), 0), Some(6));
        assert_eq!(
            bad_index_line(&mut lines_of("v 0 0 0\nf 0 1 1\n"), 0),
            Some(2)
        );
    }

    #[test]
    fn bad_vertex_line_applies_w() {
        assert_eq!(
            bad_vertex_line(&mut lines_of("v 1 2 3\nv 1 2 3 1e-38\n")),
            Some(2)
        );
        assert_eq!(bad_vertex_line(&mut lines_of("v 1 2 nan\n")), Some(1));
        assert_eq!(bad_vertex_line(&mut lines_of("v 1 2 3\n")), None);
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
