//! The benchmark parameters of BicycleParameters' bench measurement files
//! (`tests/data/bicycleparameters/measured/raw/bicycles/<Name>/RawData/<Name>Measured.txt`)
//! against BicycleParameters 1.5.2's own computation of them
//! (`tests/data/bicycleparameters/measured/reference.json`, written by `make_reference.py`
//! there; the method is `docs/measured-parameters.md`).
//!
//! Tolerances. Nominal values: the same formulas in a different order of operations, and on
//! the `h`/`d` path a steer axis tilt that SciPy's secant iteration leaves about 1e-14 from
//! the root, which ours finds to round-off; the parameters agree to a few 1e-13 relative, so
//! 1e-10 relative (1e-12 absolute for values near zero) leaves room for neither more.
//! Standard deviations: first-order derivatives, BicycleParameters' from `uncertainties`
//! (analytic matrix inverses), ours from dual numbers through Gaussian elimination and the
//! normal equations; they agree to about 1e-14, checked to 1e-8 relative. On the `h`/`d`
//! path BicycleParameters makes λ an independent variable; ours is the exact function of
//! the measurements, so there our Jacobian is compared with BicycleParameters' chained
//! through our dλ/du.

use bike_core::PARAMETER_KEYS;
use bike_core::bench::BenchMeasurements;
use serde_json::Value;
use std::path::PathBuf;

/// BicycleParameters' name of its independent λ on the `h`/`d` path.
const LAM: &str = "<lam: independent variable created by bicycle.lambda_from_abc>";

/// The bicycles on the `h`/`d` geometry path.
const H_D_PATH: [&str; 4] = ["Balanceassistv1", "Gyro", "Rigid", "Rigidcl"];

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/bicycleparameters/measured")
}

fn reference() -> Value {
    let text = std::fs::read_to_string(data().join("reference.json")).expect("reference file");
    serde_json::from_str(&text).expect("valid JSON")
}

fn text(name: &str) -> String {
    let path = data().join(format!("raw/bicycles/{name}/RawData/{name}Measured.txt"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn read(name: &str) -> BenchMeasurements {
    BenchMeasurements::parse(&text(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The names in a list (`computes`) or the keys of an object (`bicycles`, `fails`).
fn names(r: &Value, list: &str) -> Vec<String> {
    match &r[list] {
        Value::Array(a) => a.iter().map(|v| v.as_str().unwrap().to_string()).collect(),
        Value::Object(o) => o.keys().cloned().collect(),
        other => panic!("{list}: {other}"),
    }
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Our ∂p/∂key for every key, parameter by parameter: `[p][key]`.
fn jacobian_by_key(m: &BenchMeasurements) -> Vec<Vec<(String, f64)>> {
    let rows = m.jacobian().unwrap();
    (0..26)
        .map(|p| {
            m.measurements
                .iter()
                .zip(&rows)
                .map(|(k, row)| (k.key.clone(), row[p]))
                .collect()
        })
        .collect()
}

#[test]
fn files_are_read_as_bicycleparameters_reads_them() {
    let r = reference();
    for name in names(&r, "bicycles") {
        let ours = read(&name);
        let theirs = r["bicycles"][&name]["measured"].as_object().unwrap();
        assert_eq!(ours.measurements.len(), theirs.len(), "{name}");
        for (key, t) in theirs {
            let m = ours.get(key).unwrap_or_else(|| panic!("{name}: {key}"));
            let (value, sigma) = (f(&t["nominal"]), f(&t["std"]));
            assert!(
                (m.value - value).abs() <= 1e-15 * value.abs(),
                "{name} {key}"
            );
            assert!((m.sigma - sigma).abs() <= 1e-15 * sigma, "{name} {key}");
            assert_eq!(
                m.repeats as u64,
                t["count"].as_u64().unwrap(),
                "{name} {key}"
            );
            // Uncertain inputs: those with `+/-` and a standard deviation that is not zero.
            let uncertain = t["uncertain"].as_bool().unwrap() && sigma > 0.0;
            let i = ours.position(key).unwrap();
            assert_eq!(ours.uncertain().contains(&i), uncertain, "{name} {key}");
        }
        assert!(
            BenchMeasurements::looks_measured(&text(&name)),
            "{name} is a measurement file"
        );
    }
    // The 26-parameter text files are not.
    let parent = data().join("..");
    for dir in ["text", "tms", "measured/stored"] {
        for entry in std::fs::read_dir(parent.join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "txt") {
                let t = std::fs::read_to_string(&path).unwrap();
                assert!(!BenchMeasurements::looks_measured(&t), "{}", path.display());
            }
        }
    }
}

#[test]
fn nominal_values_equal_bicycleparameters() {
    let r = reference();
    let computes = names(&r, "computes");
    assert_eq!(computes.len(), 12);
    let mut report = Vec::new();
    for name in &computes {
        let ours = read(name)
            .nominal()
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let theirs = &r["bicycles"][name]["benchmark"];
        let (mut worst, mut at) = (0.0f64, "");
        for (p, key) in PARAMETER_KEYS.iter().enumerate() {
            let t = f(&theirs[key]["nominal"]);
            let d = (ours[p] - t).abs();
            assert!(
                d <= 1e-10 * t.abs() || d <= 1e-12,
                "{name}: {key} = {}, BicycleParameters {t}",
                ours[p]
            );
            if d / t.abs() > worst {
                (worst, at) = (d / t.abs(), key);
            }
        }
        report.push(format!("{name} {worst:.1e} ({at})"));
    }
    eprintln!(
        "nominal values, max relative difference: {}",
        report.join(", ")
    );
}

#[test]
fn standard_deviations_equal_bicycleparameters_on_the_w_gamma_f_path() {
    let r = reference();
    let mut report = Vec::new();
    for name in names(&r, "computes") {
        if H_D_PATH.contains(&name.as_str()) {
            continue;
        }
        let m = read(&name);
        let entry = &r["bicycles"][&name];
        let sigma = m.standard_deviations().unwrap();
        let mut worst = 0.0f64;
        for (p, key) in PARAMETER_KEYS.iter().enumerate() {
            let t = f(&entry["benchmark"][key]["std"]);
            let d = (sigma[p] - t).abs();
            assert!(
                d <= 1e-8 * t,
                "{name}: std {key} = {}, theirs {t}",
                sigma[p]
            );
            worst = worst.max(d / t);
        }
        // Each term of the propagation too: (∂p/∂k) σ_k to 1e-8 of σ_p, for every key
        // (a key BicycleParameters' Jacobian lacks has derivative 0 there).
        let mut worst_term = 0.0f64;
        for (p, row) in jacobian_by_key(&m).iter().enumerate() {
            let key = PARAMETER_KEYS[p];
            let theirs = &entry["jacobian"][key];
            for (k, ours) in row {
                let t = theirs[k].as_f64().unwrap_or(0.0);
                let s = m.get(k).unwrap().sigma;
                let d = (ours - t).abs() * s;
                assert!(
                    d <= 1e-8 * sigma[p],
                    "{name}: d{key}/d{k} = {ours}, theirs {t}"
                );
                worst_term = worst_term.max(d / sigma[p]);
            }
        }
        report.push(format!("{name} {worst:.1e} (terms {worst_term:.1e})"));
    }
    eprintln!(
        "standard deviations, max relative difference: {}",
        report.join(", ")
    );
}

/// Our dλ/du for every key of a bicycle on the `h`/`d` path.
fn d_lambda(m: &BenchMeasurements) -> Vec<(String, f64)> {
    jacobian_by_key(m)[2].clone()
}

#[test]
fn h_d_path_jacobian_is_bicycleparameters_chained_through_the_exact_lambda() {
    let r = reference();
    let mut report = Vec::new();
    for name in H_D_PATH {
        let m = read(name);
        let entry = &r["bicycles"][name];
        let sigma = m.standard_deviations().unwrap();
        let nominal = m.nominal().unwrap();
        let dlam = d_lambda(&m);
        let mut worst = 0.0f64;
        for (p, row) in jacobian_by_key(&m).iter().enumerate() {
            let key = PARAMETER_KEYS[p];
            let theirs = &entry["jacobian"][key];
            let by_lam = theirs[LAM].as_f64().unwrap_or(0.0);
            for ((k, ours), (k2, dl)) in row.iter().zip(&dlam) {
                assert_eq!(k, k2);
                // Exact numbers (the counts nF, nR, plain floats) are no variables of
                // BicycleParameters'.
                if entry["jacobian_sigmas"].get(k).is_none() {
                    assert_eq!(m.get(k).unwrap().sigma, 0.0, "{name} {k}");
                    continue;
                }
                let t = theirs[k].as_f64().unwrap_or(0.0) + by_lam * dl;
                let s = m.get(k).unwrap().sigma;
                // The term (∂p/∂k) σ_k to 1e-8 of σ_p;
                let d = (ours - t).abs();
                // keys with σ = 0 (Gyro's `d3`, `h4`, …) to 1e-8 relative, or 1e-12 of
                // |p| / |x_k| where the derivative vanishes (round-off both sides).
                let bound = if s > 0.0 {
                    1e-8 * sigma[p] / s
                } else {
                    let x = m.get(k).unwrap().value.abs().max(0.01);
                    1e-8 * t.abs() + 1e-12 * nominal[p].abs() / x
                };
                assert!(
                    d <= bound,
                    "{name}: d{key}/d{k} = {ours}, BicycleParameters chained {t}"
                );
                if s > 0.0 {
                    worst = worst.max(d * s / sigma[p]);
                }
            }
        }
        // The standard deviations differ from BicycleParameters' by what the exact λ adds.
        let (mut most, mut at) = (0.0f64, "");
        for (p, key) in PARAMETER_KEYS.iter().enumerate() {
            let t = f(&entry["benchmark"][key]["std"]);
            if t > 0.0 && (sigma[p] - t).abs() / t > most {
                (most, at) = ((sigma[p] - t).abs() / t, key);
            }
        }
        report.push(format!(
            "{name} {worst:.1e} (σ differs by up to {most:.1e}, {at})"
        ));
    }
    eprintln!(
        "h/d path, Jacobian terms against BicycleParameters' chained through our dlam/du, max difference relative to sigma_p: {}",
        report.join(", ")
    );
    // What the exact λ changes (docs/measured-parameters.md, Uncertainty): the trail's σ.
    for (name, c, w) in [
        ("Rigid", 1.00e-4, 1.65e-4),
        ("Balanceassistv1", 9.5e-3, f64::NAN),
    ] {
        let s = read(name).standard_deviations().unwrap();
        assert!((s[1] - c).abs() <= 0.006 * c, "{name}: σc = {:e}", s[1]);
        assert!(
            w.is_nan() || (s[0] - w).abs() <= 0.006 * w,
            "{name}: σw = {}",
            s[0]
        );
    }
}

/// The difference quotient of the 26 parameters with respect to measurement `k` at step
/// `h`: central, or for a value of zero (a diameter or height that may not be negative) the
/// one-sided formula of the same order, `(−3 p(0) + 4 p(h) − p(2h)) / 2h`.
fn central_difference(m: &BenchMeasurements, k: usize, h: f64) -> [f64; 26] {
    let at = |dx: f64| {
        let mut x = m.values();
        x[k] += dx;
        m.benchmark(&x).unwrap()
    };
    if m.measurements[k].value == 0.0 {
        let (p0, p1, p2) = (at(0.0), at(h), at(2.0 * h));
        std::array::from_fn(|p| (-3.0 * p0[p] + 4.0 * p1[p] - p2[p]) / (2.0 * h))
    } else {
        let (up, down) = (at(h), at(-h));
        std::array::from_fn(|p| (up[p] - down[p]) / (2.0 * h))
    }
}

/// The step of a central difference in measurement `k`: 1e-5 of its size (or of ten σ, at
/// least 1e-3, when the value is zero), and 1e-4° for an angle. The truncation error is
/// `h² |p'''| / 6`, about 1e-10 relative for functions that vary on the scale of the
/// measurement. The angles need a smaller step: Rigid's frame has pendulum lines only 1.2°
/// (0.021 rad) from parallel (`alphaB1`, `alphaB5`), and their intersection, `∝ 1/sin Δβ`,
/// varies on that scale; 1e-5 of 233° would leave `(4e-5 rad / 0.021 rad)² ≈ 4e-6`, 1e-4°
/// leaves `(1.7e-6 / 0.021)² ≈ 7e-9`. The round-off is `ε |p| κ / h`, with `κ` the
/// amplification of the formulas (the `1/sin Δβ` of the intersections, the cancellation in
/// `I = I_pivot − m l²`), below 1e3. The tolerance `1e-7 |∂p/∂x| + 1e-12 |p| / h` covers
/// both.
fn step(m: &BenchMeasurements, k: usize) -> f64 {
    let x = &m.measurements[k];
    if x.key == "gamma" || x.key.starts_with("alpha") {
        1e-4
    } else {
        1e-5 * x.value.abs().max(10.0 * x.sigma).max(1e-3)
    }
}

#[test]
fn lambda_derivatives_against_central_differences() {
    let mut report = Vec::new();
    for name in H_D_PATH {
        let m = read(name);
        let nominal = m.nominal().unwrap();
        let mut worst = 0.0f64;
        for (k, (key, ours)) in d_lambda(&m).iter().enumerate() {
            let h = step(&m, k);
            let fd = central_difference(&m, k, h)[2];
            let d = (ours - fd).abs();
            let bound = 1e-7 * ours.abs() + 1e-12 * nominal[2] / h;
            assert!(
                d <= bound,
                "{name}: dlam/d{key} = {ours}, central difference {fd}"
            );
            worst = worst.max(d / bound);
        }
        report.push(format!("{name} {worst:.1e}"));
    }
    eprintln!(
        "dlam/du against central differences, worst difference / tolerance: {}",
        report.join(", ")
    );
}

#[test]
fn jacobian_against_central_differences() {
    for name in ["Browser", "Rigid"] {
        let m = read(name);
        let nominal = m.nominal().unwrap();
        let rows = m.jacobian().unwrap();
        let mut worst = 0.0f64;
        for k in 0..m.measurements.len() {
            let h = step(&m, k);
            let fd = central_difference(&m, k, h);
            for p in 0..26 {
                let d = (rows[k][p] - fd[p]).abs();
                let bound = 1e-7 * rows[k][p].abs() + 1e-12 * nominal[p].abs() / h;
                assert!(
                    d <= bound,
                    "{name}: d{}/d{} = {}, central difference {}",
                    PARAMETER_KEYS[p],
                    m.measurements[k].key,
                    rows[k][p],
                    fd[p]
                );
                worst = worst.max(d / bound);
            }
        }
        eprintln!(
            "{name}: Jacobian against central differences, worst difference / tolerance {worst:.1e}"
        );
    }
}

#[test]
fn silver_names_the_missing_rolling_distance() {
    let r = reference();
    assert_eq!(names(&r, "fails"), ["Silver"]);
    assert_eq!(r["fails"]["Silver"], "KeyError: 'dF'");
    let e = read("Silver").nominal().unwrap_err().to_string();
    assert!(e.contains("`dF`") && e.contains("missing"), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
}

/// Browser's file with `from` replaced by `to`.
fn edited(name: &str, from: &str, to: &str) -> String {
    let t = text(name);
    assert!(t.contains(from), "{from}");
    t.replacen(from, to, 1)
}

fn message(text: &str) -> String {
    let e = match BenchMeasurements::parse(text) {
        Ok(m) => m.nominal().expect_err("an error").to_string(),
        Err(e) => e.to_string(),
    };
    assert_eq!(e.lines().count(), 1, "{e}");
    e
}

#[test]
fn bad_measurements_are_named() {
    // A missing period.
    let tc = "TcB1 = 1.71730688911+/-4.98313880734e-06\n";
    let e = message(&edited("Browser", tc, ""));
    assert!(e.contains("`TcB1`") && e.contains("missing"), "{e}");
    // Not a number.
    let e = message(&edited("Browser", "dF = 28.06+/-0.01", "dF = nan+/-0.01"));
    assert!(
        e.contains("`dF`") && e.contains("finite") && e.contains("line"),
        "{e}"
    );
    // And NaN passed to benchmark().
    let m = read("Browser");
    let mut x = m.values();
    x[m.position("mH").unwrap()] = f64::NAN;
    let e = m.benchmark(&x).unwrap_err().to_string();
    assert!(e.contains("`mH`") && e.contains("finite"), "{e}");
    // A negative period.
    let e = message(&edited(
        "Browser",
        "TtB2 = 2.37671750273",
        "TtB2 = -2.37671750273",
    ));
    assert!(
        e.contains("`TtB2`") && e.contains("positive") && e.contains("-2.37671750273 s"),
        "{e}"
    );
    // Parallel pendulum lines: alphaB2 turned to alphaB1 + 180°.
    let e = message(&edited(
        "Browser",
        "alphaB2 = 138.7+/-0.2",
        "alphaB2 = 183.4+/-0.2",
    ));
    assert!(
        e.contains("`alphaB1, alphaB2`") && e.contains("parallel"),
        "{e}"
    );
    // An incomplete alternative geometry names the key and the set.
    let e = message(&edited("Rigid", "h2 = 0.1016+/-0.00001\n", ""));
    assert!(e.contains("`h2`") && e.contains("h1–h5"), "{e}");
    // A split front assembly without the handlebar's mass.
    let e = message(&edited("Rigid", "mG = 3.35+/-0.01\n", ""));
    assert!(e.contains("`mG`") && e.contains("apart"), "{e}");
    // Two orientations are too few.
    let t = edited("Browser", "alphaH3 = 287.0+/-0.2\n", "");
    let e = message(&t);
    assert!(e.contains("`alphaH3`") && e.contains("three"), "{e}");
}

/// Every line of the split (Rigid) and flywheel (Gyro) files dropped or its value replaced
/// by something absurd: an error of one line or finite parameters, never a panic or NaN.
#[test]
fn no_edit_of_a_file_panics_or_gives_nan() {
    for name in ["Rigid", "Gyro"] {
        let t = text(name);
        let lines: Vec<&str> = t.lines().collect();
        for i in 0..lines.len() {
            let key = lines[i].split('=').next().unwrap();
            let mut variants = vec![String::new()];
            for v in ["0", "-1", "1e300", "1e-300", "400", "0+/-1e300"] {
                variants.push(format!("{key}= {v}"));
            }
            for variant in variants {
                let mut edited = lines.clone();
                edited[i] = &variant;
                let edited = edited.join("\n");
                let result = BenchMeasurements::parse(&edited).and_then(|m| {
                    m.standard_deviations()?;
                    m.nominal()
                });
                match result {
                    Ok(p) => assert!(p.iter().all(|x| x.is_finite()), "{name}: {variant}"),
                    Err(e) => assert_eq!(e.to_string().lines().count(), 1, "{e}"),
                }
            }
        }
    }
}

/// `bike params show --format bp-txt` round trips through BicycleParameters: its own reader,
/// on the file bike wrote for Browser's bench measurements
/// (`tests/data/bicycleparameters/bp-txt/`, read by `read_back.py` in the peer venv), gives
/// back the values and σ bike computes from the measurements, to one unit in the last place
/// (the file prints Rust's shortest round-trip decimals; the `uncertainties` package's parser
/// of `value+/-sigma` rounds some of them one ulp away, IHyy of Browser for one).
#[test]
fn bicycleparameters_reads_bp_txt() {
    let dir = data().join("../bp-txt");
    let read: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("read_back.json")).unwrap())
            .unwrap();
    let b =
        bike_core::bicycles::read(data().join("raw/bicycles/Browser/RawData/BrowserMeasured.txt"))
            .unwrap();
    let sigma = b.uncertainty.as_ref().unwrap().sigma();
    let written = b.parameters.to_bicycleparameters_text(Some(&sigma));
    assert_eq!(
        written,
        std::fs::read_to_string(dir.join("BrowserBenchmark.txt")).unwrap(),
        "the stored file is what bike writes now"
    );
    for (k, key) in PARAMETER_KEYS.iter().enumerate() {
        let r = &read["read"][key];
        let ulp = |a: f64, b: f64| (a - b).abs() <= 2.3e-16 * b.abs();
        assert!(
            ulp(f(&r["nominal"]), b.parameters.get(key).unwrap()),
            "{key}"
        );
        assert!(ulp(f(&r["std"]), sigma[k]), "{key} σ");
    }
}
