//! Each gated module of `inloop-wasm`'s handles lists exactly the kinds of object its tables
//! register (`KINDS`, which `liveHandles` reports even when none is alive), and
//! `handles/mod.rs` gathers each list under the same feature as the module's `mod` line.
//! Read from the sources, so a misspelt, missing or extra kind fails here with its module
//! named, whichever features a test build has.

mod common;

use common::rust_files;
use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

/// The wasm crate's sources.
fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../wasm/src")
}

/// `text` without its `//` comments.
fn code(text: &str) -> String {
    text.lines()
        .map(|line| line.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The string literals between `open` and the next `close` after it, for every `open`.
fn literals_after(text: &str, open: &str, close: char) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(at) = rest.find(open) {
        rest = &rest[at + open.len()..];
        let end = rest.find(close).expect("a closed list");
        out.extend(
            rest[..end]
                .split('"')
                .skip(1)
                .step_by(2)
                .map(str::to_string),
        );
    }
    out
}

/// The handles module a file belongs to (`handles/page/trainer.rs` -> `page`,
/// `handles/grade.rs` -> `grade`), or `None` outside the gated submodules.
fn handles_module(file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src().join("handles")).ok()?;
    let first = rel.components().next()?.as_os_str().to_str()?;
    let name = first.strip_suffix(".rs").unwrap_or(first);
    (name != "mod.rs" && name != "mod" && name != "tests").then(|| name.to_string())
}

/// The `#[cfg(...)]` attribute on the line before the first line of `text` that, trimmed,
/// starts with `item`.
fn cfg_of(text: &str, item: &str) -> Option<String> {
    let lines: Vec<&str> = text.lines().map(str::trim).collect();
    let at = lines.iter().position(|l| l.starts_with(item))?;
    let before = lines.get(at.checked_sub(1)?)?;
    before.starts_with("#[cfg(").then(|| before.to_string())
}

#[test]
fn each_module_lists_exactly_the_kinds_its_tables_register() {
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    let mut registered: Vec<(String, BTreeSet<String>)> = Vec::new();
    let mut listed: Vec<(String, BTreeSet<String>)> = Vec::new();
    for file in &files {
        let text = code(&fs::read_to_string(file).unwrap());
        let tables = literals_after(&text, "Registry::new(", ')');
        let kinds = literals_after(&text, "const KINDS: &[&str] = &[", ']');
        if file.ends_with("registry.rs") || file.ends_with("handles/mod.rs") {
            continue; // the table's own tests; the gathering list, checked below
        }
        let Some(module) = handles_module(file) else {
            assert!(
                tables.is_empty() && kinds.is_empty(),
                "{}: a table or a kinds list outside wasm/src/handles/<module>",
                file.display()
            );
            continue;
        };
        for (into, names) in [(&mut registered, tables), (&mut listed, kinds)] {
            match into.iter_mut().find(|(m, _)| *m == module) {
                Some((_, set)) => set.extend(names),
                None => into.push((module.clone(), names.into_iter().collect())),
            }
        }
    }
    registered.retain(|(_, s)| !s.is_empty());
    listed.retain(|(_, s)| !s.is_empty());
    assert_eq!(
        listed, registered,
        "each module's KINDS (left) must name exactly the tables its handles register (right)"
    );
    let names: Vec<&str> = registered.iter().map(|(m, _)| m.as_str()).collect();
    assert_eq!(
        names,
        ["clinic", "grade", "page"],
        "the modules with tables"
    );

    // handles/mod.rs gathers every list, each under its module's own feature.
    let root = code(&fs::read_to_string(src().join("handles/mod.rs")).unwrap());
    let gathered = root
        .split("const KINDS: &[&[&str]] = &[")
        .nth(1)
        .and_then(|rest| rest.split("];").next())
        .expect("handles/mod.rs's list of the modules' kinds");
    for module in names {
        let entry = format!("{module}::KINDS,");
        assert!(
            gathered.contains(&entry),
            "handles/mod.rs does not gather {module}::KINDS"
        );
        let gate = cfg_of(&root, &format!("mod {module};"));
        assert!(gate.is_some(), "mod {module}; is not gated by a feature");
        assert_eq!(
            cfg_of(gathered, &entry),
            gate,
            "{module}::KINDS is gathered under another feature than its module"
        );
    }
}
