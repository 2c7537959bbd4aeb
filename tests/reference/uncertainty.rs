//! First-order uncertainty of the critical speeds and eigenvalues against central
//! differences and Monte Carlo, and the budget against the variance it splits.
//!
//! The bicycles are BicycleParameters' bench measurement files
//! (`tests/data/bicycleparameters/measured/raw/…/<Name>Measured.txt`, every measurement's σ
//! carried exactly) and, for the stated-σ path, its stored parameter files with their standard
//! deviations (`tests/data/bicycleparameters/text/*Benchmark.txt`, read as independent σ).

use bike_core::uncertainty::{
    CanonicalDerivatives, MonteCarloOptions, Uncertainty, critical_speed_gradient,
    eigenvalue_gradients,
};
use bike_core::{Bicycle, CriticalSpeeds, EigenSweep, LinearModel, PARAMETER_KEYS, Parameters};
use std::path::PathBuf;

fn text_file(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("data/bicycleparameters/text")
        .join(format!("{name}Benchmark.txt"))
}

fn measured_file(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("data/bicycleparameters/measured/raw/bicycles")
        .join(name)
        .join(format!("RawData/{name}Measured.txt"))
}

fn read(path: PathBuf) -> (Parameters, Uncertainty) {
    let b: Bicycle = bike_core::bicycles::read(path).expect("file");
    (b.parameters, b.uncertainty.expect("the file carries σ"))
}

/// A bicycle from its bench measurements.
fn bicycle(name: &str) -> (Parameters, Uncertainty) {
    read(measured_file(name))
}

/// A bicycle from its stored parameters and their stated σ.
fn stated(name: &str) -> (Parameters, Uncertainty) {
    read(text_file(name))
}

fn speeds() -> Vec<f64> {
    (0..=1000).map(|i| i as f64 * 0.01).collect()
}

fn analysis(p: &Parameters) -> (EigenSweep, CriticalSpeeds) {
    let sweep = LinearModel::new(p).unwrap().eigen_sweep(&speeds()).unwrap();
    let critical = sweep.critical_speeds().unwrap();
    (sweep, critical)
}

const BICYCLES: [&str; 4] = ["Browser", "Crescendo", "Fisher", "Pista"];

/// The sets whose first order is compared with Monte Carlo: four from bench measurements,
/// one from stated σ.
fn sets() -> Vec<(String, Parameters, Uncertainty)> {
    let mut out: Vec<_> = BICYCLES
        .iter()
        .map(|n| {
            let (p, u) = bicycle(n);
            (format!("{n} (bench)"), p, u)
        })
        .collect();
    let (p, u) = stated("Browser");
    out.push(("Browser (stated σ)".into(), p, u));
    out
}

/// The implicit-function derivatives of the weave and capsize speeds against central
/// differences of the refined critical speeds (`SPEED_TOLERANCE` = 1e-13 m/s), step
/// `h = 1e-5 max(|p|, 1e-2)`: the difference's truncation error is O(h²) (~1e-10 relative),
/// its round-off 1e-13/h ≲ 1e-6 m/s per unit; 1e-5 relative to the gradient's largest entry
/// leaves room for both and catches any wrong term.
#[test]
fn critical_speed_derivatives_match_central_differences() {
    for name in ["Browser", "Fisher"] {
        let (p, _) = bicycle(name);
        let (_, critical) = analysis(&p);
        let d = CanonicalDerivatives::new(&p);
        for change in [critical.weave_speed, critical.capsize_speed] {
            let v = change.unwrap();
            let c = critical.changes.iter().find(|c| c.speed == v).unwrap();
            let g = critical_speed_gradient(&p, &d, v, c.crossing).unwrap();
            let scale = g.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (k, key) in PARAMETER_KEYS.iter().enumerate() {
                let x = p.get(key).unwrap();
                let h = 1e-5 * x.abs().max(1e-2);
                let at = |dx: f64| {
                    let mut q = p.clone();
                    q.set(key, x + dx).unwrap();
                    let (_, cr) = analysis(&q);
                    let same = cr
                        .changes
                        .iter()
                        .filter(|d| d.crossing == c.crossing && d.mode == c.mode)
                        .min_by(|a, b| (a.speed - v).abs().total_cmp(&(b.speed - v).abs()))
                        .unwrap();
                    same.speed
                };
                let fd = (at(h) - at(-h)) / (2.0 * h);
                assert!(
                    (fd - g[k]).abs() <= 1e-5 * scale,
                    "{name} {v} m/s, d/d{key}: implicit function {} vs central difference {fd}",
                    g[k]
                );
            }
        }
    }
}

/// Eigenvalue derivatives against central differences of the eigenvalues at 3 m/s and
/// 7 m/s (away from double roots), step 1e-6 relative: agreement to 1e-6 of the largest.
#[test]
fn eigenvalue_derivatives_match_central_differences() {
    let (p, _) = bicycle("Browser");
    let d = CanonicalDerivatives::new(&p);
    for v in [3.0, 7.0] {
        let values = LinearModel::new(&p).unwrap().eigenvalues(v).unwrap();
        let g = eigenvalue_gradients(&p, &d, v, &values);
        for (k, key) in PARAMETER_KEYS.iter().enumerate() {
            let x = p.get(key).unwrap();
            let h = 1e-6 * x.abs().max(1e-2);
            let at = |dx: f64| {
                let mut q = p.clone();
                q.set(key, x + dx).unwrap();
                LinearModel::new(&q).unwrap().eigenvalues(v).unwrap()
            };
            let (up, down) = (at(h), at(-h));
            for j in 0..4 {
                let scale = g[j].iter().fold(0.0f64, |m, z| m.max(z.norm()));
                // The sorted eigenvalues keep their order under a small step here.
                let fd = (up[j] - down[j]) / (2.0 * h);
                assert!(
                    (fd - g[j][k]).norm() <= 1e-6 * scale.max(1e-3),
                    "{v} m/s, eigenvalue {j}, d/d{key}: {} vs {fd}",
                    g[j][k]
                );
            }
        }
    }
}

/// First order against Monte Carlo (4,000 samples) for four measured bicycles and one of
/// stated σ: the critical speeds'
/// σ and the eigenvalues' σ at 3, 5 and 8 m/s. The standard error of a sample standard
/// deviation is σ/√(2(N−1)) = 1.1 % at N = 4,000; the responses are near-linear at these
/// σ (the parameters' σ are 0.1–2 %) away from double eigenvalues, so
/// agreement within 5 % (4.5 standard errors) is asked.
#[test]
fn first_order_agrees_with_monte_carlo() {
    for (name, p, u) in sets() {
        let (sweep, critical) = analysis(&p);
        let first = u.critical_speed_sigmas(&p, &critical).unwrap();
        let mc = u
            .monte_carlo(
                &p,
                &sweep,
                &critical,
                &MonteCarloOptions {
                    samples: 4000,
                    seed: 7,
                },
            )
            .unwrap();
        assert_eq!(mc.invalid, 0, "{name}");
        for (what, f, m) in [
            ("weave", &first.weave_speed, &mc.weave_speed),
            ("capsize", &first.capsize_speed, &mc.capsize_speed),
        ] {
            let (f, m) = (f.as_ref().unwrap(), m.as_ref().unwrap());
            assert_eq!(m.samples, 4000, "{name} {what}");
            let rel = (f.sigma - m.sigma).abs() / m.sigma;
            println!(
                "{name} {what}: first order {} ± {}, Monte Carlo {} ± {} ({rel:.3})",
                f.speed, f.sigma, m.mean, m.sigma
            );
            assert!(
                rel < 0.05,
                "{name} {what}: first order σ {} vs Monte Carlo {}",
                f.sigma,
                m.sigma
            );
            // The mean moves by second-order terms only: well within σ/√N·5.
            assert!(
                (m.mean - f.speed).abs() < 5.0 * m.sigma / 4000f64.sqrt() + 1e-3 * m.sigma,
                "{name} {what} mean"
            );
        }
        let eig = u.eigenvalue_sigmas(&p, &sweep);
        for v in [3.0, 5.0, 8.0] {
            let i = sweep
                .speeds
                .iter()
                .position(|s| (*s - v).abs() < 1e-9)
                .unwrap();
            // Near-linear only away from double eigenvalues: every two eigenvalues (but a
            // conjugate pair's) at least 20 σ apart at these speeds.
            let row = &sweep.eigenvalues[i];
            let most = eig[i].iter().flatten().fold(0.0f64, |m, x| m.max(*x));
            for a in 0..4 {
                for b in a + 1..4 {
                    if (row[a] - row[b].conj()).norm() > 1e-9 {
                        assert!(
                            (row[a] - row[b]).norm() > 20.0 * most,
                            "{name} {v} m/s: {row:?}"
                        );
                    }
                }
            }
            for k in 0..4 {
                for r in 0..2 {
                    let (f, m) = (eig[i][k][r], mc.eigenvalue_sigmas[i][k][r]);
                    if m < 1e-9 && f < 1e-9 {
                        continue; // the imaginary part of a real eigenvalue
                    }
                    assert!(
                        (f - m).abs() < 0.05 * m,
                        "{name} {v} m/s column {k} part {r}: {f} vs {m}"
                    );
                }
            }
        }
    }
}

/// The budget's shares sum to one and rebuild the first-order variance.
#[test]
fn budget_shares_sum_to_one() {
    for (name, p, u) in sets() {
        let (_, critical) = analysis(&p);
        let s = u.critical_speed_sigmas(&p, &critical).unwrap();
        let b = u.budget(&s);
        for (shares, speed) in [
            (&b.weave_speed, &s.weave_speed),
            (&b.capsize_speed, &s.capsize_speed),
        ] {
            let speed = speed.as_ref().unwrap();
            let sum: f64 = shares.iter().map(|x| x.share).sum();
            assert!((sum - 1.0).abs() < 1e-12, "{name}: {sum}");
            assert!(shares.windows(2).all(|w| w[0].share >= w[1].share));
            // Each share is (∂v/∂u σ_u)²/σ²: rebuild σ² from the gradient.
            let var: f64 = u
                .inputs
                .iter()
                .zip(&speed.input_gradient)
                .map(|(i, g)| (g * i.sigma).powi(2))
                .sum();
            assert!((var.sqrt() - speed.sigma).abs() < 1e-14 * speed.sigma);
        }
    }
}

/// A run split into pieces along chunks, sent through the flat arrays and merged, equals
/// the whole run bit for bit (the contract that lets a cluster share the work).
#[test]
fn a_split_monte_carlo_run_equals_the_whole_bit_for_bit() {
    use bike_core::uncertainty::MonteCarloParts;
    let (p, u) = bicycle("Crescendo");
    let speeds: Vec<f64> = (0..=80).map(|i| i as f64 * 0.1).collect();
    let sweep = LinearModel::new(&p).unwrap().eigen_sweep(&speeds).unwrap();
    let critical = sweep.critical_speeds().unwrap();
    let options = MonteCarloOptions {
        samples: 1100,
        seed: 11,
    };
    let whole = u.monte_carlo(&p, &sweep, &critical, &options).unwrap();
    let pieces: Vec<MonteCarloParts> = [3..5, 0..1, 1..3]
        .into_iter()
        .map(|r| {
            let part = u
                .monte_carlo_parts(&p, &sweep, &critical, &options, r)
                .unwrap();
            let (i, f) = part.to_flat();
            MonteCarloParts::from_flat(&i, &f, speeds.len()).unwrap()
        })
        .collect();
    let merged = MonteCarloParts::concat(pieces).unwrap().merge(&critical);
    assert_eq!(merged.samples, 1100);
    let bits = |m: &bike_core::uncertainty::MonteCarlo| {
        let mut v: Vec<u64> = m
            .eigenvalue_sigmas
            .iter()
            .flatten()
            .flatten()
            .map(|x| x.to_bits())
            .collect();
        for s in [&m.weave_speed, &m.capsize_speed] {
            let s = s.as_ref().unwrap();
            v.extend([s.mean, s.sigma, s.interval[0], s.interval[1]].map(f64::to_bits));
        }
        v
    };
    assert_eq!(bits(&merged), bits(&whole));
    assert!(MonteCarloParts::from_flat(&[0, 5, 0], &[1.0; 3], speeds.len()).is_err());
}
