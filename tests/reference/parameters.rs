//! Parameter sets: presets, files, validation.

use bike_core::{PARAMETER_KEYS, ParameterError, Parameters};
use bike_tests::reference_parameters;

#[test]
fn benchmark_preset_equals_published_table_1() {
    let published = reference_parameters();
    let preset = Parameters::benchmark();
    for (k, v) in preset.entries() {
        assert_eq!(Some(v), published.get(k), "{k}");
    }
    assert_eq!(preset.lam, std::f64::consts::PI / 10.0);
    assert!(preset.validate().is_ok());
}

#[test]
fn toml_json_and_text_round_trips_are_exact() {
    let p = Parameters::benchmark();
    assert_eq!(Parameters::from_toml_str(&p.to_toml_string()).unwrap(), p);
    assert_eq!(Parameters::from_json_str(&p.to_json_string()).unwrap(), p);
    let text: String = p
        .entries()
        .iter()
        .map(|(k, v)| format!("{k} = {v}+/-0.01\n"))
        .collect();
    let mut q = Parameters::from_bicycleparameters_str(&format!("# comment\n\n{text}")).unwrap();
    q.name = p.name.clone();
    assert_eq!(q, p);
    // The name is optional.
    let mut unnamed = p.clone();
    unnamed.name = None;
    assert_eq!(
        Parameters::from_toml_str(&unnamed.to_toml_string()).unwrap(),
        unnamed
    );
}

#[test]
fn files_are_read_by_extension() {
    let dir = std::env::temp_dir().join(format!("bike-params-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = Parameters::benchmark();
    let toml = dir.join("b.toml");
    let json = dir.join("b.json");
    std::fs::write(&toml, p.to_toml_string()).unwrap();
    std::fs::write(&json, p.to_json_string()).unwrap();
    assert_eq!(Parameters::from_path(&toml).unwrap(), p);
    assert_eq!(
        bike_core::bicycles::resolve(json.to_str().unwrap())
            .unwrap()
            .parameters,
        p
    );
    let missing = dir.join("nope.toml");
    assert!(matches!(
        bike_core::bicycles::resolve(missing.to_str().unwrap()),
        Err(ParameterError::UnknownBicycle { .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

fn with(key: &str, value: f64) -> Parameters {
    let mut p = Parameters::benchmark();
    p.set(key, value).unwrap();
    p
}

fn message(p: &Parameters) -> String {
    p.validate().unwrap_err().to_string()
}

#[test]
fn non_finite_values_are_rejected_by_name() {
    for key in PARAMETER_KEYS {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let err = with(key, bad).validate().unwrap_err();
            assert!(
                matches!(err, ParameterError::NonFinite { field, .. } if field == key),
                "{key}: {err}"
            );
        }
    }
}

#[test]
fn non_positive_masses_radii_wheelbase_gravity_are_rejected() {
    for key in ["w", "g", "rR", "rF", "mR", "mB", "mH", "mF"] {
        for bad in [0.0, -1.0] {
            let err = with(key, bad).validate().unwrap_err();
            assert!(
                matches!(err, ParameterError::NotPositive { field, value } if field == key && value == bad),
                "{key}: {err}"
            );
        }
    }
    assert_eq!(
        message(&with("w", -1.0)),
        "parameter `w` must be positive, got -1"
    );
}

#[test]
fn steer_axis_tilt_must_be_below_a_right_angle() {
    for bad in [
        std::f64::consts::FRAC_PI_2,
        -std::f64::consts::FRAC_PI_2,
        2.0,
    ] {
        let err = with("lam", bad).validate().unwrap_err();
        assert!(
            matches!(err, ParameterError::OutOfRange { field: "lam", .. }),
            "{err}"
        );
    }
    assert!(with("lam", 1.5).validate().is_ok());
    assert!(with("lam", -0.2).validate().is_ok());
}

#[test]
fn frame_inertias_must_be_positive_definite() {
    // IBxz too large for IBxx IBzz: an indefinite xz block.
    let err = with("IBxz", 6.0).validate().unwrap_err();
    assert!(
        matches!(
            err,
            ParameterError::InertiaNotPositiveDefinite { body: "B", .. }
        ),
        "{err}"
    );
    assert!(message(&with("IBxz", 6.0)).contains("IBxz"));
    let err = with("IHyy", -0.01).validate().unwrap_err();
    assert!(
        matches!(
            err,
            ParameterError::InertiaNotPositiveDefinite { body: "H", .. }
        ),
        "{err}"
    );
}

/// The triangle inequality of principal moments is a warning naming the body, its keys and
/// the margin (the models need only positive definite tensors); the strict check refuses it.
#[test]
fn the_triangle_inequality_warns_and_strict_refuses() {
    // IByy = 30 exceeds the sum of the xz principal moments (9.2 + 2.8 = 12 for the trace).
    for (key, value, body) in [
        ("IByy", 30.0, "B"),
        ("IHxx", 1.0, "H"),
        ("IRyy", 0.1207, "R"),
        ("IFyy", 0.2811, "F"),
    ] {
        let p = with(key, value);
        let warnings = p.validate().unwrap();
        assert_eq!(warnings.len(), 1, "{key}");
        let bike_core::ParameterWarning::TriangleInequality {
            body: b,
            fields,
            moments,
            margin,
            ..
        } = &warnings[0]
        else {
            panic!("{:?}", warnings[0]);
        };
        assert_eq!(*b, body);
        assert!(fields.contains(key));
        assert!((margin - (moments[2] - moments[0] - moments[1])).abs() < 1e-15 && *margin > 0.0);
        let text = warnings[0].to_string();
        assert!(
            text.contains(&format!("body {body}")) && text.contains(key) && text.contains("kg m^2"),
            "{text}"
        );
        assert_eq!(p.validate_linear().unwrap(), warnings);
        assert!(
            matches!(
                p.validate_strict(),
                Err(ParameterError::InertiaTriangleInequality { body: b, .. }) if b == body
            ),
            "{key}"
        );
        // Both models are built and agree with each other as for any bicycle.
        assert!(bike_core::NonlinearModel::new(&p).is_ok());
    }
    // A thin ring (polar exactly twice diametral) and planar bodies are no violation.
    assert!(with("IRyy", 0.1206).validate().unwrap().is_empty());
    Parameters::benchmark().validate_strict().unwrap();
}

#[test]
fn wheel_moments_must_be_positive() {
    for (key, bad) in [("IRyy", 0.0), ("IRyy", -0.1), ("IFyy", 0.0), ("IFxx", 0.0)] {
        let err = with(key, bad).validate().unwrap_err();
        assert!(
            matches!(err, ParameterError::NotPositive { field, .. } if field == key),
            "{key} = {bad}: {err}"
        );
    }
}

#[test]
fn unknown_missing_and_non_numeric_keys_in_files() {
    let p = Parameters::benchmark();
    let text = p.to_toml_string();
    let err = Parameters::from_toml_str(&format!("{text}IBxq = 1.0\n")).unwrap_err();
    assert_eq!(
        err,
        ParameterError::UnknownKey {
            key: "IBxq".into(),
            location: String::new()
        }
    );
    let without_c: String = text
        .lines()
        .filter(|l| !l.starts_with("c "))
        .map(|l| format!("{l}\n"))
        .collect();
    let err = Parameters::from_toml_str(&without_c).unwrap_err();
    assert_eq!(err, ParameterError::MissingKey { key: "c" });
    let err = Parameters::from_toml_str(&text.replace("w = 1.02", "w = \"wide\"")).unwrap_err();
    assert!(
        matches!(err, ParameterError::NotANumber { ref key, .. } if key == "w"),
        "{err}"
    );
    let err =
        Parameters::from_json_str(&p.to_json_string().replace("\"mB\"", "\"mass\"")).unwrap_err();
    assert!(
        matches!(err, ParameterError::UnknownKey { ref key, .. } if key == "mass"),
        "{err}"
    );
    let err = Parameters::from_json_str("[1, 2]").unwrap_err();
    assert!(
        matches!(err, ParameterError::Syntax { format: "JSON", .. }),
        "{err}"
    );
    let err = Parameters::from_toml_str("w = = 1").unwrap_err();
    assert!(
        matches!(err, ParameterError::Syntax { format: "TOML", .. }),
        "{err}"
    );
    let err = Parameters::from_bicycleparameters_str("w = 1.02+/-0.0\nfoo = 3+/-0\n").unwrap_err();
    assert_eq!(err.to_string(), "unknown parameter `foo` (line 2)");
    let err = Parameters::from_bicycleparameters_str("w = abc\n").unwrap_err();
    assert!(err.to_string().contains("line 1"), "{err}");
}

mod conversions {
    use bike_core::linear::AssemblyQuantities;
    use bike_core::parameters::{
        MooreParameters, WholeBicycle, mechanical_trail, offset_from_trail, trail_from_offset,
    };
    use bike_core::{PARAMETER_KEYS, Parameters};
    use bike_tests::strategies;
    use proptest::prelude::*;

    fn max_difference(a: &Parameters, b: &Parameters) -> f64 {
        PARAMETER_KEYS
            .iter()
            .map(|k| {
                let (x, y) = (a.get(k).unwrap(), b.get(k).unwrap());
                (x - y).abs() / (1.0 + y.abs())
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn moore_set_of_the_benchmark_is_pydys() {
        // PyDy's Carvallo-Whipple example (pydy.readthedocs.io): the benchmark in Moore's set.
        let m = MooreParameters::from_benchmark(&Parameters::benchmark());
        let published = [
            (m.d1, 0.9534570696121849),
            (m.d2, 0.2676445084476887),
            (m.d3, 0.03207142672761929),
            (m.l1, 0.4707271515135145),
            (m.l2, -0.47792881146460797),
            (m.l3, -0.00597083392418685),
            (m.l4, -0.3699518200282974),
            (m.ic11, 7.178169776497895),
            (m.ic22, 11.0),
            (m.ic31, 3.8225535938357873),
            (m.ic33, 4.821830223502103),
            (m.ie11, 0.05841337700152972),
            (m.ie22, 0.06),
            (m.ie31, 0.009119225261946298),
            (m.ie33, 0.007586622998470264),
            (m.mc, 85.0),
            (m.md, 2.0),
            (m.me, 4.0),
            (m.mf, 3.0),
            (m.id11, 0.0603),
            (m.id22, 0.12),
            (m.if11, 0.1405),
            (m.if22, 0.28),
            (m.rf, 0.35),
            (m.rr, 0.3),
        ];
        for (i, (ours, theirs)) in published.iter().enumerate() {
            // Theirs are printed to 16-17 digits: agreement to a few ulps.
            assert!(
                (ours - theirs).abs() <= 4e-15 * theirs.abs().max(1.0),
                "entry {i}: {ours} vs {theirs}"
            );
        }
        // Moore's d3 is the fork offset.
        let p = Parameters::benchmark();
        assert!((offset_from_trail(p.rF, p.lam, p.c) - m.d3).abs() < 1e-16);
    }

    #[test]
    fn notes_quantities_agree_with_appendix_a() {
        let p = Parameters::benchmark();
        let n = WholeBicycle::from_benchmark(&p);
        let a = AssemblyQuantities::new(&p);
        for (ours, theirs) in [
            (n.mT, a.mT),
            (n.xT, a.xT),
            (n.zT, a.zT),
            (n.mA, a.mA),
            (n.xA, a.xA),
            (n.zA, a.zA),
            (n.uA, a.uA),
            (n.IAll, a.IAll),
            (n.angular_momentum_per_speed[0], a.SR),
            (n.angular_momentum_per_speed[1], a.SF),
            // Appendix A's totals are about the rear contact: shift ours there.
            (n.IT[0] + n.mT * n.zT * n.zT, a.ITxx),
            (n.IT[2] + n.mT * n.xT * n.xT, a.ITzz),
            (n.IT[3] - n.mT * n.xT * n.zT, a.ITxz),
        ] {
            assert!(
                (ours - theirs).abs() < 1e-12 * (1.0 + theirs.abs()),
                "{ours} vs {theirs}"
            );
        }
        assert!((mechanical_trail(p.c, p.lam) - a.mu * p.w).abs() < 1e-15);
    }

    #[test]
    fn bad_moore_geometry_is_refused() {
        let mut m = MooreParameters::from_benchmark(&Parameters::benchmark());
        m.rr = 5.0; // no tilt can put both wheels down
        let e = m.to_benchmark(None).unwrap_err().to_string();
        assert!(e.contains("d2"), "{e}");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(500))]

        #[test]
        fn round_trips_to_1e_12(p in strategies::parameters()) {
            let back = MooreParameters::from_benchmark(&p).to_benchmark(p.name.clone()).unwrap();
            prop_assert!(max_difference(&back, &p) < 1e-12, "Moore: {}", max_difference(&back, &p));
            let back = WholeBicycle::from_benchmark(&p).to_benchmark(p.name.clone()).unwrap();
            prop_assert!(max_difference(&back, &p) < 1e-12, "notes: {}", max_difference(&back, &p));
            let offset = offset_from_trail(p.rF, p.lam, p.c);
            prop_assert!((trail_from_offset(p.rF, p.lam, offset) - p.c).abs() < 1e-14);
        }
    }
}

/// File errors keep what a user needs: a syntax error names the file and the line, an
/// unreadable file keeps the operating system's error as its source.
#[test]
fn file_errors_name_the_file_and_keep_their_cause() {
    let dir = std::env::temp_dir().join(format!("bike-file-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    std::fs::write(&path, "w = 1.02\nc = = 0.08\n").unwrap();
    let e = Parameters::from_path(&path).unwrap_err().to_string();
    assert!(
        e.contains(&format!("{} (line 2)", path.display())) && e.starts_with("cannot parse TOML"),
        "{e}"
    );
    let missing = dir.join("missing.toml");
    let e = Parameters::from_path(&missing).unwrap_err();
    let source = std::error::Error::source(&e).expect("the OS error is the source");
    let io = source
        .downcast_ref::<bike_core::error::IoError>()
        .expect("an IoError");
    assert_eq!(io.get().kind(), std::io::ErrorKind::NotFound);
    assert!(
        e.to_string().contains(&missing.display().to_string()),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
