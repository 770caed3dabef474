//! The scene's node tree, walked without recursion (a file may nest nodes
//! arbitrarily deep) and with every node visited at most once (a node
//! reached twice is a cycle or a node with two parents, both invalid).
//! Transforms are composed in `f64`, parent first: `world = parent · local`,
//! with `local = T·R·S` or the node's matrix.

use glam::{DAffine3, DMat3, DQuat, DVec3};

use super::error::GltfError;
use super::json::At;
use crate::level::f32_safe;

/// A node of the scene with its object-to-world transform.
pub(super) struct Placed {
    pub node: usize,
    pub world: DAffine3,
}

/// The displayed scene's nodes in depth-first order (a parent before its
/// children, children in file order). Each reference is checked when it is
/// met, so the pending stack never holds a node twice and stays within the
/// node count, whatever the file claims.
pub(super) fn walk(root: &At) -> Result<Vec<Placed>, GltfError> {
    let scene = root.need("scenes")?.index(root.whole_or("scene", 0)?)?;
    let nodes = root.get("nodes")?;
    let count = match &nodes {
        Some(n) => n.len()?,
        None => 0,
    };
    let mut seen = vec![false; count];
    let mut out: Vec<Placed> = Vec::new();
    // (node, index in `out` of its parent).
    let mut stack: Vec<(usize, Option<usize>)> = Vec::new();
    if let Some(roots) = scene.get("nodes")? {
        push(&roots, None, &mut seen, &mut stack)?;
    }
    while let Some((i, parent)) = stack.pop() {
        let Some(nodes) = &nodes else { break };
        let node = nodes.index(i)?;
        let above = parent.map_or(DAffine3::IDENTITY, |p| out[p].world);
        let world = above * local(&node)?;
        if !f32_safe(world) {
            return Err(
                node.err("transform is not finite or exceeds ±1e30 once composed with its parents")
            );
        }
        out.push(Placed { node: i, world });
        if let Some(children) = node.get("children")? {
            push(&children, Some(out.len() - 1), &mut seen, &mut stack)?;
        }
    }
    Ok(out)
}

/// Checks the node references in `list` and stacks them (reversed, so that
/// they pop in file order).
fn push(
    list: &At,
    parent: Option<usize>,
    seen: &mut [bool],
    stack: &mut Vec<(usize, Option<usize>)>,
) -> Result<(), GltfError> {
    let start = stack.len();
    for reference in list.items()? {
        let i = reference.whole()?;
        let Some(flag) = seen.get_mut(i) else {
            return Err(reference.err(format!("no such node: there are {}", seen.len())));
        };
        if std::mem::replace(flag, true) {
            return Err(reference.err(format!(
                "node {i} is reached twice: expected a tree of nodes (no cycles, one parent each)"
            )));
        }
        stack.push((i, parent));
    }
    stack[start..].reverse();
    Ok(())
}

/// A node's own transform: its matrix, or `T·R·S`.
fn local(node: &At) -> Result<DAffine3, GltfError> {
    if let Some(matrix) = node.get("matrix")? {
        let m: [f64; 16] = matrix.numbers()?;
        if m[3] != 0.0 || m[7] != 0.0 || m[11] != 0.0 || m[15] != 1.0 {
            return Err(matrix.err("expected an affine matrix (last row 0 0 0 1)"));
        }
        return Ok(DAffine3::from_cols_array(&[
            m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10], m[12], m[13], m[14],
        ]));
    }
    let translation = match node.get("translation")? {
        Some(t) => DVec3::from_array(t.numbers()?),
        None => DVec3::ZERO,
    };
    let rotation = match node.get("rotation")? {
        Some(r) => {
            let q = DQuat::from_array(r.numbers()?);
            let length = q.length();
            if !(length.is_finite() && length > 1e-6) {
                return Err(r.err("expected a unit quaternion (x, y, z, w)"));
            }
            DMat3::from_quat(q / length)
        }
        None => DMat3::IDENTITY,
    };
    let scale = match node.get("scale")? {
        Some(s) => DVec3::from_array(s.numbers()?),
        None => DVec3::ONE,
    };
    Ok(DAffine3::from_mat3_translation(
        rotation * DMat3::from_diagonal(scale),
        translation,
    ))
}
