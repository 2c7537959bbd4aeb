//! The text of yeadon's measurement and configuration files: a flat YAML mapping, one
//! `key: value` per line, as yeadon's templates (`misc/meastemplate.txt`,
//! `misc/CFGtemplate.txt`) and its writers (`Human.write_measurements`, `Human.write_CFG`,
//! PyYAML's `yaml.dump` of a dictionary) spell it, and as yeadon reads it (`yaml.safe_load`).
//!
//! Blank lines, `---`, and comments (`#` at the start of a line or after a space) are
//! skipped; the key ends at the first `:` followed by a space or the end of the line (YAML's
//! mapping indicator, so `measurementconversionfactor :  .01` reads); a key or value in
//! matching quotes is unquoted; an empty value, `~` or `null` is no value. YAML beyond that
//! (indented blocks, flow mappings, anchors, multi-line values) is refused with the line.

use crate::error::ParameterError;

/// One `key: value` line.
#[derive(Debug, Clone, Copy)]
pub(super) struct Entry<'a> {
    /// The key as written (unquoted).
    pub key: &'a str,
    /// The value as written (trimmed, unquoted), `None` for an empty value, `~` or `null`.
    pub value: Option<&'a str>,
    /// Line number, from 1.
    pub line: usize,
}

impl Entry<'_> {
    /// `" (line n)"`, as the crate's errors write locations.
    pub fn location(&self) -> String {
        format!(" (line {})", self.line)
    }
}

/// The text before a YAML comment: a `#` at the start or after whitespace.
fn before_comment(line: &str) -> &str {
    let bytes = line.as_bytes();
    for (i, &b) in bytes.iter().enumerate() {
        if b == b'#' && (i == 0 || bytes[i - 1].is_ascii_whitespace()) {
            return &line[..i];
        }
    }
    line
}

/// `text` without one pair of matching quotes around it.
fn unquoted(text: &str) -> &str {
    for q in ['"', '\''] {
        if text.len() >= 2 && text.starts_with(q) && text.ends_with(q) {
            return &text[1..text.len() - 1];
        }
    }
    text
}

/// The entries of a flat `key: value` file, in order. `format` names the file in syntax
/// errors (`yeadon measurement`). A key given twice is the caller's to refuse (PyYAML
/// would keep the last value silently).
pub(super) fn entries<'a>(
    text: &'a str,
    format: &'static str,
) -> Result<Vec<Entry<'a>>, ParameterError> {
    let mut out: Vec<Entry<'a>> = Vec::with_capacity(100);
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let syntax = |message: String| ParameterError::Syntax {
            format,
            location: format!(" (line {line})"),
            message,
        };
        let content = before_comment(raw).trim_end();
        if content.trim().is_empty() || content.trim() == "---" {
            continue;
        }
        if content.starts_with(char::is_whitespace) {
            return Err(syntax(format!(
                "indented line `{}`: yeadon's files are a flat `key: value` mapping",
                content.trim()
            )));
        }
        let colon = content
            .char_indices()
            .find(|&(at, c)| {
                c == ':'
                    && content[at + 1..]
                        .chars()
                        .next()
                        .is_none_or(char::is_whitespace)
            })
            .map(|(at, _)| at);
        let Some(colon) = colon else {
            return Err(syntax(format!("expected `key: value`, got `{content}`")));
        };
        let key = unquoted(content[..colon].trim());
        if key.is_empty() || key.contains(char::is_whitespace) || key.contains(['{', '[', ',']) {
            return Err(syntax(format!(
                "expected one key before `:`, got `{content}`"
            )));
        }
        let value = unquoted(content[colon + 1..].trim());
        let value = match value {
            "" | "~" | "null" | "Null" | "NULL" => None,
            v if v.starts_with(['{', '[', '&', '*', '!', '|', '>']) => {
                return Err(syntax(format!(
                    "the value of `{key}` is `{v}`: yeadon's files give each key a plain number"
                )));
            }
            v => Some(v),
        };
        out.push(Entry { key, value, line });
    }
    Ok(out)
}

/// `e` with the file's path before its location (`" JasonYeadonMeas.txt (line 3)"`).
pub(super) fn at_path(e: ParameterError, path: &std::path::Path) -> ParameterError {
    let at = |location: String| format!(" {}{location}", path.display());
    match e {
        ParameterError::HumanMeasurement {
            key,
            location,
            reason,
        } => ParameterError::HumanMeasurement {
            key,
            location: at(location),
            reason,
        },
        ParameterError::HumanJointAngle {
            key,
            location,
            reason,
        } => ParameterError::HumanJointAngle {
            key,
            location: at(location),
            reason,
        },
        ParameterError::Syntax {
            format,
            location,
            message,
        } => ParameterError::Syntax {
            format,
            location: at(location),
            message,
        },
        ParameterError::Repeated { key, location } => ParameterError::Repeated {
            key,
            location: at(location),
        },
        other => other,
    }
}

/// A number as a YAML file writes it: what [`str::parse::<f64>`] reads (`17.6`, `.01`, `-1`,
/// `1.5e-3`, `inf`, `NaN`) and YAML's `.inf`, `-.inf`, `.nan`, so that a non-finite value is
/// reported as such rather than as "not a number". `None` for anything else.
pub(super) fn number(text: &str) -> Option<f64> {
    if let Ok(x) = text.parse::<f64>() {
        return Some(x);
    }
    match text {
        ".inf" | ".Inf" | ".INF" | "+.inf" | "+.Inf" | "+.INF" => Some(f64::INFINITY),
        "-.inf" | "-.Inf" | "-.INF" => Some(f64::NEG_INFINITY),
        ".nan" | ".NaN" | ".NAN" => Some(f64::NAN),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_mappings_read_as_yeadon_writes_them() {
        let text = "# comment\n---\nmeasurementconversionfactor :  .01\n\ntotalmass: 83.5 # kg\nLs1L: 17.6\nLs2L:\n'Ls3L': \"3\"\nLs4L: ~\nLs5L: a#b\n";
        let e = entries(text, "yeadon measurement").unwrap();
        let kv: Vec<(&str, Option<&str>, usize)> =
            e.iter().map(|e| (e.key, e.value, e.line)).collect();
        assert_eq!(
            kv,
            [
                ("measurementconversionfactor", Some(".01"), 3),
                ("totalmass", Some("83.5"), 5),
                ("Ls1L", Some("17.6"), 6),
                ("Ls2L", None, 7),
                ("Ls3L", Some("3"), 8),
                ("Ls4L", None, 9),
                ("Ls5L", Some("a#b"), 10),
            ]
        );
        assert_eq!(number(".01"), Some(0.01));
        assert_eq!(number("-1"), Some(-1.0));
        assert!(number(".nan").unwrap().is_nan());
        assert_eq!(number("-.inf"), Some(f64::NEG_INFINITY));
        assert_eq!(number("pi"), None);
    }

    #[test]
    fn other_yaml_is_refused_with_its_line() {
        for (text, line) in [
            ("a: 1\n  b: 2\n", 2),
            ("a: 1\nb 2\n", 2),
            ("a:1\n", 1),
            ("a: {b: 1}\n", 1),
            ("a b: 1\n", 1),
        ] {
            let e = entries(text, "yeadon measurement").unwrap_err();
            assert!(
                e.to_string().contains(&format!("(line {line})")),
                "{text:?}: {e}"
            );
        }
    }
}
