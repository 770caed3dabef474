//! Why an edit or a frame was refused. A refused edit changes nothing.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum WorldError {
    #[error("instance {index}: expected an instance index below {count}")]
    NoInstance { index: usize, count: usize },
    #[error("mesh {mesh}: expected one of the level's {count} loaded meshes")]
    NoMesh { mesh: usize, count: usize },
    #[error("instance {0} is not a portal: expected a portal (an instance with portal=true)")]
    NotAPortal(usize),
    #[error("portal {0} linked to itself: expected two different portals")]
    SelfLink(usize),
    #[error(
        "placement {position:?} {rotation_deg:?} {scale:?}: expected finite numbers, \
         non-zero scales, and a placed mesh within the level's coordinate bounds"
    )]
    BadPlacement {
        position: [f64; 3],
        rotation_deg: [f64; 3],
        scale: [f64; 3],
    },
    #[error(
        "link between instances {a} and {b}: its mapping does not survive rounding to f32 \
         (portals of wildly different scales?); expected portals of comparable size"
    )]
    BadLink { a: usize, b: usize },
    #[error("name {0:?}: expected a name no other instance has, not all digits, without commas")]
    BadName(String),
    #[error("{0}")]
    TooDeep(String),
    #[error("model {name:?}: {message}; expected it in the level's models/ folder")]
    Model { name: String, message: String },
    #[error("cannot write {path}: {message}")]
    Write { path: String, message: String },
}
