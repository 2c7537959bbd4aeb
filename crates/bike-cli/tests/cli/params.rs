//! `bike params`: show, check, warnings, strict mode, and the measured bicycles of
//! BicycleParameters.

use super::*;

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
