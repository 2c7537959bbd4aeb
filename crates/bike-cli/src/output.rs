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
