//! No import circle between the top-level modules of `inloop-wasm` and `inloop-lab`: a
//! module that reaches `crate::x` depends on `x`, and no chain of such dependencies may come
//! back to where it started (one module one idea: an idea's owner never needs its users).
//! Read from the sources, so a circle fails here with its modules named, before any review.

mod common;

use common::rust_files;
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// The dependencies of a crate's top-level modules: module -> the modules its code names
/// as `crate::x` (comments left out; a module's submodules count as the module).
type Graph = BTreeMap<String, Vec<String>>;

/// The top-level module a file under `src` belongs to (`handles/page/tempering.rs` ->
/// `handles`), or `None` for the crate root (`lib.rs`).
fn top_module(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).expect("a file under src");
    let first = rel.components().next()?.as_os_str().to_str()?;
    let name = first.strip_suffix(".rs").unwrap_or(first);
    (name != "lib").then(|| name.to_string())
}

/// The modules `text` names as `crate::x`, outside comments.
fn crate_paths(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(at) = rest.find("crate::") {
            let before = rest[..at].chars().next_back();
            rest = &rest[at + "crate::".len()..];
            // `inloop_crate::`, say, is another path; `$crate::` is a macro's.
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$') {
                continue;
            }
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if !name.is_empty() {
                out.push(name);
            }
        }
    }
    out
}

/// The module graph of the crate whose sources are `src`.
fn graph(src: &Path) -> Graph {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let modules: Vec<String> = files.iter().filter_map(|f| top_module(src, f)).collect();
    let mut graph = Graph::new();
    for file in &files {
        let Some(from) = top_module(src, file) else {
            continue;
        };
        let text = fs::read_to_string(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let deps = graph.entry(from.clone()).or_default();
        for to in crate_paths(&text) {
            if to != from && modules.contains(&to) && !deps.contains(&to) {
                deps.push(to);
            }
        }
    }
    graph
}

/// A circle of `graph`, as the modules along it (the first repeated at the end), if any.
fn find_cycle(graph: &Graph) -> Option<Vec<String>> {
    /// Depth-first from `node`; `path` holds the modules being visited.
    fn visit<'a>(
        graph: &'a Graph,
        node: &'a str,
        path: &mut Vec<&'a str>,
        done: &mut Vec<&'a str>,
    ) -> Option<Vec<String>> {
        if let Some(at) = path.iter().position(|&n| n == node) {
            let mut cycle: Vec<String> = path[at..].iter().map(|s| s.to_string()).collect();
            cycle.push(node.to_string());
            return Some(cycle);
        }
        if done.contains(&node) {
            return None;
        }
        path.push(node);
        for next in graph.get(node).into_iter().flatten() {
            if let Some(cycle) = visit(graph, next, path, done) {
                return Some(cycle);
            }
        }
        path.pop();
        done.push(node);
        None
    }
    let mut done = Vec::new();
    graph
        .keys()
        .find_map(|start| visit(graph, start, &mut Vec::new(), &mut done))
}

/// The sources of the workspace crate in `dir`.
fn src_of(dir: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(dir)
        .join("src")
}

#[test]
fn the_wasm_and_lab_crates_have_no_import_circle() {
    for dir in ["wasm", "lab"] {
        let graph = graph(&src_of(dir));
        assert!(
            graph.len() > 3,
            "{dir}/src: too few modules read: {graph:?}"
        );
        if let Some(cycle) = find_cycle(&graph) {
            panic!(
                "{dir}/src has an import circle: {} (each module names the next as crate::...)",
                cycle.join(" -> ")
            );
        }
    }
}

#[test]
fn a_circle_is_found_and_named() {
    let text = |s: &str| crate_paths(s);
    assert_eq!(
        text("use crate::paint::{a, b}; // crate::draw\nx = $crate::y; z = crate::error::E;"),
        ["paint", "error"]
    );
    let mut g = Graph::new();
    g.insert("draw".into(), vec!["error".into(), "paint".into()]);
    g.insert("error".into(), vec![]);
    g.insert("paint".into(), vec!["draw".into()]);
    assert_eq!(
        find_cycle(&g),
        Some(vec!["draw".into(), "paint".into(), "draw".into()])
    );
    g.insert("paint".into(), vec!["error".into()]);
    assert_eq!(find_cycle(&g), None);
}
