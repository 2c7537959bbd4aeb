//! Exact linearization of both nonlinear formulations against the closed-form canonical
//! matrices, Basu-Mandal et al. (2007) eqs. (6.1)–(6.2), and the reversed-handlebar capsize
//! speed.

use bike_core::{
    CanonicalMatrices, Crossing, Formulation, Handlebar, LinearModel, NonlinearModel, Parameters,
    SpeedGrid, canonical_matrices,
};
use bike_tests::basu_mandal2007;
use bike_tests::strategies;
use proptest::prelude::*;

/// Largest entry-wise difference relative to the largest entry of each closed-form matrix.
fn matrices_agree(a: &CanonicalMatrices, b: &CanonicalMatrices, tol: f64) -> Result<(), String> {
    for (name, x, y) in [
        ("M", a.m, b.m),
        ("C1", a.c1, b.c1),
        ("K0", a.k0, b.k0),
        ("K2", a.k2, b.k2),
    ] {
        let scale = y.abs().max().max(1e-300);
        let rel = (x - y).abs().max() / scale;
        if rel > tol {
            return Err(format!("{name}: {x} vs {y} (rel {rel:e})"));
        }
    }
    Ok(())
}

#[test]
fn benchmark_linearization_equals_closed_form() {
    let p = Parameters::benchmark();
    let bike = NonlinearModel::new(&p).unwrap();
    let closed = canonical_matrices(&p);
    let model = LinearModel::new(&p).unwrap();
    for method in [
        Formulation::NewtonEuler,
        Formulation::Lagrange,
        Formulation::Kane,
    ] {
        for v in [0.0, 3.0, 5.0, 10.0] {
            let lin = bike.linearize(v, Handlebar::Forward, method).unwrap();
            matrices_agree(&lin.matrices, &closed, 1e-10).unwrap();
            let (a, b) = model.state_space(v);
            assert!(
                (lin.a - a).abs().max() < 1e-10 * a.abs().max(),
                "{method:?} v = {v}"
            );
            assert!((lin.b - b).abs().max() < 1e-10 * b.abs().max());
            assert_eq!(lin.pitch, 0.0);
        }
    }
}

#[test]
fn basu_mandal_straight_motion_equations() {
    // Eqs. (6.1)-(6.2), printed to 5 decimals, in lean-left/steer-left perturbations; the
    // linear equations are invariant under negating both, so they compare with ours directly.
    let r = basu_mandal2007();
    assert!(
        r["straight_motion_linearized"]["form"][0]
            .as_str()
            .unwrap()
            .contains("0.10552")
    );
    let bike = NonlinearModel::new(&Parameters::benchmark()).unwrap();
    for v in [0.0, 1.0, 4.0] {
        let a = bike
            .linearize(v, Handlebar::Forward, Formulation::NewtonEuler)
            .unwrap()
            .a;
        let expected = [
            (2, 0, 9.48977),
            (2, 1, -(0.57152 + 0.89120 * v * v)),
            (2, 2, -0.10552 * v),
            (2, 3, -0.33052 * v),
            (3, 0, 11.71948),
            (3, 1, 30.90875 - 1.97172 * v * v),
            (3, 2, 3.67681 * v),
            (3, 3, -3.08487 * v),
        ];
        for (i, j, e) in expected {
            let tol = 5e-6 * (1.0 + v * v);
            assert!(
                (a[(i, j)] - e).abs() < tol,
                "v = {v}: A[{i}][{j}] = {} vs {e}",
                a[(i, j)]
            );
        }
    }
}

#[test]
fn reversed_handlebar_capsize_speed() {
    let r = basu_mandal2007();
    let published = r["special_points"]["C_capsize_speed_HR_m_per_s"]
        .as_f64()
        .unwrap();
    let p = Parameters::benchmark();
    let bike = NonlinearModel::new(&p).unwrap();
    for method in [Formulation::NewtonEuler, Formulation::Lagrange] {
        let lin = bike.linearize(0.0, Handlebar::Reversed, method).unwrap();
        assert!(
            lin.pitch.abs() > 1e-3,
            "the reversed fork changes the pitch"
        );
        let model = lin.model(p.g);
        let speeds = "0:12:0.01".parse::<SpeedGrid>().unwrap().speeds().unwrap();
        let c = model
            .eigen_sweep(&speeds)
            .unwrap()
            .critical_speeds()
            .unwrap();
        let capsize = c
            .changes
            .iter()
            .filter(|ch| ch.crossing == Crossing::Real && !ch.becomes_stable)
            .map(|ch| ch.speed)
            .find(|s| (s - published).abs() < 0.01)
            .unwrap_or_else(|| {
                panic!(
                    "{method:?}: no real crossing near {published}: {:?}",
                    c.changes
                )
            });
        // Printed to 4 decimals.
        assert!((capsize - published).abs() < 5e-5, "{method:?}: {capsize}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn random_bicycles_linearize_to_the_closed_form(p in strategies::parameters()) {
        let bike = NonlinearModel::new(&p).unwrap();
        let closed = canonical_matrices(&p);
        for method in [Formulation::NewtonEuler, Formulation::Lagrange] {
            let lin = bike.linearize(4.0, Handlebar::Forward, method).unwrap();
            if let Err(e) = matrices_agree(&lin.matrices, &closed, 1e-10) {
                return Err(TestCaseError::fail(format!("{method:?}: {e}")));
            }
        }
    }
}
