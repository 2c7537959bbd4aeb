//! The Hopf point of upright straight running at the weave speed, and its first Lyapunov
//! coefficient: whether the periodic weave motions born there are unstable and lie on the
//! self-stable side (subcritical) or stable on the other (supercritical).
//!
//! The hands-free bicycle conserves its energy `E = T + V`, so straight running is a line of
//! equilibria (one per speed) and the Hopf point is one within each energy level. Energy is
//! the parameter: on the level `E = E0` of straight running at the weave speed `v_w`, the
//! rear wheel rate `w` follows from the lean, steer and their rates,
//! `x = [phi, delta, phi_dot, delta_dot]`, as the root of `E(x, w) = E0` near `-v_w / rR`
//! (the energy is quadratic in `w`, so the root is in closed form), and the motion on the
//! level is the 4-dimensional system `x' = g(x) = [phi_dot, delta_dot, phi_ddot, delta_ddot]`.
//! Its equilibrium `x0` (upright, steer `0` or `pi` for a reversed handlebar) has the weave
//! pair `±iω` of the linear model at `v_w` (the energy is even in `x`, so `w` has no first
//! derivative there and the Jacobian is the linear model's `A(v_w)`).
//!
//! The first Lyapunov coefficient is Kuznetsov's invariant formula (*Elements of Applied
//! Bifurcation Theory*, 3rd ed., §3.5, eq. 3.20):
//!
//! `l1 = Re[⟨p, C(q,q,q̄)⟩ − 2⟨p, B(q, A⁻¹B(q,q̄))⟩ + ⟨p, B(q̄, (2iωI − A)⁻¹B(q,q))⟩] / (2ω)`
//!
//! with `A q = iω q`, `Aᵀ p = −iω p`, `⟨p, q⟩ = p̄ᵀq = 1`, and `B`, `C` the second and
//! third derivatives of `g` at `x0` as symmetric multilinear forms. Every derivative is exact:
//! `g` is evaluated once per multilinear term in hyper-hyper-dual numbers (num-dual), whose
//! `ε1ε2ε3` part is `C(u, v, w)` and whose `ε1ε2` part is `B(u, v)`; pitch and dependent
//! speeds come from the constraints inside, as everywhere.
//!
//! Near the Hopf point the normal form `ż = (α + iω) z + c1 |z|² z` (`l1 = Re c1 / ω`, `α`
//! the real part of the weave pair on the level) has periodic orbits of radius
//! `|z| = sqrt(-α / (ω l1))`, i.e. of lean amplitude `2 |z| |q_phi|` for `q` so normalized.

use crate::dynamics::{Formulation, NonlinearModel, hands_free_energy, hands_free_rates};
use crate::error::{BikeError, NumericalError};
use crate::kinematics::Geometry;
use crate::kinematics::Handlebar;
use nalgebra::{Complex, Matrix4, Vector4};
use num_dual::{DualNum, HyperHyperDual64};
use serde::Serialize;

type C64 = Complex<f64>;
type H = HyperHyperDual64;

/// Whether the periodic motions born at a Hopf point are unstable (and exist where the
/// equilibrium is stable) or stable (where it is unstable).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Criticality {
    /// `l1 > 0`: unstable periodic motions on the stable side, which bound its basin.
    Subcritical,
    /// `l1 < 0`: stable periodic motions on the unstable side.
    Supercritical,
    /// `l1 = 0` to round-off: a higher-order coefficient decides.
    Degenerate,
}

impl Criticality {
    /// `subcritical`, `supercritical` or `degenerate`.
    pub fn as_str(self) -> &'static str {
        match self {
            Criticality::Subcritical => "subcritical",
            Criticality::Supercritical => "supercritical",
            Criticality::Degenerate => "degenerate",
        }
    }
}

/// The Hopf point of straight running at the weave speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HopfPoint {
    /// Which straight running: handlebar forward or turned through pi.
    pub handlebar: Handlebar,
    /// The weave speed (forward speed of the rear contact), m/s.
    pub speed: f64,
    /// The weave frequency `ω` there, rad/s.
    pub frequency: f64,
    /// `2π/ω`, s.
    pub period: f64,
    /// Energy of the straight running there, J (potential zero with the mass centres on the
    /// ground).
    pub energy: f64,
    /// The first Lyapunov coefficient `l1` on the energy level (units of
    /// 1/(s·z²), with `z` the amplitude of the eigenvector `q` normalized by `⟨p, q⟩ = 1` and
    /// `|q| = 1`).
    pub first_lyapunov_coefficient: f64,
    /// The verdict from its sign.
    pub criticality: Criticality,
    /// The critical eigenvector `q` (`A q = iω q`, unit norm, lean component real positive)
    /// over `[phi, delta, phi_dot, delta_dot]`, each entry `[re, im]`.
    pub eigenvector: [C64; 4],
    /// The lean amplitude of a periodic orbit per unit `sqrt(-α)`, rad·s^½: the orbit of a
    /// level whose weave pair has real part `α` (1/s, of the sign opposite to `l1`) has lean
    /// amplitude `sqrt(-α) · this`. NaN when degenerate.
    pub lean_amplitude_per_sqrt_alpha: f64,
}

impl NonlinearModel {
    /// The critical speeds of straight running with the handlebar `handlebar` from its
    /// linear model (the Newton–Euler linearization) on speeds 0 to 100 m/s in steps of
    /// 0.01 m/s: the weave speed, the capsize speed and the stable speed ranges.
    pub fn straight_running_critical_speeds(
        &self,
        handlebar: Handlebar,
    ) -> Result<crate::eigen::CriticalSpeeds, BikeError> {
        let speeds: Vec<f64> = (0..=10_000).map(|i| i as f64 * 0.01).collect();
        self.straight_running_linear(handlebar)?
            .eigen_sweep(&speeds)?
            .critical_speeds()
    }

    /// The linear model of straight running with the handlebar `handlebar` (the exact
    /// Newton–Euler linearization, the forward speed its parameter), at this bicycle's
    /// gravity.
    pub fn straight_running_linear(
        &self,
        handlebar: Handlebar,
    ) -> Result<crate::linear::LinearModel, BikeError> {
        Ok(self
            .linearize(1.0, handlebar, Formulation::NewtonEuler)?
            .model(self.parameters().g))
    }

    /// The Hopf point of straight running with the handlebar `handlebar` at its weave speed
    /// (the first speed, from 0 to 100 m/s, where the weave pair becomes stable), with the
    /// first Lyapunov coefficient.
    ///
    /// ```
    /// use bike_core::{Handlebar, NonlinearModel, Parameters};
    /// let bike = NonlinearModel::new(&Parameters::benchmark()).unwrap();
    /// let h = bike.weave_hopf(Handlebar::Forward).unwrap();
    /// assert!((h.speed - 4.29238253634111).abs() < 1e-9);
    /// assert!((h.frequency - 3.43503384866144).abs() < 1e-8);
    /// ```
    pub fn weave_hopf(&self, handlebar: Handlebar) -> Result<HopfPoint, BikeError> {
        let critical = self.straight_running_critical_speeds(handlebar)?;
        let speed = critical.weave_speed.ok_or(NumericalError::NoConvergence {
            what: "weave speed (the weave pair never becomes stable from 0 to 100 m/s)",
            hint: "",
        })?;
        let frequency = critical
            .changes
            .iter()
            .find(|c| c.speed == speed)
            .map(|c| c.frequency)
            .unwrap_or(f64::NAN);
        let level = Level::new(self, handlebar, speed)?;
        let a = level.jacobian()?;
        // The critical eigenvectors: inverse iteration from the linear model's frequency.
        let shift = C64::new(0.0, frequency);
        let ac = a.map(|x| C64::new(x, 0.0));
        let right = inverse_iteration(&ac, shift)?;
        let left = inverse_iteration(&ac.transpose(), shift)?;
        let lambda = right.dotc(&(ac * right)) / right.dotc(&right);
        let omega = lambda.im;
        // Scale q: unit norm, lean component real positive; p: p̄ᵀq = 1 with left = p̄.
        let phase = right[0].conj() / right[0].norm();
        let q = right * (phase / right.norm());
        let p_bar = left / left.dot(&q);
        let bq = |u: &Vector4<C64>, v: &Vector4<C64>| level.bilinear(u, v);
        let qb = q.conjugate();
        let b_qqb = bq(&q, &qb)?;
        let b_qq = bq(&q, &q)?;
        let c_qqqb = level.trilinear(&q, &q, &qb)?;
        let singular = || NumericalError::Singular {
            system: "Jacobian at the Hopf point",
        };
        let h1 = ac.try_inverse().ok_or_else(singular)? * b_qqb;
        let h2 = (Matrix4::<C64>::identity() * C64::new(0.0, 2.0 * omega) - ac)
            .try_inverse()
            .ok_or_else(singular)?
            * b_qq;
        let pair = |w: Vector4<C64>| p_bar.dot(&w);
        let sum = pair(c_qqqb) - pair(bq(&q, &h1)?) * 2.0 + pair(bq(&qb, &h2)?);
        let l1 = sum.re / (2.0 * omega);
        // Degenerate where l1 is round-off against the size of its terms.
        let scale = pair(c_qqqb).norm() + pair(bq(&q, &h1)?).norm() + pair(bq(&qb, &h2)?).norm();
        let criticality = if l1.abs() <= 1e-10 * scale.max(f64::MIN_POSITIVE) {
            Criticality::Degenerate
        } else if l1 > 0.0 {
            Criticality::Subcritical
        } else {
            Criticality::Supercritical
        };
        let lean_amplitude_per_sqrt_alpha = if criticality == Criticality::Degenerate {
            f64::NAN
        } else {
            2.0 * q[0].norm() / (omega * l1.abs()).sqrt()
        };
        Ok(HopfPoint {
            handlebar,
            speed,
            frequency: omega,
            period: 2.0 * std::f64::consts::PI / omega,
            energy: level.e0,
            first_lyapunov_coefficient: l1,
            criticality,
            eigenvector: std::array::from_fn(|k| q[k]),
            lean_amplitude_per_sqrt_alpha,
        })
    }
}

/// An eigenvector of `m` for the eigenvalue nearest `shift`, by inverse iteration.
fn inverse_iteration(m: &Matrix4<C64>, shift: C64) -> Result<Vector4<C64>, BikeError> {
    // Shifted a hair off the eigenvalue so that the shifted matrix stays invertible.
    let near = shift * C64::new(1.0 + 1e-9, 0.0) + C64::new(1e-9, 0.0);
    let inv = (m - Matrix4::identity() * near)
        .try_inverse()
        .ok_or(NumericalError::Singular {
            system: "shifted Jacobian at the Hopf point",
        })?;
    let mut v = Vector4::new(
        C64::new(1.0, 0.0),
        C64::new(0.5, 0.1),
        C64::new(0.25, -0.2),
        C64::new(0.125, 0.3),
    );
    for _ in 0..6 {
        v = inv * v;
        v /= C64::new(v.norm(), 0.0);
    }
    Ok(v)
}

/// The energy level of straight running at the weave speed, and the motion on it.
struct Level<'a> {
    model: &'a NonlinearModel,
    geo: Geometry<H>,
    steer0: f64,
    pitch0: f64,
    w0: f64,
    e0: f64,
}

impl<'a> Level<'a> {
    fn new(model: &'a NonlinearModel, handlebar: Handlebar, speed: f64) -> Result<Self, BikeError> {
        let p = model.parameters();
        let steer0 = handlebar.steer();
        let pitch0 = crate::kinematics::pitch(model.geometry(), 0.0, steer0, 0.0)?;
        let w0 = -speed / p.rR;
        let geo = Geometry::<H>::new(p);
        let mut level = Level {
            model,
            geo,
            steer0,
            pitch0,
            w0,
            e0: 0.0,
        };
        let zero = [H::from(0.0); 4];
        level.e0 = level.energy(&zero, H::from(w0))?.re;
        Ok(level)
    }

    /// `E(x, w)` at `x0 + x`.
    fn energy(&self, x: &[H; 4], w: H) -> Result<H, BikeError> {
        let state = [x[0], x[1] + self.steer0, x[2], x[3], w];
        hands_free_energy(&self.geo, &state, self.pitch0)
    }

    /// `g(x0 + x)`: the rates and accelerations on the level.
    fn rhs(&self, x: &[H; 4]) -> Result<[H; 4], BikeError> {
        // E is quadratic in w: E = a w² + b w + c.
        let (e_m, e_0, e_p) = (
            self.energy(x, H::from(-1.0))?,
            self.energy(x, H::from(0.0))?,
            self.energy(x, H::from(1.0))?,
        );
        let a = (e_p + e_m) * 0.5 - e_0;
        let b = (e_p - e_m) * 0.5;
        let c = e_0 - self.e0;
        let disc = (b * b - a * c * 4.0).sqrt();
        // The root of the sign of the rolling direction.
        let w = if self.w0 < 0.0 {
            (-b - disc) / (a * 2.0)
        } else {
            (-b + disc) / (a * 2.0)
        };
        let state = [x[0], x[1] + self.steer0, x[2], x[3], w];
        let g = hands_free_rates(self.model.parameters(), &self.geo, &state, self.pitch0)?;
        Ok([g[0], g[1], g[2], g[3]])
    }

    /// `g` at `x0 + ε1 u + ε2 v + ε3 w` for real directions.
    fn seeded(&self, u: &[f64; 4], v: &[f64; 4], w: &[f64; 4]) -> Result<[H; 4], BikeError> {
        let x: [H; 4] = std::array::from_fn(|k| H::new(0.0, u[k], v[k], w[k], 0.0, 0.0, 0.0, 0.0));
        self.rhs(&x)
    }

    fn jacobian(&self) -> Result<Matrix4<f64>, BikeError> {
        let mut a = Matrix4::zeros();
        for j in 0..4 {
            let mut e = [0.0; 4];
            e[j] = 1.0;
            let g = self.seeded(&e, &[0.0; 4], &[0.0; 4])?;
            for i in 0..4 {
                a[(i, j)] = g[i].eps1;
            }
        }
        Ok(a)
    }

    /// `B(u, v)` for complex directions, from the real bilinear form by linearity.
    fn bilinear(&self, u: &Vector4<C64>, v: &Vector4<C64>) -> Result<Vector4<C64>, BikeError> {
        let parts = |z: &Vector4<C64>| -> [([f64; 4], C64); 2] {
            [
                (std::array::from_fn(|k| z[k].re), C64::new(1.0, 0.0)),
                (std::array::from_fn(|k| z[k].im), C64::new(0.0, 1.0)),
            ]
        };
        let mut out = Vector4::zeros();
        for (ur, cu) in parts(u) {
            for (vr, cv) in parts(v) {
                let g = self.seeded(&ur, &vr, &[0.0; 4])?;
                for k in 0..4 {
                    out[k] += cu * cv * g[k].eps1eps2;
                }
            }
        }
        Ok(out)
    }

    /// `C(u, v, w)` for complex directions, from the real trilinear form by linearity.
    fn trilinear(
        &self,
        u: &Vector4<C64>,
        v: &Vector4<C64>,
        w: &Vector4<C64>,
    ) -> Result<Vector4<C64>, BikeError> {
        let parts = |z: &Vector4<C64>| -> [([f64; 4], C64); 2] {
            [
                (std::array::from_fn(|k| z[k].re), C64::new(1.0, 0.0)),
                (std::array::from_fn(|k| z[k].im), C64::new(0.0, 1.0)),
            ]
        };
        let mut out = Vector4::zeros();
        for (ur, cu) in parts(u) {
            for (vr, cv) in parts(v) {
                for (wr, cw) in parts(w) {
                    let g = self.seeded(&ur, &vr, &wr)?;
                    for k in 0..4 {
                        out[k] += cu * cv * cw * g[k].eps1eps2eps3;
                    }
                }
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Parameters;

    /// The exact multilinear forms against central differences of `g` along a direction:
    /// `d²/ds² g(x0 + s u) = B(u, u)`, `d³/ds³ g(x0 + s u) = C(u, u, u)`.
    #[test]
    fn derivatives_match_finite_differences() {
        let bike = NonlinearModel::new(&Parameters::benchmark()).unwrap();
        let level = Level::new(&bike, Handlebar::Forward, 4.5).unwrap();
        let u = [0.3, -0.2, 0.5, 0.4];
        let exact = level.seeded(&u, &u, &u).unwrap();
        let g = |s: f64| -> [f64; 4] {
            let x: [H; 4] = std::array::from_fn(|k| H::from(s * u[k]));
            level.rhs(&x).unwrap().map(|v| v.re)
        };
        let h = 1e-3;
        for k in 0..4 {
            let (m2, m1, z, p1, p2) = (g(-2.0 * h)[k], g(-h)[k], g(0.0)[k], g(h)[k], g(2.0 * h)[k]);
            let second = (p1 - 2.0 * z + m1) / (h * h);
            let third = (p2 - 2.0 * p1 + 2.0 * m1 - m2) / (2.0 * h * h * h);
            let first = (p1 - m1) / (2.0 * h);
            assert!(
                (exact[k].eps1 - first).abs() < 1e-5 * (1.0 + first.abs()),
                "J {k}: {} vs {first}",
                exact[k].eps1
            );
            assert!(
                (exact[k].eps1eps2 - second).abs() < 1e-4 * (1.0 + second.abs()),
                "B {k}: {} vs {second}",
                exact[k].eps1eps2
            );
            assert!(
                (exact[k].eps1eps2eps3 - third).abs() < 1e-2 * (1.0 + third.abs()),
                "C {k}: {} vs {third}",
                exact[k].eps1eps2eps3
            );
        }
    }
}
