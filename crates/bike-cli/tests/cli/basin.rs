//! `bike basin`: the JSON and CSV of a basin and of a tolerance sweep, the plot, and bad
//! requests.

use super::{assert_input_error, bike, scratch, stdout};
use serde_json::Value;

#[test]
fn basin_json_has_the_documented_keys_and_agrees_with_the_csv() {
    let args = [
        "basin",
        "--speed",
        "5",
        "--vary",
        "lean_rate=-2:2:1",
        "--vary",
        "lean=0deg:4deg:2deg",
    ];
    let o = bike(&[&args[..], &["--format", "json"]].concat());
    assert!(o.status.success());
    let j: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(j["speed"], 5.0);
    assert_eq!(j["vary"], serde_json::json!(["lean_rate", "lean"]));
    let points = j["points"].as_array().unwrap();
    assert_eq!(points.len(), 15);
    for p in points {
        for key in ["values", "recovered", "end_reason", "end_time", "detail"] {
            assert!(p.get(key).is_some(), "{key}");
        }
    }
    // Degrees are read as degrees: the last lean value is 4 deg in rad.
    let lean = points[2]["values"][1].as_f64().unwrap();
    assert!((lean - 4f64.to_radians()).abs() < 1e-15);
    // No perturbation recovers at once; +-2 rad/s does not at 5 m/s.
    assert_eq!(points[6]["recovered"], true);
    assert_eq!(points[0]["recovered"], false);
    assert!(!j["boundary"].as_array().unwrap().is_empty());
    let csv = stdout(&bike(&args));
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(
        rows[0],
        "lean_rate,lean,recovered,end_reason,end_time,detail"
    );
    assert_eq!(rows.len(), 16);
    for (row, p) in rows[1..].iter().zip(points) {
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!(cells[2], p["recovered"].to_string());
        assert_eq!(cells[3], p["end_reason"].as_str().unwrap());
        assert_eq!(cells[5], p["detail"].as_str().unwrap_or(""));
    }
}

#[test]
fn tolerance_against_speed_and_the_plots() {
    let dir = scratch("basin-tolerance");
    let plot = dir.join("tolerance.svg");
    let o = bike(&[
        "basin",
        "--speeds",
        "3:5:2",
        "--vary",
        "lean_rate=0:2:2",
        "--format",
        "json",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let j: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(j["vary"], "lean_rate");
    let rows = j["tolerance"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0]["speed"], 3.0);
    assert_eq!(
        rows[0]["value"], 0.0,
        "below the weave speed nothing recovers"
    );
    assert!(rows[1]["value"].as_f64().unwrap() > 1.0);
    assert!(std::fs::read_to_string(&plot).unwrap().contains("<svg"));
    let map = dir.join("basin.png");
    let o = bike(&[
        "basin",
        "--speed",
        "5",
        "--vary",
        "lean=-0.1:0.1:0.1",
        "--vary",
        "steer_rate=-1:1:1",
        "--plot",
        map.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert!(std::fs::metadata(&map).unwrap().len() > 1000);
}

#[test]
fn bad_basin_requests_are_one_line_errors() {
    assert_input_error(
        &bike(&["basin", "--speed", "5", "--vary", "lean_angle=0:1:0.5"]),
        "lean_angle",
    );
    assert_input_error(
        &bike(&[
            "basin",
            "--speed",
            "5",
            "--vary",
            "lean_rate=0deg:1deg:1deg",
        ]),
        "rate",
    );
    assert_input_error(
        &bike(&["basin", "--speed", "nan", "--vary", "lean=0:0.1:0.1"]),
        "speed",
    );
    assert_input_error(
        &bike(&[
            "basin",
            "--speeds",
            "4:5:1",
            "--vary",
            "lean=0:0.1:0.1",
            "--vary",
            "steer=0:0.1:0.1",
        ]),
        "one --vary",
    );
    assert_input_error(
        &bike(&[
            "basin",
            "--speed",
            "5",
            "--vary",
            "lean=0:0.1:0.0001",
            "--vary",
            "steer=0:0.1:0.0001",
        ]),
        "limit",
    );
}
