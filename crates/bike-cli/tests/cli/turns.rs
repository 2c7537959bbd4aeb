//! `bike turns`.

use super::*;

#[test]
fn turns_families_json_has_the_documented_keys() {
    let o = bike(&["turns", "families", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let fams = v["families"].as_array().unwrap();
    let labels: Vec<&str> = fams.iter().map(|f| f["label"].as_str().unwrap()).collect();
    assert_eq!(labels, ["B-A", "C-E", "F-K"]);
    for f in fams {
        assert!(f["handlebar"].is_string());
        let ends = f["ends"].as_array().unwrap();
        assert_eq!(ends.len(), 2);
        for e in ends {
            assert!(e["label"].is_string() && e["reason"].is_string(), "{e}");
        }
        let pts = &f["points"];
        let n = pts["lean"].as_array().unwrap().len();
        assert!(n >= 500);
        for key in [
            "lean",
            "steer",
            "speed",
            "rear_wheel_rate",
            "radius_rear_wheel_centre",
            "stable",
            "eigenvalues",
        ] {
            assert_eq!(pts[key].as_array().unwrap().len(), n, "{key}");
        }
        assert_eq!(pts["eigenvalues"][0].as_array().unwrap().len(), 4);
        assert_eq!(pts["eigenvalues"][0][0].as_array().unwrap().len(), 2);
    }
    assert_eq!(fams[0]["ends"][0]["reason"], "capsize-bifurcation");
    assert_eq!(fams[0]["ends"][1]["label"], "A");
}

#[test]
fn turns_solve_reproduces_table_2_from_the_radius() {
    // Basu-Mandal et al. (2007) Table 2 no. 2, in our coordinates (lean and steer positive
    // right, rolling forward a negative rate, radius positive right).
    let data: serde_json::Value =
        serde_json::from_str(include_str!("../../../../tests/data/basu-mandal-2007.json")).unwrap();
    let row = &data["table2"]["rows"][1];
    assert_eq!(row["no"], 2);
    let field = |k: &str| row[k].as_f64().unwrap();
    let lean = std::f64::consts::FRAC_PI_2 - field("roll_psi");
    let (steer, rate, radius) = (
        -field("steer_psi_f"),
        -field("rear_wheel_rate_beta_r_dot"),
        -field("R"),
    );
    let radius_arg = radius.to_string();
    // Guesses rounded to 0.1 rad.
    let (lean_guess, steer_guess) = (
        ((lean * 10.0).round() / 10.0).to_string(),
        ((steer * 10.0).round() / 10.0).to_string(),
    );
    let o = bike(&[
        "turns",
        "solve",
        "--radius",
        &radius_arg,
        "--lean-guess",
        &lean_guess,
        "--steer-guess",
        &steer_guess,
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let num = |k: &str| v[k].as_f64().unwrap();
    assert!((num("lean") - lean).abs() < 1e-9);
    assert!((num("steer") - steer).abs() < 1e-9);
    assert!((num("rear_wheel_rate") - rate).abs() < 1e-9);
    for key in [
        "pitch",
        "front_wheel_rate",
        "yaw_rate",
        "speed",
        "radius_rear_wheel_centre",
    ] {
        assert!(v[key].is_f64(), "{key}");
    }
    assert_eq!(v["eigenvalues"].as_array().unwrap().len(), 4);
    assert_eq!(v["stable"], false);
    assert!(v["contact_forces"]["rear"].is_array());
    // Without guesses the same turn is looked up on the families.
    let o = bike(&[
        "turns",
        "solve",
        "--radius",
        &radius_arg,
        "--handlebar",
        "forward",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let w: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!((w["lean"].as_f64().unwrap() - num("lean")).abs() < 1e-9);
}

#[test]
fn turns_bad_input_exits_2_and_writes_no_file() {
    assert_input_error(&bike(&["turns", "solve", "--radius", "0"]), "radius");
    assert_input_error(&bike(&["turns", "solve", "--radius", "nan"]), "radius");
    assert_input_error(&bike(&["turns", "torque-map", "--speeds", "-1,2"]), "speed");
    let dir = scratch("turns-bad");
    let plot = dir.join("turns.txt");
    assert_input_error(
        &bike(&["turns", "families", "--plot", plot.to_str().unwrap()]),
        ".svg or .png",
    );
    assert!(!plot.exists());
}

#[test]
fn turns_families_write_mcap_and_plot() {
    let dir = scratch("turns-out");
    let mcap = dir.join("turns.mcap");
    let svg = dir.join("turns.svg");
    let o = bike(&[
        "turns",
        "families",
        "--output",
        mcap.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&mcap).unwrap();
    // MCAP magic at both ends: the file was finalized.
    assert_eq!(&bytes[..8], b"\x89MCAP0\r\n");
    assert_eq!(&bytes[bytes.len() - 8..], b"\x89MCAP0\r\n");
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(svg_text.contains("<svg") && svg_text.contains("B-A"));
    // No temporary files left behind.
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("tmp"))
        .collect();
    assert!(left.is_empty());
}
