//! The `bike` binary: outputs, exit codes and one-line error messages.

mod basin;
mod eig;
mod errors;
mod measure;
mod nonlinear;
mod optimize;
mod orbits;
mod outputs;
mod params;
mod reference;
mod riders;
mod serve;
mod serve_misuse;
mod sweep;
mod turns;

use std::path::PathBuf;
use std::process::{Command, Output};

pub fn bike(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bike"))
        .args(args)
        .output()
        .expect("bike runs")
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A scratch directory unique to one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bike-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub fn assert_input_error(o: &Output, fragment: &str) {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(o));
    let e = stderr(o);
    assert_eq!(e.trim_end().lines().count(), 1, "one line: {e}");
    assert!(e.contains(fragment), "{e:?} should mention {fragment:?}");
}

pub fn measured_files() -> Vec<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/bicycleparameters");
    let mut files: Vec<PathBuf> = ["text", "yaml"]
        .iter()
        .flat_map(|d| std::fs::read_dir(root.join(d)).unwrap())
        .map(|e| e.unwrap().path())
        // The leaning-rider set (Moore 2012) is another model's: `bike_core::rider_lean`.
        .filter(|p| {
            !p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("mooreriderlean2012"))
        })
        .collect();
    files.sort();
    files
}
