//! Figures out of `raygate render`'s one-line summary (`... (0.76 Mrays/s,
//! 1.04 rays/pixel, 203 portal pixels) ...`), for the tests that hold
//! another interface's counts against it. Included with `#[path]`.
#![allow(dead_code)]

/// The number written just before `label` (e.g. `" portal pixels"`).
pub fn figure(summary: &str, label: &str) -> f64 {
    let at = summary
        .find(label)
        .unwrap_or_else(|| panic!("no {label:?} in {summary}"));
    let word = summary[..at]
        .rsplit([' ', '(', ','])
        .find(|w| !w.is_empty())
        .unwrap_or_else(|| panic!("no number before {label:?} in {summary}"));
    word.parse()
        .unwrap_or_else(|e| panic!("{word:?} before {label:?}: {e}"))
}
