//! The nonlinear bicycle as a control system for the collocation: steered by a steer torque,
//! optionally driven by a drive torque on the rear wheel and carrying a path parameter, its
//! rates by Kane's equations with their exact derivatives.

use super::system::{ControlSystem, NodeLinearization, dual, hyper_dual};
use crate::dynamics::NonlinearModel;
use crate::dynamics::kane::Configuration;
use crate::error::{BikeError, NumericalError};
use crate::kinematics::{Geometry, Pose, coordinate::*};
use crate::scalar::Real;
use num_dual::{Dual64, HyperDual64};

/// The pose and the configuration part of Kane's equations at the states `x` (x, y, yaw,
/// lean and steer are used), pitch from the holonomic constraint. Errors where there is no
/// contact or the speed partition is singular.
fn configuration<T: Real>(
    geo: &Geometry<T>,
    x: &[T],
) -> Result<(Pose<T>, Configuration<T>), BikeError> {
    Configuration::rear_wheel(geo, [x[0], x[1], x[2]], x[LEAN_STATE], x[STEER_STATE], 0.0)
}

/// Names of the states of [`SteerControlled`], in order (the keys of the manoeuvres' node
/// records in the shells).
pub const STATE_NAMES: [&str; 8] = [
    "x",
    "y",
    "yaw",
    "lean",
    "steer",
    "lean_rate",
    "steer_rate",
    "rear_wheel_rate",
];

/// Indices of lean, steer, the lean rate and the rear wheel rate among the states of
/// [`SteerControlled`] (the steer rate lies between the two rates).
const LEAN_STATE: usize = 3;
const STEER_STATE: usize = 4;
const LEAN_RATE_STATE: usize = 5;
const REAR_WHEEL_RATE_STATE: usize = 7;

/// The nonlinear bicycle steered by a steer torque: states `[x, y, yaw, lean, steer,
/// lean_rate, steer_rate, rear_wheel_rate]` (m, rad, rad/s), inputs `[T_delta]` (N m), then
/// the drive torque `T_d` on the rear wheel (N m) when [`with_drive`](Self::with_drive), then
/// a path parameter `s` (m, ignored by the rates) when
/// [`with_path_parameter`](Self::with_path_parameter). Pitch and dependent speeds from the
/// constraints, accelerations by Kane's equations.
#[derive(Debug, Clone, Copy)]
pub struct SteerControlled<'a> {
    model: &'a NonlinearModel,
    pub(super) drive: bool,
    pub(super) path_parameter: bool,
}

impl<'a> SteerControlled<'a> {
    /// The steer-controlled system of `model`.
    pub fn new(model: &'a NonlinearModel) -> Self {
        SteerControlled {
            model,
            drive: false,
            path_parameter: false,
        }
    }

    /// The same with the drive torque as a second input.
    pub fn with_drive(self) -> Self {
        SteerControlled {
            drive: true,
            ..self
        }
    }

    /// The variables whose derivatives the dual numbers carry: lean, steer, the three rates
    /// and the torques (the rest follow from the structure, see
    /// [`ControlSystem::linearization`]).
    fn direct_variables(&self) -> std::ops::Range<usize> {
        LEAN_STATE..8 + 1 + usize::from(self.drive)
    }

    /// The rates from Kane's configuration part `c` at pose `pose` (of the node's
    /// configuration) and the node's rates and inputs. Errors where the mass matrix is
    /// singular.
    fn rates_from<T: Real>(
        &self,
        geo: &Geometry<T>,
        pose: &Pose<T>,
        c: &Configuration<T>,
        x: &[T],
        u: &[T],
    ) -> Result<Vec<T>, BikeError> {
        let zero = T::from(0.0);
        let drive = if self.drive { u[1] } else { zero };
        let (speeds, udot) = c
            .accelerations(geo, pose, [x[5], x[6], x[7]], [zero, u[0], drive])
            .ok_or(NumericalError::Singular {
                system: "constrained system of the equations of motion",
            })?;
        Ok(vec![
            speeds[X],
            speeds[Y],
            speeds[YAW],
            speeds[LEAN],
            speeds[STEER],
            udot[LEAN],
            udot[STEER],
            udot[REAR_WHEEL],
        ])
    }

    /// The same with a path parameter as the last node variable.
    pub fn with_path_parameter(self) -> Self {
        SteerControlled {
            path_parameter: true,
            ..self
        }
    }
}

impl ControlSystem for SteerControlled<'_> {
    fn state_size(&self) -> usize {
        8
    }
    fn input_size(&self) -> usize {
        1 + usize::from(self.drive) + usize::from(self.path_parameter)
    }
    fn rates<T: Real>(&self, x: &[T], u: &[T]) -> Result<Vec<T>, BikeError> {
        let geo: Geometry<T> = self.model.geometry().lift(T::from);
        let (pose, c) = configuration(&geo, x)?;
        self.rates_from(&geo, &pose, &c, x, u)
    }

    fn curved(&self) -> Vec<bool> {
        // The rates depend on neither the position x, y nor the path parameter.
        let mut c = vec![false, false, true, true, true, true, true, true, true];
        if self.drive {
            c.push(true);
        }
        if self.path_parameter {
            c.push(false);
        }
        c
    }

    /// The Jacobian by dual numbers along lean, steer, the three rates and the torques only:
    /// the rates ignore x, y and the path parameter, and depend on the yaw only through the
    /// heading of the rear contact's velocity, `(x', y') = R(yaw) v`, so that
    /// `∂x'/∂yaw = -y'` and `∂y'/∂yaw = x'` (the other rates are the same at every heading).
    /// Along the rates and torques the configuration part of Kane's equations (pitch, pose,
    /// speed map, partial velocities, mass matrix) has no derivative: it is computed once in
    /// `f64` and lifted.
    fn linearization(&self, z: &[f64]) -> Result<NodeLinearization, BikeError> {
        let (nx, nv) = (8, z.len());
        let mut jac = vec![0.0; nx * nv];
        let geo = self.model.geometry();
        let (pose0, c0) = configuration(geo, &z[..nx])?;
        let gd: Geometry<Dual64> = geo.lift(Dual64::from);
        let (pd, cd) = (pose0.lift(Dual64::from), c0.lift(Dual64::from));
        let mut f = Vec::new();
        for j in self.direct_variables() {
            let d = dual(z, j);
            let r = if j == LEAN_STATE || j == STEER_STATE {
                let (p, c) = configuration(&gd, &d[..nx])?;
                self.rates_from(&gd, &p, &c, &d[..nx], &d[nx..])?
            } else {
                self.rates_from(&gd, &pd, &cd, &d[..nx], &d[nx..])?
            };
            for i in 0..nx {
                jac[i * nv + j] = r[i].eps;
            }
            f = r.iter().map(|v| v.re).collect();
        }
        jac[X * nv + YAW] = -f[Y];
        jac[Y * nv + YAW] = f[X];
        Ok(NodeLinearization {
            rates: f,
            jacobian: jac,
        })
    }

    /// The Hessian by hyper-dual numbers over the pairs that can be non-zero, the rest in
    /// closed form or zero:
    /// - the yaw row from the linearization: `∂²(μᵀf)/∂yaw ∂z_b = -μ_x ∂y'/∂z_b + μ_y ∂x'/∂z_b`
    ///   (from `(x', y') = R(yaw) v`);
    /// - the torques enter linearly (the accelerations are `M(q)⁻¹ (F(q, w) + B(q) τ)`, the
    ///   kinematic rates not at all): pairs of two torques, and of a torque with a rate, are
    ///   zero; pairs of a torque with lean or steer are evaluated.
    ///
    /// The configuration part of Kane's equations is computed once per kind of pair: in
    /// `f64` for pairs of two rates, in dual numbers along lean (or steer) for the pairs of
    /// lean (or steer) with a rate or a torque, and in hyper-dual numbers only for the pairs
    /// of lean and steer. Checked against [`node_hessian`](super::node_hessian) over all
    /// pairs in the tests.
    fn weighted_hessian(
        &self,
        z: &[f64],
        mu: &[f64],
        linearization: &NodeLinearization,
    ) -> Result<Vec<f64>, BikeError> {
        let (nx, nv) = (8, z.len());
        let mut h = vec![0.0; nv * nv];
        if mu.iter().all(|&m| m == 0.0) {
            return Ok(h);
        }
        let mut set = |a: usize, b: usize, v: f64| {
            h[a * nv + b] = v;
            h[b * nv + a] = v;
        };
        let weighted =
            |r: Vec<HyperDual64>| -> f64 { r.iter().zip(mu).map(|(ri, m)| ri.eps1eps2 * m).sum() };
        let geo = self.model.geometry();
        let gh: Geometry<HyperDual64> = geo.lift(HyperDual64::from);
        let rates = LEAN_RATE_STATE..=REAR_WHEEL_RATE_STATE;
        let torques = 8..8 + 1 + usize::from(self.drive);
        // Pairs of two rates: the configuration part in f64.
        let (pose0, c0) = configuration(geo, &z[..nx])?;
        let (p0, c0) = (pose0.lift(HyperDual64::from), c0.lift(HyperDual64::from));
        for a in rates.clone() {
            for b in a..=REAR_WHEEL_RATE_STATE {
                let d = hyper_dual(z, a, b);
                set(
                    a,
                    b,
                    weighted(self.rates_from(&gh, &p0, &c0, &d[..nx], &d[nx..])?),
                );
            }
        }
        // Lean or steer with a rate or a torque: the configuration part along lean (steer).
        let gd: Geometry<Dual64> = geo.lift(Dual64::from);
        for a in [LEAN_STATE, STEER_STATE] {
            let (pq, cq) = configuration(&gd, &dual(&z[..nx], a))?;
            let first = |v: Dual64| HyperDual64::new(v.re, v.eps, 0.0, 0.0);
            let (pq, cq) = (pq.lift(first), cq.lift(first));
            for b in rates.clone().chain(torques.clone()) {
                let d = hyper_dual(z, a, b);
                set(
                    a,
                    b,
                    weighted(self.rates_from(&gh, &pq, &cq, &d[..nx], &d[nx..])?),
                );
            }
        }
        // Lean and steer together: everything in hyper-dual numbers.
        for (a, b) in [
            (LEAN_STATE, LEAN_STATE),
            (LEAN_STATE, STEER_STATE),
            (STEER_STATE, STEER_STATE),
        ] {
            let d = hyper_dual(z, a, b);
            let (p, c) = configuration(&gh, &d[..nx])?;
            set(
                a,
                b,
                weighted(self.rates_from(&gh, &p, &c, &d[..nx], &d[nx..])?),
            );
        }
        let jac = &linearization.jacobian;
        for b in 0..nv {
            set(YAW, b, -mu[X] * jac[Y * nv + b] + mu[Y] * jac[X * nv + b]);
        }
        Ok(h)
    }

    fn names(&self) -> Vec<String> {
        let mut n: Vec<String> = STATE_NAMES.iter().map(|s| s.to_string()).collect();
        n.push("steer_torque".into());
        if self.drive {
            n.push("drive_torque".into());
        }
        if self.path_parameter {
            n.push("path_parameter".into());
        }
        n
    }
}
