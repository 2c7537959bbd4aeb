//! The layers of `bike-core`: data flows one way, from the scalars through the parameters,
//! kinematics and dynamics to the studies and the output files.
//!
//! The order is the list under "## Layers" in the crate docs (`README.md`): a module may use
//! only the modules listed before it. This test reads every source file (test modules
//! aside), finds the modules each refers to (`crate::x`, `super::x`, `use crate::{x, y}`,
//! root re-exports resolved to their module), and fails when a module refers to one listed
//! after it, or when two files of one module refer to each other (a circle through any
//! number of its files).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const CRATE_DIR: &str = env!("CARGO_MANIFEST_DIR");

/// The layer list of the crate docs: the modules in order.
fn layer_order(readme: &str) -> Vec<String> {
    let section = readme
        .split("\n## Layers")
        .nth(1)
        .expect("the crate docs have a section `## Layers`");
    let section = section.split("\n## ").next().unwrap_or(section);
    let mut order = Vec::new();
    for line in section.lines() {
        let line = line.trim_start();
        let Some((number, rest)) = line.split_once(". ") else {
            continue;
        };
        if number.is_empty() || !number.chars().all(|c| c.is_ascii_digit()) {
            continue;
        }
        let names = rest.split(" — ").next().unwrap_or(rest);
        order.extend(names.split('`').skip(1).step_by(2).map(str::to_string));
    }
    order
}

/// Source text without comments, string and character literals, and `#[cfg(test)]` modules.
fn code_only(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let next = chars.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while i < chars.len() {
                if chars[i] == '/' && chars.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if chars[i] == '*' && chars.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            out.push(' ');
        } else if c == 'r' && (next == Some('"') || next == Some('#')) && !ident_before(&chars, i) {
            // A raw string r"…" or r#"…"#.
            let mut j = i + 1;
            let mut hashes = 0;
            while chars.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if chars.get(j) != Some(&'"') {
                out.push(c);
                i += 1;
                continue;
            }
            j += 1;
            loop {
                if j >= chars.len() {
                    break;
                }
                if chars[j] == '"' && (1..=hashes).all(|k| chars.get(j + k) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            out.push_str("\"\"");
            i = j;
        } else if c == '"' {
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                if chars[i] == '\\' {
                    i += 1;
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if c == '\'' {
            // A character literal ('x', '\n', '\u{..}') or a lifetime ('a).
            if next == Some('\\') {
                i += 2;
                while i < chars.len() && chars[i] != '\'' {
                    i += 1;
                }
                i += 1;
                out.push_str("' '");
            } else if chars.get(i + 2) == Some(&'\'') {
                i += 3;
                out.push_str("' '");
            } else {
                out.push(c);
                i += 1;
            }
        } else {
            out.push(c);
            i += 1;
        }
    }
    without_test_modules(&out)
}

fn ident_before(chars: &[char], i: usize) -> bool {
    i > 0 && (chars[i - 1].is_alphanumeric() || chars[i - 1] == '_')
}

/// `code` without the bodies of `#[cfg(test)] mod … { … }`.
fn without_test_modules(code: &str) -> String {
    let mut out = String::new();
    let mut rest = code;
    while let Some(at) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..at]);
        let after = &rest[at + "#[cfg(test)]".len()..];
        let trimmed = after.trim_start();
        if !trimmed.starts_with("mod ") {
            out.push_str("#[cfg(test)]");
            rest = after;
            continue;
        }
        let Some(open) = after.find('{') else {
            rest = "";
            break;
        };
        let mut depth = 0;
        let mut end = after.len();
        for (k, ch) in after[open..].char_indices() {
            match ch {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = open + k + 1;
                        break;
                    }
                }
                _ => {}
            }
        }
        rest = &after[end..];
    }
    out.push_str(rest);
    out
}

/// Every path the code names from `crate::` or `super::` (as written, after that prefix),
/// with the groups of `use crate::{a::b, c}` opened: `(prefix, path)`.
fn references(code: &str) -> Vec<(String, Vec<String>)> {
    let mut found = Vec::new();
    let bytes: Vec<char> = code.chars().collect();
    let mut i = 0;
    while i < bytes.len() {
        let starts = |word: &str| {
            let w: Vec<char> = word.chars().collect();
            bytes[i..].starts_with(&w) && !ident_before(&bytes, i)
        };
        let prefix = if starts("crate::") {
            "crate"
        } else if starts("super::") {
            "super"
        } else {
            i += 1;
            continue;
        };
        i += prefix.len() + 2;
        let mut supers = 0;
        while prefix == "super" && bytes[i..].starts_with(&['s', 'u', 'p', 'e', 'r', ':', ':']) {
            supers += 1;
            i += 7;
        }
        let tag = if prefix == "super" {
            format!("super{supers}")
        } else {
            "crate".to_string()
        };
        for path in paths_at(&bytes, &mut i) {
            found.push((tag.clone(), path));
        }
    }
    found
}

/// The paths at `chars[*i..]`: `a::b::C` or a group `{a::b, c::{d, e}}`, opened.
fn paths_at(chars: &[char], i: &mut usize) -> Vec<Vec<String>> {
    let mut head = Vec::new();
    loop {
        while *i < chars.len() && chars[*i].is_whitespace() {
            *i += 1;
        }
        if *i < chars.len() && chars[*i] == '{' {
            *i += 1;
            let mut all = Vec::new();
            loop {
                while *i < chars.len() && (chars[*i].is_whitespace() || chars[*i] == ',') {
                    *i += 1;
                }
                if *i >= chars.len() || chars[*i] == '}' {
                    *i += 1;
                    break;
                }
                for tail in paths_at(chars, i) {
                    let mut p = head.clone();
                    p.extend(tail);
                    all.push(p);
                }
                // Skip an `as alias`.
                while *i < chars.len() && !matches!(chars[*i], ',' | '}') {
                    *i += 1;
                }
            }
            return all;
        }
        let start = *i;
        while *i < chars.len() && (chars[*i].is_alphanumeric() || chars[*i] == '_') {
            *i += 1;
        }
        if start == *i {
            return if head.is_empty() { vec![] } else { vec![head] };
        }
        head.push(chars[start..*i].iter().collect());
        if chars[*i..].starts_with(&[':', ':']) {
            *i += 2;
        } else {
            return vec![head];
        }
    }
}

/// A source file: its module path (`["periodic", "point"]`) and its code.
struct Source {
    path: PathBuf,
    module: Vec<String>,
    /// Whether it is the front of its module (`mod.rs`, `lib.rs`).
    front: bool,
    code: String,
}

fn sources(dir: &Path, module: &[String], out: &mut Vec<Source>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("src is readable")
        .map(|e| e.expect("an entry").path())
        .collect();
    entries.sort();
    for path in entries {
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        if path.is_dir() {
            let mut m = module.to_vec();
            m.push(name);
            sources(&path, &m, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let front = name == "mod" || name == "lib";
            let mut m = module.to_vec();
            if !front {
                m.push(name);
            }
            let text = std::fs::read_to_string(&path).expect("a source file");
            out.push(Source {
                path,
                module: m,
                front,
                code: code_only(&text),
            });
        }
    }
}

/// The names a module front re-exports, by the child module (or crate module, for the
/// root) they come from: `pub use child::{A, B};` and `pub use child::*;` (whose names are
/// the child's `pub` items).
fn reexports(front: &Source, all: &[Source]) -> BTreeMap<String, String> {
    let mut names = BTreeMap::new();
    let code = &front.code;
    let starts = code
        .match_indices("pub use ")
        .map(|(at, m)| at + m.len())
        .chain(
            code.match_indices("pub(crate) use ")
                .map(|(at, m)| at + m.len()),
        );
    for start in starts {
        let rest = &code[start..];
        let rest = rest[..rest.find(';').unwrap_or(rest.len())]
            .trim()
            .trim_start_matches("self::")
            .trim_start_matches("crate::")
            .trim_end();
        if let Some(module) = rest.strip_suffix("::*") {
            // `pub use child::*`: every public item of the child's file.
            let mut child = front.module.clone();
            child.push(module.to_string());
            for file in all.iter().filter(|f| f.module == child) {
                for item in public_items(&file.code) {
                    names.insert(item, module.to_string());
                }
            }
            continue;
        }
        let chars: Vec<char> = rest.chars().collect();
        for path in paths_at(&chars, &mut 0) {
            if let (Some(source), Some(name), true) = (path.first(), path.last(), path.len() > 1) {
                names.insert(name.clone(), source.clone());
            }
        }
    }
    names
}

/// The names a file declares `pub`.
fn public_items(code: &str) -> Vec<String> {
    let mut items = Vec::new();
    for kind in [
        "struct ", "enum ", "fn ", "trait ", "type ", "const ", "static ", "mod ",
    ] {
        for (at, _) in code.match_indices(&format!("pub {kind}")) {
            let name: String = code[at + 4 + kind.len()..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            items.push(name);
        }
    }
    items
}

struct Graph {
    order: Vec<String>,
    /// Backward imports: (file, the module it imports).
    backward: Vec<(String, String)>,
    /// Edges between the files of one module: (module, from, to).
    inner: BTreeSet<(String, String, String)>,
}

fn graph(src: &Path, readme: &str) -> Graph {
    let order = layer_order(readme);
    let mut all = Vec::new();
    sources(src, &[], &mut all);
    let fronts: BTreeMap<Vec<String>, BTreeMap<String, String>> = all
        .iter()
        .filter(|s| s.front)
        .map(|s| (s.module.clone(), reexports(s, &all)))
        .collect();
    let files: BTreeSet<Vec<String>> = all.iter().map(|s| s.module.clone()).collect();
    let mut backward = Vec::new();
    let mut inner = BTreeSet::new();
    for s in all.iter().filter(|s| !s.module.is_empty()) {
        let own = &s.module[0];
        let display = s
            .path
            .strip_prefix(src)
            .unwrap_or(&s.path)
            .display()
            .to_string();
        for (prefix, path) in references(&s.code) {
            // The absolute path of the reference.
            let mut absolute: Vec<String> = match prefix.as_str() {
                "crate" => Vec::new(),
                p => {
                    // `super` of `a/b.rs` is `a`; of `a/mod.rs`, the crate root.
                    let ups: usize = p["super".len()..].parse::<usize>().unwrap() + 1;
                    s.module[..s.module.len().saturating_sub(ups)].to_vec()
                }
            };
            absolute.extend(path);
            let Some(first) = absolute.first().cloned() else {
                continue;
            };
            // A root re-export names its module.
            let top = if files.iter().any(|f| f.first() == Some(&first)) {
                first.clone()
            } else if let Some(m) = fronts.get(&Vec::new()).and_then(|r| r.get(&first)) {
                m.clone()
            } else {
                // Not a module of the crate (a macro, an extern name).
                continue;
            };
            if &top != own {
                let (Some(from), Some(to)) = (
                    order.iter().position(|m| m == own),
                    order.iter().position(|m| m == &top),
                ) else {
                    backward.push((display.clone(), format!("{top} (not in the layer list)")));
                    continue;
                };
                if to >= from {
                    backward.push((display.clone(), top));
                }
                continue;
            }
            // Within the module: which file of it is named?
            if s.module.len() < 2 || absolute.len() < 2 {
                continue;
            }
            let parent = &s.module[..s.module.len() - 1];
            if absolute.len() <= parent.len() || absolute[..parent.len()] != *parent {
                continue;
            }
            let child = &absolute[parent.len()];
            let sibling: Vec<String> = parent
                .iter()
                .cloned()
                .chain(std::iter::once(child.clone()))
                .collect();
            let target = if files.contains(&sibling) && !fronts.contains_key(&sibling) {
                Some(child.clone())
            } else {
                fronts.get(parent).and_then(|r| r.get(child)).cloned()
            };
            if let Some(target) = target {
                let me = s.module.last().unwrap().clone();
                if target != me && !s.front {
                    inner.insert((parent.join("::"), me, target));
                }
            }
        }
    }
    Graph {
        order,
        backward,
        inner,
    }
}

/// Circles among the files of each module: each as its files in order.
fn circles(inner: &BTreeSet<(String, String, String)>) -> Vec<String> {
    let mut by_module: BTreeMap<&str, BTreeMap<&str, Vec<&str>>> = BTreeMap::new();
    for (m, a, b) in inner {
        by_module
            .entry(m)
            .or_default()
            .entry(a)
            .or_default()
            .push(b);
    }
    let mut found = Vec::new();
    for (module, edges) in by_module {
        for &start in edges.keys() {
            // Depth-first search for a path back to `start`.
            let mut stack = vec![(start, vec![start])];
            let mut seen = BTreeSet::new();
            while let Some((node, path)) = stack.pop() {
                for &next in edges.get(node).into_iter().flatten() {
                    if next == start {
                        let mut p = path.clone();
                        p.push(start);
                        found.push(format!("{module}: {}", p.join(" -> ")));
                    } else if seen.insert(next) {
                        let mut p = path.clone();
                        p.push(next);
                        stack.push((next, p));
                    }
                }
            }
        }
    }
    found.sort();
    found.dedup();
    found
}

#[test]
fn modules_import_only_earlier_layers_and_files_form_no_circle() {
    let readme = std::fs::read_to_string(Path::new(CRATE_DIR).join("README.md")).unwrap();
    let src = Path::new(CRATE_DIR).join("src");
    let g = graph(&src, &readme);
    assert!(g.order.len() > 10, "layer list: {:?}", g.order);
    let top: BTreeSet<String> = std::fs::read_dir(&src)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir() || p.file_stem().is_some_and(|s| s != "lib"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().to_string())
        .collect();
    let missing: Vec<&String> = top.iter().filter(|m| !g.order.contains(m)).collect();
    assert!(
        missing.is_empty(),
        "modules missing from the crate docs' layer list: {missing:?}"
    );
    let mut problems: Vec<String> = g
        .backward
        .iter()
        .map(|(file, m)| format!("{file} imports `{m}`, which is not in an earlier layer"))
        .collect();
    problems.sort();
    problems.dedup();
    problems.extend(
        circles(&g.inner)
            .into_iter()
            .map(|c| format!("files import each other: {c}")),
    );
    assert!(
        problems.is_empty(),
        "layer order {:?}:\n{}",
        g.order,
        problems.join("\n")
    );
}

/// The checker itself: a backward import, a circle, a root re-export and comments.
#[test]
fn the_checker_sees_backward_imports_and_circles() {
    let dir = std::env::temp_dir().join(format!("bike-layers-{}", std::process::id()));
    let src = dir.join("src");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(src.join("b")).unwrap();
    let write = |p: &str, text: &str| std::fs::write(src.join(p), text).unwrap();
    write("lib.rs", "mod a;\nmod b;\nmod c;\npub use c::Thing;\n");
    // `a` is first: its import of `c` through the root re-export is backward; the comment
    // and the string do not count.
    write(
        "a.rs",
        "// crate::b\nconst S: &str = \"crate::b\";\nfn f() -> crate::Thing { todo!() }\n",
    );
    write("b/mod.rs", "mod x;\nmod y;\npub use x::X;\n");
    write("b/x.rs", "use super::y::Y;\npub struct X;\n");
    write(
        "b/y.rs",
        "use crate::b::X;\npub struct Y;\n#[cfg(test)]\nmod tests { use crate::c::Thing; }\n",
    );
    write("c.rs", "use crate::{a, b::X};\npub struct Thing;\n");
    let readme = "# t\n## Layers\n1. `a` — first\n2. `b`, `c` — then\n## Next\n";
    let g = graph(&src, readme);
    assert_eq!(g.order, ["a", "b", "c"]);
    assert_eq!(g.backward, [("a.rs".to_string(), "c".to_string())]);
    assert_eq!(circles(&g.inner), ["b: x -> y -> x", "b: y -> x -> y"]);
    let _ = std::fs::remove_dir_all(&dir);
}
