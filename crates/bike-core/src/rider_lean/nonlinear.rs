//! The nonlinear leaning-rider bicycle by Lagrange's equations, and its exact linearization
//! (described in the docs of [`super`], the module `rider_lean`).

use super::linear::LeanMatrices;
use super::parameters::{LeaningBody, MooreRiderLean2012};
use crate::dynamics::dependent_speeds;
use crate::dynamics::energy::{kinetic_energy, potential_energy};
use crate::error::{BikeError, InputError, NumericalError, ParameterError, StateError};
use crate::kinematics::{
    Geometry, Motion, Pose, constraint_matrix, contact_velocities, coordinate, motion, pitch, pose,
    rot_axis,
};
use crate::numerics::linalg::solve_in_place;
use crate::parameters::Parameters;
use crate::scalar::{Real, konst, re};
use nalgebra::{Const, Matrix3, SMatrix, SVector, Vector3};
use num_dual::{Dual, Dual2Vec, Dual64, DualVec, gradient, hessian};

/// Index of the rider's lean `theta` in the 9-coordinate arrays (after the Whipple
/// bicycle's eight, [`crate::kinematics::coordinate`]).
pub const RIDER_LEAN: usize = 8;

/// The upper body in a scalar type, arranged for the kinematics.
#[derive(Debug, Clone, Copy)]
struct Rider<T: Real> {
    mass: T,
    /// Hinge point relative to the rear wheel centre, reference configuration.
    hinge: Vector3<T>,
    /// Mass centre relative to the hinge point, reference configuration.
    centre: Vector3<T>,
    inertia: Matrix3<T>,
    axis: Vector3<T>,
    stiffness: T,
    damping: T,
}

impl<T: Real> Rider<T> {
    fn new(rider: &LeaningBody, rear_wheel_centre: &Vector3<f64>) -> Self {
        let k = |x: f64| konst::<T>(x);
        Rider {
            mass: k(rider.body.mass),
            hinge: (rider.hinge - rear_wheel_centre).map(k),
            centre: (rider.body.centre - rider.hinge).map(k),
            inertia: rider.body.inertia.map(k),
            axis: rider.axis.map(k),
            stiffness: k(rider.stiffness),
            damping: k(rider.damping),
        }
    }

    fn lift<U: Real>(&self, f: impl Fn(T) -> U + Copy) -> Rider<U> {
        Rider {
            mass: f(self.mass),
            hinge: self.hinge.map(f),
            centre: self.centre.map(f),
            inertia: self.inertia.map(f),
            axis: self.axis.map(f),
            stiffness: f(self.stiffness),
            damping: f(self.damping),
        }
    }
}

/// The upper body's kinetic and potential energies (J) at the Whipple pose `x`, velocities
/// `m`, lean `theta` and its rate (module docs).
fn rider_energies<T: Real>(
    rider: &Rider<T>,
    g: T,
    x: &Pose<T>,
    m: &Motion<T>,
    theta: T,
    theta_rate: T,
) -> (T, T) {
    let r_b = x.rear_frame;
    let r_g = r_b * rot_axis(&rider.axis, theta);
    let hinge = x.rear_centre + r_b * rider.hinge;
    let centre = hinge + r_g * rider.centre;
    let omega_b = m.omega[crate::kinematics::body::B];
    let omega = omega_b + r_b * rider.axis * theta_rate;
    let v_hinge = m.rear_centre + omega_b.cross(&(hinge - x.rear_centre));
    let v = v_hinge + omega.cross(&(centre - hinge));
    let w = r_g.transpose() * omega;
    let half = konst::<T>(0.5);
    let kinetic = (rider.mass * v.dot(&v) + w.dot(&(rider.inertia * w))) * half;
    let potential = -(rider.mass * g * centre.z);
    (kinetic, potential)
}

/// The Whipple pose and velocities of the first eight coordinates and speeds.
fn whipple_state<T: Real>(geo: &Geometry<T>, q: &[T; 9], u: &[T; 9]) -> (Pose<T>, Motion<T>) {
    let q8: [T; 8] = std::array::from_fn(|k| q[k]);
    let u8: [T; 8] = std::array::from_fn(|k| u[k]);
    let x = pose(geo, &q8);
    let m = motion(&x, &u8);
    (x, m)
}

/// Kinetic energy of the whole leaning-rider bicycle, J.
fn kinetic<T: Real>(geo: &Geometry<T>, rider: &Rider<T>, x: &Pose<T>, q: &[T; 9], u: &[T; 9]) -> T {
    let u8: [T; 8] = std::array::from_fn(|k| u[k]);
    let m = motion(x, &u8);
    kinetic_energy(geo, x, &m) + rider_energies(rider, geo.g, x, &m, q[RIDER_LEAN], u[RIDER_LEAN]).0
}

/// Coordinates the energies depend on.
const ACTIVE: [usize; 5] = [
    coordinate::YAW,
    coordinate::LEAN,
    coordinate::PITCH,
    coordinate::STEER,
    RIDER_LEAN,
];
const NA: usize = ACTIVE.len();

/// Accelerations `u'` at the state `(q, u)` (9 coordinates, module docs) with the torques
/// `[T4, T7, T9]` (roll, steer, lean; N m), by Lagrange's equations; `None` where the
/// constrained system is singular. `bicycle` is the benchmark set of the bicycle without the
/// upper body, `rider` the upper body and its hinge. Generic over the scalar, for the exact
/// linearization.
pub fn rider_lean_accelerations<S: Real>(
    bicycle: &Parameters,
    rider: &LeaningBody,
    q: &[S; 9],
    u: &[S; 9],
    torques: [S; 3],
) -> Option<[S; 9]> {
    const N: usize = 9;
    let geo = Geometry::<S>::new(bicycle);
    let centre0 = Vector3::new(0.0, 0.0, -bicycle.rR);
    let body = Rider::<S>::new(rider, &centre0);
    let q8: [S; 8] = std::array::from_fn(|k| q[k]);
    let x = pose(&geo, &q8);
    let u0 = SVector::<S, N>::from_fn(|k, _| u[k]);

    // M = ∂²T/∂u².
    type D2<S> = Dual2Vec<S, Const<9>>;
    let (_, _, mass) = hessian(
        |uu: SVector<D2<S>, N>| {
            let g = geo.lift(D2::<S>::from_re);
            let b = body.lift(D2::<S>::from_re);
            let xx = x.lift(D2::<S>::from_re);
            let qq = q.map(D2::<S>::from_re);
            let uu: [D2<S>; N] = std::array::from_fn(|k| uu[k]);
            kinetic(&g, &b, &xx, &qq, &uu)
        },
        &u0,
    );

    // (∂²T/∂u∂q) u = ∂/∂u [ d/dε T(q + ε u, u) ].
    let geo_e = geo.lift(Dual::<S>::from_re);
    let body_e = body.lift(Dual::<S>::from_re);
    let eps = Dual::<S>::from_re(S::zero()).derivative();
    let q_e: [Dual<S>; N] =
        std::array::from_fn(|k| Dual::from_re(q[k]) + eps * Dual::from_re(u[k]));
    let q8_e: [Dual<S>; 8] = std::array::from_fn(|k| q_e[k]);
    let x_e = pose(&geo_e, &q8_e);
    type DV<S> = DualVec<Dual<S>, Const<9>>;
    let u_e = SVector::<Dual<S>, N>::from_fn(|k, _| Dual::from_re(u[k]));
    let (_, mixed) = gradient(
        |uu: SVector<DV<S>, N>| {
            let g = geo_e.lift(DV::<S>::from_re);
            let b = body_e.lift(DV::<S>::from_re);
            let xx = x_e.lift(DV::<S>::from_re);
            let qq = q_e.map(DV::<S>::from_re);
            let uu: [DV<S>; N] = std::array::from_fn(|k| uu[k]);
            kinetic(&g, &b, &xx, &qq, &uu)
        },
        &u_e,
    );

    // ∂(T - V)/∂q over the active coordinates.
    let q_active = SVector::<S, NA>::from_fn(|i, _| q[ACTIVE[i]]);
    type DA<S> = DualVec<S, Const<NA>>;
    let (_, dl_dq) = gradient(
        |z: SVector<DA<S>, NA>| {
            let g = geo.lift(DA::<S>::from_re);
            let b = body.lift(DA::<S>::from_re);
            let mut qq: [DA<S>; N] = q.map(DA::<S>::from_re);
            for (i, &c) in ACTIVE.iter().enumerate() {
                qq[c] = z[i];
            }
            let uu: [DA<S>; N] = u.map(DA::<S>::from_re);
            let (xx, mm) = whipple_state(&g, &qq, &uu);
            let (t_g, v_g) = rider_energies(&b, g.g, &xx, &mm, qq[RIDER_LEAN], uu[RIDER_LEAN]);
            let spring = b.stiffness * qq[RIDER_LEAN] * qq[RIDER_LEAN] * konst::<DA<S>>(0.5);
            kinetic_energy(&g, &xx, &mm) + t_g - potential_energy(&g, &xx) - v_g - spring
        },
        &q_active,
    );

    let mut h: [S; N] = std::array::from_fn(|k| mixed[k].eps);
    for (i, &c) in ACTIVE.iter().enumerate() {
        h[c] -= dl_dq[i];
    }

    // Constraints: A (no theta column) and Ȧ u.
    let a = constraint_matrix(&x);
    let u8_d: [Dual<S>; 8] = std::array::from_fn(|k| Dual::from_re(u[k]));
    let adot_u = contact_velocities(&x_e, &motion(&x_e, &u8_d)).map(|c| c.eps);

    const K: usize = N + 5;
    let mut lhs = vec![S::zero(); K * K];
    let mut rhs = vec![S::zero(); K];
    for i in 0..N {
        for j in 0..N {
            lhs[i * K + j] = mass[(i, j)];
        }
        if i < 8 {
            for r in 0..5 {
                lhs[i * K + N + r] = a[r][i];
                lhs[(N + r) * K + i] = a[r][i];
            }
        }
        rhs[i] = -h[i];
    }
    rhs[coordinate::LEAN] += torques[0];
    rhs[coordinate::STEER] += torques[1];
    rhs[RIDER_LEAN] += torques[2] - body.damping * u[RIDER_LEAN];
    for r in 0..5 {
        rhs[N + r] = -adot_u[r];
    }
    solve_in_place(&mut lhs, &mut rhs, K)?;
    Some(std::array::from_fn(|k| rhs[k]))
}

/// The exact linearization about upright straight running at one speed, in
/// BicycleParameters' states and inputs ([`super::STATE_NAMES`], [`super::INPUT_NAMES`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeanLinearization {
    /// Forward speed of the rear contact, m/s.
    pub speed: f64,
    /// `A(v)`, 12×12.
    pub a: SMatrix<f64, 12, 12>,
    /// `B`, 12×3.
    pub b: SMatrix<f64, 12, 3>,
}

/// The nonlinear leaning-rider bicycle for one validated parameter set (`f64` interface):
/// the bicycle without the upper body and the upper body with its hinge.
///
/// ```
/// use bike_core::rider_lean::{MooreRiderLean2012, RiderLeanNonlinear};
/// let bike = RiderLeanNonlinear::new(&MooreRiderLean2012::browser_jason()).unwrap();
/// // Upright at 4 m/s with the upper body leaning 0.05 rad to the right: it falls further.
/// let (q, u) = bike.state([0.0, 0.0, 0.05], [0.0, 0.0, 0.0], -4.0 / 0.340958858855).unwrap();
/// let udot = bike.accelerations(&q, &u, [0.0; 3]).unwrap();
/// assert!(udot[8] > 0.0);
/// ```
#[derive(Debug, Clone)]
pub struct RiderLeanNonlinear {
    bicycle: Parameters,
    geometry: Geometry<f64>,
    rider: LeaningBody,
}

/// The BicycleParameters state `k` as one of the nonlinear model's speeds or coordinates.
#[derive(Clone, Copy)]
enum Variable {
    Coordinate(usize),
    Speed(usize),
}

/// The 12 states of [`super::STATE_NAMES`] among the nonlinear model's variables.
const STATES: [Variable; 12] = [
    Variable::Coordinate(coordinate::X),
    Variable::Coordinate(coordinate::Y),
    Variable::Coordinate(coordinate::YAW),
    Variable::Coordinate(coordinate::LEAN),
    Variable::Coordinate(coordinate::REAR_WHEEL),
    Variable::Coordinate(coordinate::STEER),
    Variable::Coordinate(coordinate::FRONT_WHEEL),
    Variable::Coordinate(RIDER_LEAN),
    Variable::Speed(coordinate::LEAN),
    Variable::Speed(coordinate::REAR_WHEEL),
    Variable::Speed(coordinate::STEER),
    Variable::Speed(RIDER_LEAN),
];

impl RiderLeanNonlinear {
    /// Validate Moore's set ([`MooreRiderLean2012::validate`]) and build the model.
    pub fn new(p: &MooreRiderLean2012) -> Result<Self, ParameterError> {
        p.validate()?;
        Self::from_parts(&p.bicycle()?, &p.rider())
    }

    /// The model of a benchmark bicycle (validated) whose rear frame carries `rider`.
    pub fn from_parts(bicycle: &Parameters, rider: &LeaningBody) -> Result<Self, ParameterError> {
        bicycle.validate()?;
        Ok(RiderLeanNonlinear {
            bicycle: bicycle.clone(),
            geometry: Geometry::new(bicycle),
            rider: *rider,
        })
    }

    /// The bicycle without the upper body.
    pub fn bicycle(&self) -> &Parameters {
        &self.bicycle
    }

    /// The upper body and its hinge.
    pub fn rider(&self) -> &LeaningBody {
        &self.rider
    }

    /// A consistent state from the independent coordinates `[lean, steer, theta]` (rad), the
    /// rates `[lean_rate, steer_rate, theta_rate]` (rad/s) and the rear wheel rate (rad/s;
    /// `-v / rR` rolls forward at `v`), at the origin with zero yaw and wheel angles: the pitch
    /// from the holonomic constraint, the dependent speeds from the rolling constraints.
    pub fn state(
        &self,
        [lean, steer, theta]: [f64; 3],
        [lean_rate, steer_rate, theta_rate]: [f64; 3],
        rear_wheel_rate: f64,
    ) -> Result<([f64; 9], [f64; 9]), BikeError> {
        for (field, value) in [
            ("lean", lean),
            ("steer", steer),
            ("theta", theta),
            ("lean_rate", lean_rate),
            ("steer_rate", steer_rate),
            ("theta_rate", theta_rate),
            ("rear_wheel_rate", rear_wheel_rate),
        ] {
            if !value.is_finite() {
                return Err(StateError::NonFinite { field, value }.into());
            }
        }
        let (q, u) = complete(
            &self.geometry,
            [0.0, 0.0, 0.0, lean, steer, 0.0, 0.0, theta],
            [lean_rate, steer_rate, rear_wheel_rate, theta_rate],
        )?;
        Ok((q, u))
    }

    /// Accelerations `u'` (9, module docs) at a consistent state with the torques `[T4, T7,
    /// T9]` (N m).
    pub fn accelerations(
        &self,
        q: &[f64; 9],
        u: &[f64; 9],
        torques: [f64; 3],
    ) -> Result<[f64; 9], BikeError> {
        let udot = rider_lean_accelerations(&self.bicycle, &self.rider, q, u, torques).ok_or(
            NumericalError::Singular {
                system: "constrained system of the leaning-rider equations of motion",
            },
        )?;
        if udot.iter().all(|x| x.is_finite()) {
            Ok(udot)
        } else {
            Err(NumericalError::Overflow {
                quantity: "accelerations",
            }
            .into())
        }
    }

    /// The reduced equations `x' = f(x, torques)` for `x = [lean, steer, theta, lean_rate,
    /// steer_rate, theta_rate, rear_wheel_rate]` (rad, rad/s; position, heading and wheel
    /// angles are ignorable): `[lean_rate, steer_rate, theta_rate, lean_acc, steer_acc,
    /// theta_acc, rear_wheel_acc]`, with the torques `[T4, T7, T9]` (N m). What an ODE solver
    /// integrates (the pitch and the dependent speeds are completed at each call).
    ///
    /// ```
    /// use bike_core::rider_lean::{MooreRiderLean2012, RiderLeanNonlinear};
    /// let bike = RiderLeanNonlinear::new(&MooreRiderLean2012::browser_jason()).unwrap();
    /// let x = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -5.0 / 0.340958858855];
    /// // Upright straight running is an equilibrium.
    /// assert!(bike.reduced_rates(&x, [0.0; 3]).unwrap().iter().all(|r| r.abs() < 1e-12));
    /// ```
    pub fn reduced_rates(&self, x: &[f64; 7], torques: [f64; 3]) -> Result<[f64; 7], BikeError> {
        let (q, u) = self.state([x[0], x[1], x[2]], [x[3], x[4], x[5]], x[6])?;
        let udot = self.accelerations(&q, &u, torques)?;
        Ok([
            x[3],
            x[4],
            x[5],
            udot[coordinate::LEAN],
            udot[coordinate::STEER],
            udot[RIDER_LEAN],
            udot[coordinate::REAR_WHEEL],
        ])
    }

    /// Total energy `T + V + ½ k9 theta²` (J) at the state `(q, u)`.
    pub fn energy(&self, q: &[f64; 9], u: &[f64; 9]) -> f64 {
        energy_generic(&self.bicycle, &self.rider, q, u)
    }

    /// Time derivative of [`energy`](Self::energy) along the accelerations `udot`, W (exact,
    /// by a directional derivative). Along the equations of motion it is the power of the
    /// torques less the hinge's dissipation, `T4 lean' + T7 steer' + T9 theta' - c9 theta'²`.
    pub fn energy_rate(&self, q: &[f64; 9], u: &[f64; 9], udot: &[f64; 9]) -> f64 {
        let t = Dual64::from_re(0.0).derivative();
        let qd: [Dual64; 9] = std::array::from_fn(|k| Dual64::from_re(q[k]) + t * u[k]);
        let ud: [Dual64; 9] = std::array::from_fn(|k| Dual64::from_re(u[k]) + t * udot[k]);
        energy_generic(&self.bicycle, &self.rider, &qd, &ud).eps
    }

    /// The exact linearization about upright straight running at speed `v` (m/s), by dual
    /// numbers through the pitch solve, the rolling constraints and Lagrange's equations, in
    /// BicycleParameters' states and inputs.
    ///
    /// ```
    /// use bike_core::rider_lean::{MooreRiderLean2012, RiderLeanModel, RiderLeanNonlinear};
    /// let p = MooreRiderLean2012::browser_jason();
    /// let lin = RiderLeanNonlinear::new(&p).unwrap().linearize(4.0).unwrap();
    /// let (a, b) = RiderLeanModel::new(&p).unwrap().state_space(4.0);
    /// assert!((lin.a - a).amax() < 1e-10 && (lin.b - b).amax() < 1e-12);
    /// ```
    pub fn linearize(&self, v: f64) -> Result<LeanLinearization, BikeError> {
        if !v.is_finite() {
            return Err(InputError::InvalidSpeed { speed: v }.into());
        }
        let (a, b) = self.jacobian(v)?;
        Ok(LeanLinearization { speed: v, a, b })
    }

    /// The matrices `M, C1, K0, K2` from the linearizations at 0 and 1 m/s: `M` the inverse
    /// of the torque block, `g K0 + K9 = K(0)`, `K2 = K(1) - K(0)`, `C1 = C(1) - C(0)`, with
    /// `K(v)`, `C(v)` `-M` times the position and rate blocks of the dynamic rows.
    pub fn matrices(&self) -> Result<LeanMatrices, BikeError> {
        const Q: [usize; 3] = [3, 5, 7];
        const U: [usize; 3] = [8, 10, 11];
        let blocks = |lin: &LeanLinearization| {
            let pos = Matrix3::from_fn(|i, j| lin.a[(U[i], Q[j])]);
            let rate = Matrix3::from_fn(|i, j| lin.a[(U[i], U[j])]);
            let torque = Matrix3::from_fn(|i, j| lin.b[(U[i], j)]);
            (pos, rate, torque)
        };
        let (p0, r0, t0) = blocks(&self.linearize(0.0)?);
        let (p1, r1, _) = blocks(&self.linearize(1.0)?);
        let m = t0.try_inverse().ok_or(NumericalError::Singular {
            system: "linearized mass matrix of the leaning-rider model",
        })?;
        let (k0, k1) = (-(m * p0), -(m * p1));
        let (c0, c1) = (-(m * r0), -(m * r1));
        let mut gk0 = k0;
        gk0[(2, 2)] -= self.rider.stiffness;
        Ok(LeanMatrices {
            m,
            c1: c1 - c0,
            k0: gk0 / self.bicycle.g,
            k2: k1 - k0,
        })
    }

    /// `(A, B)` at speed `v` by 15 passes of a one-component dual number (each of the 12
    /// states and 3 inputs seeded in turn), on a thread with room for the nested dual numbers
    /// of Lagrange's equations.
    fn jacobian(&self, v: f64) -> Result<(SMatrix<f64, 12, 12>, SMatrix<f64, 12, 3>), BikeError> {
        std::thread::scope(|scope| {
            std::thread::Builder::new()
                .stack_size(256 << 20)
                .spawn_scoped(scope, || {
                    let mut a = SMatrix::<f64, 12, 12>::zeros();
                    let mut b = SMatrix::<f64, 12, 3>::zeros();
                    for seed in 0..15 {
                        let rates = self.seeded_rates(v, seed)?;
                        for (i, r) in rates.iter().enumerate() {
                            if seed < 12 {
                                a[(i, seed)] = r.eps;
                            } else {
                                b[(i, seed - 12)] = r.eps;
                            }
                        }
                    }
                    Ok((a, b))
                })
                .map_err(|_| NumericalError::Singular {
                    system: "linearization thread (could not start)",
                })?
                .join()
                .unwrap_or_else(|e| std::panic::resume_unwind(e))
        })
    }

    /// The 12 state rates at upright straight running at speed `v`, with the state or input
    /// `seed` (0–11 states, 12–14 inputs) carrying a unit derivative.
    fn seeded_rates(&self, v: f64, seed: usize) -> Result<[Dual64; 12], BikeError> {
        let c = |x: f64, k: usize| {
            if k == seed {
                Dual64::new(x, 1.0)
            } else {
                Dual64::from(x)
            }
        };
        let mut coordinates = [Dual64::from(0.0); 9];
        let mut speeds = [Dual64::from(0.0); 9];
        speeds[coordinate::REAR_WHEEL] = Dual64::from(-v / self.bicycle.rR);
        for (k, variable) in STATES.iter().enumerate() {
            match *variable {
                Variable::Coordinate(i) => coordinates[i] = c(coordinates[i].re, k),
                Variable::Speed(i) => speeds[i] = c(speeds[i].re, k),
            }
        }
        let geo = Geometry::<Dual64>::new(&self.bicycle);
        let independent = [
            coordinates[coordinate::X],
            coordinates[coordinate::Y],
            coordinates[coordinate::YAW],
            coordinates[coordinate::LEAN],
            coordinates[coordinate::STEER],
            coordinates[coordinate::REAR_WHEEL],
            coordinates[coordinate::FRONT_WHEEL],
            coordinates[RIDER_LEAN],
        ];
        let rates = [
            speeds[coordinate::LEAN],
            speeds[coordinate::STEER],
            speeds[coordinate::REAR_WHEEL],
            speeds[RIDER_LEAN],
        ];
        let (q, u) = complete(&geo, independent, rates)?;
        let torques = [c(0.0, 12), c(0.0, 13), c(0.0, 14)];
        let udot = rider_lean_accelerations(&self.bicycle, &self.rider, &q, &u, torques).ok_or(
            NumericalError::Singular {
                system: "constrained system of the leaning-rider equations of motion",
            },
        )?;
        Ok(STATES.map(|variable| match variable {
            Variable::Coordinate(i) => u[i],
            Variable::Speed(i) => udot[i],
        }))
    }
}

/// A full state from `[x, y, yaw, lean, steer, rear_wheel, front_wheel, theta]` and the
/// rates `[lean, steer, rear_wheel, theta]`: the pitch from the holonomic constraint (the
/// branch nearest zero), the dependent speeds from the rolling constraints.
fn complete<T: Real>(
    geo: &Geometry<T>,
    [x, y, yaw, lean, steer, rear_wheel, front_wheel, theta]: [T; 8],
    [lean_rate, steer_rate, rear_rate, theta_rate]: [T; 4],
) -> Result<([T; 9], [T; 9]), BikeError> {
    let theta_p = pitch(geo, lean, steer, 0.0)?;
    let q8 = [x, y, yaw, lean, theta_p, steer, rear_wheel, front_wheel];
    let u8 = dependent_speeds(geo, &q8, [lean_rate, steer_rate, rear_rate])?;
    let mut q = [T::zero(); 9];
    let mut u = [T::zero(); 9];
    q[..8].copy_from_slice(&q8);
    u[..8].copy_from_slice(&u8);
    q[RIDER_LEAN] = theta;
    u[RIDER_LEAN] = theta_rate;
    if u.iter().any(|s| !re(*s).is_finite()) {
        return Err(NumericalError::Overflow {
            quantity: "dependent speeds",
        }
        .into());
    }
    Ok((q, u))
}

/// [`RiderLeanNonlinear::energy`] in any scalar type.
fn energy_generic<T: Real>(bicycle: &Parameters, rider: &LeaningBody, q: &[T; 9], u: &[T; 9]) -> T {
    let geo = Geometry::<T>::new(bicycle);
    let body = Rider::<T>::new(rider, &Vector3::new(0.0, 0.0, -bicycle.rR));
    let (x, m) = whipple_state(&geo, q, u);
    let (t_g, v_g) = rider_energies(&body, geo.g, &x, &m, q[RIDER_LEAN], u[RIDER_LEAN]);
    let spring = body.stiffness * q[RIDER_LEAN] * q[RIDER_LEAN] * konst::<T>(0.5);
    kinetic_energy(&geo, &x, &m) + potential_energy(&geo, &x) + t_g + v_g + spring
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The upper body's kinetic energy is that of the velocities of its pose differentiated
    /// numerically along `q' = u` (central differences), at a state away from upright with
    /// the lean moving: a check of `omega_G` and `v_G`.
    #[test]
    fn kinetic_energy_is_that_of_the_differentiated_pose() {
        let p = MooreRiderLean2012::browser_jason();
        let bicycle = p.bicycle().unwrap();
        let geo = Geometry::<f64>::new(&bicycle);
        let body = Rider::<f64>::new(&p.rider(), &geo.rear_centre);
        let q = [0.3, -0.2, 0.4, 0.25, 0.02, -0.35, 1.0, 2.0, -0.15];
        let u = [1.2, -0.4, 0.3, 0.8, -0.05, 1.1, -9.0, -8.0, 1.7];
        let place = |t: f64| {
            let qt: [f64; 9] = std::array::from_fn(|k| q[k] + u[k] * t);
            let q8: [f64; 8] = std::array::from_fn(|k| qt[k]);
            let x = pose(&geo, &q8);
            let r_g = x.rear_frame * rot_axis(&body.axis, qt[RIDER_LEAN]);
            let centre = x.rear_centre + x.rear_frame * body.hinge + r_g * body.centre;
            (centre, r_g)
        };
        let h = 1e-5;
        let ((c1, r1), (c0, r0), (_, r)) = (place(h), place(-h), place(0.0));
        let v = (c1 - c0) / (2.0 * h);
        let spin = (r1 - r0) / (2.0 * h) * r.transpose();
        let omega = Vector3::new(spin[(2, 1)], spin[(0, 2)], spin[(1, 0)]);
        let w = r.transpose() * omega;
        let numeric = 0.5 * (body.mass * v.dot(&v) + w.dot(&(body.inertia * w)));
        let (x, m) = whipple_state(&geo, &q, &u);
        let (analytic, _) = rider_energies(&body, geo.g, &x, &m, q[RIDER_LEAN], u[RIDER_LEAN]);
        assert!(
            (numeric - analytic).abs() <= 1e-8 * analytic,
            "{numeric} vs {analytic}"
        );
    }
}
