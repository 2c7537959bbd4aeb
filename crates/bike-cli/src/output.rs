//! Writing results: to stdout, or to a file as `bike_core::io::output` writes it (whole or
//! not at all; through links; FIFOs, devices and `-` written directly).

use crate::Failure;
use std::io::Write;
use std::path::Path;

/// Write `text` to the output file `path`.
pub fn write_file(path: &Path, text: &str) -> Result<(), Failure> {
    Ok(bike_core::io::output::write_bytes(path, text.as_bytes())?)
}

/// Print to stdout, or write to `output` when given.
pub fn emit(text: &str, output: Option<&Path>) -> Result<(), Failure> {
    match output {
        Some(path) => write_file(path, text),
        None => {
            let mut out = std::io::stdout().lock();
            // A closed pipe (`bike eig | head`) is not an error worth reporting.
            let _ = out.write_all(text.as_bytes());
            let _ = out.flush();
            Ok(())
        }
    }
}

/// A stable speed range in words, `A to B m/s` with `digits` decimals; an open end reads
/// `at most FIRST` or `at least LAST m/s (the end of the speed grid)`.
pub fn stable_range_text(
    r: &bike_core::StableRange,
    first: f64,
    last: f64,
    digits: usize,
) -> String {
    let from = match r.from {
        Some(v) => format!("{v:.digits$}"),
        None => format!("at most {first}"),
    };
    let to = match r.to {
        Some(v) => format!("{v:.digits$} m/s"),
        None => format!("at least {last} m/s (the end of the speed grid)"),
    };
    format!("{from} to {to}")
}
