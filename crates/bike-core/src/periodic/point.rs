//! The reduced hands-free equations `x' = f(x)` and the energy `E(x)` at one state `x =
//! [lean, steer, lean_rate, steer_rate, rear_wheel_rate]`, with their exact derivatives, by
//! Kane's equations in their two parts ([`Configuration`]).
//!
//! Only lean and steer enter the configuration part (pitch, pose, speed map, partial
//! velocities, mass matrix `M`); the rates enter through the speeds alone. So the
//! configuration part is computed twice, in dual numbers along lean and along steer (scalar
//! ones, plain pairs, cheaper to move than the vector ones), with the speed part on each;
//! the derivatives along the three rates take the speed part once more, in dual numbers
//! along the three, on the configuration part's values. The energy is
//! `E = ½ wᵀ M(q) w + V(q)` with `w` the independent speeds (the kinetic energy of the four
//! bodies, since every velocity is `Σ_r v_r w_r` with the partial velocities `v_r` of `M`),
//! so that `∂E/∂w = M w` from the configuration part's values, and `∂E/∂q` from
//! `½ wᵀ M w + V` in the dual numbers of lean and steer.
//!
//! Checked against Newton–Euler's rates and the energy of the four bodies (both in dual
//! numbers along every variable) in the tests.

use crate::dynamics::kane::Configuration;
use crate::error::{BikeError, NumericalError};
use crate::kinematics::coordinate::{LEAN, REAR_WHEEL, STEER};
use crate::kinematics::{Geometry, Pose};
use crate::parameters::Parameters;
use crate::scalar::Real;
use nalgebra::{Const, U1};
use num_dual::{Derivative, Dual64, DualVec};

/// Dual numbers along the three rates.
type D3 = DualVec<f64, Const<3>>;

/// The bicycle's geometry in each scalar type the derivatives use.
#[derive(Debug, Clone)]
pub(super) struct Geometries {
    plain: Geometry<f64>,
    dual: Geometry<Dual64>,
    d3: Geometry<D3>,
}

impl Geometries {
    pub(super) fn new(p: &Parameters) -> Self {
        Geometries {
            plain: Geometry::new(p),
            dual: Geometry::new(p),
            d3: Geometry::new(p),
        }
    }
}

/// `f` and its Jacobian, and the gradient of `E`, at one state.
#[derive(Debug, Clone, Copy)]
pub(super) struct PointDerivatives {
    /// `f(x)`.
    pub rates: [f64; 5],
    /// `∂f/∂x`, row `i` the derivatives of `f_i`.
    pub jacobian: [[f64; 5]; 5],
    /// `∇E`.
    pub gradient: [f64; 5],
}

fn singular() -> BikeError {
    NumericalError::Singular {
        system: "generalized mass matrix of the hands-free bicycle",
    }
    .into()
}

/// `½ wᵀ M w + V` with constant speeds `w`.
fn energy_of<T: Real>(geo: &Geometry<T>, pose: &Pose<T>, c: &Configuration<T>, w: [f64; 3]) -> T {
    let m = c.mass_matrix();
    let mut kinetic = T::zero();
    for r in 0..3 {
        for s in 0..3 {
            kinetic += m[3 * r + s] * (0.5 * w[r] * w[s]);
        }
    }
    kinetic + crate::dynamics::energy::potential_energy(geo, pose)
}

/// The accelerations `[lean, steer, rear wheel]` at configuration `c` with independent
/// speeds `w` and no torques.
fn accelerations<T: Real>(
    geo: &Geometry<T>,
    pose: &Pose<T>,
    c: &Configuration<T>,
    w: [T; 3],
) -> Result<[T; 3], BikeError> {
    let (_, udot) = c
        .accelerations(geo, pose, w, [T::zero(); 3])
        .ok_or_else(singular)?;
    Ok([udot[LEAN], udot[STEER], udot[REAR_WHEEL]])
}

/// The pose and configuration part at lean and steer in the scalar type `T`.
fn configuration<T: Real>(
    geo: &Geometry<T>,
    lean: T,
    steer: T,
    pitch_guess: f64,
) -> Result<(Pose<T>, Configuration<T>), BikeError> {
    Configuration::rear_wheel(geo, [T::zero(); 3], lean, steer, pitch_guess)
}

/// A pose and its configuration part in dual numbers along one direction.
type Along = (Pose<Dual64>, Configuration<Dual64>);

/// The configuration parts along lean and along steer (dual numbers) at `x`.
fn along_lean_and_steer(
    geo: &Geometries,
    x: &[f64; 5],
    pitch_guess: f64,
) -> Result<[Along; 2], BikeError> {
    let along = |k: usize| {
        let seeded = |i: usize| if i == k { 1.0 } else { 0.0 };
        let (lean, steer) = (Dual64::new(x[0], seeded(0)), Dual64::new(x[1], seeded(1)));
        configuration(&geo.dual, lean, steer, pitch_guess)
    };
    Ok([along(0)?, along(1)?])
}

/// `∇E` from the configuration parts along lean and along steer, `∂E/∂w = M w` from their
/// values.
fn gradient(geo: &Geometries, parts: &[Along; 2], w: [f64; 3]) -> [f64; 5] {
    let [(pose_lean, c_lean), (pose_steer, c_steer)] = parts;
    let m = c_lean.mass_matrix();
    let mut gradient = [
        energy_of(&geo.dual, pose_lean, c_lean, w).eps,
        energy_of(&geo.dual, pose_steer, c_steer, w).eps,
        0.0,
        0.0,
        0.0,
    ];
    for r in 0..3 {
        gradient[2 + r] = (0..3).map(|s| m[3 * r + s].re * w[s]).sum();
    }
    gradient
}

/// `∇E(x)`.
pub(super) fn energy_gradient(
    geo: &Geometries,
    x: &[f64; 5],
    pitch_guess: f64,
) -> Result<[f64; 5], BikeError> {
    let w = [x[2], x[3], x[4]];
    Ok(gradient(
        geo,
        &along_lean_and_steer(geo, x, pitch_guess)?,
        w,
    ))
}

/// `E(x)`, J.
pub(super) fn energy(geo: &Geometries, x: &[f64; 5], pitch_guess: f64) -> Result<f64, BikeError> {
    let (pose, c) = configuration(&geo.plain, x[0], x[1], pitch_guess)?;
    Ok(energy_of(&geo.plain, &pose, &c, [x[2], x[3], x[4]]))
}

/// `f`, `∂f/∂x` and `∇E` at `x`.
pub(super) fn derivatives(
    geo: &Geometries,
    x: &[f64; 5],
    pitch_guess: f64,
) -> Result<PointDerivatives, BikeError> {
    let w = [x[2], x[3], x[4]];
    let parts = along_lean_and_steer(geo, x, pitch_guess)?;
    let [(pose_lean, c_lean), (pose_steer, c_steer)] = &parts;
    let (pose, c) = (pose_lean.lift(|v| v.re), c_lean.lift(|v| v.re));
    // The rows of f: the kinematic ones (lean' and steer' are the rates), then the
    // accelerations: the columns of lean and steer from their configuration parts...
    let mut jacobian = [[0.0; 5]; 5];
    jacobian[0][2] = 1.0;
    jacobian[1][3] = 1.0;
    let w_dual = w.map(Dual64::from_re);
    let along_lean = accelerations(&geo.dual, pose_lean, c_lean, w_dual)?;
    let along_steer = accelerations(&geo.dual, pose_steer, c_steer, w_dual)?;
    for k in 0..3 {
        jacobian[2 + k][0] = along_lean[k].eps;
        jacobian[2 + k][1] = along_steer[k].eps;
    }
    // ... and the columns of the rates from the speed part along the three.
    let lift = |v: f64| D3::from_re(v);
    let seeded: [D3; 3] =
        std::array::from_fn(|r| D3::new(w[r], Derivative::derivative_generic(Const::<3>, U1, r)));
    let along_rates = accelerations(&geo.d3, &pose.lift(lift), &c.lift(lift), seeded)?;
    for k in 0..3 {
        let d = along_rates[k].eps.unwrap_generic(Const::<3>, U1);
        for r in 0..3 {
            jacobian[2 + k][2 + r] = d[r];
        }
    }
    let udot = along_lean.map(|v| v.re);
    let rates = [x[2], x[3], udot[0], udot[1], udot[2]];
    let gradient = gradient(geo, &parts, w);
    Ok(PointDerivatives {
        rates,
        jacobian,
        gradient,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{hands_free_energy, hands_free_rates};
    use nalgebra::{Const, U1};
    use num_dual::{Derivative, DualVec};

    type N5 = DualVec<f64, Const<5>>;

    /// Kane's equations in parts against Newton–Euler's rates in dual numbers along every
    /// state, and the energy `½ wᵀ M w + V` against the four bodies' energy in dual numbers
    /// along every state (another derivation each, so they agree to round-off: 1e-11 of the
    /// largest entry), at states of both handlebars.
    #[test]
    fn the_derivatives_in_parts_equal_the_plain_ones() {
        let p = Parameters::benchmark();
        let geo = Geometries::new(&p);
        let g5: Geometry<N5> = Geometry::new(&p);
        let states = [
            ([0.2, -0.1, 0.5, -1.2, -14.0], 0.0),
            ([-0.35, 0.4, -1.5, 2.0, -9.0], 0.0),
            (
                [0.1, std::f64::consts::PI + 0.05, 0.3, 0.2, -16.0],
                std::f64::consts::PI,
            ),
        ];
        for (x, steer0) in states {
            let guess = crate::kinematics::pitch(&geo.plain, 0.0, steer0, 0.0).unwrap();
            let seeded: [N5; 5] = std::array::from_fn(|i| {
                N5::new(x[i], Derivative::derivative_generic(Const::<5>, U1, i))
            });
            let ne = hands_free_rates(&p, &g5, &seeded, guess).unwrap();
            let e = hands_free_energy(&g5, &seeded, guess).unwrap();
            let g = e.eps.unwrap_generic(Const::<5>, U1);
            assert!((energy(&geo, &x, guess).unwrap() - e.re).abs() < 1e-11 * e.re.abs());
            let g0 = energy_gradient(&geo, &x, guess).unwrap();
            for c in 0..5 {
                assert!((g0[c] - g[c]).abs() < 1e-11 * g.amax(), "∂E/∂x{c}");
            }
            let d = derivatives(&geo, &x, guess).unwrap();
            let scale = ne.iter().map(|v| v.re.abs()).fold(1.0, f64::max);
            for (r, v) in ne.iter().enumerate() {
                assert!((d.rates[r] - v.re).abs() < 1e-11 * scale);
                let dv = v.eps.unwrap_generic(Const::<5>, U1);
                let row = dv.amax().max(1.0);
                for c in 0..5 {
                    assert!(
                        (d.jacobian[r][c] - dv[c]).abs() < 1e-11 * row,
                        "∂f{r}/∂x{c}: {} vs {}",
                        d.jacobian[r][c],
                        dv[c]
                    );
                }
            }
            let gs = g.amax();
            for c in 0..5 {
                assert!((d.gradient[c] - g[c]).abs() < 1e-11 * gs, "∂E/∂x{c}");
            }
        }
    }
}
