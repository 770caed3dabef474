//! One crate's module tree, read from its root file by following `mod`
//! declarations (so `#[path]` and inline modules land where rustc puts
//! them), and what each module's `use` declarations bind.

use crate::lex::{Tok, Token, lex};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

pub type ModPath = Vec<String>;

pub struct File {
    /// Relative to the repository root, `/`-separated.
    pub name: String,
    pub module: ModPath,
    pub toks: Vec<Token>,
}

/// One `use` leaf: `path` as written (first segment `crate`, `super`,
/// `self` or a name in scope), bound to `bind` (none for a glob).
#[derive(Clone)]
pub struct UseLeaf {
    pub path: ModPath,
    pub bind: Option<String>,
    pub glob: bool,
    pub public: bool,
    pub line: usize,
}

#[derive(Default)]
pub struct Scope {
    pub file: usize,
    pub bindings: HashMap<String, ModPath>,
    pub globs: Vec<ModPath>,
    pub defines: HashSet<String>,
    pub children: HashSet<String>,
}

pub struct Crate {
    pub name: String,
    pub files: Vec<File>,
    pub scopes: HashMap<ModPath, Scope>,
}

const ITEM_KEYWORDS: [&str; 9] = [
    "fn", "struct", "enum", "trait", "type", "const", "static", "union", "mod",
];

impl Crate {
    pub fn load(repo: &Path, name: &str, root: &str) -> Crate {
        let mut krate = Crate {
            name: name.to_owned(),
            files: Vec::new(),
            scopes: HashMap::new(),
        };
        krate.add_file(repo, &repo.join(root), Vec::new(), true);
        for f in 0..krate.files.len() {
            krate.read_scopes(f);
        }
        krate
    }

    fn add_file(&mut self, repo: &Path, path: &Path, module: ModPath, mod_root: bool) {
        let src =
            std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let toks = lex(&src);
        let name = path
            .strip_prefix(repo)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let index = self.files.len();
        self.files.push(File {
            name,
            module: module.clone(),
            toks: toks.clone(),
        });
        self.scopes.entry(module.clone()).or_default().file = index;
        let dir = path.parent().unwrap().to_path_buf();
        // Children of `a.rs` live in `a/`, of `lib.rs` and `mod.rs` beside it.
        let child_dir = if mod_root {
            dir.clone()
        } else {
            dir.join(path.file_stem().unwrap())
        };
        let mut inline: Vec<Option<String>> = Vec::new();
        for i in 0..toks.len() {
            match &toks[i].tok {
                Tok::Punct('{') => inline.push(mod_name_before(&toks, i)),
                Tok::Punct('}') => {
                    inline.pop();
                }
                Tok::Ident(kw) if kw == "mod" => {
                    let (Some(Tok::Ident(child)), Some(Tok::Punct(';'))) = (
                        toks.get(i + 1).map(|t| &t.tok),
                        toks.get(i + 2).map(|t| &t.tok),
                    ) else {
                        continue;
                    };
                    let inner: Vec<&String> = inline.iter().flatten().collect();
                    let mut child_path: PathBuf = child_dir.clone();
                    inner.iter().for_each(|s| child_path.push(s));
                    let file = match path_attribute(&toks, i) {
                        Some(attr) => dir.join(attr),
                        None if child_path.join(format!("{child}.rs")).exists() => {
                            child_path.join(format!("{child}.rs"))
                        }
                        None => child_path.join(child).join("mod.rs"),
                    };
                    let mut m = module.clone();
                    m.extend(inner.into_iter().cloned());
                    m.push(child.clone());
                    let is_mod_rs = file.file_name().is_some_and(|n| n == "mod.rs");
                    self.add_file(repo, &file, m, is_mod_rs);
                }
                _ => {}
            }
        }
    }

    /// Every scope (file and inline module) of file `f`: its children,
    /// items and `use` bindings.
    fn read_scopes(&mut self, f: usize) {
        let module = self.files[f].module.clone();
        let toks = self.files[f].toks.clone();
        for (scope, i) in walk(&module, &toks) {
            let entry = self.scopes.entry(scope.clone()).or_default();
            entry.file = f;
            match &toks[i].tok {
                Tok::Ident(kw) if ITEM_KEYWORDS.contains(&kw.as_str()) => {
                    if let Some(Tok::Ident(name)) = toks.get(i + 1).map(|t| &t.tok) {
                        if kw == "mod" {
                            entry.children.insert(name.clone());
                        } else {
                            entry.defines.insert(name.clone());
                        }
                    }
                }
                Tok::Ident(kw) if kw == "macro_rules" => {
                    if let Some(Tok::Ident(name)) = toks.get(i + 2).map(|t| &t.tok) {
                        entry.defines.insert(name.clone());
                    }
                }
                Tok::Ident(kw) if kw == "use" => {
                    for leaf in use_tree(&toks, i) {
                        match leaf.bind {
                            Some(bind) => {
                                entry.bindings.insert(bind, leaf.path);
                            }
                            None if leaf.glob => entry.globs.push(leaf.path),
                            None => {}
                        }
                    }
                }
                _ => {}
            }
        }
    }
}

/// `mod NAME {` opens an inline module.
fn mod_name_before(toks: &[Token], brace: usize) -> Option<String> {
    match (
        brace.checked_sub(2).map(|i| &toks[i].tok),
        brace.checked_sub(1).map(|i| &toks[i].tok),
    ) {
        (Some(Tok::Ident(kw)), Some(Tok::Ident(name))) if kw == "mod" => Some(name.clone()),
        _ => None,
    }
}

/// `#[path = "…"]` among the attributes in front of the `mod` at `at`.
fn path_attribute(toks: &[Token], at: usize) -> Option<String> {
    let mut i = at;
    while i > 0 && !matches!(toks[i - 1].tok, Tok::Punct(';' | '{' | '}')) {
        i -= 1;
        if let (Tok::Ident(p), Some(Tok::Punct('=')), Some(Tok::Str(s))) = (
            &toks[i].tok,
            toks.get(i + 1).map(|t| &t.tok),
            toks.get(i + 2).map(|t| &t.tok),
        ) && p == "path"
        {
            return Some(s.clone());
        }
    }
    None
}

/// Each token's index with the module (inline ones included) it sits in.
pub fn walk(module: &ModPath, toks: &[Token]) -> Vec<(ModPath, usize)> {
    let mut inline: Vec<Option<String>> = Vec::new();
    let mut out = Vec::with_capacity(toks.len());
    for i in 0..toks.len() {
        let mut scope = module.clone();
        scope.extend(inline.iter().flatten().cloned());
        out.push((scope, i));
        match &toks[i].tok {
            Tok::Punct('{') => inline.push(mod_name_before(toks, i)),
            Tok::Punct('}') => {
                inline.pop();
            }
            _ => {}
        }
    }
    out
}

/// The leaves of the `use` tree starting at the keyword `at`.
pub fn use_tree(toks: &[Token], at: usize) -> Vec<UseLeaf> {
    // `pub use` or `pub(crate) use`.
    let public = at > 0
        && (matches!(&toks[at - 1].tok, Tok::Ident(p) if p == "pub")
            || toks[at - 1].tok == Tok::Punct(')'));
    let mut out = Vec::new();
    let mut i = at + 1;
    tree(toks, &mut i, Vec::new(), &mut out);
    for leaf in &mut out {
        leaf.public = public;
        leaf.line = toks[at].line;
    }
    out
}

fn tree(t: &[Token], i: &mut usize, mut path: ModPath, out: &mut Vec<UseLeaf>) {
    let tok = |i: usize| t.get(i).map(|t| &t.tok);
    loop {
        match tok(*i) {
            Some(Tok::Path) => *i += 1,
            Some(Tok::Ident(s)) if s != "as" => {
                path.push(s.clone());
                *i += 1;
                if tok(*i) != Some(&Tok::Path) {
                    break;
                }
            }
            Some(Tok::Punct('{')) => {
                *i += 1;
                while !matches!(tok(*i), Some(Tok::Punct('}')) | None) {
                    tree(t, i, path.clone(), out);
                    if tok(*i) == Some(&Tok::Punct(',')) {
                        *i += 1;
                    }
                }
                *i += 1;
                return;
            }
            Some(Tok::Punct('*')) => {
                *i += 1;
                out.push(UseLeaf {
                    path,
                    bind: None,
                    glob: true,
                    public: false,
                    line: 0,
                });
                return;
            }
            _ => break,
        }
    }
    if path.last().is_some_and(|s| s == "self") {
        path.pop();
    }
    let mut bind = path.last().cloned();
    if let (Some(Tok::Ident(kw)), Some(Tok::Ident(alias))) = (tok(*i), tok(*i + 1))
        && kw == "as"
    {
        bind = Some(alias.clone());
        *i += 2;
    }
    if bind.as_deref() == Some("_") {
        bind = None;
    }
    if !path.is_empty() {
        out.push(UseLeaf {
            path,
            bind,
            glob: false,
            public: false,
            line: 0,
        });
    }
}
