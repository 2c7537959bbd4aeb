//! Optimal control by direct collocation: against the closed-form minimum-effort transfer of
//! the linear model (controllability Gramian), and the nonlinear lane change played back
//! through the simulator.

use bike_core::error::BikeError;
use bike_core::kinematics::coordinate::*;
use bike_core::nalgebra::{Matrix4, Vector4};
use bike_core::optimal::{ControlSystem, Problem, SolverOptions, lane_change, solve};
use bike_core::scalar::Real;
use bike_core::simulate::dop853::Tolerances;
use bike_core::simulate::{Inputs, Signal, SimOptions, SimulationEnd};
use bike_core::{LinearModel, NonlinearModel, Parameters, ReducedState};

/// The linear model steered by the steer torque alone: `x' = A x + b T_delta`.
struct LinearSteer {
    a: Matrix4<f64>,
    b: Vector4<f64>,
}

impl ControlSystem for LinearSteer {
    fn state_size(&self) -> usize {
        4
    }
    fn input_size(&self) -> usize {
        1
    }
    fn rates<T: Real>(&self, x: &[T], u: &[T]) -> Result<Vec<T>, BikeError> {
        Ok((0..4)
            .map(|i| (0..4).fold(u[0] * self.b[i], |acc, j| acc + x[j] * self.a[(i, j)]))
            .collect())
    }
}

/// The minimum of `∫ T² dt` from `x0` to `xf` in time `t` for `x' = A x + b T`:
/// `dᵀ W⁻¹ d` with `d = xf - e^{At} x0` and the controllability Gramian
/// `W = ∫₀ᵗ e^{As} b bᵀ e^{Aᵀs} ds`, here by 5-point Gauss–Legendre quadrature on 400
/// subintervals (exact to round-off for this smooth integrand; forming `W` through
/// `e^{-At}`, as Van Loan's block exponential does, would lose digits to the fast stable
/// modes).
fn minimum_effort(
    a: &Matrix4<f64>,
    b: &Vector4<f64>,
    x0: Vector4<f64>,
    xf: Vector4<f64>,
    t: f64,
) -> f64 {
    let nodes = [
        (0.0, 128.0 / 225.0),
        (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
        (0.906_179_845_938_664, 0.236_926_885_056_189_1),
    ];
    let pieces = 400;
    let h = t / pieces as f64;
    let mut w = Matrix4::<f64>::zeros();
    for k in 0..pieces {
        for (x, weight) in nodes {
            let s = h * (k as f64 + 0.5 * (x + 1.0));
            let e = (a * s).exp() * b;
            w += e * e.transpose() * (0.5 * h * weight);
        }
    }
    let d = xf - (a * t).exp() * x0;
    (d.transpose() * w.try_inverse().unwrap() * d)[(0, 0)]
}

/// On the linear model the problem is a quadratic program: one Newton step solves it, to
/// the KKT tolerance, and the trapezoidal optimum converges to the closed form at second
/// order in the node spacing (the error falls by a factor that tends to 4 per doubling).
#[test]
fn the_linear_minimum_effort_transfer_matches_the_gramian() {
    let p = Parameters::benchmark();
    let linear = LinearModel::new(&p).unwrap();
    for (v, t) in [(3.0, 1.5), (5.0, 2.0)] {
        let (a, bb) = linear.state_space(v);
        let b: Vector4<f64> = bb.column(1).into_owned();
        let system = LinearSteer { a, b };
        let (x0, xf) = (
            Vector4::new(0.05, 0.0, 0.0, 0.0),
            Vector4::new(0.0, 0.02, 0.0, 0.0),
        );
        let exact = minimum_effort(&a, &b, x0, xf, t);
        let mut errors = Vec::new();
        for nodes in [81, 161, 321, 641, 1281] {
            let problem = Problem::new(
                t,
                nodes,
                x0.iter().map(|&x| Some(x)).collect(),
                xf.iter().map(|&x| Some(x)).collect(),
                vec![1.0],
            );
            let s = solve(&system, &problem, &SolverOptions::default()).unwrap();
            assert!(s.converged && s.iterations == 1, "{v} m/s, {nodes}: {s:?}");
            assert!(s.stationarity < 1e-8 && s.max_constraint_violation < 1e-10);
            errors.push((s.objective - exact) / exact);
        }
        // The ratio of successive errors rises towards 4 (second order, a third-order term
        // fading), within 0.25 of 4 for the finest pair.
        let ratios: Vec<f64> = errors.windows(2).map(|w| w[0] / w[1]).collect();
        assert!(
            ratios.windows(2).all(|r| r[1] > r[0] && r[1] < 4.1),
            "{v} m/s: {ratios:?}"
        );
        assert!((ratios[3] - 4.0).abs() < 0.25, "{v} m/s: {ratios:?}");
        assert!(errors[4].abs() < 1e-4, "{errors:?}");
    }
}

/// The lane change of the nonlinear bicycle (5 m/s, 1 m to the right over 18 m): it
/// converges to the KKT tolerance, and its torque history, played back open loop through the
/// simulator at a tight tolerance, reproduces the optimized states at the nodes to the
/// collocation's discretization error, which falls at second order as the nodes double.
#[test]
fn the_lane_change_plays_back_through_the_simulator() {
    let p = Parameters::benchmark();
    let bike = NonlinearModel::new(&p).unwrap();
    let mut errors = Vec::new();
    for nodes in [46, 91, 181] {
        let s = lane_change(&bike, 5.0, 1.0, 18.0, nodes, &SolverOptions::default()).unwrap();
        assert!(
            s.converged && s.stationarity < 1e-8 && s.max_constraint_violation < 1e-8,
            "{nodes}: {} iterations, stationarity {:e}",
            s.iterations,
            s.stationarity
        );
        let last = s.states.last().unwrap();
        assert!((last[1] - 1.0).abs() < 1e-9 && last[3].abs() < 1e-9);
        let table: Vec<(f64, f64)> = s
            .times
            .iter()
            .zip(&s.inputs)
            .map(|(t, u)| (*t, u[0]))
            .collect();
        let inputs = Inputs {
            steer: Signal::Table(table),
            ..Default::default()
        };
        let duration = *s.times.last().unwrap();
        let opts = SimOptions {
            duration,
            rate: (nodes - 1) as f64 / duration,
            tolerances: Tolerances {
                rtol: 1e-12,
                atol: 1e-12,
                ..Default::default()
            },
            contact_forces: false,
            ..Default::default()
        };
        let start = ReducedState::rolling(5.0, p.rR);
        let run = bike.simulate(&start, &inputs, &opts).unwrap();
        assert_eq!(run.end_reason, SimulationEnd::EndTime);
        assert_eq!(run.time.len(), nodes);
        let mut worst = 0.0f64;
        for (k, x) in s.states.iter().enumerate() {
            let (q, u) = (&run.q[k], &run.u[k]);
            let sim = [
                q[X],
                q[Y],
                q[YAW],
                q[LEAN],
                q[STEER],
                u[LEAN],
                u[STEER],
                u[REAR_WHEEL],
            ];
            for i in 0..8 {
                worst = worst.max((sim[i] - x[i]).abs());
            }
        }
        errors.push(worst);
    }
    // Second order: the error falls by about 4 per doubling (3.4 to 4.1 measured).
    for w in errors.windows(2) {
        assert!(w[0] / w[1] > 3.0, "{errors:?}");
    }
    assert!(errors[2] < 1e-3, "{errors:?}");
}

/// The exact derivatives of the steer-controlled bicycle's rates (dual numbers for the
/// Jacobian, hyper-dual numbers for the multiplier-weighted Hessian) against central
/// differences: of the rates for the Jacobian, of the exact Jacobian for the Hessian
/// (step 1e-6: truncation about 1e-12 relative, round-off about 1e-10). The differences also
/// confirm the pairs the Hessian skips (those with x or y, on which nothing depends) are zero.
#[test]
fn the_exact_derivatives_match_central_differences() {
    use bike_core::optimal::{SteerControlled, node_hessian, node_jacobian};
    let p = Parameters::benchmark();
    let bike = NonlinearModel::new(&p).unwrap();
    let system = SteerControlled::new(&bike);
    let z = [1.0, -0.3, 0.2, 0.15, -0.1, 0.4, -0.7, -14.0, 0.8];
    let mu = [0.3, -1.2, 0.5, 2.0, -0.4, 1.1, 0.9, -0.6];
    let (_, jac) = node_jacobian(&system, &z).unwrap();
    let h = node_hessian(&system, &z, &mu).unwrap();
    let step = 1e-6;
    for j in 0..9 {
        let (mut up, mut down) = (z, z);
        up[j] += step;
        down[j] -= step;
        let fu = system.rates(&up[..8], &up[8..]).unwrap();
        let fd = system.rates(&down[..8], &down[8..]).unwrap();
        for i in 0..8 {
            let diff = (fu[i] - fd[i]) / (2.0 * step);
            let exact = jac[i * 9 + j];
            assert!(
                (diff - exact).abs() < 1e-7 * (1.0 + exact.abs()),
                "J ({i}, {j}): {diff} vs {exact}"
            );
        }
        // Column j of the Hessian of μᵀf: the difference of μᵀ J along direction j.
        let (_, ju) = node_jacobian(&system, &up).unwrap();
        let (_, jd) = node_jacobian(&system, &down).unwrap();
        for a in 0..9 {
            let weighted = |jac: &[f64]| (0..8).map(|i| mu[i] * jac[i * 9 + a]).sum::<f64>();
            let diff = (weighted(&ju) - weighted(&jd)) / (2.0 * step);
            let exact = h[a * 9 + j];
            assert!(
                (diff - exact).abs() < 1e-6 * (1.0 + exact.abs()),
                "H ({a}, {j}): {diff} vs {exact}"
            );
        }
    }
}
