//! Tokens of a level line and the checks on them: each token knows its
//! column, so every error names `file:line:column` and what was expected.

use glam::Vec3;

use super::error::{LevelError, LevelErrorKind as K};
use crate::limits::{MAX_COORD, quote};

#[derive(Clone, Copy)]
pub(super) struct Tok<'a> {
    pub text: &'a str,
    pub col: usize,
}

/// Whitespace-separated tokens of `s`; columns are 1-based and count `base`
/// characters before `s`.
pub(super) fn tokens(s: &str, base: usize) -> Vec<Tok<'_>> {
    let mut out = Vec::new();
    let mut start = None;
    for (col, (byte, ch)) in s.char_indices().enumerate() {
        match (ch.is_whitespace(), start) {
            (true, Some((b, c))) => {
                out.push(Tok {
                    text: &s[b..byte],
                    col: base + c + 1,
                });
                start = None;
            }
            (false, None) => start = Some((byte, col)),
            _ => {}
        }
    }
    if let Some((b, c)) = start {
        out.push(Tok {
            text: &s[b..],
            col: base + c + 1,
        });
    }
    out
}

/// Where we are, for errors.
pub(super) struct Line<'a> {
    pub file: &'a str,
    pub number: usize,
    /// Column just past the last character.
    pub end: usize,
}

impl Line<'_> {
    pub fn err(&self, column: usize, kind: K) -> LevelError {
        LevelError::at(self.file, self.number, column, kind)
    }

    pub fn expected(
        &self,
        column: usize,
        expected: impl Into<String>,
        found: String,
    ) -> LevelError {
        self.err(
            column,
            K::Expected {
                expected: expected.into(),
                found,
            },
        )
    }

    /// A finite number.
    fn finite(&self, tok: Tok, what: &str) -> Result<f64, LevelError> {
        match tok.text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(self.err(
                tok.col,
                K::NotFinite {
                    what: what.to_string(),
                    found: tok.text.to_string(),
                },
            )),
            Err(_) => Err(self.expected(tok.col, format!("a number for {what}"), quote(tok.text))),
        }
    }

    /// A number within ±[`MAX_COORD`], so that it stays finite when the
    /// tracer rounds it (or products of it) to `f32`.
    pub fn number(&self, tok: Tok, what: &str) -> Result<f64, LevelError> {
        let v = self.finite(tok, what)?;
        if v.abs() > MAX_COORD {
            let expected = format!("{what} between -{MAX_COORD:e} and {MAX_COORD:e}");
            return Err(self.expected(tok.col, expected, quote(tok.text)));
        }
        Ok(v)
    }

    /// A number in `range` (within ±[`MAX_COORD`]), reported as `what`.
    pub fn ranged(&self, tok: Tok, what: &str, range: (f64, f64)) -> Result<f64, LevelError> {
        debug_assert!(range.0 >= -MAX_COORD && range.1 <= MAX_COORD);
        let v = self.finite(tok, what)?;
        if v < range.0 || v > range.1 {
            let expected = if range.1 <= 1.0 {
                format!("{what} in {}..{}", range.0, range.1)
            } else {
                format!("{what} of at least {} and at most {:e}", range.0, range.1)
            };
            return Err(self.expected(tok.col, expected, quote(tok.text)));
        }
        Ok(v)
    }

    /// Between `required` and `names.len()` numbers after `key`.
    pub fn numbers(
        &self,
        key: &str,
        toks: &[Tok],
        names: &[&str],
        required: usize,
    ) -> Result<Vec<f64>, LevelError> {
        if toks.len() < required || toks.len() > names.len() {
            let col = toks.get(names.len()).map_or(self.end, |t| t.col);
            let count = if required == names.len() {
                required.to_string()
            } else {
                format!("{required} or {}", names.len())
            };
            return Err(self.expected(
                col,
                format!("{count} numbers after {key}: ({})", names.join(" ")),
                toks.len().to_string(),
            ));
        }
        toks.iter()
            .zip(names)
            .map(|(t, n)| self.number(*t, &format!("{key} {n}")))
            .collect()
    }

    /// Three numbers in `0..max`, as a colour.
    pub fn colour(&self, key: &str, toks: &[Tok], max: f64) -> Result<Vec3, LevelError> {
        let mut c = [0.0; 3];
        for (i, (t, n)) in toks.iter().zip(["r", "g", "b"]).enumerate() {
            c[i] = self.ranged(*t, &format!("{key} {n}"), (0.0, max))? as f32;
        }
        Ok(Vec3::from_array(c))
    }
}
