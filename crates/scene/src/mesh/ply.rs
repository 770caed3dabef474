//! PLY (ASCII, binary little and big endian) through ply-rs-bw, with the
//! triangles in a `face` list or a `tristrips` element. The header is
//! checked (`ply_header`) before any payload is read.

use std::io::BufRead;

use glam::Vec3;
use ply_rs_bw::parser::{ParseError, Parser, Reader};
use ply_rs_bw::ply::{
    ElementDef, Encoding, Property, PropertyAccess, PropertyAccessResult, PropertyType, ScalarType,
};

use super::common::{
    Mesh, MeshError, MeshStats, check_triangles, finish, io_error, parse_error, valid_position,
};
use super::ply_header as header;
use super::source::Source;
use crate::limits::{MAX_COORD, cut};
use crate::text::LineReader;

type PlyReader<'a> = Reader<LineReader<Box<dyn BufRead + 'a>>>;

pub(super) fn read(source: &Source) -> Result<(Mesh, MeshStats), MeshError> {
    let name = source.name();
    let (inner, size) = source.open().map_err(|e| io_error(&name, &e))?;
    let mut reader: PlyReader = Reader::new(LineReader::new(inner));
    let header = Parser::<Ignored>::new()
        .read_header(&mut reader)
        .map_err(|e| ply_error(&name, &e, true, &reader))?;
    let after_header = size.saturating_sub(reader.get_ref().offset());
    header::check(&name, &header, after_header)?;
    let ascii = header.encoding == Encoding::Ascii;

    let mut vertices = Vertices::default();
    let mut lists = Vec::new();
    // Elements must be read in header order; unknown ones are read and
    // dropped without being kept.
    for (element, def) in &header.elements {
        let first_line = if ascii { reader.line() } else { 0 };
        let fail = |e: ParseError, reader: &PlyReader| ply_error(&name, &e, ascii, reader);
        match element.as_str() {
            "vertex" => {
                let rows = Parser::<Point>::new()
                    .read_payload_for_element(&mut reader, def, &header)
                    .map_err(|e| fail(e, &reader))?;
                vertices = Vertices::new(&name, def, Rows { first_line, rows })?;
            }
            "face" | "tristrips" => {
                let rows = Parser::<Corners>::new()
                    .read_payload_for_element(&mut reader, def, &header)
                    .map_err(|e| fail(e, &reader))?;
                let topology = if element == "face" {
                    Topology::Faces
                } else {
                    Topology::Strips
                };
                lists.push((topology, list_check(&name, def, Rows { first_line, rows })?));
            }
            _ => {
                Parser::<Ignored>::new()
                    .read_payload_for_element(&mut reader, def, &header)
                    .map_err(|e| fail(e, &reader))?;
            }
        }
    }

    let count = vertices.positions.len();
    if count > u32::MAX as usize {
        return Err(parse_error(&name, 0, "more than 2^32 vertices"));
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
                    Err(parse_error(&name, line, msg))
                }
            };
            match topology {
                Topology::Faces => fan(&row.list, check, &mut triangles)?,
                Topology::Strips => strips(&row.list, check, &mut triangles)?,
            }
            check_triangles(&name, line, triangles.len())?;
        }
    }
    Ok(finish(
        &name,
        vertices.positions,
        triangles,
        vertices.normals,
    ))
}

/// A row of an element the loader does not use: nothing is kept, so a
/// large count of them costs no memory.
struct Ignored;

impl PropertyAccess for Ignored {
    fn new() -> Self {
        Ignored
    }

    fn set_property(&mut self, _: &str, _: Property) -> PropertyAccessResult {
        PropertyAccessResult::Ignored
    }
}

/// The vertex properties the loader reads; the rest are ignored.
#[derive(Default)]
struct Point {
    xyz: [f32; 3],
    normal: [f32; 3],
}

impl PropertyAccess for Point {
    fn new() -> Self {
        Point::default()
    }

    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        let slot = match name {
            "x" => &mut self.xyz[0],
            "y" => &mut self.xyz[1],
            "z" => &mut self.xyz[2],
            "nx" => &mut self.normal[0],
            "ny" => &mut self.normal[1],
            "nz" => &mut self.normal[2],
            _ => return PropertyAccessResult::Ignored,
        };
        // Integer coordinates are legal PLY; doubles beyond f32 become
        // infinite and are rejected later.
        *slot = property.to_f32_lossy().unwrap_or(f32::NAN);
        PropertyAccessResult::Set
    }
}

/// A face's or strip's index list; other properties are ignored.
#[derive(Default)]
struct Corners {
    list: Vec<i64>,
}

impl PropertyAccess for Corners {
    fn new() -> Self {
        Corners::default()
    }

    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        if matches!(name, "vertex_indices" | "vertex_index") {
            self.list = list_values(&property);
            return PropertyAccessResult::Set;
        }
        PropertyAccessResult::Ignored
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
struct Rows<R> {
    first_line: usize,
    rows: Vec<R>,
}

impl<R> Rows<R> {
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
    fn new(name: &str, def: &ElementDef, rows: Rows<Point>) -> Result<Vertices, MeshError> {
        let has = |names: [&str; 3]| names.iter().all(|n| def.properties.contains_key(*n));
        if !has(["x", "y", "z"]) {
            return Err(parse_error(name, 0, "vertex element lacks x, y or z"));
        }
        // The rows are already in memory, so their count is backed by data.
        let mut positions = Vec::with_capacity(rows.rows.len());
        for (i, row) in rows.rows.iter().enumerate() {
            let p = Vec3::from_array(row.xyz);
            if !valid_position(p) {
                let msg = format!("vertex {i}: coordinate is not finite or exceeds {MAX_COORD:e}");
                return Err(parse_error(name, rows.line(i), msg));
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
fn list_check(
    name: &str,
    def: &ElementDef,
    rows: Rows<Corners>,
) -> Result<Rows<Corners>, MeshError> {
    let is_list = |n: &str| {
        def.properties
            .get(n)
            .is_some_and(|p| matches!(&p.data_type, PropertyType::List(_, t) if is_integer(t)))
    };
    if is_list("vertex_indices") || is_list("vertex_index") {
        Ok(rows)
    } else {
        let msg = format!("{} element lacks an integer vertex_indices list", def.name);
        Err(parse_error(name, 0, msg))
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

/// Header errors always have a line; payload ones only in ASCII. A refusal
/// by the line reader (a line too long, a byte not UTF-8) is reported as
/// itself rather than as ply-rs's I/O error.
fn ply_error(name: &str, err: &ParseError, lines: bool, reader: &PlyReader) -> MeshError {
    if let Some(failure) = reader.get_ref().failure() {
        return parse_error(name, failure.line, failure.message.clone());
    }
    let text = err.to_string();
    let line = err.line().filter(|_| lines);
    // ply-rs puts "Line N: " in front when it knows N; the error has a field.
    let message = err
        .line()
        .and_then(|n| text.strip_prefix(&format!("Line {n}: ")))
        .unwrap_or(&text);
    // Its messages quote the whole offending line, which may be long.
    let message = cut(&message.replace("\n'", "'").replace("\n\t", "; "));
    parse_error(name, line.unwrap_or(0), message)
}
