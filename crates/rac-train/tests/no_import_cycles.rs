//! No two modules of a crate import each other, directly or around a circle (a module and its own
//! submodules excepted: a parent re-exporting its child's items is how Rust modules work).
//!
//! Every `crate::a::b` and `super::...` path in each crate's non-test code (doc comments and
//! `#[cfg(test)] mod tests` skipped) is resolved to the longest module path that has a file; a
//! cycle is reported as `a -> b -> a` with the fix: move the shared piece to the module that owns
//! it.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module path, e.g. `["train", "run"]`; the crate root is `[]`.
type ModPath = Vec<String>;

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("readable src dir") {
        let path = entry.expect("dir entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The module a file defines: `src/a/b.rs` and `src/a/b/mod.rs` are `a::b`; lib.rs and main.rs
/// the root.
fn module_of(src: &Path, file: &Path) -> ModPath {
    let rel = file.strip_prefix(src).expect("file under src");
    let mut parts: ModPath = rel
        .iter()
        .map(|p| p.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        parts.pop();
    }
    parts
}

/// The code of a file without comments and without its trailing test module.
fn code(text: &str) -> String {
    let text = match text.find("#[cfg(test)]\nmod tests") {
        Some(i) => &text[..i],
        None => text,
    };
    text.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The module paths a file's code names: `crate::x::y`, `super::x` (from module `me`), with one
/// level of `use crate::{a::X, b::Y}` groups expanded.
fn referenced(text: &str, me: &ModPath) -> Vec<ModPath> {
    let mut out = Vec::new();
    for (start, anchor) in [("crate::", None), ("super::", Some(()))] {
        let mut from = 0;
        while let Some(i) = text[from..].find(start) {
            let at = from + i;
            from = at + start.len();
            let before = text[..at].chars().last().unwrap_or(' ');
            if before.is_alphanumeric() || before == '_' || (anchor.is_some() && before == ':') {
                continue; // `super::super::` is taken from its first `super`
            }
            let mut base: ModPath = if anchor.is_some() {
                // `super` of `a::b` (file a/b.rs) is `a`; of `a` (file a/mod.rs) the root.
                let mut p = me.clone();
                p.pop();
                p
            } else {
                Vec::new()
            };
            let mut rest = &text[from..];
            while let Some(r) = rest.strip_prefix("super::") {
                base.pop();
                rest = r;
            }
            let mut heads = Vec::new();
            if let Some(group) = rest.strip_prefix('{') {
                let end = group.find('}').unwrap_or(group.len());
                heads.extend(group[..end].split(',').map(|s| s.trim().to_string()));
            } else {
                heads.push(rest.to_string());
            }
            for head in heads {
                let mut path = base.clone();
                for seg in head.split("::") {
                    let seg: String = seg
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    if seg.is_empty() || seg == "self" {
                        break;
                    }
                    path.push(seg);
                }
                out.push(path);
            }
        }
    }
    out
}

fn is_prefix(a: &ModPath, b: &ModPath) -> bool {
    a.len() <= b.len() && b[..a.len()] == a[..]
}

/// A cycle in `graph`, as the list of modules around it, if there is one.
fn find_cycle(graph: &BTreeMap<ModPath, BTreeSet<ModPath>>) -> Option<Vec<ModPath>> {
    fn visit(
        node: &ModPath,
        graph: &BTreeMap<ModPath, BTreeSet<ModPath>>,
        state: &mut BTreeMap<ModPath, u8>,
        stack: &mut Vec<ModPath>,
    ) -> Option<Vec<ModPath>> {
        state.insert(node.clone(), 1);
        stack.push(node.clone());
        for next in graph.get(node).into_iter().flatten() {
            match state.get(next).copied().unwrap_or(0) {
                1 => {
                    let i = stack.iter().position(|n| n == next).expect("on the stack");
                    let mut cycle = stack[i..].to_vec();
                    cycle.push(next.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(next, graph, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(node.clone(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for node in graph.keys() {
        if state.get(node).copied().unwrap_or(0) == 0 {
            let mut stack = Vec::new();
            if let Some(c) = visit(node, graph, &mut state, &mut stack) {
                return Some(c);
            }
        }
    }
    None
}

fn cycle_in(src: &Path) -> Option<Vec<ModPath>> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let modules: BTreeSet<ModPath> = files.iter().map(|f| module_of(src, f)).collect();
    let mut graph: BTreeMap<ModPath, BTreeSet<ModPath>> = BTreeMap::new();
    for file in &files {
        let me = module_of(src, file);
        let text = std::fs::read_to_string(file).expect("readable source");
        for mut target in referenced(&code(&text), &me) {
            while !target.is_empty() && !modules.contains(&target) {
                target.pop();
            }
            if !is_prefix(&target, &me) && !is_prefix(&me, &target) {
                graph.entry(me.clone()).or_default().insert(target);
            }
        }
    }
    find_cycle(&graph)
}

#[test]
fn no_crate_has_an_import_cycle_between_its_modules() {
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut checked = 0;
    for name in ["rac-core", "rac-agent", "rac-envs", "rac-train"] {
        let src = crates.join(name).join("src");
        assert!(src.is_dir(), "missing {}", src.display());
        if let Some(cycle) = cycle_in(&src) {
            let names: Vec<String> = cycle
                .iter()
                .map(|m| {
                    if m.is_empty() {
                        "crate".into()
                    } else {
                        m.join("::")
                    }
                })
                .collect();
            panic!(
                "{name}: modules import each other: {} (move the shared piece to the module that \
                 owns it)",
                names.join(" -> ")
            );
        }
        checked += 1;
    }
    assert_eq!(checked, 4);
}

#[test]
fn the_cycle_finder_finds_a_cycle_between_siblings() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("import_cycle_fixture/src");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("train")).unwrap();
    std::fs::write(dir.join("lib.rs"), "pub mod cli;\npub mod train;\n").unwrap();
    std::fs::write(
        dir.join("cli.rs"),
        "pub fn go() { crate::train::run::go(); }\n",
    )
    .unwrap();
    std::fs::write(dir.join("train/mod.rs"), "pub mod run;\npub mod eval;\n").unwrap();
    std::fs::write(
        dir.join("train/run.rs"),
        "use super::eval::evaluate;\n/// crate::cli in a comment does not count\npub fn go() {}\n",
    )
    .unwrap();
    std::fs::write(dir.join("train/eval.rs"), "pub fn evaluate() {}\n").unwrap();
    assert_eq!(cycle_in(&dir), None, "no cycle yet");
    std::fs::write(
        dir.join("train/eval.rs"),
        "use crate::{stats::x, train::run::go};\npub fn evaluate() {}\n",
    )
    .unwrap();
    let cycle = cycle_in(&dir).expect("run -> eval -> run");
    assert_eq!(cycle.first(), cycle.last());
    assert_eq!(cycle.len(), 3, "{cycle:?}");
}
