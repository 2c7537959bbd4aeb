//! The compiled module's docstrings come from the type stubs, so that `help()` and IPython
//! show the stubs' text: every class, function, method and property docstring of
//! `python/bikedyn/_bikedyn.pyi` is written to `$OUT_DIR/stub_docs/NAME.txt` (`Bicycle`,
//! `Bicycle.simulate`, `to_moore`), cleaned as `inspect.cleandoc` cleans it, and the
//! bindings include it with `stub_doc!("NAME")`. A name the stubs do not document fails
//! the build.

use std::path::{Path, PathBuf};

const STUB: &str = "python/bikedyn/_bikedyn.pyi";

fn main() {
    println!("cargo:rerun-if-changed={STUB}");
    let text = std::fs::read_to_string(STUB).expect("the type stubs are part of the crate");
    let out =
        PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("stub_docs");
    std::fs::create_dir_all(&out).expect("OUT_DIR is writable");
    for (name, doc) in docstrings(&text) {
        write(&out, &name, &doc);
    }
}

fn write(dir: &Path, name: &str, doc: &str) {
    std::fs::write(dir.join(format!("{name}.txt")), doc).expect("OUT_DIR is writable");
}

/// `(qualified name, cleaned docstring)` of every documented class and `def` of the stub.
fn docstrings(text: &str) -> Vec<(String, String)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut class: Option<String> = None;
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        let indent = line.len() - line.trim_start().len();
        let body = line.trim_start();
        let header = if let Some(rest) = body.strip_prefix("class ") {
            let name = identifier(rest);
            if indent == 0 {
                class = Some(name.clone());
            }
            Some(name)
        } else if let Some(rest) = body.strip_prefix("def ") {
            let name = identifier(rest);
            if indent == 0 {
                class = None;
                Some(name)
            } else {
                class.as_ref().map(|c| format!("{c}.{name}"))
            }
        } else {
            if indent == 0 && !body.is_empty() && !body.starts_with('@') && !body.starts_with('#') {
                class = None;
            }
            None
        };
        i += 1;
        let Some(name) = header else { continue };
        // The header runs to the line that ends with `:` outside brackets (a `: ...` body
        // has no docstring).
        let mut depth = 0i32;
        let mut j = i - 1;
        loop {
            for c in lines[j].chars() {
                match c {
                    '(' | '[' => depth += 1,
                    ')' | ']' => depth -= 1,
                    _ => {}
                }
            }
            if depth == 0
                && (lines[j].trim_end().ends_with(':') || lines[j].trim_end().ends_with("..."))
            {
                break;
            }
            j += 1;
        }
        i = j + 1;
        if lines[j].trim_end().ends_with("...") {
            continue;
        }
        let Some(first) = lines.get(i).map(|l| l.trim_start()) else {
            continue;
        };
        let Some(start) = first.strip_prefix("\"\"\"") else {
            continue;
        };
        let mut doc = Vec::new();
        if let Some(end) = start.find("\"\"\"") {
            doc.push(start[..end].to_string());
            i += 1;
        } else {
            doc.push(start.to_string());
            i += 1;
            loop {
                let l = lines[i];
                i += 1;
                if let Some(end) = l.find("\"\"\"") {
                    doc.push(l[..end].to_string());
                    break;
                }
                doc.push(l.to_string());
            }
        }
        assert!(
            !doc.iter().any(|l| l.contains('\\')),
            "{name}: backslashes in stub docstrings would need unescaping"
        );
        out.push((name, cleandoc(&doc)));
    }
    out
}

fn identifier(s: &str) -> String {
    s.chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect()
}

/// Python's `inspect.cleandoc`: the first line stripped, the others dedented by their
/// common indentation, blank lines at both ends removed.
fn cleandoc(lines: &[String]) -> String {
    let indent = lines[1..]
        .iter()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.len() - l.trim_start().len())
        .min()
        .unwrap_or(0);
    let mut out: Vec<String> = vec![lines[0].trim().to_string()];
    out.extend(lines[1..].iter().map(|l| {
        if l.trim().is_empty() {
            String::new()
        } else {
            l[indent..].trim_end().to_string()
        }
    }));
    while out.first().is_some_and(|l| l.is_empty()) {
        out.remove(0);
    }
    while out.last().is_some_and(|l| l.is_empty()) {
        out.pop();
    }
    out.join("\n")
}
