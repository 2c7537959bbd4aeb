//! Riders seated on measured bicycles (`bike_core::rider`) against BicycleParameters 1.5.2's
//! `Bicycle(bike, forceRawCalc=True).add_rider(rider, reCalc=True)`, for every rider and
//! bicycle for which BicycleParameters ships a configuration file
//! (`tests/data/bicycleparameters/riders/reference.json`, written by its `make_reference.py`).
//!
//! BicycleParameters builds the body with yeadon 2.0.1, so the comparison uses yeadon's
//! formulas ([`Formulas::Yeadon`]). Tolerance 1e-8 relative (a parameter to its own size,
//! an inertia entry to the tensor's largest): BicycleParameters' `fsolve` stops within 1e-9 rad
//! of the exact root (its reference records the difference), which moves the parameters by
//! up to 1.2e-9; against the exact root that its script polishes, the agreement is 1e-12.
//! The one pair whose grips are out of reach (Jason on the Stratos, where `fsolve` gives up
//! and BicycleParameters uses its last iterate anyway) must be refused, naming the reach.
//!
//! Independently of BicycleParameters: the seated body's hands are on the grips and its
//! feet on the bottom bracket (the positions of Yeadon's segments, not the seating's own
//! equations), and the bicycle's standard deviations after the rider is added equal
//! BicycleParameters' (its uncertainties propagated through the combination).

use bike_core::bench::{BenchMeasurements, Uncertainty};
use bike_core::human::{Formulas, HumanOptions, SegmentName};
use bike_core::nalgebra::Vector3;
use bike_core::parameters::PARAMETER_KEYS;
use bike_core::rider::{Rider, seating::yeadon_to_benchmark};
use serde_json::Value;
use std::path::PathBuf;

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/bicycleparameters/riders")
}

fn reference() -> Value {
    let text = std::fs::read_to_string(data().join("reference.json")).expect("reference file");
    serde_json::from_str(&text).expect("valid JSON")
}

fn yeadon() -> HumanOptions {
    HumanOptions {
        formulas: Formulas::Yeadon,
        ..HumanOptions::default()
    }
}

/// The bench file and the rider of one pair of the reference.
fn pair(case: &Value) -> (BenchMeasurements, Rider) {
    let files = &case["files"];
    let path = |k: &str| data().join(files[k].as_str().expect("a path"));
    let text = std::fs::read_to_string(path("bicycle_measurements")).expect("bench file");
    let bench = BenchMeasurements::parse(&text).expect("bench measurements");
    let rider = Rider::read(
        path("yeadon_measurements"),
        Some(path("yeadon_configuration")),
        &yeadon(),
    )
    .expect("rider");
    (bench, rider)
}

fn relative(got: f64, want: f64, scale: f64) -> f64 {
    (got - want).abs() / scale.max(want.abs())
}

#[test]
fn seated_riders_agree_with_bicycleparameters() {
    let r = reference();
    let mut worst: f64 = 0.0;
    let mut worst_polished: f64 = 0.0;
    let mut seated = 0;
    for (name, case) in r["results"].as_object().expect("results") {
        let (bench, rider) = pair(case);
        if !case["converged"].as_bool().expect("converged") {
            let e = rider.seat_on(&bench).unwrap_err().to_string();
            assert!(
                e.starts_with("cannot seat the rider: the rider cannot reach the grips"),
                "{name}: {e}"
            );
            assert!(!e.contains('\n'));
            continue;
        }
        let s = rider.seat_on(&bench).expect(name);
        assert!(
            s.seating.residual < 1e-12,
            "{name}: {:e}",
            s.seating.residual
        );
        let after = &case["bicycle_after"];
        let p = &s.parameters;
        let inertia_scale = ["IBxx", "IByy", "IBzz"]
            .iter()
            .map(|k| after[k]["nominal"].as_f64().unwrap().abs())
            .fold(0.0, f64::max);
        for key in PARAMETER_KEYS {
            let want = after[key]["nominal"].as_f64().expect(key);
            let scale = if key.starts_with("IB") {
                inertia_scale
            } else {
                0.0
            };
            let d = relative(p.get(key).unwrap(), want, scale);
            assert!(
                d < 1e-8,
                "{name}: {key} = {} vs {want}: {d:e}",
                p.get(key).unwrap()
            );
            worst = worst.max(d);
        }
        // The rider alone against BicycleParameters' exact root.
        let polished = &case["solver_tolerance_effect"]["rider_at_polished_root"];
        let b = &s.body;
        let [xx, yy, zz, xz] = b.planar_inertia();
        for (key, got) in [
            ("mB", b.mass),
            ("xB", b.centre.x),
            ("zB", b.centre.z),
            ("IBxx", xx),
            ("IByy", yy),
            ("IBzz", zz),
            ("IBxz", xz),
        ] {
            let want = polished[key].as_f64().expect(key);
            let scale = if key.starts_with("IB") {
                xx.max(yy)
            } else {
                0.0
            };
            let d = relative(got, want, scale);
            assert!(d < 1e-11, "{name}: rider {key} = {got} vs {want}: {d:e}");
            worst_polished = worst_polished.max(d);
        }
        // The solved angles against BicycleParameters' (fsolve's).
        let angles = &case["joint_angles"]["cfg"];
        for (key, got) in s.seating.angles.configuration_entries() {
            let want = angles[key].as_f64().expect(key);
            assert!((got - want).abs() < 1e-8, "{name}: {key} = {got} vs {want}");
        }
        seated += 1;
    }
    assert_eq!(seated, 7);
    eprintln!(
        "seated riders: parameters {worst:.1e}, rider at the exact root {worst_polished:.1e}"
    );
}

/// The seated body as Yeadon's segments place it: the base of each thumb (the far end of
/// the forearm-hand's wrist-to-thumb solid) on its grip, each heel level (the far end of
/// the foot's first solid) on the bottom bracket's side view point, the pelvis at the seat.
#[test]
fn seated_hands_and_feet_are_on_the_grips_and_the_bottom_bracket() {
    let r = reference();
    for formulas in [Formulas::Yeadon, Formulas::Exact] {
        for (name, case) in r["results"].as_object().expect("results") {
            if !case["converged"].as_bool().unwrap() {
                continue;
            }
            let (bench, _) = pair(case);
            let files = &case["files"];
            let path = |k: &str| data().join(files[k].as_str().unwrap());
            let rider = Rider::read(
                path("yeadon_measurements"),
                Some(path("yeadon_configuration")),
                &HumanOptions {
                    formulas,
                    ..HumanOptions::default()
                },
            )
            .unwrap();
            let s = rider.seat_on(&bench).unwrap();
            let to_bicycle = |p: &Vector3<f64>| s.seating.points.seat + yeadon_to_benchmark() * p;
            let solids = |seg| s.human.solids_of(seg);
            // Limb solids have their bottom face at the far end: the hand's a4 (third solid of
            // A2) ends at the base of the thumb, the foot's j5 (third of J2) at heel level.
            for (seg, grip) in [
                (SegmentName::A2, s.seating.points.left_grip),
                (SegmentName::B2, s.seating.points.right_grip),
            ] {
                let thumb = to_bicycle(&solids(seg)[2].origin);
                assert!(
                    (thumb - grip).norm() < 1e-11,
                    "{name} {seg:?}: {thumb} vs {grip}"
                );
            }
            for seg in [SegmentName::J2, SegmentName::K2] {
                let heel = to_bicycle(&solids(seg)[2].origin);
                let bb = s.seating.points.bottom_bracket;
                assert!(
                    (heel.x - bb.x).abs() < 1e-11 && (heel.z - bb.z).abs() < 1e-11,
                    "{name} {seg:?}: {heel} vs {bb}"
                );
            }
        }
    }
}

/// BicycleParameters carries the bicycle's uncertainties through the combination with the
/// (exact) rider: the standard deviations of the combined rear frame equal ours.
#[test]
fn the_bicycle_s_uncertainty_is_carried_through_the_rider() {
    let r = reference();
    let mut compared = 0;
    for (name, case) in r["results"].as_object().expect("results") {
        if !case["converged"].as_bool().unwrap() {
            continue;
        }
        let (bench, rider) = pair(case);
        let s = rider.seat_on(&bench).unwrap();
        let u0 = Uncertainty::from_bench(&bench).unwrap();
        let u = u0.with_rear_frame_addition(&s.bicycle, &s.body);
        // Where the bicycle's own standard deviations already agree with BicycleParameters'
        // (bench files with the `w`, `gamma`, `f` geometry; for the `h`, `d` geometry they
        // differ, docs/measured-parameters.md says why), the combined ones must too.
        let before_agrees = PARAMETER_KEYS.iter().zip(u0.sigma()).all(|(key, s)| {
            let want = case["bicycle_before"][key]["std"].as_f64().expect(key);
            (s - want).abs() <= 1e-9 * want
        });
        let sigma = u.sigma();
        let after = &case["bicycle_after"];
        for (k, key) in PARAMETER_KEYS.iter().enumerate() {
            let want = after[key]["std"].as_f64().expect(key);
            let d = (sigma[k] - want).abs() / want.max(1e-300);
            if before_agrees {
                assert!(
                    d < 1e-9,
                    "{name}: sigma {key} = {} vs {want}: {d:e}",
                    sigma[k]
                );
                compared += 1;
            }
        }
        // Sampled inputs at their nominal values give the combined parameters back.
        let nominal: Vec<f64> = u.inputs.iter().map(|i| i.value).collect();
        let back = u.parameters_at(&s.parameters, &nominal).unwrap();
        for (a, b) in back.values().iter().zip(s.parameters.values()) {
            assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0));
        }
    }
    eprintln!("standard deviations compared: {compared}");
    assert!(compared >= 2 * 26, "{compared}");
}
