//! Moore's (2012) leaning-rider bicycle (`bike_core::rider_lean`) against BicycleParameters
//! 1.5.2's `MooreRiderLean2012Model` on its set `mooreriderlean2012_browser_jason`
//! (`tests/data/bicycleparameters/rider_lean/reference.json` and
//! `tests/data/bicycleparameters/yaml/mooreriderlean2012-browserjason.yml`, written by
//! `tests/data/bicycleparameters/rider_lean/make_reference.py`), against the Whipple model
//! with the lean locked, and the closed form against the nonlinear model's exact
//! linearization.
//!
//! Tolerances: BicycleParameters' matrices are its SymPy-generated expressions evaluated in
//! double precision, ours the closed form, so they agree to round-off: 1e-10 of the largest
//! entry of each matrix. The locked model's matrices are the Whipple matrices of the bicycle
//! without the upper body plus its part, against Meijaard et al.'s closed form of the
//! combined rear frame: round-off, 1e-12 relative. Dual numbers differentiate exactly, so
//! the linearization agrees with the closed form to round-off too: 1e-10 relative.

use bike_core::nalgebra::DMatrix;
use bike_core::rider_lean::{
    LeanMode, MooreRiderLean2012, RIDER_LEAN, RIDER_LEAN_KEYS, RiderLeanModel, RiderLeanNonlinear,
};
use bike_core::{C64, Formulation, LinearModel, NonlinearModel, ReducedState, Torques};
use serde_json::Value;
use std::path::PathBuf;

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/bicycleparameters")
}

fn reference() -> Value {
    let text = std::fs::read_to_string(data().join("rider_lean/reference.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn yaml_path() -> PathBuf {
    data().join("yaml/mooreriderlean2012-browserjason.yml")
}

fn matrix(v: &Value) -> DMatrix<f64> {
    let rows = v.as_array().unwrap();
    let cols = rows[0].as_array().unwrap().len();
    DMatrix::from_fn(rows.len(), cols, |i, j| rows[i][j].as_f64().unwrap())
}

/// The set with the joint of a reference entry.
fn with_joint(joint: &Value) -> MooreRiderLean2012 {
    let mut p = MooreRiderLean2012::read(yaml_path()).unwrap();
    p.k9 = joint["k9"].as_f64().unwrap();
    p.c9 = joint["c9"].as_f64().unwrap();
    p
}

/// Largest entry-wise difference relative to the largest entry of `theirs`.
fn relative(ours: &DMatrix<f64>, theirs: &DMatrix<f64>) -> f64 {
    (ours - theirs).amax() / theirs.amax()
}

#[test]
fn the_yaml_set_is_bicycleparameters_set_and_reads_back_exactly() {
    let text = std::fs::read_to_string(yaml_path()).unwrap();
    let p = MooreRiderLean2012::from_yaml_str(&text).unwrap();
    assert_eq!(p, MooreRiderLean2012::browser_jason());
    // Written as BicycleParameters' to_yaml writes it, byte for byte.
    assert_eq!(p.to_yaml_string(), text);
    let r = reference();
    // The same decimals, but serde_json's default float parser (without its
    // `float_roundtrip` feature) may round the last bit the other way: one ulp.
    for key in RIDER_LEAN_KEYS {
        let (ours, theirs) = (p.get(key).unwrap(), r["parameters"][key].as_f64().unwrap());
        assert!(
            (ours - theirs).abs() <= f64::EPSILON * theirs.abs(),
            "{key} = {ours}, BicycleParameters {theirs}"
        );
    }
    p.validate().unwrap();
    assert_eq!(r["states"].as_array().unwrap().len(), 12);
    let states: Vec<&str> = r["states"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    assert_eq!(states, bike_core::rider_lean::STATE_NAMES);
    let inputs: Vec<&str> = r["inputs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    assert_eq!(inputs, bike_core::rider_lean::INPUT_NAMES);
}

/// Every error of a bad file or set is one line that names the key.
#[test]
fn parameter_errors_are_one_line_naming_the_key() {
    let text = std::fs::read_to_string(yaml_path()).unwrap();
    let cases = [
        (text.replace("  k9: 0.0\n", ""), "missing parameter `k9`"),
        (
            text.replace("  mg: 48.816\n", "  mg: .nan\n"),
            "parameter `mg` must be a finite number, got NaN",
        ),
        (
            text.replace("  md: 3.11\n", "  md: -3.11\n"),
            "parameter `md` must be positive, got -3.11",
        ),
        (
            text.replace("  c9: 0.0\n", "  c9: -1.0\n"),
            "parameter `c9` must not be negative, got -1",
        ),
        (
            text.replace("  ig11: 2.038073562525466\n", "  ig11: -2.0\n"),
            "inertia tensor of body G (ig11, ig22, ig33, ig31) is not positive definite",
        ),
        (
            text.replace("  rr: 0.340958858855\n", "  rr: fast\n"),
            "parameter `rr` must be a number, got",
        ),
        (
            text.replace("  v: 1.0\n", "  v: 1.0\n  mH: 2.0\n"),
            "unknown parameter `mH`",
        ),
        (
            text.replace("MooreRiderLean2012", "Meijaard2007"),
            "parameterization `Meijaard2007` is not MooreRiderLean2012",
        ),
    ];
    for (text, fragment) in cases {
        let err = MooreRiderLean2012::from_yaml_str(&text)
            .and_then(|p| p.validate().map(|_| p))
            .unwrap_err()
            .to_string();
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(fragment), "{err:?} should say {fragment:?}");
    }
}

/// `A` and `B` are BicycleParameters' `form_state_space_matrices` at every speed, for the
/// free joint and the dissertation's passive one.
#[test]
fn state_space_is_bicycleparameters() {
    let r = reference();
    let speeds: Vec<f64> = r["speeds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let mut worst = (0.0f64, 0.0f64);
    for joint in r["joints"].as_array().unwrap() {
        let model = RiderLeanModel::new(&with_joint(joint)).unwrap();
        for (i, &v) in speeds.iter().enumerate() {
            let (a, b) = model.state_space(v);
            let (a, b) = (
                DMatrix::from_column_slice(12, 12, a.as_slice()),
                DMatrix::from_column_slice(12, 3, b.as_slice()),
            );
            let (ta, tb) = (matrix(&joint["a"][i]), matrix(&joint["b"][i]));
            let (ea, eb) = (relative(&a, &ta), relative(&b, &tb));
            assert!(
                ea <= 1e-10,
                "{} v = {v}: A differs by {ea:e}",
                joint["name"]
            );
            assert!(
                eb <= 1e-10,
                "{} v = {v}: B differs by {eb:e}",
                joint["name"]
            );
            worst = (worst.0.max(ea), worst.1.max(eb));
        }
    }
    eprintln!(
        "A, B against BicycleParameters: {:e}, {:e} of the largest entry",
        worst.0, worst.1
    );
}

/// Our six eigenvalues are six of the twelve of BicycleParameters' `A` (numpy's LAPACK); the
/// other six are zero (the ignorable coordinates and the wheel rate).
#[test]
fn eigenvalues_are_bicycleparameters() {
    let r = reference();
    let mut worst = 0.0f64;
    for joint in r["joints"].as_array().unwrap() {
        let model = RiderLeanModel::new(&with_joint(joint)).unwrap();
        for (i, v) in r["speeds"].as_array().unwrap().iter().enumerate() {
            let v = v.as_f64().unwrap();
            let theirs = bike_tests::complex_list(&joint["eigenvalues"][i]);
            let mut theirs: Vec<C64> = theirs;
            theirs.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
            let (big, zeros) = theirs.split_at(6);
            assert!(zeros.iter().all(|z| z.norm() < 1e-4), "{zeros:?}");
            let ours = model.eigenvalues(v).unwrap();
            let d = bike_tests::multiset_distance(&ours, big);
            let scale = ours.iter().map(|l| l.norm()).fold(1.0, f64::max);
            assert!(d <= 1e-10 * scale, "{} v = {v}: {d:e}", joint["name"]);
            worst = worst.max(d / scale);
        }
    }
    eprintln!("eigenvalues against BicycleParameters: {worst:e} of the largest modulus");
}

/// With the lean locked the model is the Whipple model of the benchmark set whose rear frame
/// carries the upper body: matrices, eigenvalues and critical speeds.
#[test]
fn the_locked_lean_is_the_whipple_bicycle() {
    let p = MooreRiderLean2012::browser_jason();
    let lean = RiderLeanModel::new(&p).unwrap();
    let whipple = LinearModel::new(&p.locked().unwrap()).unwrap();
    let locked = lean.locked();
    let (ours, theirs) = (locked.matrices, whipple.matrices);
    let mut worst = 0.0f64;
    for (name, x, y) in [
        ("M", ours.m, theirs.m),
        ("C1", ours.c1, theirs.c1),
        ("K0", ours.k0, theirs.k0),
        ("K2", ours.k2, theirs.k2),
    ] {
        let e = (x - y).amax() / y.amax();
        assert!(e <= 1e-12, "{name}: {x} vs {y}");
        worst = worst.max(e);
    }
    let mut worst_eig = 0.0f64;
    for i in 0..=100 {
        let v = i as f64 * 0.1;
        let a = locked.eigenvalues(v).unwrap();
        let b = whipple.eigenvalues(v).unwrap();
        let d = bike_tests::multiset_distance(&a, &b);
        let scale = b.iter().map(|l| l.norm()).fold(1.0, f64::max);
        assert!(d <= 1e-12 * scale, "v = {v}: {a:?} vs {b:?}");
        worst_eig = worst_eig.max(d / scale);
    }
    let speeds: Vec<f64> = (0..=1000).map(|i| i as f64 * 0.01).collect();
    let c_ours = locked
        .eigen_sweep(&speeds)
        .unwrap()
        .critical_speeds()
        .unwrap();
    let c_theirs = whipple
        .eigen_sweep(&speeds)
        .unwrap()
        .critical_speeds()
        .unwrap();
    let (w0, w1) = (c_ours.weave_speed.unwrap(), c_theirs.weave_speed.unwrap());
    let (k0, k1) = (
        c_ours.capsize_speed.unwrap(),
        c_theirs.capsize_speed.unwrap(),
    );
    assert!(
        (w0 - w1).abs() <= 1e-12 && (k0 - k1).abs() <= 1e-12,
        "{w0} {w1} {k0} {k1}"
    );
    eprintln!(
        "locked vs Whipple: matrices {worst:e}, eigenvalues {worst_eig:e}, \
         weave {w1} ({:e}), capsize {k1} ({:e})",
        (w0 - w1).abs(),
        (k0 - k1).abs()
    );
}

/// The nonlinear model's exact linearization (dual numbers through the pitch solve, the
/// rolling constraints and Lagrange's equations) is the closed form.
#[test]
fn the_nonlinear_linearization_is_the_closed_form() {
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for (k9, c9) in [(0.0, 0.0), (128.0, 50.0)] {
        let mut p = MooreRiderLean2012::browser_jason();
        (p.k9, p.c9) = (k9, c9);
        let closed = RiderLeanModel::new(&p).unwrap();
        let bike = RiderLeanNonlinear::new(&p).unwrap();
        for v in [0.0, 2.5, 5.5, 10.0] {
            let lin = bike.linearize(v).unwrap();
            let (a, b) = closed.state_space(v);
            let ea = (lin.a - a).amax() / a.amax();
            let eb = (lin.b - b).amax() / b.amax();
            assert!(
                ea <= 1e-10 && eb <= 1e-10,
                "k9 = {k9}, v = {v}: {ea:e} {eb:e}"
            );
            worst = (worst.0.max(ea), worst.1.max(eb), worst.2);
        }
        let m = bike.matrices().unwrap();
        for (name, x, y) in [
            ("M", m.m, closed.matrices.m),
            ("C1", m.c1, closed.matrices.c1),
            ("K0", m.k0, closed.matrices.k0),
            ("K2", m.k2, closed.matrices.k2),
        ] {
            let e = (x - y).amax() / y.amax();
            assert!(e <= 1e-10, "k9 = {k9}: {name} {x} vs {y}");
            worst.2 = worst.2.max(e);
        }
    }
    eprintln!(
        "AD linearization vs closed form: A {:e}, B {:e}, matrices {:e}",
        worst.0, worst.1, worst.2
    );
}

/// Away from upright: with the lean torque that holds `theta'' = 0` at `theta = theta' =
/// 0`, the upper body moves with the rear frame, so the Lagrange equations of the leaning
/// rider give the accelerations of the Whipple bicycle with the lean locked (Newton–Euler).
#[test]
fn held_upper_body_moves_as_the_locked_bicycle() {
    let p = MooreRiderLean2012::browser_jason();
    let bike = RiderLeanNonlinear::new(&p).unwrap();
    let locked = NonlinearModel::new(&p.locked().unwrap()).unwrap();
    let (lean, steer, lean_rate, steer_rate, wheel) = (0.2, -0.3, 0.7, -1.1, -9.0);
    let (q, u) = bike
        .state([lean, steer, 0.0], [lean_rate, steer_rate, 0.0], wheel)
        .unwrap();
    let tau = [0.4, -0.2];
    let at = |t9: f64| bike.accelerations(&q, &u, [tau[0], tau[1], t9]).unwrap();
    // The accelerations are affine in T9.
    let (a0, a1) = (at(0.0), at(1.0));
    let hold = -a0[RIDER_LEAN] / (a1[RIDER_LEAN] - a0[RIDER_LEAN]);
    let held = at(hold);
    assert!(held[RIDER_LEAN].abs() < 1e-9, "{}", held[RIDER_LEAN]);
    let state = locked
        .state(&ReducedState {
            lean,
            steer,
            lean_rate,
            steer_rate,
            rear_wheel_rate: wheel,
            ..Default::default()
        })
        .unwrap();
    assert!((0..8).all(|k| (state.q[k] - q[k]).abs() < 1e-14 && (state.u[k] - u[k]).abs() < 1e-12));
    let whipple = locked
        .accelerations(
            &state,
            Torques {
                lean: tau[0],
                steer: tau[1],
                drive: 0.0,
            },
            Formulation::NewtonEuler,
        )
        .unwrap()
        .udot;
    let worst = (0..8)
        .map(|k| (held[k] - whipple[k]).abs())
        .fold(0.0, f64::max);
    let scale = whipple.iter().map(|x| x.abs()).fold(1.0, f64::max);
    assert!(worst <= 1e-10 * scale, "{held:?} vs {whipple:?}");
    eprintln!(
        "held upper body vs locked Newton-Euler: {:e} of {scale}",
        worst
    );

    // The lean torque that holds the upper body is the component along the hinge axis of
    // the moments its motion with the rear frame needs (Euler's equations about its mass
    // centre, the hinge force from its momentum balance): a check of the lean equation.
    use bike_core::kinematics::{Geometry, acceleration, body, motion, pose};
    let bicycle = p.bicycle().unwrap();
    let geo = Geometry::<f64>::new(&bicycle);
    let q8: [f64; 8] = std::array::from_fn(|k| q[k]);
    let x = pose(&geo, &q8);
    let m = motion(&x, &state.u);
    let acc = acceleration(&geo, &x, &m, &state.u, &whipple);
    let rider = p.rider();
    let r_b = x.rear_frame;
    let rear_centre0 = bike_core::nalgebra::Vector3::new(0.0, 0.0, -p.rr);
    let centre = x.rear_centre + r_b * (rider.body.centre - rear_centre0);
    let hinge = x.rear_centre + r_b * (rider.hinge - rear_centre0);
    let (w, alpha) = (m.omega[body::B], acc.alpha[body::B]);
    let arm = centre - x.rear_centre;
    let a_g = acc.centres[body::R] + alpha.cross(&arm) + w.cross(&w.cross(&arm));
    let inertia = r_b * rider.body.inertia * r_b.transpose();
    let gravity = bike_core::nalgebra::Vector3::new(0.0, 0.0, p.g);
    let moments = inertia * alpha
        + w.cross(&(inertia * w))
        + (centre - hinge).cross(&((a_g - gravity) * rider.body.mass));
    let euler = (r_b * rider.axis).dot(&moments);
    assert!(
        (euler - hold).abs() <= 1e-10 * hold.abs(),
        "{euler} vs {hold}"
    );
    eprintln!("holding lean torque {hold} N m, by Euler's equations {euler} N m");
}

/// Away from upright, the energy (with the hinge's spring) changes at the power of the
/// torques less the hinge's dissipation.
#[test]
fn energy_changes_at_the_power_of_the_torques() {
    let mut p = MooreRiderLean2012::browser_jason();
    (p.k9, p.c9) = (128.0, 50.0);
    let bike = RiderLeanNonlinear::new(&p).unwrap();
    let (q, u) = bike
        .state([0.15, 0.25, -0.1], [0.5, -0.8, 1.3], -12.0)
        .unwrap();
    let tau = [1.5, -0.7, 3.0];
    let udot = bike.accelerations(&q, &u, tau).unwrap();
    let rate = bike.energy_rate(&q, &u, &udot);
    let theta_rate = u[RIDER_LEAN];
    let power =
        tau[0] * u[3] + tau[1] * u[5] + tau[2] * theta_rate - p.c9 * theta_rate * theta_rate;
    assert!(
        (rate - power).abs() <= 1e-9 * power.abs().max(1.0),
        "{rate} vs {power}"
    );
}

/// The lean adds a mode; with the free hinge it makes the bicycle unstable at every speed,
/// with the dissertation's passive hinge a stable speed range returns.
#[test]
fn modes_and_critical_speeds() {
    use LeanMode::*;
    let speeds: Vec<f64> = (0..=1000).map(|i| i as f64 * 0.01).collect();
    let mut p = MooreRiderLean2012::browser_jason();
    let free = RiderLeanModel::new(&p)
        .unwrap()
        .eigen_sweep(&speeds)
        .unwrap();
    assert_eq!(free.modes, [Weave, Weave, Capsize, Caster, Lean, Lean]);
    let c = free.critical_speeds().unwrap();
    assert!(c.stable_speed_ranges.is_empty(), "{c:?}");
    // The falling upper body: a real eigenvalue above 6.9 1/s at every speed.
    assert!(free.eigenvalues.iter().all(|row| {
        row.iter()
            .zip(&free.modes)
            .any(|(l, m)| *m == Lean && l.im == 0.0 && l.re > 6.9)
    }));
    eprintln!("free hinge: {c:?}");
    (p.k9, p.c9) = (128.0, 50.0);
    let passive = RiderLeanModel::new(&p)
        .unwrap()
        .eigen_sweep(&speeds)
        .unwrap();
    let c = passive.critical_speeds().unwrap();
    eprintln!("passive hinge: {c:?}");
    assert_eq!(passive.modes, [Weave, Weave, Capsize, Caster, Lean, Lean]);
    assert_eq!(c.stable_speed_ranges.len(), 1, "{c:?}");
    // Every sampled eigenvalue is within round-off of one of the model's at that speed.
    let model = RiderLeanModel::new(&p).unwrap();
    for (row, &v) in passive.eigenvalues.iter().zip(&speeds).step_by(37) {
        let direct = model.eigenvalues(v).unwrap();
        assert!(
            bike_tests::multiset_distance(row, &direct) < 1e-10,
            "v = {v}"
        );
    }
}

/// A stiff, damped hinge holds the upper body nearly rigid: the weave and capsize speeds
/// tend to the locked bicycle's as the stiffness grows (the difference about 1/k9).
#[test]
fn a_stiff_hinge_tends_to_the_locked_critical_speeds() {
    let speeds: Vec<f64> = (0..=1000).map(|i| i as f64 * 0.01).collect();
    let mut p = MooreRiderLean2012::browser_jason();
    let whipple = LinearModel::new(&p.locked().unwrap())
        .unwrap()
        .eigen_sweep(&speeds)
        .unwrap()
        .critical_speeds()
        .unwrap();
    let (w, k) = (whipple.weave_speed.unwrap(), whipple.capsize_speed.unwrap());
    let mut errors = Vec::new();
    for k9 in [1e5, 1e7] {
        (p.k9, p.c9) = (k9, 20.0);
        let c = RiderLeanModel::new(&p)
            .unwrap()
            .eigen_sweep(&speeds)
            .unwrap()
            .critical_speeds()
            .unwrap();
        let e = (c.weave_speed.unwrap() - w)
            .abs()
            .max((c.capsize_speed.unwrap() - k).abs());
        errors.push(e);
    }
    eprintln!("stiff hinge critical speeds vs locked: {errors:?}");
    assert!(
        errors[0] < 1e-2 && errors[1] < 1e-2 * errors[0].max(1e-10),
        "{errors:?}"
    );
}

/// The Riccati solution for any dimension is the 4-state solver's on the Whipple bicycle.
#[test]
fn the_general_riccati_solver_is_the_four_state_one() {
    use bike_core::control::{care, care_general};
    use bike_core::nalgebra::{Matrix2, Matrix4};
    let model = LinearModel::new(&bike_core::Parameters::benchmark()).unwrap();
    let (a, b) = model.state_space(2.0);
    let (q, r) = (Matrix4::identity(), Matrix2::identity() * 0.5);
    let p4 = care(&a, &b, &q, &r).unwrap();
    let dyn_of = |m: &[f64], rows: usize, cols: usize| DMatrix::from_column_slice(rows, cols, m);
    let p = care_general(
        &dyn_of(a.as_slice(), 4, 4),
        &dyn_of(b.as_slice(), 4, 2),
        &dyn_of(q.as_slice(), 4, 4),
        &dyn_of(r.as_slice(), 2, 2),
    )
    .unwrap();
    let p4 = dyn_of(p4.as_slice(), 4, 4);
    assert!(relative(&p, &p4) <= 1e-13, "{p} vs {p4}");
}

/// `P` of the Lyapunov equation `(A - b k)ᵀ P + P (A - b k) + Q + kᵀ R k = 0`: the cost
/// `x0ᵀ P x0` of the feedback `-k x` from `x0` (by the 36×36 Kronecker system).
fn feedback_cost(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: f64,
) -> DMatrix<f64> {
    let n = a.nrows();
    let closed = a - b * k;
    let eye = DMatrix::<f64>::identity(n, n);
    let lhs = closed.transpose().kronecker(&eye) + eye.kronecker(&closed.transpose());
    let rhs = -(q + k.transpose() * k * r);
    let x = lhs
        .lu()
        .solve(&DMatrix::from_column_slice(n * n, 1, rhs.as_slice()))
        .unwrap();
    DMatrix::from_column_slice(n, n, x.as_slice())
}

/// The lean torque alone balances the linear bicycle at every speed, and the LQR gain is
/// optimal: its cost (the Lyapunov solution) is the Riccati solution's, and changing any
/// entry of the gain raises it.
#[test]
fn the_lean_torque_lqr_balances_and_is_optimal() {
    use bike_core::nalgebra::SMatrix;
    let model = RiderLeanModel::new(&MooreRiderLean2012::browser_jason()).unwrap();
    let q = SMatrix::<f64, 6, 6>::identity();
    let r = 0.1;
    let qd = DMatrix::<f64>::identity(6, 6);
    for v in [0.0, 1.0, 3.0, 5.0, 7.0, 10.0] {
        let k = model.lean_torque_lqr(v, &q, r).unwrap();
        let (a, b) = model.reduced_state_space(v);
        let closed = a - b.column(2) * k;
        let worst = closed
            .complex_eigenvalues()
            .iter()
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(worst < 0.0, "v = {v}: closed loop {worst}");
        let ad = DMatrix::from_column_slice(6, 6, a.as_slice());
        let bd = DMatrix::from_column_slice(6, 1, b.column(2).into_owned().as_slice());
        let kd = DMatrix::from_row_slice(1, 6, k.as_slice());
        let best = feedback_cost(&ad, &bd, &kd, &qd, r);
        // K = R⁻¹ bᵀ P: the Lyapunov solution of the optimal gain reproduces it (to the
        // conditioning of the two solves: at standstill the gain is 7e4 N m/rad).
        let again = bd.transpose() * &best / r;
        assert!(relative(&again, &kd) <= 1e-6, "v = {v}: {again} vs {kd}");
        for j in 0..6 {
            for step in [-1e-3, 1e-3] {
                let mut other = kd.clone();
                other[(0, j)] += step * kd[(0, j)].abs().max(1.0);
                let cost = feedback_cost(&ad, &bd, &other, &qd, r);
                assert!(cost.trace() > best.trace(), "v = {v}, k[{j}] {step}");
            }
        }
        eprintln!("v = {v}: slowest closed-loop real part {worst:.3} 1/s, K = {k:.3}");
    }
}

/// The nonlinear bicycle rides hands free on the lean torque alone: the LQR gain of the
/// linear model at 5 m/s (roll and steer weighted 1000, the rest 1, `R = 0.1`; slowest
/// closed-loop eigenvalue -1.38 1/s), fed back from the nonlinear state, brings a 3-degree
/// lean and a 5-degree lean of the rider back upright (fourth-order Runge–Kutta, 2 ms steps,
/// 5 s).
#[test]
fn the_nonlinear_bicycle_balances_on_the_lean_torque() {
    use bike_core::nalgebra::SMatrix;
    let p = MooreRiderLean2012::browser_jason();
    let v = 5.0;
    let model = RiderLeanModel::new(&p).unwrap();
    let mut weights = SMatrix::<f64, 6, 6>::identity();
    (weights[(0, 0)], weights[(1, 1)]) = (1000.0, 1000.0);
    let k = model.lean_torque_lqr(v, &weights, 0.1).unwrap();
    let bike = RiderLeanNonlinear::new(&p).unwrap();
    // x = [lean, steer, theta, lean', steer', theta', rear wheel rate]
    let rates = |x: &[f64; 7]| -> [f64; 7] {
        let t9 = -(0..6).map(|j| k[j] * x[j]).sum::<f64>();
        bike.reduced_rates(x, [0.0, 0.0, t9]).unwrap()
    };
    let deg = std::f64::consts::PI / 180.0;
    let mut x = [3.0 * deg, 0.0, 5.0 * deg, 0.0, 0.0, 0.0, -v / p.rr];
    let h = 0.002;
    let (mut peak, mut torque) = (0.0f64, 0.0f64);
    for _ in 0..2500 {
        let k1 = rates(&x);
        let at = |x: &[f64; 7], k: &[f64; 7], s: f64| -> [f64; 7] {
            std::array::from_fn(|i| x[i] + k[i] * s)
        };
        let k2 = rates(&at(&x, &k1, h / 2.0));
        let k3 = rates(&at(&x, &k2, h / 2.0));
        let k4 = rates(&at(&x, &k3, h));
        x = std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        peak = peak.max(x[0].abs());
        torque = torque.max((0..6).map(|j| k[j] * x[j]).sum::<f64>().abs());
    }
    let size = x[..6].iter().map(|s| s.abs()).fold(0.0, f64::max);
    eprintln!(
        "lean torque alone at 5 m/s: peak lean {:.2} deg, peak T9 {torque:.1} N m, \
         after 5 s {size:.2e} rad, speed {:.4} m/s",
        peak / deg,
        -x[6] * p.rr
    );
    assert!(size < 1e-3, "not back upright: {x:?}");
    assert!((-x[6] * p.rr - v).abs() < 0.05, "speed {}", -x[6] * p.rr);
}
