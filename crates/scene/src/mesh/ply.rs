//! PLY (ASCII, binary little and big endian) through ply-rs-bw, with the
//! triangles in a `face` list or a `tristrips` element.

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use glam::Vec3;
use ply_rs_bw::parser::{ParseError, Parser, Reader};
use ply_rs_bw::ply::{
    ElementDef, Encoding, Property, PropertyAccess, PropertyAccessResult, PropertyType, ScalarType,
};

use super::{Mesh, MeshError, MeshStats, finish, io_error, parse_error, valid_position};

pub(super) fn load(path: &Path) -> Result<(Mesh, MeshStats), MeshError> {
    let file = File::open(path).map_err(|e| io_error(path, &e))?;
    let mut reader = Reader::new(BufReader::new(file));
    let parser = Parser::<Row>::new();
    let header = parser
        .read_header(&mut reader)
        .map_err(|e| ply_error(path, &e, true))?;
    let ascii = header.encoding == Encoding::Ascii;

    let mut vertices = Vertices::default();
    let mut lists = Vec::new();
    // Elements must be read in header order; unknown ones are read and dropped.
    for (name, def) in &header.elements {
        let first_line = if ascii { reader.line() } else { 0 };
        let rows = parser
            .read_payload_for_element(&mut reader, def, &header)
            .map_err(|e| ply_error(path, &e, ascii))?;
        let at = Rows { first_line, rows };
        match name.as_str() {
            "vertex" => vertices = Vertices::new(path, def, at)?,
            "face" => lists.push((Topology::Faces, list_check(path, def, at)?)),
            "tristrips" => lists.push((Topology::Strips, list_check(path, def, at)?)),
            _ => {}
        }
    }

    let count = vertices.positions.len();
    if count > u32::MAX as usize {
        return Err(parse_error(path, 0, "more than 2^32 vertices"));
    }
    let mut triangles = Vec::new();
    for (topology, rows) in &lists {
        for (i, row) in rows.rows.iter().enumerate() {
            let line = rows.line(i);
            let what = topology.name();
            let check = |v: i64| {
                if (0..count as i64).contains(&v) {
                    Ok(v as u32)
                } else {
                    let msg = format!("{what} {i}: vertex index {v} out of range (0..{count})");
                    Err(parse_error(path, line, msg))
                }
            };
            match topology {
                Topology::Faces => fan(&row.list, check, &mut triangles)?,
                Topology::Strips => strips(&row.list, check, &mut triangles)?,
            }
        }
    }
    Ok(finish(
        path,
        vertices.positions,
        triangles,
        vertices.normals,
    ))
}

/// The properties the loader reads from any element; the rest are ignored.
#[derive(Default)]
struct Row {
    xyz: [f32; 3],
    normal: [f32; 3],
    list: Vec<i64>,
}

impl PropertyAccess for Row {
    fn new() -> Self {
        Row::default()
    }

    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        let slot = match name {
            "x" => &mut self.xyz[0],
            "y" => &mut self.xyz[1],
            "z" => &mut self.xyz[2],
            "nx" => &mut self.normal[0],
            "ny" => &mut self.normal[1],
            "nz" => &mut self.normal[2],
            "vertex_indices" | "vertex_index" => {
                self.list = list_values(&property);
                return PropertyAccessResult::Set;
            }
            _ => return PropertyAccessResult::Ignored,
        };
        // Integer coordinates are legal PLY; doubles beyond f32 become
        // infinite and are rejected later.
        *slot = property.to_f32_lossy().unwrap_or(f32::NAN);
        PropertyAccessResult::Set
    }
}

fn list_values(property: &Property) -> Vec<i64> {
    fn wide<T: Copy + Into<i64>>(v: &[T]) -> Vec<i64> {
        v.iter().map(|&x| x.into()).collect()
    }
    match property {
        Property::ListChar(v) => wide(v),
        Property::ListUChar(v) => wide(v),
        Property::ListShort(v) => wide(v),
        Property::ListUShort(v) => wide(v),
        Property::ListInt(v) => wide(v),
        Property::ListUInt(v) => wide(v),
        // Float lists are rejected from the header (`list_check`).
        _ => Vec::new(),
    }
}

/// One element's rows and where they start in an ASCII file.
struct Rows {
    first_line: usize,
    rows: Vec<Row>,
}

impl Rows {
    /// The line of row `i`: one row per line in ASCII, 0 in binary.
    fn line(&self, i: usize) -> usize {
        if self.first_line == 0 {
            0
        } else {
            self.first_line + i
        }
    }
}

#[derive(Default)]
struct Vertices {
    positions: Vec<Vec3>,
    normals: Option<Vec<Vec3>>,
}

impl Vertices {
    fn new(path: &Path, def: &ElementDef, rows: Rows) -> Result<Vertices, MeshError> {
        let has = |names: [&str; 3]| names.iter().all(|n| def.properties.contains_key(*n));
        if !has(["x", "y", "z"]) {
            return Err(parse_error(path, 0, "vertex element lacks x, y or z"));
        }
        let mut positions = Vec::with_capacity(rows.rows.len());
        for (i, row) in rows.rows.iter().enumerate() {
            let p = Vec3::from_array(row.xyz);
            if !valid_position(p) {
                let msg = format!("vertex {i}: coordinate is not finite or exceeds 1e30");
                return Err(parse_error(path, rows.line(i), msg));
            }
            positions.push(p);
        }
        let normals = has(["nx", "ny", "nz"]).then(|| {
            rows.rows
                .iter()
                .map(|r| Vec3::from_array(r.normal))
                .collect()
        });
        Ok(Vertices { positions, normals })
    }
}

#[derive(Clone, Copy)]
enum Topology {
    Faces,
    Strips,
}

impl Topology {
    fn name(self) -> &'static str {
        match self {
            Topology::Faces => "face",
            Topology::Strips => "tristrip",
        }
    }
}

/// Checks that an element carries its index list, and passes its rows on.
fn list_check(path: &Path, def: &ElementDef, rows: Rows) -> Result<Rows, MeshError> {
    let is_list = |n: &str| {
        def.properties
            .get(n)
            .is_some_and(|p| matches!(&p.data_type, PropertyType::List(_, t) if is_integer(t)))
    };
    if is_list("vertex_indices") || is_list("vertex_index") {
        Ok(rows)
    } else {
        let msg = format!("{} element lacks an integer vertex_indices list", def.name);
        Err(parse_error(path, 0, msg))
    }
}

fn is_integer(t: &ScalarType) -> bool {
    !matches!(t, ScalarType::Float | ScalarType::Double)
}

/// Fans a polygon into triangles; faces with fewer than 3 corners give none.
fn fan(
    list: &[i64],
    check: impl Fn(i64) -> Result<u32, MeshError>,
    out: &mut Vec<[u32; 3]>,
) -> Result<(), MeshError> {
    let corners = list
        .iter()
        .map(|&v| check(v))
        .collect::<Result<Vec<_>, _>>()?;
    if let Some((&first, rest)) = corners.split_first() {
        out.extend(rest.windows(2).map(|w| [first, w[0], w[1]]));
    }
    Ok(())
}

/// Decodes strips separated by -1. Odd triangles of a strip are flipped to
/// keep one winding; triangles with a repeated index only stitch strips
/// together and are skipped (but still advance the parity).
fn strips(
    list: &[i64],
    check: impl Fn(i64) -> Result<u32, MeshError>,
    out: &mut Vec<[u32; 3]>,
) -> Result<(), MeshError> {
    for run in list.split(|&v| v == -1) {
        let run = run
            .iter()
            .map(|&v| check(v))
            .collect::<Result<Vec<_>, _>>()?;
        for (k, w) in run.windows(3).enumerate() {
            let t = if k % 2 == 0 {
                [w[0], w[1], w[2]]
            } else {
                [w[1], w[0], w[2]]
            };
            if t[0] != t[1] && t[1] != t[2] && t[0] != t[2] {
                out.push(t);
            }
        }
    }
    Ok(())
}

/// Header errors always have a line; payload ones only in ASCII.
fn ply_error(path: &Path, err: &ParseError, lines: bool) -> MeshError {
    let text = err.to_string();
    let line = err.line().filter(|_| lines);
    // ply-rs puts "Line N: " in front when it knows N; the error has a field.
    let message = err
        .line()
        .and_then(|n| text.strip_prefix(&format!("Line {n}: ")))
        .unwrap_or(&text);
    // Its messages quote the whole offending line, which may be huge.
    let mut message = message.replace("\n'", "'").replace("\n\t", "; ");
    if let Some((cut, _)) = message.char_indices().nth(300) {
        message.truncate(cut);
        message.push('…');
    }
    parse_error(path, line.unwrap_or(0), message)
}
