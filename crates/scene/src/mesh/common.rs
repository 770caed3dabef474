//! What every loader builds and reports: the mesh, its errors, and the
//! loaders' shared checks and tail, below the loaders so that they and the
//! format dispatch above them both stand on it.

use glam::Vec3;

use super::normals::{self, drop_degenerate_triangles};

/// An indexed triangle mesh in its own object space.
///
/// Invariants (upheld by every loader): `normals.len() == positions.len()`,
/// every index is `< positions.len()`, no triangle has zero area, and every
/// coordinate and normal is finite.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
}

/// A model file that could not be turned into a [`Mesh`].
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    /// `line` is 0 where no line applies (a binary PLY payload, a check on
    /// the whole file).
    #[error("{path}:{line}: {message}")]
    Parse {
        path: String,
        line: usize,
        message: String,
    },
    #[error("{path}: unsupported model format (expected .obj or .ply)")]
    UnsupportedFormat { path: String },
}

/// What loading did to a file's triangles, for logs and tests.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MeshStats {
    /// Triangles the file describes once polygons are fanned and strips
    /// decoded. Strip triangles with a repeated index only stitch strips
    /// together and are not counted.
    pub source_triangles: usize,
    /// How many of those were dropped as degenerate; the mesh has the rest.
    pub dropped_degenerate: usize,
}

/// Whether a file coordinate is usable (finite and within
/// [`MAX_COORD`](crate::limits::MAX_COORD), compared in `f32` so that a
/// file's `1e30` is within it).
pub(crate) fn valid_position(p: Vec3) -> bool {
    p.is_finite() && p.abs().max_element() <= crate::limits::MAX_COORD as f32
}

pub(crate) fn parse_error(name: &str, line: usize, message: impl Into<String>) -> MeshError {
    MeshError::Parse {
        path: name.to_string(),
        line,
        message: message.into(),
    }
}

pub(crate) fn io_error(name: &str, err: &std::io::Error) -> MeshError {
    MeshError::Io {
        path: name.to_string(),
        message: err.to_string(),
    }
}

/// Refuses a mesh of more than [`MAX_TRIANGLES`](crate::limits::MAX_TRIANGLES)
/// triangles.
pub(crate) fn check_triangles(name: &str, line: usize, count: usize) -> Result<(), MeshError> {
    use crate::limits::MAX_TRIANGLES;
    if count > MAX_TRIANGLES {
        let msg = format!(
            "more than {MAX_TRIANGLES} triangles: expected a mesh within raygate's triangle cap"
        );
        return Err(parse_error(name, line, msg));
    }
    Ok(())
}

/// Shared tail of the loaders: drops degenerate triangles (logging how many)
/// and settles the normals. Positions and indices must already be valid.
pub(crate) fn finish(
    name: &str,
    positions: Vec<Vec3>,
    mut triangles: Vec<[u32; 3]>,
    file_normals: Option<Vec<Vec3>>,
) -> (Mesh, MeshStats) {
    let source_triangles = triangles.len();
    let dropped = drop_degenerate_triangles(&positions, &mut triangles);
    if dropped > 0 {
        log::warn!("{name}: dropped {dropped} degenerate triangle(s) of {source_triangles}");
    }
    let normals = normals::resolve_normals(&positions, &triangles, file_normals);
    let mesh = Mesh {
        positions,
        normals,
        triangles,
    };
    let stats = MeshStats {
        source_triangles,
        dropped_degenerate: dropped,
    };
    (mesh, stats)
}
