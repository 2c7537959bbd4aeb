//! `bike sweep`, geometric names and angles in degrees.

use super::*;

#[test]
fn sweep_json_matches_eig_at_each_point() {
    let o = bike(&[
        "sweep",
        "--vary",
        "c=0.04:0.08:0.04",
        "--speeds",
        "0:10:0.05",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["vary"], serde_json::json!(["c"]));
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 2);
    let dir = scratch("sweep");
    for pt in points {
        let c = pt["values"][0].as_f64().unwrap();
        let text = stdout(&bike(&["params", "show"])).replace("c = 0.08", &format!("c = {c:?}"));
        let file = dir.join("b.toml");
        std::fs::write(&file, text).unwrap();
        let e: serde_json::Value = serde_json::from_slice(
            &bike(&[
                "eig",
                "--bicycle",
                file.to_str().unwrap(),
                "--speeds",
                "0:10:0.05",
                "--format",
                "json",
            ])
            .stdout,
        )
        .unwrap();
        assert_eq!(pt["weave_speed"], e["weave_speed"]);
        assert_eq!(pt["capsize_speed"], e["capsize_speed"]);
        assert_eq!(pt["stable_speed_ranges"], e["stable_speed_ranges"]);
    }
    std::fs::remove_dir_all(&dir).unwrap();
    assert_input_error(
        &bike(&["sweep", "--vary", "trial=0:1:0.1"]),
        "unknown parameter `trial`",
    );
    assert_input_error(&bike(&["sweep", "--vary", "c=0:1:0"]), "invalid sweep grid");
}

#[test]
fn sweep_takes_geometric_names_with_a_designed_bicycle() {
    let o = bike(&[
        "sweep",
        "--bicycle",
        "road-bike",
        "--vary",
        "trail=0.03:0.09:0.03",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["vary"][0], "trail");
    let weave: Vec<f64> = v["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["weave_speed"].as_f64().unwrap())
        .collect();
    // Moore (2006): the weave speed rises with trail.
    assert!(weave.windows(2).all(|w| w[1] > w[0]), "{weave:?}");
    assert_input_error(
        &bike(&["sweep", "--vary", "trail=0.03:0.09:0.03"]),
        "--bicycle road-bike",
    );
}

/// Angles typed in degrees: `--vary head_angle=68deg:75deg:1deg` is the radian grid, `--lean
/// 5deg` the radian lean; design files take `"71deg"`; a sweep whose every point fails exits
/// 2 with one line and a hint about radians.
#[test]
fn angles_may_be_typed_in_degrees() {
    let degrees = bike(&[
        "sweep",
        "--bicycle",
        "road-bike",
        "--vary",
        "head_angle=68deg:75deg:1deg",
    ]);
    assert!(degrees.status.success(), "{}", stderr(&degrees));
    let grid = format!(
        "head_angle={}:{}:{}",
        68f64.to_radians(),
        75f64.to_radians(),
        1f64.to_radians()
    );
    let radians = bike(&["sweep", "--bicycle", "road-bike", "--vary", &grid]);
    assert_eq!(stdout(&degrees), stdout(&radians));
    assert_eq!(stdout(&degrees).lines().count(), 9);
    assert!(!stdout(&degrees).contains("out of range"));
    let o = bike(&[
        "sweep",
        "--bicycle",
        "road-bike",
        "--vary",
        "head_angle=68:75:1",
    ]);
    assert_input_error(&o, "angles are in radians");
    assert!(stdout(&o).is_empty());
    let lean = |text: &str| {
        let o = bike(&[
            "accel",
            "--lean",
            text,
            "--rear-wheel-rate=-15",
            "--format",
            "json",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        stdout(&o)
    };
    assert_eq!(lean("5deg"), lean(&5f64.to_radians().to_string()));
    assert_eq!(lean("-5deg"), lean(&(-5f64).to_radians().to_string()));
    let o = bike(&["sim", "--lean", "5 degrees", "--duration", "0.1"]);
    assert_input_error(&o, "invalid angle `5 degrees`");
    // A design file in degrees, swept by its own geometric names.
    let dir = scratch("degrees");
    let design = dir.join("touring.toml");
    std::fs::write(&design, "wheelbase = 1.06\nhead_angle = \"71deg\"\n").unwrap();
    let path = design.to_str().unwrap();
    let o = bike(&["eig", "--bicycle", path, "--speeds", "0:10:0.1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("# eigenvalues of touring"),
        "{}",
        stdout(&o)
    );
    let o = bike(&[
        "sweep",
        "--bicycle",
        path,
        "--vary",
        "head_angle=70deg:72deg:1deg",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let shown = bike(&["params", "show", "--bicycle", path, "--design"]);
    assert!(stdout(&shown).contains("# 71°"), "{}", stdout(&shown));
    std::fs::remove_dir_all(&dir).unwrap();
}
