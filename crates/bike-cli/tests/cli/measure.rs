//! Bench measurements through the shell: `bike params show` with σ and covariance, the
//! BicycleParameters text round trip, `bike eig` with first-order and Monte Carlo uncertainty
//! and the budget, `bike measure period`, and the one-line errors of bad measurements.

use super::{assert_input_error, bike, scratch, stdout};
use serde_json::Value;
use std::path::PathBuf;

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/bicycleparameters")
}

fn measured(name: &str) -> String {
    data()
        .join(format!(
            "measured/raw/bicycles/{name}/RawData/{name}Measured.txt"
        ))
        .display()
        .to_string()
}

fn json(args: &[&str]) -> Value {
    let o = bike(args);
    assert!(o.status.success(), "{}", super::stderr(&o));
    serde_json::from_str(&stdout(&o)).expect("JSON")
}

fn reference() -> Value {
    let text = std::fs::read_to_string(data().join("measured/reference.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// The σ and covariance of `params show` are BicycleParameters' (1e-8 relative, the
/// reference tolerance of the bench computation), the covariance symmetric with σ² on its
/// diagonal.
#[test]
fn params_show_gives_sigma_and_covariance() {
    let b = measured("Browser");
    let v = json(&[
        "params",
        "show",
        "--bicycle",
        &b,
        "--format",
        "json",
        "--covariance",
    ]);
    let r = reference();
    let want = &r["bicycles"]["Browser"]["benchmark"];
    let keys: Vec<&str> = v["covariance"]["keys"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| k.as_str().unwrap())
        .collect();
    assert_eq!(keys.len(), 26);
    let m = v["covariance"]["matrix"].as_array().unwrap();
    for (i, k) in keys.iter().enumerate() {
        let s = v["sigma"][k].as_f64().unwrap();
        let s_ref = want[k]["std"].as_f64().unwrap();
        assert!(
            (s - s_ref).abs() <= 1e-8 * s_ref.max(1e-300),
            "{k}: {s} vs {s_ref}"
        );
        let value = v[k].as_f64().unwrap();
        let value_ref = want[k]["nominal"].as_f64().unwrap();
        assert!(
            (value - value_ref).abs() <= 1e-10 * value_ref.abs().max(1e-2),
            "{k}"
        );
        for j in 0..26 {
            let (a, b) = (m[i][j].as_f64().unwrap(), m[j][i].as_f64().unwrap());
            assert_eq!(a, b, "symmetric");
        }
        let d = m[i][i].as_f64().unwrap();
        assert!(
            (d.sqrt() - s).abs() <= 1e-15 * s.max(1e-300),
            "{k}: diagonal"
        );
    }
    assert!(v["uncertainty"].as_str().unwrap().contains("bench"));
}

/// `--format bp-txt` writes BicycleParameters' own format; read back, it gives the same
/// parameters and, now stated, the same σ.
#[test]
fn bp_text_round_trips() {
    let dir = scratch("bp-txt");
    let b = measured("Fisher");
    let o = bike(&["params", "show", "--bicycle", &b, "--format", "bp-txt"]);
    assert!(o.status.success());
    let text = stdout(&o);
    assert_eq!(text.lines().count(), 26);
    assert!(text.lines().all(|l| l.contains(" = ") && l.contains("+/-")));
    let file = dir.join("FisherBenchmark.txt");
    std::fs::write(&file, &text).unwrap();
    let first = json(&["params", "show", "--bicycle", &b, "--format", "json"]);
    let back = json(&[
        "params",
        "show",
        "--bicycle",
        file.to_str().unwrap(),
        "--format",
        "json",
    ]);
    for k in bike_core::PARAMETER_KEYS {
        assert_eq!(first[k], back[k], "{k}");
        assert_eq!(first["sigma"][k], back["sigma"][k], "{k}");
    }
    assert!(
        back["uncertainty"]
            .as_str()
            .unwrap()
            .contains("independent")
    );
}

/// `bike eig` of a measured bicycle: first-order σ of the critical speeds and of every
/// eigenvalue in JSON; the table's `value ± σ`; Monte Carlo's σ within 10 % of first order
/// at 2,000 samples (the σ of a σ estimate is 1.6 % there; the response is near-linear,
/// tests/reference/uncertainty.rs) and its 95 % interval around the speed; the budget sums to
/// one.
#[test]
fn eig_carries_the_uncertainty() {
    let b = measured("Browser");
    let v = json(&["eig", "--bicycle", &b, "--format", "json", "--budget"]);
    let ws = v["weave_speed_sigma"].as_f64().unwrap();
    let cs = v["capsize_speed_sigma"].as_f64().unwrap();
    assert!(ws > 0.0 && cs > 0.0);
    assert_eq!(v["method"], "first-order");
    let speeds = v["speeds"].as_array().unwrap().len();
    let sig = v["eigenvalue_sigmas"].as_array().unwrap();
    assert_eq!(sig.len(), speeds);
    assert_eq!(sig[500].as_array().unwrap().len(), 4);
    for what in ["weave_speed", "capsize_speed"] {
        let shares = v["budget"][what].as_array().unwrap();
        let sum: f64 = shares.iter().map(|s| s["share"].as_f64().unwrap()).sum();
        assert!((sum - 1.0).abs() < 1e-12, "{what}: {sum}");
        assert!(shares[0]["measurement"].is_string());
    }
    let table = stdout(&bike(&["eig", "--bicycle", &b]));
    // σ to two significant digits, the speed to the same decimal (σ of some 0.045 m/s:
    // three), both from the JSON above.
    assert!((0.01..0.1).contains(&ws), "{ws}");
    let line = format!(
        "weave speed:        {:.3} ± {ws:.3} m/s",
        v["weave_speed"].as_f64().unwrap()
    );
    assert!(table.contains(&line), "{line:?} in {table}");
    let mc = json(&[
        "eig",
        "--bicycle",
        &b,
        "--format",
        "json",
        "--uncertainty",
        "monte-carlo",
        "--samples",
        "2000",
    ]);
    assert_eq!(mc["method"], "monte-carlo");
    assert_eq!(mc["samples"], 2000);
    let mws = mc["weave_speed_sigma"].as_f64().unwrap();
    assert!((mws - ws).abs() < 0.1 * ws, "{mws} vs {ws}");
    let [a, z] = [0, 1].map(|i| mc["weave_speed_interval"][i].as_f64().unwrap());
    let w = v["weave_speed"].as_f64().unwrap();
    assert!(
        a < w && w < z && (z - a) > 3.0 * ws && (z - a) < 5.0 * ws,
        "[{a}, {z}]"
    );
    // The plot draws the bands and names the σ (the data it draws: the legend's numbers and
    // one filled polygon per band run).
    let dir = scratch("eig-bands");
    let svg = dir.join("bands.svg");
    let o = bike(&[
        "eig",
        "--bicycle",
        &b,
        "--speeds",
        "3:6:0.01",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let svg = std::fs::read_to_string(&svg).unwrap();
    // (The legend wraps its lines: the fragments are whole words of one line each.)
    assert!(svg.contains("weave speed 4.1954 ± 0.0453"), "legend");
    assert!(svg.contains("± σ (first order)"), "legend");
    assert!(
        svg.matches("<polygon").count() >= 3,
        "a band per real column"
    );
    // Without uncertainty the keys are absent.
    let none = json(&[
        "eig",
        "--bicycle",
        &b,
        "--format",
        "json",
        "--uncertainty",
        "none",
    ]);
    assert!(none.get("weave_speed_sigma").is_none());
}

/// The same seed gives the same samples: two runs are identical.
#[test]
fn monte_carlo_is_reproducible() {
    let b = measured("Pista");
    let args = [
        "eig",
        "--bicycle",
        &b,
        "--format",
        "json",
        "--uncertainty",
        "monte-carlo",
        "--samples",
        "600",
        "--seed",
        "3",
        "--speeds",
        "3:7:0.5",
    ];
    assert_eq!(stdout(&bike(&args)), stdout(&bike(&args)));
}

/// A record too short, a bicycle without uncertainty asked for its budget, and broken
/// measurement files: one line naming what is wrong, exit 2.
#[test]
fn bad_measurements_are_one_line() {
    let dir = scratch("bad-measurements");
    let silver = measured("Silver");
    assert_input_error(&bike(&["eig", "--bicycle", &silver]), "`dF`");
    assert_input_error(&bike(&["eig", "--budget"]), "carries no uncertainty");
    let text = std::fs::read_to_string(measured("Browser")).unwrap();
    for (what, from, to, fragment) in [
        ("nan", "mF = 2.02+/-0.02", "mF = nan+/-0.02", "`mF`"),
        (
            "period",
            "TcB1 = 1.71730688911",
            "TcB1 = -1.71730688911",
            "`TcB1`",
        ),
        ("parallel", "alphaB2 = 138.7", "alphaB2 = 3.4", "alphaB"),
        ("missing", "gamma = 67.1+/-0.2\n", "", "`gamma`"),
    ] {
        assert!(text.contains(from), "{what}");
        let file = dir.join(format!("{what}Measured.txt"));
        std::fs::write(&file, text.replace(from, to)).unwrap();
        assert_input_error(
            &bike(&["params", "show", "--bicycle", file.to_str().unwrap()]),
            fragment,
        );
    }
    let short = dir.join("short.csv");
    std::fs::write(&short, "t,rate\n0,1\n0.1,2\n0.2,1\n").unwrap();
    assert_input_error(
        &bike(&["measure", "period", short.to_str().unwrap()]),
        "at least",
    );
}

/// `bike measure period` on BicycleParameters' sample record: the period and σ of its own
/// fit carried to the optimum (reference.json's `tight_optimum`, 1e-12 and 1e-9 relative: the
/// same optimum found twice), and a plot.
#[test]
fn measure_period_of_a_sample_record() {
    let dir = scratch("period");
    let record = data().join("period/BrowserForkCompoundFirst1.csv");
    let plot = dir.join("fit.svg");
    let v = json(&[
        "measure",
        "period",
        record.to_str().unwrap(),
        "--format",
        "json",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    let r: Value = serde_json::from_str(
        &std::fs::read_to_string(data().join("period/reference.json")).unwrap(),
    )
    .unwrap();
    let (t, s) = (
        r["tight_optimum"]["period"].as_f64().unwrap(),
        r["tight_optimum"]["period_sigma"].as_f64().unwrap(),
    );
    let period = v["period"].as_f64().unwrap();
    assert!((period - t).abs() < 1e-12 * t, "{period} vs {t}");
    assert!((v["period_sigma"].as_f64().unwrap() - s).abs() < 1e-9 * s);
    assert_eq!(v["samples"], 29694);
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.contains("<svg") && svg.contains("1.590314"));
}
