//! `% Link:` resolution, once every instance is known (links may name
//! instances placed further down), and the seed's pairing of the rest.

use glam::{DAffine3, DMat3};

use super::error::{LevelError, LevelErrorKind as K};
use super::parse::Parser;
use super::tokens::Tok;
use super::{LinkMapping, PortalLink};
use crate::limits::{MAX_COORD, cut, quote, travel_scale_ok};

/// A `% Link:` line, resolved once every instance is known.
pub(super) struct PendingLink<'a> {
    pub line: usize,
    pub a: Tok<'a>,
    pub b: Tok<'a>,
    pub mapping: LinkMapping,
}

impl Parser<'_> {
    /// `model (instance i, line n)`, or the instance's name in quotes.
    pub(super) fn describe(&self, i: usize) -> String {
        let inst = &self.instances[i];
        let label = match &inst.name {
            Some(name) => quote(name),
            None => cut(&self.mesh_names[inst.mesh]),
        };
        format!("{label} (instance {i}, line {})", inst.line)
    }

    fn resolve(&self, line: usize, tok: Tok) -> Result<usize, LevelError> {
        let count = self.instances.len();
        let index = self
            .names
            .get(tok.text)
            .copied()
            .or_else(|| tok.text.parse::<usize>().ok());
        let Some(i) = index.filter(|&i| i < count) else {
            return Err(self.at(
                line,
                tok.col,
                K::UnknownInstance {
                    reference: tok.text.to_string(),
                    count,
                },
            ));
        };
        if !self.instances[i].is_portal {
            return Err(self.at(
                line,
                tok.col,
                K::NotAPortal {
                    instance: self.describe(i),
                },
            ));
        }
        Ok(i)
    }

    /// Explicit links first, then the seed's rule: remaining portals pair up
    /// in file order with the doorway mapping.
    pub(super) fn resolve_links(&self) -> Result<Vec<PortalLink>, LevelError> {
        let mut linked_on: Vec<Option<usize>> = vec![None; self.instances.len()];
        let mut links = Vec::new();
        for l in &self.links {
            let a = self.resolve(l.line, l.a)?;
            let b = self.resolve(l.line, l.b)?;
            if a == b {
                return Err(self.at(
                    l.line,
                    l.b.col,
                    K::SelfLink {
                        portal: self.describe(a),
                    },
                ));
            }
            for (i, tok) in [(a, l.a), (b, l.b)] {
                if let Some(first_line) = linked_on[i] {
                    let portal = self.describe(i);
                    return Err(self.at(l.line, tok.col, K::LinkedTwice { portal, first_line }));
                }
                linked_on[i] = Some(l.line);
            }
            let rotation = l.mapping.rotation();
            self.check_link(a, b, rotation, l.line, l.a.col)?;
            links.push(PortalLink {
                a,
                b,
                mapping: l.mapping,
                rotation,
            });
        }
        let unlinked: Vec<usize> = (0..self.instances.len())
            .filter(|&i| self.instances[i].is_portal && linked_on[i].is_none())
            .collect();
        if let (true, Some(&last)) = (unlinked.len() % 2 == 1, unlinked.last()) {
            let kind = K::UnpairedPortal {
                portal: self.describe(last),
                unlinked: unlinked.len(),
            };
            return Err(self.at(self.instances[last].line, 1, kind));
        }
        for pair in unlinked.chunks_exact(2) {
            let rotation = PortalLink::doorway_rotation();
            let line = self.instances[pair[1]].line;
            self.check_link(pair[0], pair[1], rotation, line, 1)?;
            links.push(PortalLink {
                a: pair[0],
                b: pair[1],
                mapping: LinkMapping::Doorway,
                rotation,
            });
        }
        Ok(links)
    }

    /// Refuses a link whose mapping `M = X_b · R · X_a⁻¹` (or its inverse)
    /// would not survive rounding to `f32`, as between portals of wildly
    /// different scales.
    fn check_link(
        &self,
        a: usize,
        b: usize,
        rotation: DMat3,
        line: usize,
        column: usize,
    ) -> Result<(), LevelError> {
        let xa = self.instances[a].world_from_object;
        let xb = self.instances[b].world_from_object;
        let m = xb * DAffine3::from_mat3(rotation) * xa.inverse();
        if link_travels(m) {
            return Ok(());
        }
        let kind = K::BadLink {
            a: self.describe(a),
            b: self.describe(b),
        };
        Err(self.at(line, column, kind))
    }
}

/// Whether a link's mapping `m` can carry rays and bodies in `f32`: `m`
/// and its inverse survive rounding ([`f32_safe`]) and neither scales any
/// axis by more than [`MAX_TRAVEL_SCALE`](crate::limits::MAX_TRAVEL_SCALE) (a body crossing it stays within
/// [`travel_scale_ok`]).
pub fn link_travels(m: DAffine3) -> bool {
    let inverse = m.inverse();
    let scales_ok = |x: &DAffine3| {
        let l = x.matrix3;
        [l.x_axis, l.y_axis, l.z_axis]
            .iter()
            .all(|axis| travel_scale_ok(axis.length()))
    };
    f32_safe(m) && f32_safe(inverse) && scales_ok(&m) && scales_ok(&inverse)
}

/// Whether every entry of `x` is finite and within ±[`MAX_COORD`].
pub fn f32_safe(x: DAffine3) -> bool {
    x.to_cols_array()
        .iter()
        .all(|v| v.is_finite() && v.abs() <= MAX_COORD)
}
