//! The `bike` binary: outputs, exit codes and one-line error messages.

use std::path::PathBuf;
use std::process::{Command, Output};

fn bike(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bike"))
        .args(args)
        .output()
        .expect("bike runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A scratch directory unique to one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bike-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn assert_input_error(o: &Output, fragment: &str) {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(o));
    let e = stderr(o);
    assert_eq!(e.trim_end().lines().count(), 1, "one line: {e}");
    assert!(e.contains(fragment), "{e:?} should mention {fragment:?}");
}

#[test]
fn eig_default_reports_weave_and_capsize_speeds() {
    let o = bike(&["eig"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("weave speed:        4.292382536341 m/s"),
        "{out}"
    );
    assert!(
        out.contains("capsize speed:      6.024262015388 m/s"),
        "{out}"
    );
    // 0:10:0.01 gives 1001 rows.
    let rows = out
        .lines()
        .filter(|l| {
            l.split_whitespace()
                .next()
                .is_some_and(|t| t.parse::<f64>().is_ok())
        })
        .count();
    assert_eq!(rows, 1001);
}

#[test]
fn eig_json_has_the_documented_keys() {
    let o = bike(&["eig", "--speeds", "0:10:0.5", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "bicycle",
        "speeds",
        "eigenvalues",
        "modes",
        "weave_speed",
        "capsize_speed",
        "stable_speed_ranges",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let n = v["speeds"].as_array().unwrap().len();
    assert_eq!(n, 21);
    assert_eq!(v["eigenvalues"].as_array().unwrap().len(), n);
    assert_eq!(v["eigenvalues"][3].as_array().unwrap().len(), 4);
    assert_eq!(v["eigenvalues"][3][0].as_array().unwrap().len(), 2);
    assert_eq!(
        v["modes"][3],
        serde_json::json!(["weave", "weave", "capsize", "caster"])
    );
    let w = v["weave_speed"].as_f64().unwrap();
    let c = v["capsize_speed"].as_f64().unwrap();
    assert!((w - 4.29238253634111).abs() < 1e-10 && (c - 6.02426201538837).abs() < 1e-10);
    assert_eq!(v["stable_speed_ranges"], serde_json::json!([[w, c]]));
    assert_eq!(v["bicycle"]["IBxz"], serde_json::json!(2.4));
}

#[test]
fn eig_csv_output_and_plots_are_written_to_files() {
    let dir = scratch("files");
    let csv = dir.join("eig.csv");
    let svg = dir.join("eig.svg");
    let png = dir.join("eig.png");
    let o = bike(&[
        "eig",
        "--format",
        "csv",
        "--output",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("speed,weave_a_re,weave_a_im,weave_b_re"));
    assert_eq!(text.lines().count(), 1002);
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(svg_text.contains("<svg") && svg_text.contains("capsize"));
    let o = bike(&["eig", "--plot", png.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    // No temporary files are left behind.
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 3, "{names:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn params_show_round_trips_through_check() {
    let dir = scratch("params");
    for format in ["toml", "json"] {
        let path = dir.join(format!("b.{format}"));
        let o = bike(&[
            "params",
            "show",
            "--format",
            format,
            "--output",
            path.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let o = bike(&["params", "check", path.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stdout(&o).contains("valid (benchmark)"));
        let o = bike(&[
            "eig",
            "--bicycle",
            path.to_str().unwrap(),
            "--speeds",
            "4:7:0.1",
        ]);
        assert!(stdout(&o).contains("4.292382536341"));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Inertias that break the triangle inequality of principal moments are accepted with one
/// warning line on stderr naming body, fields and margin; `--strict` refuses them (exit 2).
#[test]
fn triangle_inequality_warns_and_strict_refuses() {
    let dir = scratch("triangle");
    let good = stdout(&bike(&["params", "show"]));
    for (name, text, body) in [
        (
            "frame",
            good.replace("IByy = 11.0", "IByy = 30.0"),
            "body B (IBxx, IByy, IBzz, IBxz)",
        ),
        (
            "wheel",
            good.replace("IRyy = 0.12", "IRyy = 0.5"),
            "body R (IRxx, IRyy)",
        ),
    ] {
        let path = dir.join(format!("{name}.toml"));
        std::fs::write(&path, text).unwrap();
        let file = path.to_str().unwrap();
        let o = bike(&["params", "check", file]);
        assert!(o.status.success(), "{}", stderr(&o));
        let e = stderr(&o);
        assert_eq!(e.lines().count(), 1, "{e}");
        assert!(
            e.starts_with("warning: ") && e.contains(body) && e.contains(" by "),
            "{e}"
        );
        assert!(stdout(&o).contains(": valid"), "{}", stdout(&o));
        let o = bike(&["params", "check", "--strict", file]);
        assert_input_error(&o, "triangle inequality");
        for command in [["eig", "--speeds"], ["sim", "--duration"]] {
            let o = bike(&[command[0], "--bicycle", file, command[1], "1:1.5:0.5"]);
            let o = if command[0] == "sim" {
                bike(&["sim", "--bicycle", file, "--duration", "0.1"])
            } else {
                o
            };
            assert!(o.status.success(), "{command:?}: {}", stderr(&o));
            assert!(stderr(&o).contains(body), "{}", stderr(&o));
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn params_check_names_the_bad_field_with_exit_code_2() {
    let dir = scratch("check");
    let good = stdout(&bike(&["params", "show"]));
    let cases: [(&str, String, &str); 9] = [
        (
            "mass",
            good.replace("mR = 2.0", "mR = -2.0"),
            "`mR` must be positive, got -2",
        ),
        (
            "radius",
            good.replace("rF = 0.35", "rF = 0.0"),
            "`rF` must be positive",
        ),
        (
            "nan",
            good.replace("IBxx = 9.2", "IBxx = nan"),
            "`IBxx` must be a finite number",
        ),
        (
            "lam",
            good.replace("lam = 0.3141592653589793", "lam = 1.6"),
            "`lam`",
        ),
        (
            "definite",
            good.replace("IBxz = 2.4", "IBxz = 6.0"),
            "not positive definite",
        ),
        (
            "wheel",
            good.replace("IRyy = 0.12", "IRyy = -0.1"),
            "`IRyy` must be positive",
        ),
        (
            "redundant",
            format!("{good}IRzz = 0.07\n"),
            "`IRzz` = 0.07 must equal IRxx = 0.0603",
        ),
        (
            "unknown",
            format!("{good}IBxq = 1.0\n"),
            "unknown parameter `IBxq`",
        ),
        (
            "missing",
            good.replace("c = 0.08\n", ""),
            "missing parameter `c`",
        ),
    ];
    for (name, text, fragment) in cases {
        let path = dir.join(format!("{name}.toml"));
        std::fs::write(&path, text).unwrap();
        let o = bike(&["params", "check", path.to_str().unwrap()]);
        assert_input_error(&o, fragment);
        // The same file is refused by every command that reads a bicycle: the linear model
        // (`bike eig`) admits zero masses and radii (skates), so it names the field in its
        // own words there.
        let linear = match name {
            "mass" => "`mR` must not be negative, got -2",
            "radius" => "`IFyy` = 0.28 is out of range: a wheel of zero radius",
            "wheel" => "`IRyy` must not be negative",
            _ => fragment,
        };
        let o = bike(&["eig", "--bicycle", path.to_str().unwrap()]);
        assert_input_error(&o, linear);
        let o = bike(&[
            "sim",
            "--bicycle",
            path.to_str().unwrap(),
            "--duration",
            "0.1",
        ]);
        assert_input_error(&o, fragment);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_arguments_exit_2_with_one_line() {
    assert_input_error(&bike(&["eig", "--speeds", "0:10"]), "START:STOP:STEP");
    assert_input_error(
        &bike(&["eig", "--speeds", "0:10:-1"]),
        "step must be positive",
    );
    assert_input_error(&bike(&["eig", "--speeds", "5:1:0.1"]), "below start");
    assert_input_error(
        &bike(&["eig", "--bicycle", "penny"]),
        "no bicycle preset or file named `penny`",
    );
    assert_input_error(&bike(&["eig", "--format", "xml"]), "xml");
    assert_input_error(&bike(&["eig", "--plot", "fig.pdf"]), ".svg or .png");
    assert_input_error(
        &bike(&["eig", "--output", "/nonexistent/dir/x.txt"]),
        "cannot write",
    );
    assert_input_error(
        &bike(&["params", "check", "/nonexistent.toml"]),
        "cannot read",
    );
    assert_input_error(&bike(&["frobnicate"]), "frobnicate");
}

#[test]
fn accel_json_has_the_documented_keys_and_methods_agree() {
    let args = |method: &str| {
        bike(&[
            "accel",
            "--lean",
            "0.3",
            "--steer",
            "-0.2",
            "--lean-rate",
            "0.5",
            "--steer-rate",
            "-1",
            "--rear-wheel-rate",
            "-12",
            "--steer-torque",
            "2",
            "--lean-torque",
            "-1",
            "--method",
            method,
            "--format",
            "json",
        ])
    };
    let ne: serde_json::Value = serde_json::from_slice(&args("newton-euler").stdout).unwrap();
    let la: serde_json::Value = serde_json::from_slice(&args("lagrange").stdout).unwrap();
    for key in [
        "pitch",
        "lean_acceleration",
        "steer_acceleration",
        "rear_wheel_acceleration",
        "yaw_rate",
        "pitch_rate",
        "front_wheel_rate",
        "energy",
    ] {
        let (a, b) = (ne[key].as_f64().unwrap(), la[key].as_f64().unwrap());
        assert!(
            (a - b).abs() <= 1e-10 * (1.0 + a.abs()),
            "{key}: {a} vs {b}"
        );
    }
    for wheel in ["rear", "front"] {
        assert_eq!(ne["contact_forces"][wheel].as_array().unwrap().len(), 3);
        assert!(ne["contact_forces"][wheel][2].as_f64().unwrap() < 0.0);
    }
}

#[test]
fn accel_rejects_bad_states() {
    assert_input_error(
        &bike(&["accel", "--lean", "1.7"]),
        "no contact configuration",
    );
    assert_input_error(
        &bike(&["accel", "--steer-rate", "nan"]),
        "`steer_rate` must be a finite number",
    );
    assert_input_error(&bike(&["accel", "--method", "kane"]), "kane");
}

#[test]
fn linearize_reproduces_the_canonical_matrices() {
    let o = bike(&["linearize", "--speed", "5", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let k2 = v["K2"][0][1].as_f64().unwrap();
    assert!((k2 - 76.59734589573222).abs() < 1e-10 * 76.6, "{k2}");
    assert_eq!(v["A"].as_array().unwrap().len(), 4);
    assert_input_error(
        &bike(&["linearize", "--speed", "inf"]),
        "speed must be a finite number",
    );
    let o = bike(&["eig", "--handlebar", "reversed", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["capsize_speed"].as_f64().unwrap() - 7.9008).abs() < 5e-5);
}

#[test]
fn sim_json_summary_has_the_documented_keys() {
    let dir = scratch("sim");
    let csv = dir.join("run.csv");
    let svg = dir.join("run.svg");
    let o = bike(&[
        "sim",
        "--speed",
        "4.6",
        "--lean-rate",
        "0.5",
        "--duration",
        "2",
        "--linear",
        "--format",
        "json",
        "--csv",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in [
        "end_reason",
        "end_time",
        "steps",
        "energy_drift",
        "max_constraint_residual",
        "final",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    for key in [
        "lean",
        "steer",
        "pitch",
        "yaw",
        "x",
        "y",
        "lean_rate",
        "steer_rate",
        "rear_wheel_rate",
    ] {
        assert!(v["final"][key].is_f64(), "final.{key}");
    }
    assert_eq!(v["end_reason"], "end_time");
    assert!(v["energy_drift"].as_f64().unwrap() < 1e-10);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 202);
    assert!(
        text.lines()
            .next()
            .unwrap()
            .ends_with("linear_lean,linear_steer")
    );
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sim_rejects_bad_options() {
    assert_input_error(
        &bike(&["sim", "--steer-torque", "wobble:1"]),
        "invalid torque signal",
    );
    assert_input_error(&bike(&["sim", "--controller", "pid"]), "gains:");
    assert_input_error(
        &bike(&["sim", "--duration", "-1"]),
        "duration must be positive",
    );
    assert_input_error(
        &bike(&["sim", "--rtol", "0"]),
        "rtol and atol must be positive",
    );
    assert_input_error(
        &bike(&["sim", "--steer-torque", "csv:/nonexistent.csv"]),
        "cannot read torque table",
    );
    assert_input_error(&bike(&["sim", "--lean", "2"]), "no contact configuration");
}

#[test]
fn sim_writes_an_mcap_file_foxglove_can_read() {
    let dir = scratch("mcap");
    let path = dir.join("run.mcap");
    let o = bike(&[
        "sim",
        "--duration",
        "1",
        "--rate",
        "50",
        "--output",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("a summary section");
    let mut topics: Vec<(String, String, String)> = summary
        .channels
        .values()
        .map(|c| {
            let schema = c
                .schema
                .as_ref()
                .map(|s| (s.name.clone(), s.encoding.clone()))
                .unwrap_or_default();
            (c.topic.clone(), schema.0, schema.1)
        })
        .collect();
    topics.sort();
    let expect = [
        (
            "/bicycle/contact_forces",
            "bike.ContactForces",
            "jsonschema",
        ),
        ("/bicycle/inputs", "bike.Inputs", "jsonschema"),
        ("/bicycle/state", "bike.State", "jsonschema"),
        ("/scene", "foxglove.SceneUpdate", "protobuf"),
        ("/tf", "foxglove.FrameTransforms", "protobuf"),
    ];
    assert_eq!(topics.len(), expect.len(), "{topics:?}");
    for ((t, n, e), (et, en, ee)) in topics.iter().zip(expect) {
        assert_eq!((t.as_str(), n.as_str(), e.as_str()), (et, en, ee));
    }
    let stats = summary.stats.expect("statistics");
    // 51 samples on each of four per-sample channels, plus one scene update.
    assert_eq!(stats.message_count, 4 * 51 + 1);
    assert_eq!(stats.message_end_time, 1_000_000_000);
    // Messages decode as JSON with the documented fields.
    let mut states = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        if m.channel.topic == "/bicycle/state" {
            let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
            assert!(v["lean"].is_f64() && v["energy"].is_f64() && v["time"].is_f64());
            states += 1;
        }
    }
    assert_eq!(states, 51);
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "no temporary file left: {names:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sim_bad_input_writes_no_file() {
    let dir = scratch("simbad");
    let table = dir.join("torque.csv");
    std::fs::write(&table, "time,value\n0,1\n1\n").unwrap();
    let out = dir.join("run.mcap");
    let spec = format!("csv:{}", table.display());
    let o = bike(&[
        "sim",
        "--steer-torque",
        &spec,
        "--output",
        out.to_str().unwrap(),
    ]);
    assert_input_error(&o, "line 3: expected `time,value`");
    let o = bike(&[
        "sim",
        "--duration",
        "nan",
        "--output",
        out.to_str().unwrap(),
    ]);
    assert_input_error(&o, "duration must be positive");
    let o = bike(&["sim", "--speed", "inf", "--output", out.to_str().unwrap()]);
    assert_input_error(&o, "--speed must be finite");
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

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
        serde_json::from_str(include_str!("../../../tests/data/basu-mandal-2007.json")).unwrap();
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

/// Every other way a command can fail: the exit code (2 bad input, 1 numerical failure) and
/// a one-line message naming what is wrong. With the tests above this covers each failure
/// the shell produces itself (`Failure::input`) and each kind of core error it passes on.
#[test]
fn remaining_error_paths_exit_with_their_codes() {
    let dir = scratch("errors");
    let missing = dir.join("no-such-dir");
    let m = |name: &str| missing.join(name).to_str().unwrap().to_string();
    let syntax = dir.join("syntax.toml");
    std::fs::write(&syntax, "w = [1.0\n").unwrap();
    let csv = dir.join("few-columns.csv");
    std::fs::write(&csv, "time\n0\n1\n").unwrap();
    let bad_csv = format!("csv:{}", csv.display());
    let cases: Vec<(Vec<String>, i32, &str)> = vec![
        // Parameter files and presets.
        (
            vec![
                "eig".into(),
                "--bicycle".into(),
                syntax.to_str().unwrap().into(),
            ],
            2,
            "cannot parse TOML",
        ),
        (
            vec!["accel".into(), "--bicycle".into(), "two-mass-skate".into()],
            2,
            "`rR` must be positive, got 0",
        ),
        (
            vec![
                "turns".into(),
                "families".into(),
                "--bicycle".into(),
                "two-mass-skate".into(),
            ],
            2,
            "`rR` must be positive",
        ),
        // Speeds and grids.
        (
            vec!["linearize".into(), "--speed".into(), "nan".into()],
            2,
            "speed must be a finite number",
        ),
        (
            vec!["eig".into(), "--speeds".into(), "0:1e9:1e-3".into()],
            2,
            "more than the limit",
        ),
        (
            vec!["sweep".into(), "--vary".into(), "foo=0:1:1".into()],
            2,
            "unknown parameter `foo`",
        ),
        (
            vec![
                "sweep".into(),
                "--vary".into(),
                "c=0:0.1:0.05".into(),
                "--vary".into(),
                "c=0:0.1:0.05".into(),
            ],
            2,
            "`c` is varied twice",
        ),
        (
            vec![
                "sweep".into(),
                "--vary".into(),
                "trail=0.03:0.09:0.01".into(),
            ],
            2,
            "needs a bicycle built from its geometry",
        ),
        (
            vec![
                "sweep".into(),
                "--vary".into(),
                "c=0:0.1:0.05".into(),
                "--speeds".into(),
                "0:10:0".into(),
            ],
            2,
            "step must be positive",
        ),
        (
            vec![
                "turns".into(),
                "torque-map".into(),
                "--speeds".into(),
                "1,nan".into(),
                "--radii".into(),
                "5".into(),
            ],
            2,
            "--speeds 1,nan",
        ),
        (
            vec![
                "turns".into(),
                "torque-map".into(),
                "--speeds".into(),
                "3".into(),
                "--radii".into(),
                "5:1:1".into(),
            ],
            2,
            "--radii 5:1:1",
        ),
        (
            vec![
                "turns".into(),
                "solve".into(),
                "--radius".into(),
                "1e12".into(),
            ],
            2,
            "no hands-free turn of radius",
        ),
        // Simulation options and inputs.
        (
            vec!["sim".into(), "--rate".into(), "0".into()],
            2,
            "sample rate must be positive",
        ),
        (
            vec![
                "sim".into(),
                "--rate".into(),
                "1e9".into(),
                "--duration".into(),
                "100".into(),
            ],
            2,
            "more than the limit",
        ),
        (
            vec!["sim".into(), "--atol=-1".into()],
            2,
            "rtol and atol must be positive",
        ),
        (
            vec!["sim".into(), "--lean-rate".into(), "inf".into()],
            2,
            "`lean_rate` must be a finite number",
        ),
        (
            vec!["sim".into(), "--steer-torque".into(), "step:1".into()],
            2,
            "invalid torque signal",
        ),
        (
            vec!["sim".into(), "--steer-torque".into(), bad_csv.clone()],
            2,
            "invalid torque signal",
        ),
        (
            vec!["sim".into(), "--controller".into(), "gains:1,2,3".into()],
            2,
            "gains:K11",
        ),
        (
            vec!["sim".into(), "--bicycle".into(), "two-mass-skate".into()],
            2,
            "`rR` must be positive",
        ),
        // Output paths: nothing is written, and the message names the path.
        (
            vec![
                "sim".into(),
                "--duration".into(),
                "0.1".into(),
                "--output".into(),
                m("run.mcap"),
            ],
            2,
            "cannot write",
        ),
        (
            vec![
                "sim".into(),
                "--duration".into(),
                "0.1".into(),
                "--csv".into(),
                m("run.csv"),
            ],
            2,
            "cannot write",
        ),
        (
            vec![
                "sim".into(),
                "--duration".into(),
                "0.1".into(),
                "--plot".into(),
                m("run.svg"),
            ],
            2,
            "cannot write plot",
        ),
        (
            vec![
                "sim".into(),
                "--duration".into(),
                "0.1".into(),
                "--plot".into(),
                "run.gif".into(),
            ],
            2,
            ".svg or .png",
        ),
        (
            vec![
                "turns".into(),
                "families".into(),
                "--output".into(),
                m("families.mcap"),
            ],
            2,
            "cannot write",
        ),
        (
            vec![
                "sweep".into(),
                "--vary".into(),
                "c=0:0.1:0.05".into(),
                "--output".into(),
                m("s.json"),
            ],
            2,
            "cannot write",
        ),
        // Arguments clap refuses.
        (
            vec!["sim".into(), "--speed".into(), "fast".into()],
            2,
            "invalid value 'fast'",
        ),
        (vec!["sim".into(), "--frobnicate".into()], 2, "--frobnicate"),
        (
            vec!["params".into(), "show".into(), "penny".into()],
            2,
            "penny",
        ),
        (vec!["sweep".into()], 2, "--vary"),
        // Numerical failures on valid input exit 1.
        (
            vec!["eig".into(), "--speeds".into(), "1e300:1e300:1".into()],
            1,
            "did not converge",
        ),
        (
            vec![
                "sim".into(),
                "--controller".into(),
                "lqr".into(),
                "--speed".into(),
                "1e200".into(),
                "--duration".into(),
                "0.1".into(),
            ],
            1,
            "Riccati",
        ),
    ];
    for (args, code, fragment) in &cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = bike(&args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(*code), "{args:?}: {e}");
        assert_eq!(
            e.trim_end().lines().count(),
            1,
            "{args:?}: one line, got {e:?}"
        );
        assert!(
            e.starts_with("error:") || e.contains(fragment),
            "{args:?}: {e:?}"
        );
        assert!(
            e.contains(fragment),
            "{args:?}: {e:?} should mention {fragment:?}"
        );
        assert!(
            stdout(&o).is_empty() || *code == 2,
            "{args:?} printed a result"
        );
    }
    assert!(!missing.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

fn measured_files() -> Vec<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/bicycleparameters");
    let mut files: Vec<PathBuf> = ["text", "yaml"]
        .iter()
        .flat_map(|d| std::fs::read_dir(root.join(d)).unwrap())
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    files
}

/// Every measured bicycle of BicycleParameters 1.5.2 loads with `params check` and `eig`,
/// and `eig`'s weave and capsize speeds are BicycleParameters' (reference file) to 1e-10.
#[test]
fn every_measured_bicycle_loads_and_matches_bicycleparameters() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/bicycleparameters");
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("reference.json")).unwrap())
            .unwrap();
    let files = measured_files();
    assert_eq!(files.len(), 19);
    for file in files {
        let path = file.to_str().unwrap();
        let o = bike(&["params", "check", path]);
        assert!(o.status.success(), "{path}: {}", stderr(&o));
        assert!(stdout(&o).contains(": valid"), "{path}: {}", stdout(&o));
        let o = bike(&["eig", "--bicycle", path, "--format", "json"]);
        assert!(o.status.success(), "{path}: {}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let key = format!(
            "{}/{}",
            file.parent()
                .unwrap()
                .file_name()
                .unwrap()
                .to_str()
                .unwrap(),
            file.file_name().unwrap().to_str().unwrap()
        );
        for speed in ["weave_speed", "capsize_speed"] {
            let (ours, theirs) = (&v[speed], &reference["bicycles"][&key][speed]);
            match (ours.as_f64(), theirs.as_f64()) {
                (Some(a), Some(b)) => assert!((a - b).abs() < 1e-10, "{key} {speed}: {a} {b}"),
                _ => assert_eq!(ours, theirs, "{key} {speed}"),
            }
        }
    }
}

/// On Fisher the capsize and caster roots form one complex pair from 0.22 to 2.57 m/s: the
/// table notes it, the CSV's mode columns and the JSON's `modes` say `capsize-caster` for both
/// columns there, and `capsize` and `caster` elsewhere.
#[test]
fn merged_modes_are_labelled_in_every_format() {
    let file = measured_files()
        .into_iter()
        .find(|f| f.ends_with("FisherBenchmark.txt"))
        .unwrap();
    let path = file.to_str().unwrap();
    let o = bike(&[
        "eig",
        "--bicycle",
        path,
        "--speeds",
        "0:4:0.5",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let merged = serde_json::json!(["weave", "weave", "capsize-caster", "capsize-caster"]);
    let apart = serde_json::json!(["weave", "weave", "capsize", "caster"]);
    for (i, s) in v["speeds"].as_array().unwrap().iter().enumerate() {
        let s = s.as_f64().unwrap();
        let expect = if s > 0.22 && s < 2.57 {
            &merged
        } else {
            &apart
        };
        assert_eq!(&v["modes"][i], expect, "{s} m/s");
    }
    let o = bike(&[
        "eig",
        "--bicycle",
        path,
        "--speeds",
        "0:4:0.5",
        "--format",
        "csv",
    ]);
    let out = stdout(&o);
    let mut lines = out.lines();
    let header = lines.next().unwrap();
    assert!(
        header.ends_with(",weave_a_mode,weave_b_mode,capsize_mode,caster_mode"),
        "{header}"
    );
    let row = lines.nth(2).unwrap(); // 1 m/s
    assert!(
        row.ends_with(",weave,weave,capsize-caster,capsize-caster"),
        "{row}"
    );
    let o = bike(&["eig", "--bicycle", path, "--speeds", "0:4:0.5"]);
    let table = stdout(&o);
    let one = table
        .lines()
        .find(|l| l.trim_start().starts_with("1.0000"))
        .unwrap();
    assert!(one.ends_with("(capsize-caster pair)"), "{one}");
    let four = table
        .lines()
        .find(|l| l.trim_start().starts_with("4.0000"))
        .unwrap();
    assert!(!four.contains("pair"), "{four}");
    assert!(table.contains("double real root:   0.220340630735 m/s, -3.7052093227 1/s (capsize-caster pair turns complex)"), "{table}");
}

/// Stable to the end of the grid: JSON `null`, and the table says "to at least".
#[test]
fn open_stable_ranges_are_said_open() {
    let o = bike(&["eig", "--speeds", "0:5:0.01", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let w = v["weave_speed"].as_f64().unwrap();
    assert_eq!(v["stable_speed_ranges"], serde_json::json!([[w, null]]));
    let o = bike(&["eig", "--speeds", "0:5:0.01"]);
    assert!(
        stdout(&o).contains("stable speed range: 4.292382536341 to at least 5 m/s"),
        "{}",
        stdout(&o)
    );
    let o = bike(&[
        "sweep",
        "--vary",
        "c=0.08:0.08:0.01",
        "--speeds",
        "0:5:0.1",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["points"][0]["stable_speed_ranges"][0][1].is_null(), "{v}");
}

/// Grids on both sides of zero: the forward critical speeds, nothing reported backwards.
#[test]
fn backward_speeds_report_no_stability_change() {
    let o = bike(&["eig", "--speeds=-10:10:0.01", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["weave_speed"].as_f64().unwrap() - 4.29238253634111).abs() < 1e-10);
    assert!((v["capsize_speed"].as_f64().unwrap() - 6.02426201538837).abs() < 1e-10);
    let changes = v["stability_changes"].as_array().unwrap();
    assert_eq!(changes.len(), 2);
    assert!(changes.iter().all(|c| c["speed"].as_f64().unwrap() > 0.0));
    assert_eq!(changes[0]["mode"], "weave");
    assert_eq!(changes[1]["mode"], "capsize");
    // At -5 m/s the modes keep their forward names.
    let i = v["speeds"]
        .as_array()
        .unwrap()
        .iter()
        .position(|s| s.as_f64() == Some(-5.0))
        .unwrap();
    assert_eq!(
        v["modes"][i],
        serde_json::json!(["weave", "weave", "capsize", "caster"])
    );
    let o = bike(&["eig", "--speeds=-10:0:0.01"]);
    let out = stdout(&o);
    assert!(!out.contains("stability change"), "{out}");
    assert!(out.contains("weave speed:        none in range"), "{out}");
}

/// `--output`, `--csv` and `--plot` write through links, to FIFOs and to `-` without
/// replacing them; regular files are replaced whole.
#[test]
fn output_paths_that_are_not_plain_files() {
    let dir = scratch("paths");
    // `-` is standard output.
    let o = bike(&[
        "eig", "--speeds", "0:1:0.5", "--format", "csv", "--output", "-",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).starts_with("speed,weave_a_re"), "{}", stdout(&o));
    assert!(!std::path::Path::new("-").exists());
    // A link is written through; it stays a link.
    let target = dir.join("target.csv");
    std::fs::write(&target, "stale").unwrap();
    let link = dir.join("link.csv");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let o = bike(&[
        "eig",
        "--speeds",
        "0:1:0.5",
        "--format",
        "csv",
        "--output",
        link.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(
        std::fs::read_to_string(&target)
            .unwrap()
            .starts_with("speed,")
    );
    // A plot through a link.
    let plot_target = dir.join("figure.svg");
    let plot_link = dir.join("plot-link.svg");
    std::os::unix::fs::symlink(&plot_target, &plot_link).unwrap();
    let o = bike(&[
        "eig",
        "--speeds",
        "0:1:0.5",
        "--plot",
        plot_link.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::read_to_string(&plot_target)
            .unwrap()
            .contains("<svg")
    );
    assert!(
        std::fs::symlink_metadata(&plot_link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    // A FIFO gets the output and stays a FIFO.
    let fifo = dir.join("pipe.csv");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(&fifo).unwrap())
    };
    let o = bike(&["sim", "--duration", "0.2", "--csv", fifo.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(reader.join().unwrap().starts_with("time,"));
    assert!(!std::fs::metadata(&fifo).unwrap().is_file());
    // /dev/stdout is written to, not replaced.
    let o = bike(&[
        "sim",
        "--duration",
        "0.2",
        "--format",
        "json",
        "--csv",
        "/dev/stdout",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("time,"), "{}", stdout(&o));
    assert!(!std::fs::symlink_metadata("/dev/stdout").unwrap().is_file());
    // No temporary files left behind.
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    std::fs::remove_dir_all(&dir).unwrap();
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

/// The texts of an SVG figure with their anchor positions.
fn svg_texts(svg: &str) -> Vec<(f64, f64, String)> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find("<text ") {
        rest = &rest[i..];
        let head_end = rest.find('>').unwrap();
        let head = &rest[..head_end];
        let attr = |name: &str| -> f64 {
            let k = head.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
            head[k..k + head[k..].find('"').unwrap()].parse().unwrap()
        };
        let body_end = rest.find("</text>").unwrap();
        let text = rest[head_end + 1..body_end].trim().to_string();
        out.push((attr("x"), attr("y"), text));
        rest = &rest[body_end..];
    }
    out
}

/// The point lists of the SVG polylines drawn in `stroke` colour.
fn svg_polylines(svg: &str, stroke: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polyline ")
        .skip(1)
        .filter(|p| p.contains(&format!("stroke=\"{stroke}\"")))
        .map(|p| {
            let k = p.find("points=\"").unwrap() + 8;
            p[k..k + p[k..].find('"').unwrap()]
                .split_whitespace()
                .map(|xy| {
                    let (x, y) = xy.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .collect()
}

/// The legend panel starts at this x (figure width 1200 less the panel's 280 pixels).
const LEGEND_X: f64 = 920.0;

/// Figures checked by what they draw: titles name the bicycle, every axis has a unit, legend
/// entries sit in the panel right of the plots and no data does, merged pairs have their own
/// colour over their speeds, sweep maps have a colour bar and contours, the 1-D band is
/// filled, end reasons are words.
#[test]
fn figures_draw_what_they_say() {
    let dir = scratch("figures");
    let svg = |args: &[&str], name: &str| -> String {
        let path = dir.join(name);
        let mut all: Vec<&str> = args.to_vec();
        all.extend(["--plot", path.to_str().unwrap()]);
        let o = bike(&all);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        std::fs::read_to_string(&path).unwrap()
    };
    let fisher = measured_files()
        .into_iter()
        .find(|f| f.ends_with("FisherBenchmark.txt"))
        .unwrap();
    let fisher = fisher.to_str().unwrap();
    let eig = svg(&["eig", "--bicycle", fisher], "eig.svg");
    let texts = svg_texts(&eig);
    let find = |texts: &[(f64, f64, String)], s: &str| {
        texts
            .iter()
            .find(|t| t.2.contains(s))
            .cloned()
            .unwrap_or_else(|| panic!("no {s:?} in {texts:?}"))
    };
    assert_eq!(
        find(&texts, "Eigenvalues of").2,
        "Eigenvalues of Fisher against forward speed"
    );
    find(&texts, "forward speed v [m/s]");
    find(&texts, "[1/s]");
    for entry in [
        "capsize-caster",
        "weave",
        "caster",
        "stable from 3.7981",
        "weave speed 3.7981 m/s",
    ] {
        assert!(
            find(&texts, entry).0 >= LEGEND_X,
            "{entry} in the legend panel"
        );
    }
    // The merged pair's colour (purple) is drawn only over its speeds, 0.22 to 2.57 m/s:
    // the axis maps 0 to 10 m/s onto the pixels of the ticks "0.0" and "10.0".
    let tick = |t: &str| texts.iter().find(|x| x.2 == t && x.1 > 600.0).unwrap().0;
    let (p0, p10) = (tick("0.0"), tick("10.0"));
    let purple = svg_polylines(&eig, "#9467BD");
    assert!(
        !purple.iter().all(|l| l.iter().all(|p| p.0 >= LEGEND_X)),
        "purple curves drawn"
    );
    for line in purple.iter().filter(|l| l.iter().all(|p| p.0 < LEGEND_X)) {
        for &(x, _) in line {
            let v = (x - p0) / (p10 - p0) * 10.0;
            assert!(v > 0.2 - 0.02 && v < 2.6 + 0.02, "purple at {v} m/s");
        }
    }
    // No data in the legend panel: every data curve stays left of it.
    for colour in ["#1F77B4", "#D62728", "#2CA02C"] {
        let lines = svg_polylines(&eig, colour);
        assert!(
            lines
                .iter()
                .any(|l| l.len() > 10 && l.iter().all(|p| p.0 < LEGEND_X)),
            "{colour}"
        );
        assert!(
            lines
                .iter()
                .all(|l| l.iter().all(|p| p.0 < LEGEND_X) || l.len() == 2)
        );
    }
    // A 2-D sweep map: axes with units (the head angle in degrees), a colour bar with its unit,
    // weave and capsize contours with their levels.
    let map = svg(
        &[
            "sweep",
            "--bicycle",
            "road-bike",
            "--vary",
            "trail=0:0.12:0.01",
            "--vary",
            "head_angle=68deg:76deg:1deg",
        ],
        "map.svg",
    );
    let texts = svg_texts(&map);
    assert_eq!(
        find(&texts, "Critical speeds").2,
        "Critical speeds of road-bike against trail and head angle"
    );
    find(&texts, "trail [m]");
    find(&texts, "head angle [°]");
    find(&texts, "76.0");
    assert!(find(&texts, "width of the stable").0 >= LEGEND_X - 10.0);
    find(&texts, "speed range [m/s]");
    find(&texts, "weave speed contours [m/s]");
    find(&texts, "capsize speed contours [m/s]");
    assert!(
        svg_polylines(&map, "#1F77B4")
            .iter()
            .any(|l| l.iter().all(|p| p.0 < LEGEND_X))
    );
    // A 1-D sweep: the stable band is one filled polygon.
    let curves = svg(&["sweep", "--vary", "c=0:0.15:0.005"], "curves.svg");
    assert_eq!(
        curves.matches("fill=\"#BEE4BE\" points=").count(),
        1,
        "one band"
    );
    let texts = svg_texts(&curves);
    find(&texts, "trail c [m]");
    find(&texts, "forward speed [m/s]");
    assert_eq!(
        find(&texts, "Critical speeds").2,
        "Critical speeds of benchmark against trail c"
    );
    // A simulation names its end in words.
    let run = svg(&["sim", "--duration", "1", "--linear"], "run.svg");
    let texts = svg_texts(&run);
    assert_eq!(
        find(&texts, "Simulation of").2,
        "Simulation of benchmark, 1.000 s (ended by: end time)"
    );
    assert!(!run.contains("EndTime"));
    find(&texts, "time [s]");
    find(&texts, "lean [rad]");
    assert!(find(&texts, "linear model").0 >= LEGEND_X);
    // The steady turns.
    let turns = svg(&["turns", "families"], "turns.svg");
    let texts = svg_texts(&turns);
    assert!(find(&texts, "B-A (handlebar forward)").0 >= LEGEND_X);
    find(&texts, "arctan(front wheel speed / 4 m/s) [rad]");
    std::fs::remove_dir_all(&dir).unwrap();
}
