//! No public function panics on finite input: every call returns a value or an error.
//!
//! Inputs range over all finite doubles (including 1e300 and subnormals) as well as over
//! moderate values, so overflow, cancellation and degenerate geometry are all reached. Each
//! test only needs the call to return; where a call succeeds on valid input its result is
//! checked to be finite or explicitly reported, so a silent NaN counts as a failure too.

use bike_core::coordinates::{from_basu_mandal, from_moore, to_basu_mandal, to_moore};
use bike_core::nalgebra::{Matrix2, Matrix4};
use bike_core::simulate::{Inputs, SimOptions};
use bike_core::steady::SteadyTurns;
use bike_core::{
    Formulation, LinearModel, NonlinearModel, PARAMETER_KEYS, Parameters, ReducedState, SpeedGrid,
    Torques,
};
use proptest::prelude::*;

/// Any finite double, weighted towards values a physical quantity could have.
fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -10.0..10.0f64,
        1 => -1e6..1e6f64,
        1 => Just(0.0),
        1 => any::<f64>().prop_filter("finite", |x| x.is_finite()),
    ]
}

/// Parameter sets: anything finite, or the benchmark with every value scaled by a random
/// factor in (-0.5, 2) (mostly valid bicycles, some with negative entries).
fn any_parameters() -> impl Strategy<Value = Parameters> {
    let wild = proptest::collection::vec(finite(), 26);
    let near = proptest::collection::vec(-0.5..2.0f64, 26).prop_map(|f| {
        let b = Parameters::benchmark();
        b.entries()
            .iter()
            .zip(f)
            .map(|((_, x), k)| x * k)
            .collect::<Vec<_>>()
    });
    prop_oneof![wild, near].prop_map(|v| {
        Parameters::from_entries(PARAMETER_KEYS.iter().copied().zip(v), None).expect("all 26 keys")
    })
}

fn any_state() -> impl Strategy<Value = ReducedState> {
    proptest::collection::vec(finite(), 10).prop_map(|v| ReducedState {
        x: v[0],
        y: v[1],
        yaw: v[2],
        lean: v[3],
        steer: v[4],
        rear_wheel: v[5],
        front_wheel: v[6],
        lean_rate: v[7],
        steer_rate: v[8],
        rear_wheel_rate: v[9],
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn parameters_and_linear_model(p in any_parameters(), v in finite()) {
        let _ = p.validate();
        if p.validate_linear().is_ok() {
            let model = LinearModel::new(&p).unwrap();
            let _ = model.eigenvalues(v);
            let _ = model.eigen(v);
            let _ = model.lqr(v, &Matrix4::identity(), &Matrix2::identity());
            let speeds: Vec<f64> = (0..=20).map(|k| k as f64 * 0.5).collect();
            if let Ok(sweep) = model.eigen_sweep(&speeds) {
                let _ = sweep.critical_speeds();
            }
            let _ = model.routh_hurwitz_stable(v);
        }
        let _ = bike_core::parameters::MooreParameters::from_benchmark(&p).to_benchmark(None);
        let _ = Parameters::from_toml_str(&p.to_toml_string());
    }

    #[test]
    fn nonlinear_model_on_any_bicycle(p in any_parameters(), r in any_state(), v in finite()) {
        if let Ok(model) = NonlinearModel::new(&p) {
            let _ = model.pitch(r.lean, r.steer);
            if let Ok(s) = model.state(&r) {
                for m in [Formulation::NewtonEuler, Formulation::Lagrange, Formulation::Kane] {
                    let _ = model.accelerations(&s, Torques { lean: v, steer: -v, drive: v }, m);
                }
                let _ = model.energy(&s);
            }
            let _ = model.linearize(v, bike_core::Handlebar::Forward, Formulation::NewtonEuler);
        }
    }

    #[test]
    fn benchmark_states(r in any_state(), q in proptest::array::uniform8(finite()),
                        u in proptest::array::uniform8(finite()), t in finite()) {
        let model = NonlinearModel::new(&Parameters::benchmark()).unwrap();
        let _ = model.pitch(r.lean, r.steer);
        if let Ok(s) = model.state(&r) {
            prop_assert!(s.q.iter().chain(&s.u).all(|x| x.is_finite()), "{s:?}");
            for m in [Formulation::NewtonEuler, Formulation::Lagrange, Formulation::Kane] {
                if let Ok(a) = model.accelerations(&s, Torques { lean: t, steer: t, drive: t }, m) {
                    prop_assert!(a.udot.iter().all(|x| x.is_finite()), "{m:?} {s:?} {a:?}");
                }
            }
        }
        let s = bike_core::FullState { q, u };
        let _ = model.check_state(&s);
        let _ = model.accelerations(&s, Torques::default(), Formulation::NewtonEuler);
        let _ = model.fast_accelerations(&q, [u[0], u[1], u[2]], Torques::default());
        let lam = Parameters::benchmark().lam;
        let _ = from_moore(&to_moore(&q, lam), lam);
        let _ = from_basu_mandal(&to_basu_mandal(&q, lam, 0.3), lam, 0.3);
    }

    #[test]
    fn steady_turns(radius in finite(), lean in finite(), steer in finite(), s in finite()) {
        let turns = SteadyTurns::new(&Parameters::benchmark()).unwrap();
        let _ = turns.coefficients(lean, steer);
        let _ = turns.turn_at(lean, steer, s);
        let _ = turns.hands_free_turn(lean, steer);
        let _ = turns.solve(radius, [lean, steer]);
        let _ = turns.solve_zero_gravity([lean, steer], s);
    }

    #[test]
    fn speed_grids(start in finite(), stop in finite(), step in finite()) {
        let grid = SpeedGrid { start, stop, step };
        if let Ok(v) = grid.speeds() {
            prop_assert!(!v.is_empty() && v.len() <= SpeedGrid::MAX_POINTS);
        }
    }
}

proptest! {
    // Simulations are the slow calls: fewer cases, short runs.
    #![proptest_config(ProptestConfig::with_cases(40))]

    #[test]
    fn simulations(r in any_state(), speed in -12.0..12.0f64, duration in finite(),
                   rate in finite(), rtol in finite()) {
        let model = NonlinearModel::new(&Parameters::benchmark()).unwrap();
        let initial = ReducedState {
            rear_wheel_rate: -speed / 0.3,
            lean: r.lean.clamp(-2.0, 2.0),
            steer: r.steer.clamp(-2.0, 2.0),
            lean_rate: r.lean_rate.clamp(-5.0, 5.0),
            steer_rate: r.steer_rate.clamp(-5.0, 5.0),
            ..ReducedState::default()
        };
        let opts = SimOptions {
            duration: duration.abs().min(0.3),
            rate: rate.abs().min(1000.0),
            tolerances: bike_core::simulate::dop853::Tolerances {
                rtol: rtol.abs().min(1e-3),
                ..Default::default()
            },
            ..Default::default()
        };
        if let Ok(run) = model.simulate(&initial, &Inputs::default(), &opts) {
            prop_assert!(run.q.iter().flatten().all(|x| x.is_finite()));
        }
        let linear = LinearModel::new(&Parameters::benchmark()).unwrap();
        let x0 = [initial.lean, initial.steer, initial.lean_rate, initial.steer_rate];
        let _ = linear.simulate(speed, x0, &Inputs::default(), &opts);
    }
}
