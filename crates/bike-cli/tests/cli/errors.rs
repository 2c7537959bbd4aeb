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

/// Every other way a command fails: the command line (`{name}` stands for a file the test
/// writes, `{missing}` for a folder that does not exist), the exit code, and a fragment of
/// the one-line message.
#[rustfmt::skip]
const CASES: &[(&[&str], i32, &str)] = &[
    // Parameter files and presets.
    (&["eig", "--bicycle", "{syntax}"], 2, "cannot parse TOML"),
    (&["eig", "--bicycle", "{yaml}"], 2, "cannot parse YAML parameter file"),
    (&["eig", "--bicycle", "{repeated}"], 2, "`w` is given twice (line 3)"),
    (&["eig", "--bicycle", "{parameterization}"], 2, "parameterization `moore` is not supported"),
    (&["eig", "--bicycle", "{design}"], 2, "`head_angle` must be a number"),
    (&["params", "check", "--strict", "{triangle}"], 2, "breaks the triangle inequality"),
    (&["params", "show", "--design"], 2, "not built from its geometry"),
    // Angles.
    (&["sim", "--lean", "5degrees"], 2, "invalid angle `5degrees`"),
    (&["sweep", "--vary", "c=1deg:2deg:1deg"], 2, "`c` is not an angle"),
    (&["sweep", "--bicycle", "road-bike", "--vary", "head_angle=68:70:1"], 2, "angles are in radians"),
    // Output paths.
    (&["eig", "--output", "{folder}"], 2, "directory"),
    (&["accel", "--bicycle", "two-mass-skate"], 2, "`rR` must be positive, got 0"),
    (&["turns", "families", "--bicycle", "two-mass-skate"], 2, "`rR` must be positive"),
    // Speeds and grids.
    (&["linearize", "--speed", "nan"], 2, "speed must be a finite number"),
    (&["eig", "--speeds", "0:1e9:1e-3"], 2, "more than the limit"),
    (&["sweep", "--vary", "foo=0:1:1"], 2, "unknown parameter `foo`"),
    (&["sweep", "--vary", "c=0:0.1:0.05", "--vary", "c=0:0.1:0.05"], 2, "`c` is varied twice"),
    (&["sweep", "--vary", "trail=0.03:0.09:0.01"], 2, "needs a bicycle built from its geometry"),
    (&["sweep", "--vary", "c=0:0.1:0.05", "--speeds", "0:10:0"], 2, "step must be positive"),
    (&["turns", "torque-map", "--speeds", "1,nan", "--radii", "5"], 2, "--speeds 1,nan"),
    (&["turns", "torque-map", "--speeds", "3", "--radii", "5:1:1"], 2, "--radii 5:1:1"),
    (&["turns", "solve", "--radius", "1e12"], 2, "no hands-free turn of radius"),
    // Simulation options and inputs.
    (&["sim", "--rate", "0"], 2, "sample rate must be positive"),
    (&["sim", "--rate", "1e9", "--duration", "100"], 2, "more than the limit"),
    (&["sim", "--atol=-1"], 2, "rtol and atol must be positive"),
    (&["sim", "--lean-rate", "inf"], 2, "`lean_rate` must be a finite number"),
    (&["sim", "--steer-torque", "step:1"], 2, "invalid torque signal"),
    (&["sim", "--steer-torque", "{bad_csv}"], 2, "invalid torque signal"),
    (&["sim", "--controller", "gains:1,2,3"], 2, "gains:K11"),
    (&["sim", "--bicycle", "two-mass-skate"], 2, "`rR` must be positive"),
    // Output paths: nothing is written, and the message names the path.
    (&["sim", "--duration", "0.1", "--output", "{missing}/run.mcap"], 2, "cannot write"),
    (&["sim", "--duration", "0.1", "--csv", "{missing}/run.csv"], 2, "cannot write"),
    (&["sim", "--duration", "0.1", "--plot", "{missing}/run.svg"], 2, "cannot write plot"),
    (&["sim", "--duration", "0.1", "--plot", "run.gif"], 2, ".svg or .png"),
    (&["turns", "families", "--output", "{missing}/families.mcap"], 2, "cannot write"),
    (&["sweep", "--vary", "c=0:0.1:0.05", "--output", "{missing}/s.json"], 2, "cannot write"),
    // Arguments clap refuses.
    (&["sim", "--speed", "fast"], 2, "invalid value 'fast'"),
    (&["sim", "--frobnicate"], 2, "--frobnicate"),
    (&["params", "show", "penny"], 2, "penny"),
    (&["sweep"], 2, "--vary"),
    // Numerical failures on valid input exit 1.
    (&["eig", "--speeds", "1e300:1e300:1"], 1, "did not converge"),
    (&["sim", "--controller", "lqr", "--speed", "1e200", "--duration", "0.1"], 1, "Riccati"),
];

/// Every other way a command can fail: the exit code (2 bad input, 1 numerical failure) and
/// a one-line message naming what is wrong. With the tests above this covers each failure
/// the shell produces itself (`Failure::input`) and each kind of core error it passes on.
#[test]
fn remaining_error_paths_exit_with_their_codes() {
    let dir = scratch("errors");
    let missing = dir.join("no-such-dir");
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
    let files: Vec<(&str, String)> = vec![
        ("{missing}", missing.to_str().unwrap().to_string()),
        ("{syntax}", syntax.to_str().unwrap().to_string()),
        ("{bad_csv}", bad_csv),
        ("{yaml}", yaml),
        ("{repeated}", repeated),
        ("{parameterization}", parameterization),
        ("{design}", design),
        ("{triangle}", triangle),
        ("{folder}", folder),
    ];
    for (template, code, fragment) in CASES {
        let args: Vec<String> = template
            .iter()
            .map(|a| {
                files
                    .iter()
                    .fold(a.to_string(), |a, (name, path)| a.replace(name, path))
            })
            .collect();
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
