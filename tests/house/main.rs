//! The house rule that dependencies point down only: no import cycle, not
//! even between two files of one crate. Each crate's module tree is read
//! from its root, every `use` and every `crate::`/`super::`/`self::` or
//! child-module path becomes an edge from its file to the file that
//! defines what it names (re-exports followed), and any cycle fails the
//! test with the edges that make it.
//!
//! A textual scan, not rustc: method calls on a type whose `impl` lives in
//! another file make no edge, and neither does a name a parent only
//! re-exports (a door, not a use).

mod graph;
mod lex;
mod modules;

use modules::Crate;
use std::collections::BTreeSet;
use std::path::Path;

fn crates(repo: &Path) -> Vec<Crate> {
    let mut out = vec![Crate::load(repo, "raygate", "src/main.rs")];
    let mut dirs: Vec<_> = std::fs::read_dir(repo.join("crates"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("src/lib.rs").exists())
        .collect();
    dirs.sort();
    for dir in dirs {
        let name = dir.file_name().unwrap().to_string_lossy().into_owned();
        out.push(Crate::load(
            repo,
            &name,
            &format!("crates/{name}/src/lib.rs"),
        ));
    }
    out
}

/// A report of every cycle: its crate, its files and the edges that make it.
fn cycle_reports() -> Vec<String> {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    for krate in crates(repo) {
        let edges = krate.edges();
        for scc in graph::cycles(krate.files.len(), &edges) {
            let names: BTreeSet<String> =
                scc.iter().map(|&f| krate.files[f].name.clone()).collect();
            let mut report = format!(
                "{}: {}\n",
                krate.name,
                names.iter().cloned().collect::<Vec<_>>().join(" ↔ ")
            );
            for (&(a, b), (line, path)) in &edges {
                if scc.contains(&a) && scc.contains(&b) {
                    let (a, b) = (&krate.files[a].name, &krate.files[b].name);
                    report += &format!("    {a}:{line} → {b} ({path})\n");
                }
            }
            out.push(report);
        }
    }
    out
}

#[test]
fn no_file_level_import_cycles() {
    let reports = cycle_reports();
    assert!(reports.is_empty(), "import cycles:\n{}", reports.concat());
}

/// The scan sees what it must: a parent and child that name each other
/// make a cycle, a re-export alone does not.
#[test]
fn the_scan_finds_a_planted_cycle() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("house-planted");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("src/a")).unwrap();
    let write = |p: &str, s: &str| std::fs::write(dir.join(p), s).unwrap();
    write("src/lib.rs", "mod a;\nmod b;\npub use a::Thing;\n");
    write(
        "src/a/mod.rs",
        "mod inner;\npub struct Thing;\nfn f() { inner::g(); }\n",
    );
    write(
        "src/a/inner.rs",
        "use super::Thing;\n// crate::b::X in a comment is no edge\npub fn g() {}\n",
    );
    write(
        "src/b.rs",
        "pub struct X; fn h() -> &'static str { \"crate::a::Thing\" }\n",
    );
    let krate = Crate::load(&dir, "planted", "src/lib.rs");
    let edges = krate.edges();
    let cycles = graph::cycles(krate.files.len(), &edges);
    let names: Vec<BTreeSet<&str>> = cycles
        .iter()
        .map(|c| c.iter().map(|&f| krate.files[f].name.as_str()).collect())
        .collect();
    assert_eq!(
        names,
        vec![BTreeSet::from(["src/a/inner.rs", "src/a/mod.rs"])],
        "{edges:?}"
    );
}
