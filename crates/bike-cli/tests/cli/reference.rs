//! `docs/cli.md`, the command-line reference, against the binary: every leaf subcommand of
//! `bike --help` has a section (`## bike eig`, in the order of `--help`), each section names
//! every long flag of its command's `--help` and lists it in its flag table (the table whose
//! header starts `| flag |`), that table names no flag the help lacks, and the key table of
//! `bike eig` (the first table whose header starts `| key |`) lists exactly the keys of
//! `bike eig --format json`.

use super::*;
use std::collections::BTreeSet;

const DOC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/cli.md");

fn doc() -> String {
    std::fs::read_to_string(DOC).unwrap_or_else(|e| panic!("cannot read {DOC}: {e}"))
}

/// The `--help` text of `bike <path…>`.
fn help(path: &[String]) -> String {
    let mut args: Vec<&str> = path.iter().map(String::as_str).collect();
    args.push("--help");
    let o = bike(&args);
    assert!(
        o.status.success(),
        "`bike {}` failed: {}",
        args.join(" "),
        stderr(&o)
    );
    stdout(&o)
}

/// The subcommands a `--help` lists under `Commands:` (two spaces in, the name first),
/// without `help`.
fn subcommands(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| l.trim_end() != "Commands:")
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .filter(|l| l.starts_with("  ") && !l.starts_with("   "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|name| *name != "help")
        .map(str::to_owned)
        .collect()
}

/// A subcommand without subcommands: its name after `bike` (`turns solve`) and its help.
struct Leaf {
    name: String,
    help: String,
}

fn collect_leaves(path: &[String], out: &mut Vec<Leaf>) {
    let text = help(path);
    let subs = subcommands(&text);
    if subs.is_empty() {
        out.push(Leaf {
            name: path.join(" "),
            help: text,
        });
    }
    for s in subs {
        let mut p = path.to_vec();
        p.push(s);
        collect_leaves(&p, out);
    }
}

/// Every leaf subcommand, in the order of `--help`.
fn leaves() -> Vec<Leaf> {
    let mut out = Vec::new();
    collect_leaves(&[], &mut out);
    let names: Vec<&str> = out.iter().map(|l| l.name.as_str()).collect();
    for known in [
        "params show",
        "eig",
        "optimize lane-change",
        "turns solve",
        "serve",
    ] {
        assert!(
            names.contains(&known),
            "the subcommands parsed from `bike --help` should include `bike {known}`: {names:?}"
        );
    }
    out
}

/// Every `--name` in `text`: lowercase letters, digits and inner dashes after `--`, the
/// `--` not preceded by a letter, digit or dash (so `---` and `a--b` are none).
fn long_flags(text: &str) -> Vec<String> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while let Some(k) = text[i..].find("--") {
        let start = i + k;
        let mut end = start + 2;
        while end < b.len()
            && (b[end].is_ascii_lowercase() || b[end].is_ascii_digit() || b[end] == b'-')
        {
            end += 1;
        }
        let preceded = start > 0 && (b[start - 1].is_ascii_alphanumeric() || b[start - 1] == b'-');
        let name = text[start + 2..end].trim_end_matches('-');
        if !preceded && name.starts_with(|c: char| c.is_ascii_lowercase()) {
            out.push(format!("--{name}"));
        }
        i = end;
    }
    out
}

/// The long flags a `--help` defines: the first `--name` of each option line (a line that
/// starts with `-` at most six spaces in, as clap writes `  -h, --help` and
/// `      --bicycle <BICYCLE>`; descriptions are further in), without `--help` and
/// `--version`.
fn help_flags(help: &str) -> Vec<String> {
    help.lines()
        .filter(|l| {
            let t = l.trim_start();
            t.starts_with('-') && l.len() - t.len() <= 6
        })
        .filter_map(|l| long_flags(l).into_iter().next())
        .filter(|f| !matches!(f.as_str(), "--help" | "--version"))
        .collect()
}

/// The `## ` sections of the doc (outside code fences): heading without backticks, and the
/// text up to the next `## ` heading.
fn sections(doc: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    let mut fenced = false;
    for line in doc.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
        }
        match line.strip_prefix("## ") {
            Some(title) if !fenced => {
                out.push((title.replace('`', "").trim().to_owned(), String::new()))
            }
            _ => {
                if let Some((_, body)) = out.last_mut() {
                    body.push_str(line);
                    body.push('\n');
                }
            }
        }
    }
    out
}

/// The command sections (`## bike turns solve`) by subcommand name (`turns solve`), in
/// their order in the doc.
fn command_sections(doc: &str) -> Vec<(String, String)> {
    sections(doc)
        .into_iter()
        .filter_map(|(title, body)| Some((title.strip_prefix("bike ")?.trim().to_owned(), body)))
        .collect()
}

/// The cells of a table row; `\|` is a pipe inside a cell.
fn cells(row: &str) -> Vec<String> {
    let row = row.trim().replace("\\|", "\u{1}");
    let row = row.strip_prefix('|').unwrap_or(&row);
    let row = row.strip_suffix('|').unwrap_or(row);
    row.split('|')
        .map(|c| c.replace('\u{1}', "|").trim().to_owned())
        .collect()
}

/// The body rows (as cells) of each table in `section` whose header's first cell is
/// `header`, one list per table.
fn tables(section: &str, header: &str) -> Vec<Vec<Vec<String>>> {
    let mut out = Vec::new();
    let mut lines = section.lines().peekable();
    while let Some(line) = lines.next() {
        if !line.trim_start().starts_with('|') {
            continue;
        }
        let mut rows = vec![cells(line)];
        while let Some(next) = lines.next_if(|l| l.trim_start().starts_with('|')) {
            rows.push(cells(next));
        }
        if rows[0]
            .first()
            .is_some_and(|c| c.eq_ignore_ascii_case(header))
        {
            let body = rows
                .into_iter()
                .skip(1)
                .filter(|r| {
                    !r.iter()
                        .all(|c| c.chars().all(|ch| matches!(ch, '-' | ':' | ' ')))
                })
                .collect();
            out.push(body);
        }
    }
    out
}

/// The code spans of a cell: `` `a`, `b` `` gives `a` and `b`.
fn code_spans(cell: &str) -> Vec<String> {
    cell.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_owned)
        .collect()
}

#[test]
fn every_leaf_subcommand_has_a_section_in_help_order() {
    let doc = doc();
    let documented: Vec<String> = command_sections(&doc).into_iter().map(|(n, _)| n).collect();
    let leaves: Vec<String> = leaves().into_iter().map(|l| l.name).collect();
    let mut failures = Vec::new();
    for name in &leaves {
        if !documented.contains(name) {
            failures.push(format!(
                "`bike {name}` has no `## bike {name}` section in docs/cli.md"
            ));
        }
    }
    for name in &documented {
        if !leaves.contains(name) {
            failures.push(format!(
                "docs/cli.md has a section `## bike {name}`, but `bike --help` has no such subcommand"
            ));
        }
    }
    if failures.is_empty() {
        assert_eq!(
            documented, leaves,
            "the command sections of docs/cli.md should follow the order of `bike --help`"
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn each_section_names_every_flag_of_its_help() {
    let doc = doc();
    let sections = command_sections(&doc);
    let mut failures = Vec::new();
    for leaf in leaves() {
        let name = &leaf.name;
        let Some((_, section)) = sections.iter().find(|(n, _)| n == name) else {
            failures.push(format!(
                "`bike {name}` has no `## bike {name}` section in docs/cli.md"
            ));
            continue;
        };
        let help: Vec<String> = help_flags(&leaf.help);
        assert!(
            !help.is_empty(),
            "no flags parsed from `bike {name} --help`:\n{}",
            leaf.help
        );
        let mentioned: BTreeSet<String> = long_flags(section).into_iter().collect();
        let flag_tables = tables(section, "flag");
        if flag_tables.is_empty() {
            failures.push(format!(
                "docs/cli.md, `bike {name}`: no flag table (a table whose header starts `| flag |`)"
            ));
        }
        let listed: BTreeSet<String> = flag_tables
            .iter()
            .flatten()
            .filter_map(|row| row.first())
            .flat_map(|cell| long_flags(cell.as_str()))
            .collect();
        for flag in &help {
            if !mentioned.contains(flag) {
                failures.push(format!(
                    "docs/cli.md, `bike {name}`: `{flag}` is in `bike {name} --help` but the section does not mention it"
                ));
            } else if !listed.contains(flag) {
                failures.push(format!(
                    "docs/cli.md, `bike {name}`: `{flag}` is in `bike {name} --help` but not in the section's flag table"
                ));
            }
        }
        for flag in &listed {
            if !help.contains(flag) {
                failures.push(format!(
                    "docs/cli.md, `bike {name}`: the flag table names `{flag}`, which `bike {name} --help` does not have"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn eig_json_keys_are_the_documented_keys() {
    let doc = doc();
    let sections = command_sections(&doc);
    let (_, section) = sections
        .iter()
        .find(|(n, _)| n == "eig")
        .expect("docs/cli.md has a `## bike eig` section");
    let key_tables = tables(section, "key");
    let table = key_tables
        .first()
        .expect("the `bike eig` section of docs/cli.md has a key table (header `| key | value |`)");
    let documented: BTreeSet<String> = table
        .iter()
        .filter_map(|row| row.first())
        .flat_map(|cell| code_spans(cell.as_str()))
        .collect();
    let o = bike(&["eig", "--speeds", "0:1:0.5", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("bike eig prints JSON");
    let printed: BTreeSet<String> = v
        .as_object()
        .expect("bike eig --format json prints one object")
        .keys()
        .cloned()
        .collect();
    let undocumented: Vec<&String> = printed.difference(&documented).collect();
    let absent: Vec<&String> = documented.difference(&printed).collect();
    assert!(
        undocumented.is_empty() && absent.is_empty(),
        "`bike eig --format json` keys against the key table of docs/cli.md, `bike eig`: \
         printed but not documented {undocumented:?}; documented but not printed {absent:?}"
    );
}

#[test]
fn long_flags_reads_whole_names() {
    assert_eq!(
        long_flags("| `--speeds` | a --speed, ---, a--b, `--cruise-max-torque`- |"),
        ["--speeds", "--speed", "--cruise-max-torque"]
    );
    assert_eq!(
        help_flags(
            "Options:\n  -h, --help  Print\n      --vary <VARY>\n          Lean, same as --steer\n"
        ),
        ["--vary"]
    );
    assert_eq!(cells("| `a\\|b` | c |"), ["`a|b`", "c"]);
}
