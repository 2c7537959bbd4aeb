//! Yeadon's human inertia model (`bike_core::human`) against yeadon 2.0.1 itself
//! (`tests/data/yeadon/reference.json`, written by `tests/data/yeadon/make_reference.py`):
//! every rider of BicycleParameters and every sample of yeadon, in yeadon's zero
//! configuration with each of the three density sets, in each configuration file
//! BicycleParameters ships, in the configuration of yeadon's regression test that turns
//! every joint, and with the limbs not averaged; the whole body and each segment. Also the
//! numbers yeadon's own tests assert and its bad input files.
//!
//! Tolerance: 1e-10 relative. The same closed forms are evaluated in another arrangement
//! (polynomial integrals, `R I Rᵀ` products, sums in another order), so the results differ
//! by rounding only (about 1e-15 relative); a mass relative to the mass, a mass centre or
//! position relative to its largest component, an inertia relative to its largest entry, a
//! rotation matrix absolutely.

use bike_core::human::{
    Configuration, DensitySet, Formulas, Human, HumanOptions, JointAngle, MeasurementKey,
    Measurements, SegmentName,
};
use bike_core::nalgebra::{Matrix3, Vector3};
use bike_core::{Named, ParameterError, RigidBody};
use serde_json::Value;
use std::path::PathBuf;

const TOLERANCE: f64 = 1e-10;

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/yeadon")
}

fn reference() -> Value {
    let text = std::fs::read_to_string(data().join("reference.json")).expect("reference file");
    serde_json::from_str(&text).expect("valid JSON")
}

fn vector(v: &Value) -> Vector3<f64> {
    let a: Vec<f64> = v
        .as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect();
    Vector3::new(a[0], a[1], a[2])
}

fn matrix(v: &Value) -> Matrix3<f64> {
    let mut m = Matrix3::zeros();
    for i in 0..3 {
        for j in 0..3 {
            m[(i, j)] = v[i][j].as_f64().expect("number");
        }
    }
    m
}

fn density_set(name: &str) -> DensitySet {
    DensitySet::from_name(&name.to_lowercase()).expect("a density set")
}

/// The largest relative differences seen, by quantity, for the report.
#[derive(Default, Debug)]
struct Worst {
    mass: f64,
    centre: f64,
    inertia: f64,
    segment_mass: f64,
    segment_centre: f64,
    segment_inertia: f64,
    positions: f64,
    orientation: f64,
    solids: f64,
}

fn rel_vector(got: &Vector3<f64>, want: &Vector3<f64>) -> f64 {
    (got - want).abs().max() / want.abs().max()
}

fn rel_matrix(got: &Matrix3<f64>, want: &Matrix3<f64>) -> f64 {
    (got - want).abs().max() / want.abs().max()
}

/// Compare a body with the reference's `mass`, `center_of_mass` and `inertia`; the three
/// relative differences.
fn compare(got: &RigidBody, want: &Value) -> [f64; 3] {
    let mass = want["mass"].as_f64().expect("mass");
    [
        (got.mass - mass).abs() / mass,
        rel_vector(&got.centre, &vector(&want["center_of_mass"])),
        rel_matrix(&got.inertia, &matrix(&want["inertia"])),
    ]
}

/// The model of a case as the reference built it.
fn human_of(case: &Value) -> Human {
    let meas = Measurements::read(data().join(case["measurements"].as_str().expect("path")))
        .expect("a measurement file");
    let pairs: Vec<(String, f64)> = case["configuration"]
        .as_object()
        .expect("configuration")
        .iter()
        .map(|(k, v)| (k.clone(), v.as_f64().expect("angle")))
        .collect();
    let configuration =
        Configuration::from_pairs(pairs.iter().map(|(k, v)| (k.as_str(), *v))).expect("angles");
    if let Some(file) = case["configuration_file"].as_str() {
        // The file reads to the angles yeadon read from it.
        assert_eq!(
            Configuration::read(data().join(file)).expect("a configuration file"),
            configuration,
            "{file}"
        );
    }
    let options = HumanOptions {
        density: density_set(case["density_set"].as_str().expect("density set")),
        symmetric: case["symmetric"].as_bool().expect("symmetric"),
        formulas: Formulas::Yeadon,
    };
    Human::new(&meas, &configuration, &options).expect("a model")
}

#[test]
fn every_person_agrees_with_yeadon() {
    let r = reference();
    let cases = r["cases"].as_array().expect("cases");
    assert_eq!(cases.len(), 102);
    let mut worst = Worst::default();
    let mut compared = 0;
    for case in cases {
        let name = case["name"].as_str().expect("name");
        let h = human_of(case);
        let [m, c, i] = compare(&h.body(), case);
        assert!(
            m <= TOLERANCE && c <= TOLERANCE && i <= TOLERANCE,
            "{name}: mass {m:e}, centre {c:e}, inertia {i:e}"
        );
        worst.mass = worst.mass.max(m);
        worst.centre = worst.centre.max(c);
        worst.inertia = worst.inertia.max(i);
        if let Some(measured) = case["measured_mass"].as_f64() {
            assert!((h.mass() - measured).abs() <= 1e-12 * measured, "{name}");
        }
        for &segment in SegmentName::ALL {
            let want = &case["segments"][segment.name()];
            let s = h.segment(segment);
            let [m, c, i] = compare(&s.body, want);
            let p = rel_vector(&s.origin, &vector(&want["pos"]))
                .max(rel_vector(&s.end, &vector(&want["end_pos"])));
            let o = (s.orientation - matrix(&want["rot_mat"])).abs().max();
            assert!(
                m <= TOLERANCE && c <= TOLERANCE && i <= TOLERANCE,
                "{name} {segment}: mass {m:e}, centre {c:e}, inertia {i:e}"
            );
            assert!(
                p <= TOLERANCE && o <= TOLERANCE,
                "{name} {segment}: position {p:e}, orientation {o:e}"
            );
            worst.segment_mass = worst.segment_mass.max(m);
            worst.segment_centre = worst.segment_centre.max(c);
            worst.segment_inertia = worst.segment_inertia.max(i);
            worst.positions = worst.positions.max(p);
            worst.orientation = worst.orientation.max(o);
        }
        if let Some(solids) = case.get("solids").and_then(Value::as_object) {
            assert_eq!(solids.len(), 40);
            for solid in h.solids() {
                let want = &solids[solid.label];
                let [m, c, i] = compare(&solid.body, want);
                let p = rel_vector(&solid.origin, &vector(&want["pos"]))
                    .max(rel_vector(&solid.top(), &vector(&want["end_pos"])));
                let d = m.max(c).max(i).max(p);
                assert!(d <= TOLERANCE, "{name} {}: {d:e}", solid.label);
                worst.solids = worst.solids.max(d);
            }
        }
        compared += 1;
    }
    eprintln!("{compared} cases against yeadon 2.0.1, largest relative differences: {worst:#?}");
}

/// The values yeadon's own tests assert (`yeadon/tests/test_human.py`), at the precision
/// they assert them.
#[test]
fn yeadon_s_own_test_values_hold() {
    let r = reference();
    for t in r["yeadon_tests"].as_array().expect("tests") {
        let name = t["test"].as_str().expect("test");
        let meas = Measurements::read(data().join(t["measurements"].as_str().expect("path")))
            .expect("measurements");
        let configuration = match t.get("configuration").and_then(Value::as_object) {
            Some(angles) => Configuration::from_pairs(
                angles
                    .iter()
                    .map(|(k, v)| (k.as_str(), v.as_f64().expect("angle"))),
            )
            .expect("angles"),
            None => Configuration::zero(),
        };
        let options = HumanOptions {
            density: density_set(t["density_set"].as_str().expect("set")),
            formulas: Formulas::Yeadon,
            ..HumanOptions::default()
        };
        let h = Human::new(&meas, &configuration, &options).expect("model");
        let body = h.body();
        if let Some(mass) = t["mass"].as_f64() {
            let decimal = t["mass_decimal"].as_i64().unwrap_or(7) as i32;
            assert!(
                (body.mass - mass).abs() < 1.5 * 10f64.powi(-decimal),
                "{name}: {}",
                body.mass
            );
        }
        // numpy's assert_allclose: |got − want| <= atol + rtol |want|, entry by entry.
        let (atol, rtol) = (
            t["atol"].as_f64().unwrap_or(0.0),
            t["rtol"].as_f64().unwrap_or(1e-7),
        );
        let allclose =
            |got: f64, want: f64, rtol: f64| (got - want).abs() <= atol + rtol * want.abs();
        if let Some(diagonal) = t.get("inertia_diagonal") {
            let want = Matrix3::from_diagonal(&vector(diagonal));
            for (g, w) in body.inertia.iter().zip(want.iter()) {
                assert!(
                    allclose(*g, *w, rtol),
                    "{name}: {} against {want}",
                    body.inertia
                );
            }
        }
        if let Some(inertia) = t.get("inertia") {
            let want = matrix(inertia);
            for (g, w) in body.inertia.iter().zip(want.iter()) {
                assert!(
                    allclose(*g, *w, rtol),
                    "{name}: {} against {want}",
                    body.inertia
                );
            }
        }
        if let Some(centre) = t.get("center_of_mass") {
            let want = vector(centre);
            let crtol = t["center_of_mass_rtol"].as_f64().unwrap_or(rtol);
            for (g, w) in body.centre.iter().zip(want.iter()) {
                assert!(
                    allclose(*g, *w, crtol),
                    "{name}: {} against {want}",
                    body.centre
                );
            }
        }
        if let Some(z) = t.get("segment_z").and_then(Value::as_object) {
            for (key, want) in z {
                let (segment, end) = key.split_once('.').expect("segment.attribute");
                let s = h.segment(SegmentName::from_name(segment).expect("segment"));
                let got = if end == "pos" { s.origin.z } else { s.end.z };
                assert!(
                    (got - want.as_f64().unwrap()).abs() < 1.5e-7,
                    "{name} {key}: {got}"
                );
            }
        }
    }
}

/// yeadon's bad input files (its tests' `male1_badkey.txt`, …): each is refused, with a
/// message that names the key yeadon's names (or, where yeadon only counts, the key that is
/// missing).
#[test]
fn yeadon_s_bad_files_are_refused_naming_the_key() {
    let r = reference();
    let expected = [
        ("male1_badkey", "`LsLL` (line 29)", "Variable LsLL"),
        (
            "male1_badval",
            "`Ls1L` (line 29): has no value",
            "Variable Ls1L",
        ),
        (
            "male1_mcf",
            "`measurementconversionfactor`: missing",
            "measurementconversionfactor",
        ),
        ("male1_missingkey", "`Lk8w`: missing", "There should be 95"),
        ("CFG_badkey", "`invalid` (line 16)", "'invalid'"),
        (
            "CFG_badval",
            "`PTsagittalFlexion` (line 4): has no value",
            "PTsagittalFlexion",
        ),
        (
            "CFG_missingkey",
            "`TCsagittalSpinalFlexion`: missing",
            "Number of CFG variables, 20",
        ),
    ];
    let errors = r["errors"].as_array().expect("errors");
    assert_eq!(errors.len(), expected.len());
    for (e, (file, ours, theirs)) in errors.iter().zip(expected) {
        assert_eq!(e["file"], file);
        assert!(e["yeadon"].as_str().unwrap().contains(theirs), "{e}");
        let path = |k: &str| e[k].as_str().map(|p| data().join(p));
        let text = |p: &PathBuf| std::fs::read_to_string(p).unwrap();
        let (err, read) = match path("configuration") {
            Some(cfg) => (
                Configuration::parse(&text(&cfg)).unwrap_err(),
                Configuration::read(&cfg).unwrap_err(),
            ),
            None => {
                let meas = path("measurements").unwrap();
                (
                    Measurements::parse(&text(&meas)).unwrap_err(),
                    Measurements::read(&meas).unwrap_err(),
                )
            }
        };
        let message = err.to_string();
        assert!(message.contains(ours), "{file}: {message}");
        // Read from the file, the message names it too.
        assert!(read.to_string().contains(&format!("{file}.txt")), "{read}");
        eprintln!(
            "{file}: yeadon: {}\n    ours: {message}",
            e["yeadon"].as_str().unwrap()
        );
    }
}

/// yeadon's `write_measurements` and `write_CFG` output (PyYAML's dump, sorted keys, metres)
/// reads back to the same person and configuration.
#[test]
fn yeadon_s_written_files_read_back() {
    let written = Measurements::read(data().join("samples/tests/meas_output_des.txt")).unwrap();
    let original = Measurements::read(data().join("samples/male1.txt"))
        .unwrap()
        .symmetrized();
    for (a, b) in written.values().iter().zip(original.values()) {
        assert!((a - b).abs() <= 1e-15 * b, "{a} {b}");
    }
    assert_eq!(
        written.measured_mass(),
        None,
        "totalmass: -1 is no measured mass"
    );
    let c = Configuration::read(data().join("samples/tests/CFG_output_des.txt")).unwrap();
    assert_eq!(c[JointAngle::Twist], std::f64::consts::FRAC_PI_2);
    assert_eq!(c[JointAngle::CB1abduction], std::f64::consts::FRAC_PI_4);
}

/// Bad input: each error is one line naming the key and the value.
#[test]
fn bad_measurements_and_angles_name_the_key() {
    let male1 = std::fs::read_to_string(data().join("samples/male1.txt")).unwrap();
    let cases = [
        (
            male1.replace("Ls1L: 4.9", "Ls1L: -4.9"),
            "human measurement `Ls1L` (line 29): must be positive, got -4.9",
        ),
        (
            male1.replace("Ls1L: 4.9", "Ls1L: nan"),
            "human measurement `Ls1L` (line 29): must be a finite number, got NaN",
        ),
        (
            male1.replace("Ls1L: 4.9", "Ls1L: four"),
            "human measurement `Ls1L` (line 29): must be a number, got `four`",
        ),
        (
            male1.replace("Ls1L: 4.9", "Ls1Q: 4.9"),
            "human measurement `Ls1Q` (line 29): not one of yeadon's 95 measurements",
        ),
        (
            male1.replace("Ls1L: 4.9\n", ""),
            "human measurement `Ls1L`: missing (the model needs all 95 measurements)",
        ),
        (
            male1.replace("Ls1L: 4.9", "Ls1L: 4.9\nLs1L: 5"),
            "parameter `Ls1L` is given twice (line 30)",
        ),
        (
            male1.replace(
                "measurementconversionfactor :  .01",
                "measurementconversionfactor: -1",
            ),
            "human measurement `measurementconversionfactor` (line 14): must be a positive number",
        ),
        (
            male1.replace("Ls2L: 18.8", "Ls2L: 4.0"),
            "human measurement `Ls2L, Ls1L`: the solid s1 would have height Ls2L − Ls1L = -0.009",
        ),
    ];
    for (text, want) in cases {
        let e = Human::from_text(&text, None, &HumanOptions::default()).unwrap_err();
        let message = e.to_string();
        assert!(message.starts_with(want), "{message}\nwanted {want}");
        assert!(!message.contains('\n'), "{message}");
    }
    let zero: String = JointAngle::ALL
        .iter()
        .map(|a| format!("{a}: 0.0\n"))
        .collect();
    let angle_cases = [
        (
            zero.replace("twist: 0.0", "twist: 9.42"),
            "human joint angle `twist` (line 3): 9.42 rad is out of yeadon's range [-π, π]",
        ),
        (
            zero.replace("K1K2flexion: 0.0", "K1K2flexion: -0.1"),
            "human joint angle `K1K2flexion` (line 21): -0.1 rad is out of yeadon's range [0, π]",
        ),
        (
            zero.replace("tilt: 0.0", "tilt: inf"),
            "human joint angle `tilt` (line 2): must be a finite number of radians, got inf",
        ),
        (
            zero.replace("tilt: 0.0", "tilted: 0.0"),
            "human joint angle `tilted` (line 2): not one of yeadon's 21 joint angles",
        ),
        (
            zero.replace("tilt: 0.0\n", ""),
            "human joint angle `tilt`: missing",
        ),
    ];
    for (text, want) in angle_cases {
        let e = Configuration::parse(&text).unwrap_err();
        let message = e.to_string();
        assert!(message.starts_with(want), "{message}\nwanted {want}");
        assert!(matches!(e, ParameterError::HumanJointAngle { .. }), "{e:?}");
    }
    // A measurement set from values: a NaN is refused with its key.
    let mut values = *Measurements::parse(&male1).unwrap().values();
    values[MeasurementKey::La4w as usize] = f64::NAN;
    let e = Measurements::new(values, None).unwrap_err();
    assert_eq!(
        e.to_string(),
        "human measurement `La4w`: must be a finite number, got NaN"
    );
}

/// The exact formulas are the shapes': the whole body in the configuration that turns every
/// joint, by quadrature of every solid where it is (its origin, orientation, dimensions and
/// density; Gauss–Legendre over the height and the cross-section, the head in polar
/// coordinates), to 1e-12 (relative to the mass, the largest centre component and the
/// largest inertia entry: the quadratures are exact to rounding, summed over some 10⁵
/// points). yeadon's formulas differ from it in the inertia by 1e-3 or more.
#[test]
fn the_exact_body_is_the_solids_by_quadrature() {
    let r = reference();
    let crazy = r["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "Jason/crazy/Dempster")
        .expect("the crazy case");
    let angles = crazy["configuration"].as_object().unwrap();
    let configuration = Configuration::from_pairs(
        angles
            .iter()
            .map(|(k, v)| (k.as_str(), v.as_f64().unwrap())),
    )
    .unwrap();
    let meas = Measurements::read(data().join("riders/JasonYeadonMeas.txt")).unwrap();
    for symmetric in [true, false] {
        let options = HumanOptions {
            symmetric,
            formulas: Formulas::Exact,
            ..HumanOptions::default()
        };
        let exact = Human::new(&meas, &configuration, &options).unwrap();
        let by_quadrature = quadrature(exact.solids());
        let [m, c, i] = [
            (exact.mass() - by_quadrature.mass).abs() / by_quadrature.mass,
            rel_vector(&exact.body().centre, &by_quadrature.centre),
            rel_matrix(&exact.body().inertia, &by_quadrature.inertia),
        ];
        assert!(
            m < 1e-12 && c < 1e-12 && i < 1e-12,
            "symmetric {symmetric}: {m:e} {c:e} {i:e}"
        );
        let yeadon = Human::new(
            &meas,
            &configuration,
            &HumanOptions {
                formulas: Formulas::Yeadon,
                ..options
            },
        )
        .unwrap();
        let d = rel_matrix(&yeadon.body().inertia, &by_quadrature.inertia);
        assert!(d > 1e-3, "{d:e}");
        eprintln!(
            "Jason, every joint turned, symmetric {symmetric}: exact against quadrature {m:.1e} {c:.1e} {i:.1e}; yeadon's inertia differs by {d:.2e} of its largest entry, its centre by {:.2e}",
            rel_vector(&yeadon.body().centre, &by_quadrature.centre)
        );
    }
}

/// Gauss–Legendre points and weights of order `n` on `[a, b]` (Newton's method on `P_n`).
fn gauss_legendre(n: usize, a: f64, b: f64) -> Vec<(f64, f64)> {
    use std::f64::consts::PI;
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let step = p1 / dp;
                x -= step;
                if step.abs() < 1e-16 {
                    break;
                }
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            (0.5 * (b - a) * x + 0.5 * (a + b), 0.5 * (b - a) * w)
        })
        .collect()
}

/// The mass, mass centre and inertia of placed solids by quadrature of their shapes at
/// their places: each point of a solid's own frame taken to the global frame by its origin
/// and orientation, weighted by its density.
fn quadrature(solids: &[bike_core::human::Solid]) -> RigidBody {
    use bike_core::human::{Alignment, Shape};
    use std::f64::consts::PI;
    let (mut mass, mut first, mut second) = (0.0, Vector3::zeros(), Matrix3::zeros());
    for solid in solids {
        let mut add = |local: Vector3<f64>, w: f64| {
            let p = solid.origin + solid.orientation * local;
            let w = w * solid.density;
            mass += w;
            first += p * w;
            second += p * p.transpose() * w;
        };
        match solid.shape {
            Shape::Stadium(s) => {
                for (z, wz) in gauss_legendre(8, 0.0, s.height) {
                    let f = z / s.height;
                    let r = s.bottom.radius + (s.top.radius - s.bottom.radius) * f;
                    let t = s.bottom.thickness + (s.top.thickness - s.bottom.thickness) * f;
                    let mut point = |x: f64, y: f64, w: f64| {
                        let local = match s.alignment {
                            Alignment::Mediolateral => Vector3::new(x, y, z),
                            Alignment::Anteroposterior => Vector3::new(-y, x, z),
                        };
                        add(local, wz * w);
                    };
                    if t > 0.0 {
                        for (x, wx) in gauss_legendre(6, -t, t) {
                            for (y, wy) in gauss_legendre(6, -r, r) {
                                point(x, y, wx * wy);
                            }
                        }
                    }
                    // The caps: x = t + r sin θ, half-height r cos θ.
                    for (theta, wt) in gauss_legendre(30, 0.0, PI / 2.0) {
                        let half = r * theta.cos();
                        for (u, wu) in gauss_legendre(6, -1.0, 1.0) {
                            let w = wt * r * theta.cos() * wu * half;
                            point(t + r * theta.sin(), half * u, w);
                            point(-t - r * theta.sin(), half * u, w);
                        }
                    }
                }
            }
            Shape::Semiellipsoid(s) => {
                for (phi, wp) in gauss_legendre(30, 0.0, PI / 2.0) {
                    let (z, dz, rho) = (
                        s.height * phi.sin(),
                        s.height * phi.cos(),
                        s.radius * phi.cos(),
                    );
                    for (u, wu) in gauss_legendre(6, 0.0, rho) {
                        for k in 0..8 {
                            let a = 2.0 * PI * k as f64 / 8.0;
                            add(
                                Vector3::new(u * a.cos(), u * a.sin(), z),
                                wp * dz * wu * u * (2.0 * PI / 8.0),
                            );
                        }
                    }
                }
            }
        }
    }
    let c = first / mass;
    let central = second / mass - c * c.transpose();
    RigidBody::new(
        mass,
        c,
        (Matrix3::identity() * central.trace() - central) * mass,
    )
}

/// Turning the whole body (the somersault) turns the exact inertia, `I(θ) = R I(0) Rᵀ`, and
/// moves the mass centre to `R c(0)`; yeadon 2.0.1's inertia does not turn so (its
/// segments' inertias are turned the other way, `Rᵀ I R`).
#[test]
fn a_somersault_turns_the_exact_inertia() {
    let meas = Measurements::read(data().join("samples/male1.txt")).unwrap();
    let theta = 0.6;
    let turned = Configuration::zero()
        .with(JointAngle::Somersault, theta)
        .unwrap();
    let rotation = bike_core::human::euler_123([theta, 0.0, 0.0]);
    for formulas in [Formulas::Exact, Formulas::Yeadon] {
        let options = HumanOptions {
            formulas,
            ..HumanOptions::default()
        };
        let upright = Human::new(&meas, &Configuration::zero(), &options)
            .unwrap()
            .body();
        let h = Human::new(&meas, &turned, &options).unwrap().body();
        let want = upright.turned(&rotation);
        assert!(rel_vector(&h.centre, &want.centre) < 1e-14);
        let d = rel_matrix(&h.inertia, &want.inertia);
        match formulas {
            Formulas::Exact => assert!(d < 1e-14, "{d:e}"),
            Formulas::Yeadon => assert!(d > 0.05, "{d:e}"),
        }
    }
}

/// The measured mass scales every density by one factor: the mass is the measured one, the
/// mass centre does not move, the inertia scales by the factor.
#[test]
fn a_measured_mass_scales_the_densities() {
    let meas = Measurements::read(data().join("samples/male1.txt")).unwrap();
    let plain = Human::new(&meas, &Configuration::zero(), &HumanOptions::default()).unwrap();
    let scaled = Human::new(
        &meas.clone().with_measured_mass(Some(100.0)).unwrap(),
        &Configuration::zero(),
        &HumanOptions::default(),
    )
    .unwrap();
    let k = scaled.density_scale();
    assert!((k - 100.0 / plain.mass()).abs() < 1e-15 * k);
    assert!((scaled.mass() - 100.0).abs() < 1e-12);
    assert!((scaled.body().centre - plain.body().centre).norm() < 1e-15);
    assert!(rel_matrix(&scaled.body().inertia, &(plain.body().inertia * k)) < 1e-14);
    for (d, p) in scaled
        .densities()
        .iter()
        .zip(DensitySet::Dempster.densities())
    {
        assert_eq!(*d, p * k);
    }
    assert_eq!(plain.density_scale(), 1.0);
}
