//! `bike accel`, `bike linearize` and `bike sim`.

use super::*;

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

/// A ride from walking pace under a drive torque with the scheduled steer controller: the
/// summary's final speed and input work, and the CSV's torque and work columns, whose energy
/// gain is the work to 1e-10 of the energy.
#[test]
fn sim_with_a_drive_torque_and_the_scheduled_controller() {
    let dir = scratch("sim-drive");
    let csv = dir.join("run.csv");
    let o = bike(&[
        "sim",
        "--speed",
        "1",
        "--lean",
        "0.05",
        "--lean-rate",
        "0",
        "--drive-torque",
        "pulse:0:10:12",
        "--controller",
        "scheduled",
        "--duration",
        "12",
        "--format",
        "json",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["end_reason"], "end_time");
    assert!(v["final"]["speed"].as_f64().unwrap() > 5.0, "{v}");
    let work = v["work"]["drive"].as_f64().unwrap();
    assert!(work > 1000.0, "{v}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let (energy, drive) = (column("energy"), column("drive_torque"));
    let works = [
        column("lean_work"),
        column("steer_work"),
        column("drive_work"),
    ];
    assert_eq!(rows[500][drive], 12.0);
    assert_eq!(rows.last().unwrap()[drive], 0.0);
    let e0 = rows[0][energy];
    for r in &rows {
        let total: f64 = works.iter().map(|&k| r[k]).sum();
        assert!((r[energy] - e0 - total).abs() < 1e-10 * e0.abs());
    }
    assert_eq!(rows.last().unwrap()[works[2]], work);
    assert_eq!(rows.last().unwrap()[works[0]], 0.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sim_rejects_bad_options() {
    assert_input_error(
        &bike(&["sim", "--drive-torque", "ramp:2:1:5"]),
        "--drive-torque: invalid torque signal",
    );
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

/// `bike support --format json`: the documented keys, a ride that reaches the cruising
/// speed, a collapse without the controller, a push tolerance per speed; bad options are one
/// line and exit code 2.
#[test]
fn support_json_has_the_documented_keys() {
    let o = bike(&["support", "--speeds", "1:5:4", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let ride = &v["ride"];
    for key in [
        "end_reason",
        "end_time",
        "final_speed",
        "time_to_cruise",
        "peak_steer_torque",
        "rms_steer_torque",
        "peak_steer_power",
        "energy_drift",
    ] {
        assert!(!ride[key].is_null(), "ride.{key}: {v}");
    }
    assert_eq!(ride["end_reason"], "end_time");
    assert!((ride["final_speed"].as_f64().unwrap() - 5.0).abs() < 0.05);
    assert!(ride["work"]["drive"].as_f64().unwrap() > 1000.0);
    assert_ne!(v["uncontrolled"]["end_reason"], "end_time");
    let t = v["tolerance"].as_array().unwrap();
    assert_eq!(t.len(), 2);
    assert_eq!(t[0]["speed"], 1.0);
    assert_eq!(t[0]["hands_free"], 0.0);
    assert!(t[0]["controlled"].as_f64().unwrap() > 0.5);
    assert_eq!(v["lowest_held_speed"], 1.0);
    assert_input_error(&bike(&["support", "--hold-push", "0"]), "hold push");
    assert_input_error(&bike(&["support", "--start-speed", "-1"]), "speed");
    assert_input_error(&bike(&["support", "--speeds", "5:1:1"]), "speed");
}

/// `BIKE_ISA=baseline` keeps the run in the baseline instruction set, and its samples and
/// summary are the same, byte for byte, as the default run's (AVX2 where the processor has
/// it): a hands-free run with contact forces and one pushed by a steer torque.
#[test]
fn sim_gives_the_same_output_in_every_instruction_set() {
    let dir = scratch("sim-isa");
    let run = |args: &[&str], baseline: bool| {
        let csv = dir.join(if baseline {
            "baseline.csv"
        } else {
            "default.csv"
        });
        let mut c = Command::new(env!("CARGO_BIN_EXE_bike"));
        c.args(args)
            .arg("--format")
            .arg("json")
            .arg("--csv")
            .arg(&csv);
        if baseline {
            c.env("BIKE_ISA", "baseline");
        } else {
            c.env_remove("BIKE_ISA");
        }
        let o = c.output().expect("bike runs");
        assert!(o.status.success(), "{}", stderr(&o));
        (o.stdout, std::fs::read(&csv).expect("the samples"))
    };
    let hands_free = [
        "sim",
        "--speed",
        "4.6",
        "--lean-rate",
        "0.5",
        "--duration",
        "5",
    ];
    let pushed = [
        "sim",
        "--speed",
        "4.0",
        "--steer-torque",
        "pulse:1:0.1:2",
        "--duration",
        "3",
    ];
    for args in [&hands_free[..], &pushed[..]] {
        let (summary, samples) = run(args, false);
        assert!(samples.len() > 10_000, "{} bytes", samples.len());
        let (baseline_summary, baseline_samples) = run(args, true);
        assert_eq!(baseline_summary, summary, "{args:?}");
        assert_eq!(baseline_samples, samples, "{args:?}");
    }
}
