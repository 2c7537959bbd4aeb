//! `bike orbits`: the Hopf point and the branch of periodic weave motions as JSON, the
//! table, the plot, and bad requests.

use super::{assert_input_error, bike, scratch, stdout};
use serde_json::Value;

#[test]
fn orbits_json_has_the_documented_keys() {
    let dir = scratch("orbits");
    let plot = dir.join("orbits.svg");
    let o = bike(&[
        "orbits",
        "--max-orbits",
        "3",
        "--step",
        "0.05",
        "--format",
        "json",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let j: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let h = &j["hopf"];
    for key in [
        "speed",
        "frequency",
        "period",
        "first_lyapunov_coefficient",
        "criticality",
    ] {
        assert!(h.get(key).is_some(), "{key}");
    }
    assert!((h["speed"].as_f64().unwrap() - 4.29238253634111).abs() < 1e-9);
    assert_eq!(h["criticality"], "supercritical");
    let orbits = j["orbits"].as_array().unwrap();
    assert_eq!(orbits.len(), 3);
    for o in orbits {
        for key in [
            "period",
            "energy",
            "mean_speed",
            "lean_amplitude",
            "steer_amplitude",
            "unfolding",
            "floquet_multipliers",
            "stable",
            "state",
        ] {
            assert!(o.get(key).is_some(), "{key}");
        }
        for key in [
            "lean",
            "steer",
            "lean_rate",
            "steer_rate",
            "rear_wheel_rate",
            "speed",
        ] {
            assert!(o["state"].get(key).is_some(), "state.{key}");
        }
        assert_eq!(o["floquet_multipliers"].as_array().unwrap().len(), 5);
        assert!(o["unfolding"].as_f64().unwrap().abs() < 1e-10);
    }
    // The amplitude grows along the branch, the mean speed falls (supercritical: below v_w).
    assert!(orbits[2]["lean_amplitude"].as_f64() > orbits[0]["lean_amplitude"].as_f64());
    assert!(orbits[2]["mean_speed"].as_f64() < orbits[0]["mean_speed"].as_f64());
    // The plot: the diagram with straight running's stable range, and each orbit beside it
    // under its mean speed and period.
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.contains("<svg") && svg.contains("stable straight running"));
    for (i, o) in orbits.iter().enumerate() {
        let key = format!(
            "#{i}: {:.3} m/s, {:.3} s",
            o["mean_speed"].as_f64().unwrap(),
            o["period"].as_f64().unwrap()
        );
        assert!(svg.contains(&key), "{key}");
    }
    let table = stdout(&bike(&["orbits", "--max-orbits", "2"]));
    assert!(
        table.contains("supercritical") && table.lines().count() == 5,
        "{table}"
    );
    assert_eq!(table.lines().last(), Some("the branch ends: max orbits"));
    // Past the fold in energy near 3.48 m/s the levels hold no orbit: the branch says so,
    // with the remedy, in the table and in JSON.
    let short = ["orbits", "--max-orbits", "100"];
    let table = stdout(&bike(&short));
    assert!(table.contains("no convergence") && table.contains("--continuation arclength"));
    let j: Value = serde_json::from_str(&stdout(&bike(
        &[&short[..], &["--format", "json"]].concat(),
    )))
    .unwrap();
    assert_eq!(j["end"], "no-convergence");
    assert!(j["orbits"].as_array().unwrap().len() < 100);
}

/// `--continuation arclength` lists the notable points (none on energy levels); its first
/// orbits are those of continuation in energy (the same start), and the first point is the
/// loss of stability near 4 m/s, where the largest multiplier leaves the unit circle,
/// located between the two orbits.
#[test]
fn arclength_branches_list_their_points_and_end() {
    let run = |continuation: &str| -> Value {
        let o = bike(&[
            "orbits",
            "--continuation",
            continuation,
            "--max-orbits",
            "14",
            "--format",
            "json",
        ]);
        assert!(o.status.success());
        serde_json::from_str(&stdout(&o)).unwrap()
    };
    let (arc, energy) = (run("arclength"), run("energy"));
    assert_eq!(energy["points"], serde_json::json!([]));
    assert_eq!(energy["end"], "max-orbits");
    assert_eq!(arc["end"], "max-orbits");
    let orbits = arc["orbits"].as_array().unwrap();
    assert_eq!(orbits.len(), 14);
    for k in 0..2 {
        assert_eq!(orbits[k]["period"], energy["orbits"][k]["period"]);
    }
    let points = arc["points"].as_array().unwrap();
    let first = &points[0];
    assert_eq!(first["kind"], "cyclic-fold");
    assert_eq!(first["stable_after"], false);
    let index = first["index"].as_u64().unwrap() as usize;
    assert_eq!(orbits[index - 1]["stable"], true);
    assert_eq!(orbits[index]["stable"], false);
    // Located on the branch between the two orbits: the crossing multiplier is 1 there.
    assert_eq!(first["located"], true);
    let m = first["multiplier"].as_array().unwrap();
    let (re, im) = (m[0].as_f64().unwrap(), m[1].as_f64().unwrap());
    assert!((re - 1.0).hypot(im) < 1e-3, "{m:?}");
    let speed = first["mean_speed"].as_f64().unwrap();
    assert!((3.9..4.05).contains(&speed), "{speed}");
    let period = first["period"].as_f64().unwrap();
    let (before, after) = (
        orbits[index - 1]["period"].as_f64().unwrap(),
        orbits[index]["period"].as_f64().unwrap(),
    );
    assert!(
        before < period && period < after,
        "{before} {period} {after}"
    );
    let table = stdout(&bike(&[
        "orbits",
        "--continuation",
        "arclength",
        "--max-orbits",
        "3",
    ]));
    assert!(table.ends_with("the branch ends: max orbits\n"), "{table}");
}

#[test]
fn bad_orbit_requests_are_one_line_errors() {
    assert_input_error(&bike(&["orbits", "--max-orbits", "0"]), "orbits");
    assert_input_error(&bike(&["orbits", "--step=-1"]), "step");
    assert_input_error(&bike(&["orbits", "--intervals", "2"]), "intervals");
    assert_input_error(&bike(&["orbits", "--direction", "up"]), "--from");
    assert_input_error(
        &bike(&["orbits", "--from", "/nonexistent/run.csv"]),
        "--from",
    );
    let mcap = scratch("orbits-refused").join("o.mcap");
    let o = bike(&[
        "orbits",
        "--mcap-orbits",
        "0",
        "--output",
        mcap.to_str().unwrap(),
    ]);
    assert_input_error(&o, "--mcap-orbits");
    assert!(!mcap.exists());
    assert_input_error(&bike(&["orbits", "--bicycle", "two-mass-skate"]), "");
}
