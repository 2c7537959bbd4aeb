//! Canonical matrices against the benchmark paper, and properties on random bicycles.

use bike_core::{LinearModel, Parameters, canonical_matrices};
use bike_tests::strategies;
use bike_tests::{matrix2, meijaard2007};
use proptest::prelude::*;

/// Published matrices are printed to 14 significant digits; our closed forms differ from
/// them only by round-off in the last printed digit, so 1e-13 relative to the largest entry
/// of each matrix (entries that are exactly zero must be exactly zero).
#[test]
fn benchmark_canonical_matrices_equal_the_published_ones() {
    let r = meijaard2007();
    let c = canonical_matrices(&Parameters::benchmark());
    for (name, ours) in [("M", c.m), ("C1", c.c1), ("K0", c.k0), ("K2", c.k2)] {
        let published = matrix2(&r["canonical"][name]);
        for i in 0..2 {
            for j in 0..2 {
                let (a, b) = (ours[(i, j)], published[i][j]);
                if b == 0.0 {
                    assert_eq!(a, 0.0, "{name}[{i}][{j}]");
                } else {
                    let rel = (a - b).abs() / b.abs();
                    assert!(rel < 1e-13, "{name}[{i}][{j}]: {a} vs {b}, rel {rel:e}");
                }
            }
        }
    }
}

#[test]
fn state_space_reproduces_the_second_order_equations() {
    let model = LinearModel::new(&Parameters::benchmark()).unwrap();
    let v = 3.7;
    let (a, b) = model.state_space(v);
    let x = bike_core::nalgebra::Vector4::new(0.1, -0.2, 0.3, 0.05);
    let f = bike_core::nalgebra::Vector2::new(1.5, -0.4);
    let xdot = a * x + b * f;
    let q = x.fixed_rows::<2>(0).into_owned();
    let qd = x.fixed_rows::<2>(2).into_owned();
    let qdd = xdot.fixed_rows::<2>(2).into_owned();
    let residual = model.matrices.m * qdd + model.damping(v) * qd + model.stiffness(v) * q - f;
    assert!(residual.norm() < 1e-13, "{residual}");
    assert_eq!(xdot.fixed_rows::<2>(0), qd);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn mass_matrix_is_symmetric_positive_definite(p in strategies::parameters()) {
        prop_assert!(p.validate().is_ok());
        let c = canonical_matrices(&p);
        prop_assert_eq!(c.m[(0, 1)], c.m[(1, 0)]);
        prop_assert_eq!(c.k0[(0, 1)], c.k0[(1, 0)]);
        let eig = c.m.symmetric_eigen();
        prop_assert!(eig.eigenvalues.iter().all(|&l| l > 0.0), "{:?}", eig.eigenvalues);
    }

    #[test]
    fn characteristic_polynomial_vanishes_at_the_eigenvalues(p in strategies::parameters(), v in 0.0f64..12.0) {
        let model = LinearModel::new(&p).unwrap();
        let a = model.characteristic_polynomial(v);
        for l in model.eigenvalues(v).unwrap() {
            let value = a.iter().rev().fold(bike_core::C64::new(0.0, 0.0), |acc, &c| acc * l + c);
            let scale = a.iter().enumerate().map(|(k, c)| c.abs() * l.norm().powi(k as i32)).sum::<f64>();
            prop_assert!(value.norm() <= 1e-12 * scale, "p({l}) = {value}, scale {scale}");
        }
    }
}

/// Gyroscopic options: scaling the spin terms equals scaling the wheels' polar moments (the
/// only place they enter), gyros held at the speed v0 give the normal model at v = v0, and
/// the benchmark with its gyroscopic effects cancelled has no self-stable speed up to 20 m/s
/// (the first special case of Papadopoulos' lean and steer notes).
#[test]
fn gyroscopic_options() {
    use bike_core::{Gyroscopic, SpeedGrid};
    let p = Parameters::benchmark();
    for f in [0.25, 0.5, 1.0] {
        let mut q = p.clone();
        q.IRyy *= f;
        q.IFyy *= f;
        let direct = LinearModel::new(&q).unwrap();
        let scaled = LinearModel::with_gyroscopic(&p, Gyroscopic::Scaled(f)).unwrap();
        for v in [0.0, 2.0, 7.0] {
            let (a, _) = direct.state_space(v);
            let (b, _) = scaled.state_space(v);
            assert!(
                (a - b).abs().max() < 1e-12 * a.abs().max(),
                "f = {f}, v = {v}"
            );
        }
    }
    let normal = LinearModel::new(&p).unwrap();
    let held = LinearModel::with_gyroscopic(&p, Gyroscopic::ConstantAt(5.0)).unwrap();
    let (a, _) = normal.state_space(5.0);
    let (b, _) = held.state_space(5.0);
    assert!((a - b).abs().max() < 1e-12 * a.abs().max());
    let (a, _) = normal.state_space(3.0);
    let (b, _) = held.state_space(3.0);
    assert!((a - b).abs().max() > 1e-3, "away from v0 the models differ");
    let speeds = "0:20:0.01".parse::<SpeedGrid>().unwrap().speeds().unwrap();
    let cancelled = LinearModel::with_gyroscopic(&p, Gyroscopic::Scaled(0.0)).unwrap();
    let c = cancelled
        .eigen_sweep(&speeds)
        .unwrap()
        .critical_speeds()
        .unwrap();
    assert!(
        c.stable_speed_ranges.is_empty(),
        "{:?}",
        c.stable_speed_ranges
    );
    for v in [2.0, 5.0, 10.0, 20.0] {
        assert!(!cancelled.routh_hurwitz_stable(v), "v = {v}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// The one-degree-of-freedom reductions (steer prescribed by lean, lean held) are stable
    /// exactly when both roots of their quadratic have negative real parts, and those roots
    /// satisfy the equation.
    #[test]
    fn reduced_equations_verdicts_match_their_roots(p in strategies::parameters(), v in 0.0f64..12.0, gain in -2.0f64..2.0) {
        let model = LinearModel::new(&p).unwrap();
        for eq in [model.prescribed_steer(gain, v), model.lean_held(v)] {
            let roots = eq.roots();
            for s in roots {
                let r = s * s * eq.m + s * eq.c + eq.k;
                prop_assert!(r.norm() < 1e-9 * (eq.m.abs() * s.norm_sqr() + eq.c.abs() * s.norm() + eq.k.abs()));
            }
            let max_re = roots.iter().map(|s| s.re).fold(f64::NEG_INFINITY, f64::max);
            if max_re.abs() > 1e-9 {
                prop_assert_eq!(eq.is_stable(), max_re < 0.0);
            }
        }
    }
}

/// With the lean held (a tricycle) the benchmark's hands-free steer is stable at speed:
/// M22 > 0, v C22 > 0 and K22 = g K0_22 + v² K2_22 > 0 once v² K2_22 beats g |K0_22|.
#[test]
fn tricycle_steer_is_stable_at_speed() {
    let model = LinearModel::new(&Parameters::benchmark()).unwrap();
    assert!(!model.lean_held(0.5).is_stable());
    assert!(model.lean_held(5.0).is_stable());
    // The threshold speed is sqrt(-g K0_22 / K2_22).
    let m = model.matrices;
    let v_star = (-model.g * m.k0[(1, 1)] / m.k2[(1, 1)]).sqrt();
    assert!(
        !model.lean_held(0.999 * v_star).is_stable() && model.lean_held(1.001 * v_star).is_stable()
    );
}

#[test]
fn steer_torque_responses_from_rest() {
    use bike_core::nalgebra::Vector2;
    use bike_core::simulate::{Inputs, Signal, SimOptions};
    // The steer response of the linear model to a step and to a ramp of steer torque from
    // rest (the notes' third special analysis), against two identities: the initial
    // acceleration `M q'' = f` and, inside the stable speed range, the static response
    // `K(v) q = f` it settles to.
    let model = LinearModel::new(&Parameters::benchmark()).unwrap();
    let v = 5.0; // stable (4.29 to 6.02 m/s)
    let torque = 0.5;
    for steer in [
        Signal::Step {
            start: 0.0,
            value: torque,
        },
        Signal::Ramp {
            start: 0.0,
            end: 1.0,
            value: torque,
        },
    ] {
        let inputs = Inputs {
            lean: Signal::Constant(0.0),
            steer,
            ..Default::default()
        };
        let opts = SimOptions {
            // The slowest mode decays at 0.32/s at 5 m/s: after 80 s it is below 1e-11.
            duration: 80.0,
            rate: 1000.0,
            ..Default::default()
        };
        let run = model.simulate(v, [0.0; 4], &inputs, &opts).unwrap();
        let settled = model
            .stiffness(v)
            .lu()
            .solve(&Vector2::new(0.0, torque))
            .unwrap();
        let last = run.state.last().unwrap();
        assert!(
            (last[0] - settled[0]).abs() < 1e-8 && (last[1] - settled[1]).abs() < 1e-8,
            "{:?} vs {settled:?}",
            &last[..2]
        );
        // Settled: at rest in lean and steer rates.
        assert!(last[2].abs() < 1e-8 && last[3].abs() < 1e-8);
        if let Signal::Step { .. } = inputs.steer {
            // Over the first millisecond the rates grow as q'' t + q''' t²/2, with
            // M q'' = f and M q''' = -v C1 q'' from rest.
            let m = model.matrices.m;
            let qdd = m.lu().solve(&Vector2::new(0.0, torque)).unwrap();
            let qddd = m.lu().solve(&(-(model.damping(v) * qdd))).unwrap();
            let (t1, x1) = (run.time[1], run.state[1]);
            for k in 0..2 {
                let expected = qdd[k] + 0.5 * qddd[k] * t1;
                let got = x1[2 + k] / t1;
                assert!(
                    (got - expected).abs() < 1e-3 * expected.abs(),
                    "rate {k}: {got} vs {expected}"
                );
            }
        }
    }
}
