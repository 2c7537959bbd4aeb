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

/// `bike optimize path`: a path from a CSV file (a header line, a 12 m arc), followed with
/// the tracking objective; the JSON keeps the lane change's keys, starts on the path along
/// its heading, and ends near the path's end (within 0.5 m: the bicycle cannot turn in at
/// once from upright); the figure draws the tracked path. With the time objective it ends
/// there exactly, sooner than at the cruising speed.
#[test]
fn path_following_reads_a_csv_path() {
    let dir = scratch("optimize-path");
    let csv = dir.join("arc.csv");
    let mut text = String::from("x,y\n");
    for k in 0..60 {
        let a = k as f64 * 0.03;
        text += &format!("{},{}\n", 12.0 * a.sin(), 12.0 * (1.0 - a.cos()));
    }
    std::fs::write(&csv, text).unwrap();
    let svg = dir.join("path.svg");
    // The path's optimization on 80 nodes with `extra` flags, as JSON.
    let optimize = |extra: &[&str]| -> serde_json::Value {
        let mut args = vec![
            "optimize",
            "path",
            "--path",
            csv.to_str().unwrap(),
            "--nodes",
            "80",
            "--format",
            "json",
        ];
        args.extend_from_slice(extra);
        let o = bike(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let v = optimize(&["--plot", svg.to_str().unwrap()]);
    assert_eq!(v["converged"], true);
    assert!(v["stationarity"].as_f64().unwrap() < 1e-8);
    let nodes = v["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), 80);
    assert!(nodes[0]["drive_torque"].is_null());
    let last = &nodes[79];
    let end = (12.0 * 1.77f64.sin(), 12.0 * (1.0 - 1.77f64.cos()));
    let miss = (last["x"].as_f64().unwrap() - end.0).hypot(last["y"].as_f64().unwrap() - end.1);
    assert!(miss < 0.5, "{miss} m from the path's end");
    let svg = std::fs::read_to_string(&svg).unwrap();
    assert!(svg.contains("tracked path"));
    // The least time along it: the end point is reached exactly (a boundary condition),
    // sooner than the 12 × 1.77 m take at 5 m/s, under the drive torque.
    let v = optimize(&["--objective", "time"]);
    assert_eq!(v["converged"], true);
    assert!(v["time"].as_f64().unwrap() < 12.0 * 1.77 / 5.0);
    let last = &v["nodes"].as_array().unwrap()[79];
    let miss = (last["x"].as_f64().unwrap() - end.0).hypot(last["y"].as_f64().unwrap() - end.1);
    assert!(miss < 1e-8, "{miss} m from the path's end");
    assert!(last["drive_torque"].is_f64());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The time objective adds the drive torque to every node object and frees the duration;
/// a path that doubles back, a missing path file, an empty or negative bound and an infeasible
/// combination of weights are bad input (exit 2, one line naming the cause).
#[test]
fn manoeuvre_options_and_bad_paths() {
    let o = bike(&[
        "optimize",
        "lane-change",
        "--objective",
        "time",
        "--nodes",
        "40",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let nodes = v["nodes"].as_array().unwrap();
    assert!(
        nodes
            .iter()
            .all(|n| n["drive_torque"].as_f64().unwrap() <= 10.0)
    );
    assert!(v["time"].as_f64().unwrap() < 3.6);
    assert!((nodes[39]["x"].as_f64().unwrap() - 18.0).abs() < 1e-9);
    let dir = scratch("optimize-bad-path");
    let back = dir.join("back.csv");
    std::fs::write(&back, "0,0\n5,0\n2,0.5\n").unwrap();
    assert_input_error(
        &bike(&["optimize", "path", "--path", back.to_str().unwrap()]),
        "not a function of arc length",
    );
    let same = dir.join("same.csv");
    std::fs::write(&same, "0,0\n1,0\n1,0\n").unwrap();
    assert_input_error(
        &bike(&["optimize", "path", "--path", same.to_str().unwrap()]),
        "coincide",
    );
    assert_input_error(
        &bike(&["optimize", "path", "--path", "/nonexistent/path.csv"]),
        "--path /nonexistent/path.csv",
    );
    assert_input_error(
        &bike(&["optimize", "lane-change", "--max-steer-torque", "0"]),
        "infeasible bound",
    );
    // A bound on |lean| is a magnitude: a negative one is refused, as in Python.
    assert_input_error(
        &bike(&["optimize", "lane-change", "--max-lean=-5deg"]),
        "largest |lean| must be positive",
    );
    assert_input_error(
        &bike(&[
            "optimize",
            "path",
            "--path",
            same.to_str().unwrap(),
            "--objective",
            "effort",
        ]),
        "coincide",
    );
    let line = dir.join("line.csv");
    std::fs::write(&line, "0,0\n20,0\n").unwrap();
    assert_input_error(
        &bike(&[
            "optimize",
            "path",
            "--path",
            line.to_str().unwrap(),
            "--tracking-weight",
            "0",
        ]),
        "positive tracking weight",
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
