//! Shared helpers of the integration tests: reference data loading and tolerances.

use bike_core::{C64, Parameters};

pub mod strategies;
use serde_json::Value;

/// The Meijaard et al. (2007) reference file, parsed.
pub fn meijaard2007() -> Value {
    serde_json::from_str(include_str!("../data/meijaard2007.json")).expect("valid JSON")
}

/// The Basu-Mandal et al. (2007) reference file, parsed.
pub fn basu_mandal2007() -> Value {
    serde_json::from_str(include_str!("../data/basu-mandal-2007.json")).expect("valid JSON")
}

/// The benchmark parameters as printed in the reference file (`lam` given as `"pi/10"`).
pub fn reference_parameters() -> Parameters {
    let r = meijaard2007();
    let obj = r["parameters"].as_object().expect("object");
    let entries = obj.iter().map(|(k, v)| {
        let x = match v {
            Value::String(s) if s == "pi/10" => std::f64::consts::PI / 10.0,
            other => other.as_f64().expect("number"),
        };
        (k.as_str(), x)
    });
    Parameters::from_entries(entries.collect::<Vec<_>>(), Some("reference".into()))
        .expect("complete parameter set")
}

/// A 2×2 matrix from a JSON array of rows.
pub fn matrix2(v: &Value) -> [[f64; 2]; 2] {
    let row = |i: usize| {
        [
            v[i][0].as_f64().expect("number"),
            v[i][1].as_f64().expect("number"),
        ]
    };
    [row(0), row(1)]
}

/// Eigenvalues `[[re, im], …]` from JSON.
pub fn complex_list(v: &Value) -> Vec<C64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|p| C64::new(p[0].as_f64().expect("re"), p[1].as_f64().expect("im")))
        .collect()
}

/// Largest distance between two multisets of complex numbers of equal size, under the best
/// matching (brute force over permutations; sizes here are four).
pub fn multiset_distance(a: &[C64], b: &[C64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let n = a.len();
    let mut idx: Vec<usize> = (0..n).collect();
    let mut best = f64::INFINITY;
    permute(&mut idx, 0, &mut |perm| {
        let d = (0..n)
            .map(|i| (a[i] - b[perm[i]]).norm())
            .fold(0.0, f64::max);
        best = best.min(d);
    });
    best
}

fn permute(idx: &mut Vec<usize>, k: usize, f: &mut impl FnMut(&[usize])) {
    if k == idx.len() {
        f(idx);
        return;
    }
    for i in k..idx.len() {
        idx.swap(k, i);
        permute(idx, k + 1, f);
        idx.swap(k, i);
    }
}

/// The Rust code blocks of the guides in `docs/` and of the repository's README, compiled and
/// run as doc tests of this (unpublished) crate, so the published `bike-core` package needs
/// no files outside it.
#[cfg(doctest)]
mod guides {
    #[doc = include_str!("../../docs/getting-started.md")]
    struct GettingStarted;
    #[doc = include_str!("../../docs/linear-analysis.md")]
    struct LinearAnalysis;
    #[doc = include_str!("../../docs/simulation.md")]
    struct Simulation;
    #[doc = include_str!("../../docs/steady-turns.md")]
    struct SteadyTurns;
    #[doc = include_str!("../../docs/design-studies.md")]
    struct DesignStudies;
    #[doc = include_str!("../../docs/nonlinear-stability.md")]
    struct NonlinearStability;
    #[doc = include_str!("../../docs/manoeuvres.md")]
    struct Manoeuvres;
    #[doc = include_str!("../../docs/measuring.md")]
    struct Measuring;
    #[doc = include_str!("../../README.md")]
    struct Readme;
}
