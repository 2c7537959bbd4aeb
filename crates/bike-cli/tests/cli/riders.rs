//! `--rider`: a Yeadon rider seated on a bench-measured bicycle, against BicycleParameters'
//! `add_rider` (`tests/data/bicycleparameters/riders/reference.json`), and `bike eig --model
//! rider-lean`.

use super::*;
use serde_json::Value;

fn data(path: &str) -> String {
    format!("{}/../../tests/data/{path}", env!("CARGO_MANIFEST_DIR"))
}

fn bench(name: &str) -> String {
    data(&format!(
        "bicycleparameters/measured/raw/bicycles/{name}/RawData/{name}Measured.txt"
    ))
}

fn rider(file: &str) -> String {
    data(&format!("yeadon/riders/{file}"))
}

/// Jason on the Browser with yeadon's formulas: the combined parameters are
/// BicycleParameters' to 1e-8 relative (its fsolve stops within 1e-9 of the root), and the
/// rider alone is the difference.
#[test]
fn a_seated_rider_gives_bicycleparameters_parameters() {
    let text = std::fs::read_to_string(data("bicycleparameters/riders/reference.json")).unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let case = &reference["results"]["Jason+Browser"];
    let (b, m, c) = (
        bench("Browser"),
        rider("JasonYeadonMeas.txt"),
        rider("JasonBrowserYeadonCFG.txt"),
    );
    let args = [
        "params",
        "show",
        "--bicycle",
        &b,
        "--rider",
        &m,
        "--rider-config",
        &c,
        "--rider-formulas",
        "yeadon",
        "--format",
        "json",
    ];
    let o = bike(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    for (key, want) in case["bicycle_after"].as_object().unwrap() {
        let want = want["nominal"].as_f64().unwrap();
        let got = v[key].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-8 * want.abs().max(1.0),
            "{key}: {got} vs {want}"
        );
        // The standard deviations come with the combined set.
        assert!(v["sigma"][key].as_f64().is_some(), "{key}");
    }
    let mut only = args.to_vec();
    only.push("--rider-only");
    let o = bike(&only);
    assert!(o.status.success(), "{}", stderr(&o));
    let r: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let want = &case["rider"];
    let body = &r["rider"];
    assert!((body["mass"].as_f64().unwrap() - want["mB"].as_f64().unwrap()).abs() < 1e-9);
    let com = body["center_of_mass"].as_array().unwrap();
    for (i, key) in [(0, "xB"), (2, "zB")] {
        let (got, w) = (com[i].as_f64().unwrap(), want[key].as_f64().unwrap());
        assert!((got - w).abs() < 1e-8, "{key}: {got} vs {w}");
    }
    let inertia = &body["inertia"];
    for (i, j, key) in [
        (0, 0, "IBxx"),
        (1, 1, "IByy"),
        (2, 2, "IBzz"),
        (0, 2, "IBxz"),
    ] {
        let (got, w) = (inertia[i][j].as_f64().unwrap(), want[key].as_f64().unwrap());
        assert!((got - w).abs() < 1e-7, "{key}: {got} vs {w}");
    }
    let angles = &r["joint_angles"];
    assert_eq!(angles.as_object().unwrap().len(), 21);
    let solved = &case["joint_angles"]["cfg"];
    for key in [
        "PJ1extension",
        "J1J2flexion",
        "CA1extension",
        "A1A2extension",
    ] {
        let (got, w) = (angles[key].as_f64().unwrap(), solved[key].as_f64().unwrap());
        assert!((got - w).abs() < 1e-8, "{key}: {got} vs {w}");
    }
}

/// A rider who cannot reach, a bicycle without bench measurements, a rider file with a bad
/// measurement: exit 2 and one line naming what is wrong (after the bench file's note).
#[test]
fn riders_who_cannot_be_seated_are_refused_in_one_line() {
    let last = |o: &Output| {
        stderr(o)
            .trim_end()
            .lines()
            .last()
            .unwrap_or("")
            .to_string()
    };
    let (b, m, c) = (
        bench("Stratos"),
        rider("JasonYeadonMeas.txt"),
        rider("JasonStratosYeadonCFG.txt"),
    );
    let o = bike(&["eig", "--bicycle", &b, "--rider", &m, "--rider-config", &c]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        last(&o).starts_with("error: cannot seat the rider: the rider cannot reach the grips"),
        "{}",
        stderr(&o)
    );
    assert_input_error(&bike(&["eig", "--rider", &m]), "has no bench measurements");
    let dir = scratch("bad-rider");
    let bad = dir.join("BadYeadonMeas.txt");
    let text = std::fs::read_to_string(&m).unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with("Ls1L"))
        .unwrap()
        .to_string();
    std::fs::write(&bad, text.replace(&line, "Ls1L: -4.9")).unwrap();
    let o = bike(&[
        "eig",
        "--bicycle",
        &bench("Browser"),
        "--rider",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        last(&o).contains("`Ls1L`") && last(&o).contains("-4.9"),
        "{}",
        stderr(&o)
    );
}

/// `bike eig --model rider-lean`: the keys of `bike eig`, six eigenvalues per speed, and a
/// weave speed at which the weave pair's real part changes sign on the grid.
#[test]
fn the_leaning_rider_has_eigenvalues_and_critical_speeds() {
    let set = data("bicycleparameters/yaml/mooreriderlean2012-browserjason.yml");
    let o = bike(&[
        "eig",
        "--model",
        "rider-lean",
        "--bicycle",
        &set,
        "--speeds",
        "0:10:0.01",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    for key in [
        "bicycle",
        "speeds",
        "eigenvalues",
        "modes",
        "weave_speed",
        "capsize_speed",
        "stable_speed_ranges",
        "stability_changes",
    ] {
        assert!(v.get(key).is_some(), "{key}");
    }
    let speeds: Vec<f64> = serde_json::from_value(v["speeds"].clone()).unwrap();
    let eig: Vec<Vec<[f64; 2]>> = serde_json::from_value(v["eigenvalues"].clone()).unwrap();
    assert!(eig.iter().all(|row| row.len() == 6));
    let weave = v["weave_speed"].as_f64().unwrap();
    let i = speeds.iter().position(|&s| s > weave).unwrap();
    let weave_re = |row: &Vec<[f64; 2]>| {
        row.iter()
            .filter(|l| l[1] > 0.0)
            .map(|l| l[0])
            .fold(f64::NAN, f64::max)
    };
    assert!(
        weave_re(&eig[i - 1]) > 0.0 && weave_re(&eig[i]) < 0.0,
        "{weave}"
    );
    let o = bike(&[
        "eig",
        "--model",
        "rider-lean",
        "--bicycle",
        &set,
        "--plot",
        "x.svg",
    ]);
    assert_input_error(&o, "--plot");
}
