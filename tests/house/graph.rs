//! The file-level dependency graph of one crate: an edge from a file to
//! the file that defines what one of its paths names, re-exports followed
//! to their source; and the graph's cycles.

use crate::lex::Tok;
use crate::modules::{Crate, ModPath, use_tree, walk};
use std::collections::{BTreeMap, BTreeSet, HashSet};

/// `from → to` with the first place that makes it.
pub type Edges = BTreeMap<(usize, usize), (usize, String)>;

/// Depth bound for following re-exports (a bad tree must not loop).
const DEPTH: usize = 16;

impl Crate {
    /// The absolute module path a path written in `scope` starts from.
    fn absolute(&self, scope: &ModPath, path: &[String], depth: usize) -> Option<ModPath> {
        let (first, rest) = path.split_first()?;
        if depth > DEPTH {
            return None;
        }
        let mut base = match first.as_str() {
            "crate" => Vec::new(),
            "self" => scope.clone(),
            "super" => scope[..scope.len().checked_sub(1)?].to_vec(),
            name => {
                let here = self.scopes.get(scope)?;
                if here.children.contains(name) {
                    let mut m = scope.clone();
                    m.push(name.to_owned());
                    m
                } else {
                    let bound = here.bindings.get(name)?;
                    // A binding to itself is an external crate's name.
                    if bound.len() == 1 && bound[0] == name {
                        return None;
                    }
                    self.absolute(scope, bound, depth + 1)?
                }
            }
        };
        let mut rest = rest;
        while let Some(("super", tail)) = rest.split_first().map(|(h, t)| (h.as_str(), t)) {
            base.pop()?;
            rest = tail;
        }
        base.extend(rest.iter().cloned());
        Some(base)
    }

    /// The file that defines what the absolute path `path` names.
    fn resolve(&self, path: &[String], depth: usize) -> Option<usize> {
        let mut cur: ModPath = Vec::new();
        for (k, seg) in path.iter().enumerate() {
            let mut next = cur.clone();
            next.push(seg.clone());
            if self.scopes.contains_key(&next) {
                cur = next;
                continue;
            }
            let scope = &self.scopes[&cur];
            if depth > DEPTH || scope.defines.contains(seg) {
                break;
            }
            let rest = &path[k + 1..];
            if let Some(bound) = scope.bindings.get(seg) {
                let mut abs = self.absolute(&cur, bound, depth + 1)?;
                abs.extend(rest.iter().cloned());
                return self.resolve(&abs, depth + 1);
            }
            for glob in &scope.globs {
                let Some(source) = self.absolute(&cur, glob, depth + 1) else {
                    continue;
                };
                let Some(there) = self.scopes.get(&source) else {
                    continue;
                };
                if there.defines.contains(seg)
                    || there.children.contains(seg)
                    || there.bindings.contains_key(seg)
                {
                    let mut abs = source;
                    abs.extend(path[k..].iter().cloned());
                    return self.resolve(&abs, depth + 1);
                }
            }
            break;
        }
        Some(self.scopes[&cur].file)
    }

    /// Every edge between two different files of the crate.
    pub fn edges(&self) -> Edges {
        let mut edges = Edges::new();
        for (f, file) in self.files.iter().enumerate() {
            let toks = &file.toks;
            let mut in_use = vec![false; toks.len()];
            let mut body_idents = HashSet::new();
            // (scope, path, line, glob, the name a re-export binds)
            let mut found: Vec<(ModPath, ModPath, usize, bool, Option<String>)> = Vec::new();
            let positions = walk(&file.module, toks);
            for (scope, i) in &positions {
                if !matches!(&toks[*i].tok, Tok::Ident(kw) if kw == "use") || in_use[*i] {
                    continue;
                }
                let end = (*i..toks.len())
                    .find(|&j| toks[j].tok == Tok::Punct(';'))
                    .unwrap_or(*i);
                in_use[*i..=end].iter_mut().for_each(|u| *u = true);
                for leaf in use_tree(toks, *i) {
                    // A public, unglobbed re-export is a door, not a use,
                    // unless the file itself uses the name.
                    let door = leaf.bind.filter(|_| leaf.public);
                    found.push((scope.clone(), leaf.path, leaf.line, leaf.glob, door));
                }
            }
            for (scope, i) in &positions {
                if in_use[*i] {
                    continue;
                }
                let Tok::Ident(first) = &toks[*i].tok else {
                    continue;
                };
                body_idents.insert(first.clone());
                let after_path = *i > 0 && toks[*i - 1].tok == Tok::Path;
                if after_path || toks.get(*i + 1).map(|t| &t.tok) != Some(&Tok::Path) {
                    continue;
                }
                let mut path = vec![first.clone()];
                let mut j = *i + 1;
                while toks.get(j).map(|t| &t.tok) == Some(&Tok::Path) {
                    let Some(Tok::Ident(seg)) = toks.get(j + 1).map(|t| &t.tok) else {
                        break;
                    };
                    path.push(seg.clone());
                    j += 2;
                }
                found.push((scope.clone(), path, toks[*i].line, false, None));
            }
            for (scope, path, line, glob, door) in found {
                if door.is_some_and(|name| !body_idents.contains(&name)) {
                    continue;
                }
                let Some(abs) = self.absolute(&scope, &path, 0) else {
                    continue;
                };
                let Some(to) = self.resolve(&abs, 0) else {
                    continue;
                };
                // Importing a module itself is not a use of any file: the
                // paths through it are.
                if to != f && (glob || !self.scopes.contains_key(&abs)) {
                    edges.entry((f, to)).or_insert((line, path.join("::")));
                }
            }
        }
        edges
    }
}

/// The strongly connected components of more than one file, each sorted.
pub fn cycles(n: usize, edges: &Edges) -> Vec<BTreeSet<usize>> {
    let mut next = vec![Vec::new(); n];
    for &(a, b) in edges.keys() {
        next[a].push(b);
    }
    // Tarjan's algorithm; the graphs are small enough to recurse.
    struct T<'a> {
        next: &'a [Vec<usize>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        stack: Vec<usize>,
        on: Vec<bool>,
        count: usize,
        out: Vec<BTreeSet<usize>>,
    }
    fn visit(t: &mut T, v: usize) {
        t.index[v] = Some(t.count);
        t.low[v] = t.count;
        t.count += 1;
        t.stack.push(v);
        t.on[v] = true;
        for &w in &t.next[v] {
            match t.index[w] {
                None => {
                    visit(t, w);
                    t.low[v] = t.low[v].min(t.low[w]);
                }
                Some(iw) if t.on[w] => t.low[v] = t.low[v].min(iw),
                Some(_) => {}
            }
        }
        if Some(t.low[v]) == t.index[v] {
            let mut scc = BTreeSet::new();
            while let Some(w) = t.stack.pop() {
                t.on[w] = false;
                scc.insert(w);
                if w == v {
                    break;
                }
            }
            if scc.len() > 1 {
                t.out.push(scc);
            }
        }
    }
    let mut t = T {
        next: &next,
        index: vec![None; n],
        low: vec![0; n],
        stack: Vec::new(),
        on: vec![false; n],
        count: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if t.index[v].is_none() {
            visit(&mut t, v);
        }
    }
    t.out
}
