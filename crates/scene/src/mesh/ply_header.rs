//! Checks on a PLY header before any payload is read: every element has
//! properties, and every declared count fits in the bytes that follow the
//! header and in raygate's caps. ply-rs would otherwise loop (and
//! allocate) as many times as a count says, whatever the file holds.

use ply_rs_bw::ply::{ElementDef, Encoding, Header, PropertyType, ScalarType};

use super::common::{MeshError, parse_error};
use crate::limits::{MAX_TRIANGLES, MAX_VERTICES, quote};

/// Refuses a header whose counts the file cannot back. `available` is the
/// number of bytes after the header.
pub(super) fn check(name: &str, header: &Header, available: u64) -> Result<(), MeshError> {
    let ascii = header.encoding == Encoding::Ascii;
    let mut needed: u128 = 0;
    for def in header.elements.values() {
        let element = quote(&def.name);
        if def.properties.is_empty() {
            let msg = format!("element {element} has no properties: expected at least one");
            return Err(parse_error(name, 0, msg));
        }
        let cap = match def.name.as_str() {
            "vertex" => Some((MAX_VERTICES, "vertices")),
            "face" | "tristrips" => Some((MAX_TRIANGLES, "triangles")),
            _ => None,
        };
        if let Some((cap, what)) = cap.filter(|&(cap, _)| def.count > cap) {
            let msg = format!(
                "element {element} declares {} items: expected at most {cap} (raygate's cap on {what})",
                def.count
            );
            return Err(parse_error(name, 0, msg));
        }
        let each = min_item_bytes(def, ascii);
        needed += def.count as u128 * u128::from(each);
        // An ASCII file's last line may lack its newline.
        if needed > u128::from(available) + u128::from(ascii) {
            let msg = format!(
                "element {element} declares {} items of at least {each} bytes each, \
                 more than the {available} bytes after the header hold: \
                 expected counts that match the file (is it truncated?)",
                def.count
            );
            return Err(parse_error(name, 0, msg));
        }
    }
    Ok(())
}

/// The fewest bytes one item of `def` can take: in binary the sizes of its
/// scalars and list counts (a list may be empty); in ASCII one character
/// and one separator per property (a list has at least its count).
fn min_item_bytes(def: &ElementDef, ascii: bool) -> u64 {
    if ascii {
        return 2 * def.properties.len() as u64;
    }
    def.properties
        .values()
        .map(|p| match &p.data_type {
            PropertyType::Scalar(t) | PropertyType::List(t, _) => scalar_bytes(t),
        })
        .sum()
}

fn scalar_bytes(t: &ScalarType) -> u64 {
    match t {
        ScalarType::Char | ScalarType::UChar => 1,
        ScalarType::Short | ScalarType::UShort => 2,
        ScalarType::Int | ScalarType::UInt | ScalarType::Float => 4,
        ScalarType::Double => 8,
    }
}
