//! Level errors. Everything found in the text names `file:line:column`
//! (1-based; the column is that of the offending token) and says what was
//! expected.

use crate::limits::{cut, quote};
use crate::mesh::MeshError;

#[derive(Debug, thiserror::Error)]
pub enum LevelError {
    /// The level file itself could not be read.
    #[error("{file}: cannot read level: {message}")]
    Read { file: String, message: String },
    #[error("{file}:{line}:{column}: {kind}")]
    At {
        file: String,
        line: usize,
        column: usize,
        kind: LevelErrorKind,
    },
    /// A glTF level: `at` is the JSON path (`accessors[2].count`) or the
    /// node the problem belongs to.
    #[error("{file}: {at}: {message}")]
    Gltf {
        file: String,
        at: String,
        message: String,
    },
}

impl LevelError {
    /// `kind` at `line` and `column` of `file`.
    pub fn at(file: &str, line: usize, column: usize, kind: LevelErrorKind) -> LevelError {
        LevelError::At {
            file: file.to_string(),
            line,
            column,
            kind,
        }
    }

    pub fn line(&self) -> Option<usize> {
        match self {
            LevelError::At { line, .. } => Some(*line),
            LevelError::Read { .. } | LevelError::Gltf { .. } => None,
        }
    }

    pub fn column(&self) -> Option<usize> {
        match self {
            LevelError::At { column, .. } => Some(*column),
            LevelError::Read { .. } | LevelError::Gltf { .. } => None,
        }
    }

    pub fn kind(&self) -> Option<&LevelErrorKind> {
        match self {
            LevelError::At { kind, .. } => Some(kind),
            LevelError::Read { .. } | LevelError::Gltf { .. } => None,
        }
    }
}

/// What went wrong at a place in a level file.
#[derive(Debug, thiserror::Error)]
pub enum LevelErrorKind {
    /// `found` is already quoted, or says "end of line".
    #[error("expected {expected}, found {found}")]
    Expected { expected: String, found: String },
    #[error("expected UTF-8 text, found a byte that is not")]
    NotUtf8,
    #[error("expected a finite number for {what}, found {}", quote(.found))]
    NotFinite { what: String, found: String },
    #[error("unknown model {}: expected {}", quote(.model), alternatives(.tried))]
    UnknownModel { model: String, tried: Vec<String> },
    #[error("model {}: {message}", quote(.model))]
    ModelNotFile { model: String, message: String },
    // Shown inline rather than as `source()` so that it is printed once.
    #[error("cannot load model {}: {error}", quote(.model))]
    Mesh { model: String, error: MeshError },
    #[error(
        "unknown key {}: expected one of ModelCount, PortalSize, Link, Light, Ambient, Fog, Terminal, Camera, Shadows, LightHops, Bounces",
        quote(.key)
    )]
    UnknownKey { key: String },
    #[error("duplicate key {key}: expected it once, first given on line {first_line}")]
    DuplicateKey { key: String, first_line: usize },
    #[error(
        "expected 9 numbers after the model name (position xyz, rotation xyz, scale xyz), found {found}"
    )]
    NumberCount { found: usize },
    #[error("zero scale {axis}: expected a non-zero scale")]
    ZeroScale { axis: char },
    #[error(
        "expected a finite, invertible transform (it and its inverse within ±1e30), found one that over- or underflows"
    )]
    BadTransform,
    #[error("placed model reaches beyond ±{max:e}: expected a smaller position or scale")]
    BeyondWorld { max: f64 },
    #[error(
        "link between {a} and {b} over- or underflows: expected portals whose sizes differ by a factor of at most {:e}",
        crate::limits::MAX_TRAVEL_SCALE
    )]
    BadLink { a: String, b: String },
    #[error("the level's models have more than {max} triangles together: expected fewer")]
    TooManyTriangles { max: usize },
    #[error("line is longer than {max} bytes: expected a level file (short text lines)")]
    LineTooLong { max: usize },
    #[error("bad attribute {}: expected {expected}", cut(.attribute))]
    BadAttribute { attribute: String, expected: String },
    #[error(
        "duplicate instance name {}: expected a unique name, first used on line {first_line}",
        quote(.name)
    )]
    DuplicateName { name: String, first_line: usize },
    #[error("too many lights: expected at most {max} % Light: lines")]
    TooManyLights { max: usize },
    #[error(
        "LightHops {hops} with {pairs} portal pairs and {lights} lights gives {paths} light paths per shading point: expected at most {max} (lower LightHops)"
    )]
    TooManyLightPaths {
        hops: u32,
        pairs: usize,
        lights: usize,
        paths: u64,
        max: u64,
    },
    #[error("ModelCount is {declared} but the level has {found} instances: expected them to match")]
    ModelCount { declared: usize, found: usize },
    #[error("level has no instances: expected at least one model line")]
    Empty,
    #[error(
        "unknown instance {}: expected an instance name or a 0-based index below {count}",
        quote(.reference)
    )]
    UnknownInstance { reference: String, count: usize },
    #[error(
        "{instance} is not a portal: expected a portal (model name starting with \"portal\", or portal=true)"
    )]
    NotAPortal { instance: String },
    #[error("portal {portal} is linked to itself: expected two different portals")]
    SelfLink { portal: String },
    #[error(
        "portal {portal} is already linked on line {first_line}: expected each portal in at most one link"
    )]
    LinkedTwice { portal: String, first_line: usize },
    #[error(
        "portal {portal} has no partner: expected an even number of portals not named by % Link:, found {unlinked}"
    )]
    UnpairedPortal { portal: String, unlinked: usize },
}

/// The places tried, each cut like any quoted text.
fn alternatives(tried: &[String]) -> String {
    let cut: Vec<String> = tried.iter().map(|t| cut(t)).collect();
    cut.join(" or ")
}
