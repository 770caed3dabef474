//! The modules' contracts, checked against their text: in a composition
//! (modules in order, the entry module last), each module may use what a
//! module before it declares and what its `from_entry` names, which the
//! entry must declare; nothing is declared twice; and a `from_entry` name
//! is one the module really uses. So a module's needs are stated, and a
//! renderer composing it knows what it must provide.

use std::collections::{BTreeMap, BTreeSet};

use super::Module;

/// Every rule `composition` breaks, one line each; empty when it keeps
/// them all.
pub fn check(composition: &[Module]) -> Vec<String> {
    let Some((entry, modules)) = composition.split_last() else {
        return vec!["an empty composition".to_owned()];
    };
    let mut owner: BTreeMap<String, usize> = BTreeMap::new();
    let mut errors = Vec::new();
    for (i, m) in composition.iter().enumerate() {
        for name in declarations(m.text) {
            if let Some(&j) = owner.get(&name) {
                let first = composition[j].name;
                errors.push(format!(
                    "{name} is declared by {first} and again by {}",
                    m.name
                ));
            }
            owner.insert(name, i);
        }
    }
    let entry_at = composition.len() - 1;
    for (i, m) in modules.iter().enumerate() {
        let used = identifiers(m.text);
        for name in &used {
            match owner.get(name) {
                Some(&j) if j <= i => {}
                Some(&j) if j == entry_at && m.from_entry.contains(&name.as_str()) => {}
                Some(&j) if j == entry_at => errors.push(format!(
                    "{} uses {name}, which the entry {} declares, without naming it in from_entry",
                    m.name, entry.name
                )),
                Some(&j) => errors.push(format!(
                    "{} uses {name}, which {} declares after it",
                    m.name, composition[j].name
                )),
                None => {}
            }
        }
        for need in m.from_entry {
            if !used.contains(*need) {
                errors.push(format!(
                    "{} names {need} in from_entry but does not use it",
                    m.name
                ));
            } else if owner.get(*need) != Some(&entry_at) {
                errors.push(format!(
                    "{} takes {need} from the entry, which {} does not declare",
                    m.name, entry.name
                ));
            }
        }
    }
    errors
}

/// `text` without its `//` comments.
fn code(text: &str) -> String {
    text.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

fn words(text: &str) -> impl Iterator<Item = &str> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .filter(|w| w.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_'))
}

/// The names `text` declares at module scope: functions, structs,
/// constants, overrides, aliases and variables.
pub fn declarations(text: &str) -> Vec<String> {
    let code = code(text);
    let mut out = Vec::new();
    let mut depth = 0usize;
    let mut after_keyword = false;
    let mut token = String::new();
    let flush = |token: &mut String, after: &mut bool, out: &mut Vec<String>, depth: usize| {
        if token.is_empty() {
            return;
        }
        if depth == 0 {
            if *after {
                out.push(token.clone());
                *after = false;
            } else if matches!(
                token.as_str(),
                "fn" | "struct" | "const" | "override" | "alias" | "var"
            ) {
                *after = true;
            }
        }
        token.clear();
    };
    let mut angle = 0usize;
    for c in code.chars() {
        if c.is_ascii_alphanumeric() || c == '_' {
            if angle == 0 {
                token.push(c);
            }
            continue;
        }
        flush(&mut token, &mut after_keyword, &mut out, depth);
        match c {
            '{' => depth += 1,
            '}' => depth = depth.saturating_sub(1),
            // `var<private> name`: the address space is not the name.
            '<' if after_keyword && depth == 0 => angle += 1,
            '>' if angle > 0 => angle -= 1,
            _ => {}
        }
    }
    flush(&mut token, &mut after_keyword, &mut out, depth);
    out
}

/// Every identifier `text` mentions outside comments.
pub fn identifiers(text: &str) -> BTreeSet<String> {
    words(&code(text)).map(str::to_owned).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: Module = super::super::module(
        "a",
        "const K: u32 = 1u;\nfn f() -> u32 { return K + g(); }\n",
        &[],
    );
    const B: Module = super::super::module("b", "fn g() -> u32 { return 2u; }\n", &[]);
    const ENTRY: Module = super::super::module(
        "entry",
        "var<private> frame: u32;\nfn main() { f(); }\n",
        &[],
    );

    #[test]
    fn declarations_are_module_scope_names_only() {
        let text = "struct S { a: u32 }\nvar<private> frame: S;\nfn f(x: u32) -> u32 { let y = x; var z = y; return z; }\n";
        assert_eq!(declarations(text), ["S", "frame", "f"]);
    }

    #[test]
    fn a_use_before_its_declaration_is_refused_and_order_fixes_it() {
        let errors = check(&[A, B, ENTRY]);
        assert_eq!(errors, ["a uses g, which b declares after it"]);
        assert!(check(&[B, A, ENTRY]).is_empty());
    }

    #[test]
    fn what_the_entry_provides_must_be_named_and_used() {
        let uses_frame = super::super::module("c", "fn h() -> u32 { return frame; }\n", &[]);
        let errors = check(&[uses_frame, ENTRY]);
        assert_eq!(errors.len(), 1, "{errors:?}");
        assert!(errors[0].contains("without naming it in from_entry"));
        let named = super::super::module("c", "fn h() -> u32 { return frame; }\n", &["frame"]);
        assert!(check(&[named, ENTRY]).is_empty());
        let unused = super::super::module("d", "fn h() -> u32 { return 1u; }\n", &["frame"]);
        assert!(check(&[unused, ENTRY])[0].contains("does not use it"));
    }

    #[test]
    fn a_name_declared_twice_is_refused() {
        let again = super::super::module("e", "fn g() -> u32 { return 3u; }\n", &[]);
        assert!(check(&[B, again, ENTRY])[0].contains("declared by b and again by e"));
    }
}
