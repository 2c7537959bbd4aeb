//! The nonlinear equations of motion: the two formulations against each other, against
//! Basu-Mandal et al. (2007) Table 1, against static equilibrium, and identities.

use bike_core::coordinates::{from_basu_mandal, map_motion, to_basu_mandal};
use bike_core::kinematics::coordinate::*;
use bike_core::{Method, NonlinearModel, Parameters, ReducedState, State, Torques, strategies};
use bike_tests::{basu_mandal2007, meijaard2007};
use proptest::prelude::*;

fn benchmark() -> NonlinearModel {
    NonlinearModel::new(&Parameters::benchmark()).unwrap()
}

const BM_KEYS: [&str; 9] = [
    "x", "y", "z", "theta", "psi", "phi", "psi_f", "beta_r", "beta_f",
];

fn bm_vector(v: &serde_json::Value) -> [f64; 9] {
    BM_KEYS.map(|k| v[k].as_f64().unwrap())
}

/// Largest relative difference, relative to the largest magnitude of the reference set
/// (entries near zero are compared at that scale).
fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().map(|x| x.abs()).fold(0.0, f64::max);
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / scale)
        .fold(0.0, f64::max)
}

#[test]
fn basu_mandal_table_1_accelerations() {
    let r = basu_mandal2007();
    let t = &r["table1"];
    let (q_bm, qd_bm, qdd_bm) = (
        bm_vector(&t["q"]),
        bm_vector(&t["q_dot"]),
        bm_vector(&t["q_ddot"]),
    );
    let p = Parameters::benchmark();
    let bike = benchmark();
    let (lam, rr) = (p.lam, p.rR);
    let (q, u, published_udot) =
        map_motion(|b| from_basu_mandal(b, lam, rr), &q_bm, &qd_bm, &qdd_bm);
    // Their pitch satisfies our holonomic constraint (printed to 13 digits).
    let pitch = bike.pitch(q[LEAN], q[STEER]).unwrap();
    assert!(
        (pitch - q[PITCH]).abs() < 1e-11,
        "pitch {pitch} vs {}",
        q[PITCH]
    );
    // Complete their state from the independent speeds, then compare the dependent speeds.
    let state = bike
        .state(&ReducedState {
            x: q[X],
            y: q[Y],
            yaw: q[YAW],
            lean: q[LEAN],
            steer: q[STEER],
            rear_wheel: q[REAR_WHEEL],
            front_wheel: q[FRONT_WHEEL],
            lean_rate: u[LEAN],
            steer_rate: u[STEER],
            rear_wheel_rate: u[REAR_WHEEL],
        })
        .unwrap();
    assert!(max_rel(&state.u, &u) < 1e-11, "{:?} vs {u:?}", state.u);
    for method in [Method::NewtonEuler, Method::Lagrange] {
        let a = bike
            .accelerations(&state, Torques::default(), method)
            .unwrap();
        // Back to their coordinates, z included; 13 printed digits: 1e-11 relative.
        let (_, _, ours_bm) =
            map_motion(|x| to_basu_mandal(x, lam, rr), &state.q, &state.u, &a.udot);
        for k in 0..9 {
            let rel = (ours_bm[k] - qdd_bm[k]).abs() / qdd_bm[k].abs();
            assert!(
                rel < 1e-11,
                "{method:?} {}: {} vs {} ({rel:e})",
                BM_KEYS[k],
                ours_bm[k],
                qdd_bm[k]
            );
        }
        assert!(max_rel(&a.udot, &published_udot) < 1e-11);
    }
}

#[test]
fn static_upright_normal_forces() {
    let r = meijaard2007();
    let f = &r["static_normal_forces_upright"];
    let bike = benchmark();
    let s = bike.state(&ReducedState::default()).unwrap();
    let c = bike.contact_forces(&s, Torques::default()).unwrap();
    let rear = f["rear_N"].as_f64().unwrap();
    let front = f["front_N"].as_f64().unwrap();
    assert!(((-c.rear[2]) - rear).abs() < 1e-9 * rear, "{:?}", c.rear);
    assert!(
        ((-c.front[2]) - front).abs() < 1e-9 * front,
        "{:?}",
        c.front
    );
    assert!(c.rear[0].abs() < 1e-9 && c.rear[1].abs() < 1e-9 && c.front[0].abs() < 1e-9);
}

fn random_state(bike: &NonlinearModel, x: [f64; 10]) -> Option<State> {
    bike.state(&ReducedState {
        x: x[0],
        y: x[1],
        yaw: x[2],
        lean: x[3],
        steer: x[4],
        rear_wheel: x[5],
        front_wheel: x[6],
        lean_rate: x[7],
        steer_rate: x[8],
        rear_wheel_rate: x[9],
    })
    .ok()
}

fn state_strategy() -> impl Strategy<Value = [f64; 10]> {
    (
        (
            -5.0f64..5.0,
            -5.0f64..5.0,
            -3.1f64..3.1,
            -1.0f64..1.0,
            -1.2f64..1.2,
        ),
        (
            -3.0f64..3.0,
            -3.0f64..3.0,
            -3.0f64..3.0,
            -5.0f64..5.0,
            -40.0f64..5.0,
        ),
    )
        .prop_map(|((a, b, c, d, e), (f, g, h, i, j))| [a, b, c, d, e, f, g, h, i, j])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    /// Both formulations agree to 1e-11 relative (to the largest acceleration) on random
    /// bicycles, states and torques.
    #[test]
    fn newton_euler_and_lagrange_agree(p in strategies::parameters(), x in state_strategy(),
                                       tl in -20.0f64..20.0, ts in -10.0f64..10.0) {
        let bike = NonlinearModel::new(&p).unwrap();
        let Some(s) = random_state(&bike, x) else { return Ok(()); };
        let tau = Torques { lean: tl, steer: ts };
        let ne = bike.accelerations(&s, tau, Method::NewtonEuler).unwrap();
        let la = bike.accelerations(&s, tau, Method::Lagrange).unwrap();
        let rel = max_rel(&ne.udot, &la.udot);
        prop_assert!(rel < 1e-11, "rel {rel:e}: {:?} vs {:?}", ne.udot, la.udot);
    }

    /// dE/dt along the accelerations equals the power of the input torques.
    #[test]
    fn energy_rate_is_input_power(p in strategies::parameters(), x in state_strategy(),
                                  tl in -20.0f64..20.0, ts in -10.0f64..10.0) {
        let bike = NonlinearModel::new(&p).unwrap();
        let Some(s) = random_state(&bike, x) else { return Ok(()); };
        let tau = Torques { lean: tl, steer: ts };
        for method in [Method::NewtonEuler, Method::Lagrange] {
            let a = bike.accelerations(&s, tau, method).unwrap();
            let rate = bike.energy_rate(&s, &a.udot);
            let power = tl * s.u[LEAN] + ts * s.u[STEER];
            // Scale: the size of the individual power terms of the energy balance.
            let scale = 1.0 + power.abs() + bike.energy(&s).abs() * a.udot.iter().map(|v| v.abs()).fold(0.0, f64::max) / (1.0 + s.u.iter().map(|v| v.abs()).fold(0.0, f64::max));
            prop_assert!((rate - power).abs() < 1e-10 * scale, "{method:?}: {rate} vs {power}");
        }
    }
}
