//! `bike optimize lane-change`: the JSON interface, the figure's data, exit codes.

use super::{assert_input_error, bike, scratch, stderr, stdout};

/// The documented keys, one object per node with the documented names, boundary conditions
/// met, and a figure whose steer-torque curve has a point per node.
#[test]
fn lane_change_json_has_the_documented_keys() {
    let dir = scratch("optimize");
    let svg = dir.join("lane-change.svg");
    let o = bike(&[
        "optimize",
        "lane-change",
        "--nodes",
        "60",
        "--format",
        "json",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "converged",
        "iterations",
        "objective",
        "max_constraint_violation",
        "time",
        "nodes",
    ] {
        assert!(!v[key].is_null(), "missing {key}");
    }
    assert_eq!(v["converged"], true);
    assert!(v["max_constraint_violation"].as_f64().unwrap() < 1e-8);
    assert!((v["time"].as_f64().unwrap() - 3.6).abs() < 1e-12);
    let nodes = v["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), 60);
    for key in [
        "t",
        "x",
        "y",
        "yaw",
        "lean",
        "steer",
        "lean_rate",
        "steer_rate",
        "rear_wheel_rate",
        "steer_torque",
    ] {
        assert!(nodes[0][key].is_f64(), "nodes[].{key}");
    }
    let last = &nodes[59];
    assert!((last["y"].as_f64().unwrap() - 1.0).abs() < 1e-9);
    assert!(last["lean"].as_f64().unwrap().abs() < 1e-9);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("Optimal manoeuvre of benchmark, 3.600 s"));
    assert!(text.contains("torque [N m]") && text.contains("x [m]"));
    let green = text
        .split("<polyline ")
        .skip(1)
        .find(|p| p.contains("stroke=\"#2CA02C\""))
        .unwrap();
    let k = green.find("points=\"").unwrap() + 8;
    let points = green[k..k + green[k..].find('"').unwrap()]
        .split_whitespace()
        .count();
    assert_eq!(points, 60);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Too few nodes is bad input (exit 2); a shift no bicycle makes in that length does not
/// converge (exit 1, one line), and the solver's last iterate is printed.
#[test]
fn lane_change_refuses_bad_input_and_reports_failure() {
    assert_input_error(
        &bike(&["optimize", "lane-change", "--nodes", "5"]),
        "at least 10 nodes",
    );
    assert_input_error(
        &bike(&["optimize", "lane-change", "--speed", "-1"]),
        "speed",
    );
    let o = bike(&[
        "optimize",
        "lane-change",
        "--shift",
        "30",
        "--nodes",
        "40",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(stderr(&o).trim_end().lines().count(), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("did not converge"));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["converged"], false);
    assert_eq!(v["nodes"].as_array().unwrap().len(), 40);
}
