//! Data flows one way: the crate's import graph has no cycles, neither
//! between its top-level modules (scene, geometry, pipeline, shadow ...) nor
//! between the files inside them. Edges are the `crate::` and `super::`
//! paths each file names (in `use` lines, re-exports and inline paths),
//! outside its unit tests.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

type Graph = BTreeMap<String, BTreeSet<String>>;

/// Every source file of `dir` as (module path, text): `lib.rs` is "",
/// `a/mod.rs` and `a.rs` are "a", `a/b.rs` is "a::b".
fn modules(dir: &Path, prefix: &[String], out: &mut Vec<(String, String)>) {
    for entry in std::fs::read_dir(dir).expect("source folder reads") {
        let path = entry.expect("entry").path();
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        if path.is_dir() {
            modules(&path, &[prefix, &[name]].concat(), out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let parts = if name == "mod" || name == "lib" { prefix.to_vec() } else { [prefix, &[name]].concat() };
            out.push((parts.join("::"), std::fs::read_to_string(&path).expect("source reads")));
        }
    }
}

/// The text without comments and without a trailing `#[cfg(test)] mod tests`.
fn code(text: &str) -> String {
    let text = text.find("#[cfg(test)]\nmod tests").map_or(text, |i| &text[..i]);
    text.lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n")
}

/// `a::{b, c::{d, self}}` → a::b, a::c::d, a::c.
fn expand(path: &str) -> Vec<String> {
    let Some(open) = path.find("::{") else { return vec![path.to_string()] };
    let (head, body) = (&path[..open], &path[open + 3..path.len() - 1]);
    let (mut items, mut depth, mut item) = (Vec::new(), 0, String::new());
    for c in body.chars() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(std::mem::take(&mut item));
                continue;
            }
            _ => {}
        }
        item.push(c);
    }
    items.push(item);
    items
        .iter()
        .filter(|i| !i.is_empty())
        .flat_map(|i| if i == "self" { vec![head.to_string()] } else { expand(&format!("{head}::{i}")) })
        .collect()
}

/// Every `crate::`/`super::` path `text` names: whole `use` trees, and inline paths.
fn paths(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let flat: String = text.chars().filter(|c| !c.is_whitespace()).collect();
    for part in flat.split("use").skip(1) {
        let tree = part.split(';').next().unwrap_or("");
        if tree.starts_with("crate::") || tree.starts_with("super::") {
            out.extend(expand(tree).into_iter().map(|p| p.split("as").next().unwrap_or("").to_string()));
        }
    }
    let bytes = text.as_bytes();
    for start in ["crate::", "super::"] {
        for (i, _) in text.match_indices(start) {
            if i > 0 && (bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_' || bytes[i - 1] == b':') {
                continue;
            }
            let end = text[i..].find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':')).map_or(text.len(), |e| i + e);
            out.push(text[i..end].trim_end_matches(':').to_string());
        }
    }
    out
}

/// The module a path from module `from` lands in: its longest prefix that is a file.
fn target(from: &str, path: &str, known: &BTreeSet<String>) -> Option<String> {
    let mut parts: Vec<&str> = path.split("::").collect();
    let mut base: Vec<&str> = if from.is_empty() { Vec::new() } else { from.split("::").collect() };
    match parts.first() {
        Some(&"crate") => base.clear(),
        Some(&"super") => {
            while parts.first() == Some(&"super") {
                base.pop();
                parts.remove(0);
            }
            parts.insert(0, "super");
        }
        _ => return None,
    }
    let full: Vec<&str> = base.into_iter().chain(parts.into_iter().skip(1)).collect();
    (0..=full.len()).rev().map(|k| full[..k].join("::")).find(|m| known.contains(m))
}

fn graph(files: &[(String, String)]) -> Graph {
    let known: BTreeSet<String> = files.iter().map(|(m, _)| m.clone()).collect();
    let mut g = Graph::new();
    for (m, text) in files {
        for p in paths(&code(text)) {
            if let Some(t) = target(m, &p, &known).filter(|t| t != m && !t.is_empty()) {
                g.entry(m.clone()).or_default().insert(t);
            }
        }
    }
    g
}

/// The same graph between top-level modules.
fn top_level(g: &Graph) -> Graph {
    let top = |m: &str| m.split("::").next().unwrap_or("").to_string();
    let mut out = Graph::new();
    for (m, ts) in g {
        for t in ts.iter().filter(|t| top(t) != top(m) && !top(m).is_empty()) {
            out.entry(top(m)).or_default().insert(top(t));
        }
    }
    out
}

/// A cycle of `g` (as its nodes in order), if it has one.
fn cycle(g: &Graph) -> Option<Vec<String>> {
    fn visit(n: &str, g: &Graph, state: &mut BTreeMap<String, u8>, stack: &mut Vec<String>) -> Option<Vec<String>> {
        state.insert(n.to_string(), 1);
        stack.push(n.to_string());
        for t in g.get(n).into_iter().flatten() {
            match state.get(t.as_str()) {
                Some(1) => return Some(stack[stack.iter().position(|s| s == t).unwrap()..].to_vec()),
                Some(_) => {}
                None => {
                    if let Some(c) = visit(t, g, state, stack) {
                        return Some(c);
                    }
                }
            }
        }
        stack.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    g.keys().find_map(|n| if state.contains_key(n) { None } else { visit(n, g, &mut state, &mut Vec::new()) })
}

#[test]
fn the_crate_imports_one_way() {
    let mut files = Vec::new();
    modules(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), &[], &mut files);
    assert!(files.len() > 80, "only {} source files found", files.len());
    let g = graph(&files);
    assert!(g.get("pipeline::shade").is_some_and(|t| t.contains("pipeline::triangle")), "the graph misses edges: {g:?}");
    if let Some(c) = cycle(&top_level(&g)) {
        panic!("top-level modules import each other: {}", c.join(" → "));
    }
    if let Some(c) = cycle(&g) {
        panic!("source files import each other: {}", c.join(" → "));
    }
}

#[test]
fn the_check_finds_cycles_through_use_trees_super_and_inline_paths() {
    let file = |m: &str, text: &str| (m.to_string(), text.to_string());
    let files = [
        file("", "mod a; mod b;"),
        file("a", "mod x;\nuse crate::b::{self, y::{Z}};"),
        file("a::x", "fn f() { super::super::b::y::g() }"),
        file("b", "pub mod y;\n// use crate::a;\n"),
        file("b::y", "pub struct Z; fn h() -> crate::a::x::T { todo!() }\n#[cfg(test)]\nmod tests { use crate::b; }"),
    ];
    let g = graph(&files);
    assert_eq!(g["a"], BTreeSet::from(["b".to_string(), "b::y".to_string()]));
    assert_eq!(g["a::x"], BTreeSet::from(["b::y".to_string()]));
    assert!(!g.contains_key("b"), "comments are not imports");
    assert_eq!(g["b::y"], BTreeSet::from(["a::x".to_string()]), "unit tests are not imports");
    assert_eq!(cycle(&top_level(&g)).map(|c| c.len()), Some(2));
    assert_eq!(cycle(&g).map(|c| c.len()), Some(2), "a::x → b::y → a::x");
    let acyclic = [file("a", "use crate::b::y::Z;"), file("b", ""), file("b::y", "")];
    assert!(cycle(&graph(&acyclic)).is_none() && cycle(&top_level(&graph(&acyclic))).is_none());
}
