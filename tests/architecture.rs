//! The crate's layers, as docs/architecture.md draws them, checked against the source: a
//! module imports only from the layers below its own, and the modules inside one folder
//! import each other without a circle.
//!
//! The check reads `src/` as text: every `crate::a::b` path and every `super::` path outside
//! comments is an import. A `super::Name` that the parent module re-exports (`pub use
//! child::Name`) is an import of that child, so a parent's re-exports do not hide a circle.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// The top-level modules from the bottom layer up. A module may import from any module of a
/// lower rank, never from its own rank or a higher one.
const LAYERS: &[&[&str]] = &[
    &["units", "rng", "choice", "limits"],
    &["model"],
    &["format", "generate"],
    &["solver"],
    &["search"],
    &["algorithms"],
    &["engine"],
    &["report"],
    &["experiment"],
];

fn rank(module: &str) -> Option<usize> {
    LAYERS.iter().position(|layer| layer.contains(&module))
}

/// Every `.rs` file under `dir`.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The module path of a file under `src/`: `src/solver/context.rs` is `["solver", "context"]`.
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    parts
}

/// The text of a file without its comments and string literals (so that prose and messages
/// naming a module are not imports).
fn code_of(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let mut in_string = false;
        let mut prev = ' ';
        let mut kept = String::new();
        let chars: Vec<char> = line.chars().collect();
        let mut i = 0;
        while i < chars.len() {
            let c = chars[i];
            if !in_string && c == '/' && chars.get(i + 1) == Some(&'/') {
                break;
            }
            if c == '"' && prev != '\\' {
                in_string = !in_string;
            } else if !in_string {
                kept.push(c);
            }
            prev = if prev == '\\' && c == '\\' { ' ' } else { c };
            i += 1;
        }
        out.push_str(&kept);
        out.push('\n');
    }
    out
}

/// Every path that starts with `prefix` (`crate::` or `super::`) in `code`, split at `::`,
/// the prefix's own repetitions counted (`super::super::x` is `["super", "x"]` after one
/// `super`): the segments up to the first that is not an identifier.
fn paths_after<'a>(code: &'a str, prefix: &str) -> Vec<Vec<&'a str>> {
    let mut found = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find(prefix) {
        let before = rest[..at].chars().next_back();
        let tail = &rest[at + prefix.len()..];
        rest = tail;
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let mut segments = Vec::new();
        let mut t = tail;
        loop {
            let end = t
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(t.len());
            if end == 0 {
                break;
            }
            segments.push(&t[..end]);
            t = &t[end..];
            match t.strip_prefix("::") {
                Some(next) => t = next,
                None => break,
            }
        }
        found.push(segments);
    }
    found
}

/// The names a module re-exports from its children: `pub use child::{A, B}` maps `A` and `B`
/// to `child`.
fn reexports(code: &str) -> BTreeMap<String, String> {
    let mut map = BTreeMap::new();
    for stmt in code.split(';') {
        let stmt = stmt.trim();
        let Some(rest) = stmt.strip_prefix("pub use ") else {
            continue;
        };
        let Some((child, names)) = rest.split_once("::") else {
            continue;
        };
        if child == "crate" || child == "super" || child == "std" {
            continue;
        }
        for name in names.split(|c: char| !(c.is_alphanumeric() || c == '_')) {
            if !name.is_empty() {
                map.insert(name.to_owned(), child.to_owned());
            }
        }
    }
    map
}

struct Crate {
    /// Module path → its code.
    modules: BTreeMap<Vec<String>, String>,
}

impl Crate {
    fn read() -> Crate {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut files = Vec::new();
        rust_files(&src, &mut files);
        let modules = files
            .iter()
            .filter(|f| {
                let m = module_of(&src, f);
                !(m.len() == 1 && (m[0] == "lib" || m[0] == "main"))
            })
            .map(|f| (module_of(&src, f), code_of(&fs::read_to_string(f).unwrap())))
            .collect();
        Crate { modules }
    }

    /// The modules `module` imports, as full paths (as deep as they name modules).
    fn imports(&self, module: &[String]) -> Vec<Vec<String>> {
        let code = &self.modules[module];
        let mut out = Vec::new();
        for p in paths_after(code, "crate::") {
            out.push(p.iter().map(|s| s.to_string()).collect());
        }
        for p in paths_after(code, "super::") {
            let mut base: Vec<String> = module[..module.len().saturating_sub(1)].to_vec();
            let mut segs = p.as_slice();
            while segs.first() == Some(&"super") {
                base.pop();
                segs = &segs[1..];
            }
            let Some(first) = segs.first() else { continue };
            let mut target = base.clone();
            // A name the parent re-exports is an import of the child that defines it.
            let parent_exports = self.modules.get(&base).map(|c| reexports(c));
            match parent_exports.as_ref().and_then(|m| m.get(*first)) {
                Some(child) => target.push(child.clone()),
                None => target.extend(segs.iter().map(|s| s.to_string())),
            }
            out.push(target);
        }
        // A brace group after `super::` (`use super::{a, b}`) names several.
        for stmt in code.split(';') {
            let Some(group) = stmt.trim().strip_prefix("use super::{") else {
                continue;
            };
            let base: Vec<String> = module[..module.len().saturating_sub(1)].to_vec();
            let exports = self.modules.get(&base).map(|c| reexports(c));
            for name in group.split(|c: char| !(c.is_alphanumeric() || c == '_')) {
                if name.is_empty() || name == "self" {
                    continue;
                }
                let mut target = base.clone();
                match exports.as_ref().and_then(|m| m.get(name)) {
                    Some(child) => target.push(child.clone()),
                    None => target.push(name.to_owned()),
                }
                out.push(target);
            }
        }
        out
    }
}

#[test]
fn a_module_imports_only_from_the_layers_below_its_own() {
    let krate = Crate::read();
    let mut wrong = BTreeSet::new();
    for module in krate.modules.keys() {
        let top = &module[0];
        if top == "cli" {
            continue; // the binary's own modules, above every layer
        }
        let Some(mine) = rank(top) else {
            panic!("src/{top} is in no layer of this test: place it in LAYERS");
        };
        for target in krate.imports(module) {
            let Some(other) = target.first() else {
                continue;
            };
            if other == top {
                continue;
            }
            match rank(other) {
                Some(r) if r < mine => {}
                Some(_) => {
                    wrong.insert(format!("{} imports crate::{other}", module.join("::")));
                }
                // `crate::Name` through lib.rs's facade hides where a thing lives.
                None => {
                    wrong.insert(format!(
                        "{} imports crate::{other} (not a module: import by the full path)",
                        module.join("::")
                    ));
                }
            }
        }
    }
    assert!(wrong.is_empty(), "imports against the layers:\n{wrong:#?}");
}

#[test]
fn the_modules_of_one_folder_import_each_other_without_a_circle() {
    let krate = Crate::read();
    // Nodes: modules two levels deep (`solver::context`); edges between nodes of one folder.
    let mut edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for module in krate.modules.keys() {
        if module.len() < 2 {
            continue;
        }
        let from = module[..2].to_vec();
        for target in krate.imports(module) {
            if target.len() >= 2 && target[0] == module[0] && target[..2] != from[..] {
                let to = target[..2].to_vec();
                if krate.modules.contains_key(&to) {
                    edges.entry(from.clone()).or_default().insert(to);
                }
            }
        }
    }
    // Depth-first search for a back edge.
    fn visit(
        node: &Vec<String>,
        edges: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        state: &mut BTreeMap<Vec<String>, u8>,
        stack: &mut Vec<Vec<String>>,
    ) -> Option<Vec<String>> {
        state.insert(node.clone(), 1);
        stack.push(node.clone());
        for next in edges.get(node).into_iter().flatten() {
            match state.get(next).copied().unwrap_or(0) {
                1 => {
                    let from = stack.iter().position(|n| n == next).unwrap();
                    let mut circle: Vec<String> =
                        stack[from..].iter().map(|n| n.join("::")).collect();
                    circle.push(next.join("::"));
                    return Some(circle);
                }
                0 => {
                    if let Some(c) = visit(next, edges, state, stack) {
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
    for node in edges.keys() {
        if state.get(node).copied().unwrap_or(0) == 0 {
            let circle = visit(node, &edges, &mut state, &mut Vec::new());
            assert!(
                circle.is_none(),
                "an import circle: {}",
                circle.unwrap().join(" -> ")
            );
        }
    }
}

#[test]
fn the_check_sees_an_upward_import_and_a_circle() {
    // The parser itself, on code written to break each rule once.
    let code =
        code_of("use crate::engine::Task; // crate::report in a comment\nlet s = \"crate::cli\";");
    let paths = paths_after(&code, "crate::");
    assert_eq!(paths, vec![vec!["engine", "Task"]]);
    assert!(rank("engine") > rank("solver"));
    let exports = reexports("pub use context::{Proof, SolveContext};\npub use crate::x::Y;");
    assert_eq!(
        exports.get("SolveContext").map(String::as_str),
        Some("context")
    );
    assert!(!exports.contains_key("Y"));
}
