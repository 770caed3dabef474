//! `% Link:` lines, read as they come and resolved once every instance is
//! known (links may name instances placed further down), and the seed's
//! pairing of the rest.

use glam::{DAffine3, DMat3};

use super::error::{LevelError, LevelErrorKind as K};
use super::finite::link_travels;
use super::instance::Placed;
use super::tokens::{Line, Tok};
use super::{LinkMapping, PortalLink};
use crate::limits::quote;

/// A `% Link:` line, resolved once every instance is known.
struct PendingLink<'a> {
    pub line: usize,
    pub a: Tok<'a>,
    pub b: Tok<'a>,
    pub mapping: LinkMapping,
}

/// The `% Link:` lines read so far.
pub(super) struct Links<'a> {
    pending: Vec<PendingLink<'a>>,
}

impl<'a> Links<'a> {
    pub(super) fn new() -> Links<'a> {
        Links {
            pending: Vec::new(),
        }
    }

    /// A `% Link:` line: `a b [doorway|window|rx,ry,rz]`.
    pub(super) fn line(&mut self, line: &Line, values: &[Tok<'a>]) -> Result<(), LevelError> {
        let expected = "two portals and an optional doorway, window or rx,ry,rz after Link";
        let (a, b, mapping) = match values {
            [a, b] => (*a, *b, None),
            [a, b, m] => (*a, *b, Some(*m)),
            [_, _, _, extra, ..] => {
                return Err(line.expected(extra.col, expected, quote(extra.text)));
            }
            _ => return Err(line.expected(line.end, expected, "end of line".into())),
        };
        let mapping = match mapping {
            None => LinkMapping::Doorway,
            Some(m) if m.text == "doorway" => LinkMapping::Doorway,
            Some(m) if m.text == "window" => LinkMapping::Window,
            Some(m) => LinkMapping::Euler(link_euler(line, m)?),
        };
        self.pending.push(PendingLink {
            line: line.number,
            a,
            b,
            mapping,
        });
        Ok(())
    }

    /// Explicit links first, then the seed's rule: remaining portals pair up
    /// in file order with the doorway mapping.
    pub(super) fn resolve(
        &self,
        file: &str,
        placed: &Placed,
    ) -> Result<Vec<PortalLink>, LevelError> {
        Resolver { file, placed }.links(&self.pending)
    }
}

/// The links' checks against the placed instances.
struct Resolver<'p, 'a> {
    file: &'p str,
    placed: &'p Placed<'a>,
}

impl Resolver<'_, '_> {
    fn at(&self, line: usize, column: usize, kind: K) -> LevelError {
        LevelError::at(self.file, line, column, kind)
    }

    fn describe(&self, i: usize) -> String {
        self.placed.describe(i)
    }

    fn resolve(&self, line: usize, tok: Tok) -> Result<usize, LevelError> {
        let count = self.placed.instances.len();
        let index = self
            .placed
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
        if !self.placed.instances[i].is_portal {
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

    fn links(&self, pending: &[PendingLink]) -> Result<Vec<PortalLink>, LevelError> {
        let instances = &self.placed.instances;
        let mut linked_on: Vec<Option<usize>> = vec![None; instances.len()];
        let mut links = Vec::new();
        for l in pending {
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
        let unlinked: Vec<usize> = (0..instances.len())
            .filter(|&i| instances[i].is_portal && linked_on[i].is_none())
            .collect();
        if let (true, Some(&last)) = (unlinked.len() % 2 == 1, unlinked.last()) {
            let kind = K::UnpairedPortal {
                portal: self.describe(last),
                unlinked: unlinked.len(),
            };
            return Err(self.at(self.placed.instances[last].line, 1, kind));
        }
        for pair in unlinked.chunks_exact(2) {
            let rotation = PortalLink::doorway_rotation();
            let line = self.placed.instances[pair[1]].line;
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
        let xa = self.placed.instances[a].world_from_object;
        let xb = self.placed.instances[b].world_from_object;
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

/// `rx,ry,rz` in degrees; each part is reported at its own column.
fn link_euler(line: &Line, m: Tok) -> Result<[f64; 3], LevelError> {
    let parts: Vec<&str> = m.text.split(',').collect();
    if parts.len() != 3 {
        let expected = "doorway, window or rx,ry,rz (degrees, Unity convention)";
        return Err(line.expected(m.col, expected, quote(m.text)));
    }
    let mut deg = [0.0; 3];
    let mut col = m.col;
    for (i, (part, n)) in parts.iter().zip(["rx", "ry", "rz"]).enumerate() {
        deg[i] = line.number(Tok { text: part, col }, &format!("Link rotation {n}"))?;
        col += part.chars().count() + 1;
    }
    Ok(deg)
}
