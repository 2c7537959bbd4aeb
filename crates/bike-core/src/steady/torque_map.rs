//! Rider-held steady turns and the steer-torque map.
//!
//! A rider who holds the handlebar can follow any circle at any speed (within the limits of
//! contact): lean balances the turn (`T_phi = 0`) and the steer torque is whatever holds the
//! steer, `T_delta = s² a_delta + g b_delta`. On a grid of speeds and radii this map shows
//! where the torque changes sign and slope (Basu-Mandal et al. 2007, discussion after
//! Fig. 5): zero torque is a hands-free turn.

use super::{D2, SteadyTurn, SteadyTurns, gradient};
use crate::error::{BikeError, InputError, NumericalError};
use crate::kinematics::coordinate::*;
use serde::Serialize;

/// Most turns a torque map may hold (speeds × radii).
pub const MAX_TURNS: usize = 10_000_000;

/// Steady turns held by the rider over a grid of speeds and radii.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TorqueMap {
    /// Forward speeds of the rear contact, m/s.
    pub speeds: Vec<f64>,
    /// Radii of the rear wheel centre's path, m (positive to the right).
    pub radii: Vec<f64>,
    /// `turns[i][j]` at `speeds[i]`, `radii[j]`; `None` where no turn was found.
    pub turns: Vec<Vec<Option<SteadyTurn>>>,
}

impl SteadyTurns {
    /// The steady turn at rear contact speed `speed` (m/s) on a circle of the rear wheel
    /// centre of `radius` (m, positive to the right), balanced in lean (`T_phi = 0`) and held
    /// in steer by the rider, by Newton's method from `guess = [lean, steer]` (rad).
    pub fn held_turn(
        &self,
        speed: f64,
        radius: f64,
        guess: [f64; 2],
    ) -> Result<SteadyTurn, BikeError> {
        if !speed.is_finite() || speed <= 0.0 {
            return Err(InputError::InvalidSpeed { speed }.into());
        }
        super::check_radius_and_guess(radius, guess)?;
        let g = self.gravity();
        let rr = self.geometry().rR;
        let weight =
            g.max(1.0) * (self.parameters().mB + self.parameters().mH) * self.parameters().w;
        let p = self
            .newton2(guess, |p| {
                let (k, dk, c) = self.curvature_with_gradient(p)?;
                let scale = c.n[REAR_WHEEL] * rr;
                let s2 = D2::from(speed * speed) / (scale * scale);
                let (t_phi, dt_phi) = gradient(&((s2 * c.a[0] + c.b[0] * g) / weight));
                Some((
                    [t_phi, k * radius - 1.0],
                    [dt_phi, [dk[0] * radius, dk[1] * radius]],
                ))
            })
            .ok_or(NumericalError::NoConvergence {
                what: "rider-held steady turn at this speed and radius",
                hint: "",
            })?;
        let c = self.coefficients(p[0], p[1])?;
        let s = super::scale_for_speed(&c, speed, rr);
        self.describe(p[0], p[1], &c, s)
    }

    /// The steer-torque map: [`SteadyTurns::held_turn`] on every speed and radius, each
    /// started from its neighbour (from the largest radius inwards) or from the small-angle
    /// estimates `lean = atan(v²/(g R))`, `steer = atan(w/R)/cos(lam)`.
    pub fn torque_map(&self, speeds: &[f64], radii: &[f64]) -> Result<TorqueMap, BikeError> {
        self.torque_map_with(speeds, radii, None)
    }

    /// [`SteadyTurns::torque_map`], stopped with [`BikeError::Interrupted`] soon after
    /// `cancel` is set (it is checked after every turn).
    pub fn torque_map_with(
        &self,
        speeds: &[f64],
        radii: &[f64],
        cancel: Option<&std::sync::atomic::AtomicBool>,
    ) -> Result<TorqueMap, BikeError> {
        let cancelled = || cancel.is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed));
        let bad = |reason: String| -> BikeError { InputError::InvalidOption { reason }.into() };
        if speeds.is_empty() || radii.is_empty() {
            return Err(bad(
                "the torque map needs at least one speed and one radius".into(),
            ));
        }
        if speeds.len().saturating_mul(radii.len()) > MAX_TURNS {
            return Err(bad(format!(
                "{} speeds x {} radii is more than the limit of {MAX_TURNS} turns",
                speeds.len(),
                radii.len()
            )));
        }
        if let Some(v) = speeds.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            return Err(bad(format!(
                "`speeds` must be finite and positive (the rear contact moving forward), got {v}"
            )));
        }
        if let Some(r) = radii.iter().find(|r| !(r.is_finite() && **r != 0.0)) {
            return Err(bad(format!("`radii` must be finite and nonzero, got {r}")));
        }
        let p = self.parameters();
        let mut order: Vec<usize> = (0..radii.len()).collect();
        order.sort_by(|&a, &b| radii[b].abs().total_cmp(&radii[a].abs()));
        let turns = speeds
            .iter()
            .map(|&v| {
                let mut row = vec![None; radii.len()];
                let mut last: Option<(f64, [f64; 2])> = None;
                for &j in &order {
                    if cancelled() {
                        return Err(BikeError::Interrupted);
                    }
                    let r = radii[j];
                    let estimate = [
                        (v * v / (p.g.max(1e-9) * r)).atan(),
                        (p.w / r).atan() / p.lam.cos(),
                    ];
                    let guess = match last {
                        Some((rl, g)) if rl.signum() == r.signum() => g,
                        _ => estimate,
                    };
                    let t = self
                        .held_turn(v, r, guess)
                        .or_else(|_| self.held_turn(v, r, estimate))
                        .ok();
                    if let Some(t) = &t {
                        last = Some((r, [t.lean, t.steer]));
                    }
                    row[j] = t;
                }
                Ok(row)
            })
            .collect::<Result<_, BikeError>>()?;
        Ok(TorqueMap {
            speeds: speeds.to_vec(),
            radii: radii.to_vec(),
            turns,
        })
    }
}
