//! Writing results: to stdout, or to a file through a temporary name renamed when complete.

use crate::Failure;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A temporary sibling of `path` that keeps its extension (`run.tmp-1234.svg`), so that
/// writers choosing a format by extension still work.
pub fn temporary_sibling(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match path.extension() {
        Some(ext) => format!(
            ".{stem}.tmp-{}.{}",
            std::process::id(),
            ext.to_string_lossy()
        ),
        None => format!(".{stem}.tmp-{}", std::process::id()),
    };
    path.with_file_name(name)
}

/// Write `text` to `path` atomically: a temporary file in the same directory, renamed over
/// `path` once fully written.
pub fn write_atomically(path: &Path, text: &str) -> Result<(), Failure> {
    let tmp = temporary_sibling(path);
    let result = std::fs::File::create(&tmp)
        .and_then(|mut f| {
            f.write_all(text.as_bytes())?;
            f.sync_all()
        })
        .and_then(|_| std::fs::rename(&tmp, path));
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Failure::input(format!("cannot write {}: {e}", path.display()))
    })
}

/// Print to stdout, or write to `output` when given.
pub fn emit(text: &str, output: Option<&Path>) -> Result<(), Failure> {
    match output {
        Some(path) => write_atomically(path, text),
        None => {
            let mut out = std::io::stdout().lock();
            // A closed pipe (`bike eig | head`) is not an error worth reporting.
            let _ = out.write_all(text.as_bytes());
            let _ = out.flush();
            Ok(())
        }
    }
}
