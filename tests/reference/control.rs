//! Outside control of long calls and the requests they refuse: a set cancellation flag stops
//! every long loop with `BikeError::Interrupted` (or, for a simulation, a partial run ending
//! `interrupted`); oversized or self-contradicting requests are refused before any work.

use bike_core::simulate::{Inputs, RunControl, SimOptions, SimulationEnd};
use bike_core::steady::{FamilyOptions, SteadyTurns};
use bike_core::sweep::{SweepAxis, sweep, sweep_design};
use bike_core::{BikeError, Design, LinearModel, NonlinearModel, Parameters, ReducedState};
use std::sync::atomic::AtomicBool;

fn set() -> AtomicBool {
    AtomicBool::new(true)
}

#[test]
fn a_set_flag_stops_the_eigen_sweep() {
    let model = LinearModel::new(&Parameters::benchmark()).unwrap();
    let speeds: Vec<f64> = (0..100_000).map(|i| i as f64 * 1e-4).collect();
    let flag = set();
    assert_eq!(
        model.eigen_sweep_with(&speeds, Some(&flag)),
        Err(BikeError::Interrupted)
    );
    // Short of the first check (every 4096 speeds) it finishes, as without a flag.
    assert_eq!(
        model.eigen_sweep_with(&speeds[..4000], Some(&flag)),
        model.eigen_sweep(&speeds[..4000])
    );
}

#[test]
fn a_set_flag_stops_the_families_and_the_torque_map() {
    let turns = SteadyTurns::new(&Parameters::benchmark()).unwrap();
    let flag = set();
    assert_eq!(
        turns.families_with(&FamilyOptions::default(), Some(&flag)),
        Err(BikeError::Interrupted)
    );
    assert_eq!(
        turns.torque_map_with(&[3.0, 5.0], &[5.0, -10.0], Some(&flag)),
        Err(BikeError::Interrupted)
    );
    let clear = AtomicBool::new(false);
    assert_eq!(
        turns.torque_map_with(&[3.0], &[5.0], Some(&clear)),
        turns.torque_map(&[3.0], &[5.0])
    );
}

#[test]
fn a_set_flag_ends_a_simulation_with_its_partial_run() {
    let bike = NonlinearModel::new(&Parameters::benchmark()).unwrap();
    let flag = set();
    let control = RunControl {
        cancel: Some(&flag),
        progress: None,
        ..Default::default()
    };
    let initial = ReducedState {
        lean_rate: 0.5,
        ..ReducedState::rolling(4.6, Parameters::benchmark().rR)
    };
    let run = bike
        .simulate_with(
            &initial,
            &Inputs::default(),
            &SimOptions::default(),
            &control,
        )
        .unwrap();
    assert_eq!(run.end_reason, SimulationEnd::Interrupted);
    assert!(run.end_time < SimOptions::default().duration);
    assert_eq!(run.time.last().copied(), Some(run.end_time));
}

#[test]
fn the_end_state_is_recorded_when_the_duration_is_off_the_sample_grid() {
    let bike = NonlinearModel::new(&Parameters::benchmark()).unwrap();
    let initial = ReducedState {
        lean_rate: 0.5,
        ..ReducedState::rolling(4.6, Parameters::benchmark().rR)
    };
    let run = |duration: f64, rate: f64| {
        let opts = SimOptions {
            duration,
            rate,
            ..SimOptions::default()
        };
        bike.simulate(&initial, &Inputs::default(), &opts).unwrap()
    };
    let off = run(1.05, 10.0);
    assert_eq!(off.time.len(), 12);
    assert_eq!(off.time.last().copied(), Some(1.05));
    assert_eq!(off.end_time, 1.05);
    // On the grid, no extra sample: 0, 0.1, ..., 1.0.
    assert_eq!(run(1.0, 10.0).time.len(), 11);
    // The end sample is the motion at 1.05 s: the same as a run sampled there (to the
    // integrator's tolerance, 1e-10 relative on different step sequences).
    let fine = run(1.05, 20.0);
    for k in 0..8 {
        let (a, b) = (off.q[11][k], fine.q[21][k]);
        assert!((a - b).abs() < 1e-8 * (1.0 + b.abs()), "q[{k}]: {a} vs {b}");
    }
}

#[test]
fn sweeps_refuse_oversized_grids_and_keys_that_fix_one_quantity() {
    let values = |n: usize| (0..n).map(|i| 0.05 + i as f64 * 1e-6).collect::<Vec<_>>();
    let speeds: Vec<f64> = (0..=100).map(|i| i as f64 * 0.1).collect();
    let big = [
        SweepAxis::new("c", values(5000)).unwrap(),
        SweepAxis::new("w", values(5000).iter().map(|x| x + 1.0).collect()).unwrap(),
    ];
    let err = sweep(&Parameters::benchmark(), &big, &speeds, None, None).unwrap_err();
    assert!(err.to_string().contains("limit"), "{err}");
    let road = Design::road_bike();
    for (a, b) in [
        ("trail", "c"),
        ("head_angle", "lam"),
        ("fork_offset", "head_angle"),
        ("wheelbase", "w"),
        ("rider_mass", "mB"),
    ] {
        let axes = [
            SweepAxis::new(a, vec![0.06]).unwrap(),
            SweepAxis::new(b, vec![0.5]).unwrap(),
        ];
        let err = sweep_design(&road, &axes, &speeds, None, None).unwrap_err();
        assert!(
            err.to_string().contains("fix the same quantity"),
            "{a}, {b}: {err}"
        );
    }
    // Keys that do not override each other are swept together.
    let axes = [
        SweepAxis::new("trail", vec![0.05, 0.07]).unwrap(),
        SweepAxis::new("head_angle", vec![1.2, 1.3]).unwrap(),
    ];
    assert!(sweep_design(&road, &axes, &speeds, None, None).is_ok());
}

#[test]
fn a_design_refuses_a_negative_rider() {
    let road = Design::road_bike();
    for (key, value) in [("rider_mass", -10.0), ("rider_height", -1.0)] {
        let err = road.set(key, value).unwrap_err();
        assert!(
            matches!(err, BikeError::Parameter(_)) && err.to_string().contains(key),
            "{err}"
        );
    }
    // Zero is no rider: the bicycle alone.
    let riderless = road
        .set("rider_mass", 0.0)
        .unwrap()
        .parameters(None)
        .unwrap();
    let ridden = road.parameters(None).unwrap();
    assert!((ridden.mB - riderless.mB - road.rider_mass).abs() < 1e-9);
    let err = road.set("spokes", 1.0).unwrap_err();
    assert!(matches!(err, BikeError::Input(_)) && err.to_string().contains("spokes"));
}

#[test]
fn family_steps_below_the_bound_are_refused_and_min_points_samples_finely() {
    let turns = SteadyTurns::new(&Parameters::benchmark()).unwrap();
    let small = FamilyOptions {
        max_step: FamilyOptions::MIN_STEP / 10.0,
        ..FamilyOptions::default()
    };
    assert!(
        turns
            .families(&small)
            .unwrap_err()
            .to_string()
            .contains("min_points")
    );
    let finest = FamilyOptions {
        max_step: FamilyOptions::MIN_STEP,
        ..FamilyOptions::default()
    };
    let labels = |o: &FamilyOptions| -> Vec<String> {
        turns
            .families(o)
            .unwrap()
            .into_iter()
            .map(|f| f.label)
            .collect()
    };
    assert_eq!(labels(&finest), ["B-A", "C-E", "F-K"]);
    assert_eq!(labels(&FamilyOptions::default()), ["B-A", "C-E", "F-K"]);
}

/// The gain schedule: with both actuators its gains at the grid speeds are the LQR gains of
/// the linear model designed there (the same Riccati solution, bit for bit); steer-only, the
/// lean row is zero and the closed loop `A - B K` is stable at every grid speed of the
/// riding-support schedule, walking pace included.
#[test]
fn the_gain_schedule_is_lqr_at_its_speeds() {
    use bike_core::control::{Actuators, GainSchedule};
    use bike_core::nalgebra::{Matrix2, Matrix4};
    let model = bike_core::LinearModel::new(&bike_core::Parameters::benchmark()).unwrap();
    let (q, r) = (Matrix4::identity(), Matrix2::identity());
    let speeds = [0.5, 2.0, 4.0, 7.0];
    let both = GainSchedule::lqr(&model, &speeds, &q, &r, Actuators::LeanAndSteer).unwrap();
    for (v, k) in speeds.iter().zip(both.gains()) {
        assert_eq!(*k, model.lqr(*v, &q, &r).unwrap());
        assert_eq!(both.gain(*v), *k);
    }
    let steer = GainSchedule::riding_support(&model).unwrap();
    for (&v, k) in steer.speeds().iter().zip(steer.gains()) {
        assert_eq!(k.row(0).norm(), 0.0);
        let (a, b) = model.state_space(v);
        let ev = bike_core::eigen::schur_eigenvalues(&(a - b * k), v).unwrap();
        assert!(ev.iter().all(|l| l.re < 0.0), "{v} m/s: {ev:?}");
    }
    assert!(GainSchedule::lqr(&model, &[2.0, 1.0], &q, &r, Actuators::Steer).is_err());
    assert!(GainSchedule::lqr(&model, &[], &q, &r, Actuators::Steer).is_err());
}
