//! Exit codes and one-line messages of every failure.

use super::*;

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
    let write = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    let yaml = write("syntax.yml", "values:\n  w: [1.0\n");
    let repeated = write("repeated.txt", "w = 1.0+/-0\nc = 0.08+/-0\nw = 1.1+/-0\n");
    let parameterization = write("other.yml", "parameterization: moore\nvalues:\n  w: 1.0\n");
    let design = write(
        "design.toml",
        "wheelbase = 1.0\nhead_angle = \"71 degrees\"\n",
    );
    let good = stdout(&bike(&["params", "show"]));
    let triangle = write("triangle.toml", &good.replace("IByy = 11.0", "IByy = 30.0"));
    let folder = dir.to_str().unwrap().to_string();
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
            vec!["eig".into(), "--bicycle".into(), yaml],
            2,
            "cannot parse YAML parameter file",
        ),
        (
            vec!["eig".into(), "--bicycle".into(), repeated],
            2,
            "`w` is given twice (line 3)",
        ),
        (
            vec!["eig".into(), "--bicycle".into(), parameterization],
            2,
            "parameterization `moore` is not supported",
        ),
        (
            vec!["eig".into(), "--bicycle".into(), design],
            2,
            "`head_angle` must be a number",
        ),
        (
            vec!["params".into(), "check".into(), "--strict".into(), triangle],
            2,
            "breaks the triangle inequality",
        ),
        (
            vec!["params".into(), "show".into(), "--design".into()],
            2,
            "not built from its geometry",
        ),
        // Angles.
        (
            vec!["sim".into(), "--lean".into(), "5degrees".into()],
            2,
            "invalid angle `5degrees`",
        ),
        (
            vec!["sweep".into(), "--vary".into(), "c=1deg:2deg:1deg".into()],
            2,
            "`c` is not an angle",
        ),
        (
            vec![
                "sweep".into(),
                "--bicycle".into(),
                "road-bike".into(),
                "--vary".into(),
                "head_angle=68:70:1".into(),
            ],
            2,
            "angles are in radians",
        ),
        // Output paths.
        (
            vec!["eig".into(), "--output".into(), folder],
            2,
            "directory",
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
