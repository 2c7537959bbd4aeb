//! The notable points of a branch of orbits: folds in energy and changes of stability
//! (cyclic folds, period doublings, torus bifurcations), their test functions, and their
//! location on the branch by the Illinois iteration on one continuation step.

use super::collocation::{EnergyScale, Problem};
use super::orbit::PeriodicOrbit;
use crate::error::BikeError;
use crate::numerics::roots::illinois;
use crate::scalar::C64;
use nalgebra::{DVector, SMatrix};
use serde::Serialize;

/// The kinds of notable points between two orbits of a branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BranchPointKind {
    /// The energy has an extremum along the branch: it turns back (a fold in energy).
    EnergyFold,
    /// A real multiplier crosses the unit circle at +1: a fold of cycles or a branch point.
    CyclicFold,
    /// A real multiplier crosses the unit circle at −1: a period doubling.
    PeriodDoubling,
    /// A complex pair crosses the unit circle: a torus (Neimark–Sacker) bifurcation.
    Torus,
}

impl BranchPointKind {
    /// The kebab-case name, as serialized (`energy-fold`, …).
    pub fn as_str(&self) -> &'static str {
        match self {
            BranchPointKind::EnergyFold => "energy-fold",
            BranchPointKind::CyclicFold => "cyclic-fold",
            BranchPointKind::PeriodDoubling => "period-doubling",
            BranchPointKind::Torus => "torus",
        }
    }
}

/// A notable point of a branch, between orbits `index − 1` and `index`: located on the
/// branch where its test function is zero ([`BranchOptions::locate_points`](super::BranchOptions::locate_points)), or else
/// midway between the two orbits.
///
/// The test functions, zero exactly at the point and of opposite signs on either side:
/// - energy fold: the energy component of the branch's tangent `dz/ds` (from the Jacobian
///   of the arclength system);
/// - cyclic fold (a multiplier through +1): the sum of the principal 3×3 minors of `I − Φ`,
///   `Φ` the monodromy matrix, which is `q(1)` for the characteristic polynomial `(μ − 1)²
///   q(μ)`: the product of `1 − μ` over the non-trivial multipliers, found without telling
///   them from the trivial pair at 1 (which an error splits);
/// - period doubling (through −1): `det(I + Φ)`;
/// - torus (a complex pair through the circle): `|μ|² − 1` of the complex pair nearest it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchPoint {
    /// What happens there.
    pub kind: BranchPointKind,
    /// The orbit just past the point (the point lies between this orbit and the one before).
    pub index: usize,
    /// Mean forward speed of the orbit at the point, m/s.
    pub mean_speed: f64,
    /// Its energy, J.
    pub energy: f64,
    /// Its period, s.
    pub period: f64,
    /// Its largest |lean|, rad.
    pub lean_amplitude: f64,
    /// For a change of stability, the crossing multiplier `[re, im]`: where located, the
    /// non-trivial one nearest +1 (cyclic fold), −1 (period doubling) or the unit circle
    /// (torus) at the point (at a cyclic fold three multipliers meet at 1, and the error of
    /// the monodromy matrix splits them by about its cube root); otherwise the non-trivial
    /// one nearest the circle on the orbit past the point. `None` for an energy fold.
    pub multiplier: Option<C64>,
    /// Whether the orbits are stable past the point.
    pub stable_after: bool,
    /// Whether the point was located (its test function zero to `1e-6` of the step in
    /// arclength, `1e-4` where the corrector fails closer to it, as it may at a branch
    /// point), or lies midway between the two orbits (the search failed or was not asked
    /// for).
    pub located: bool,
}

impl BranchPoint {
    /// The point of kind `kind` midway between orbits `before` and `after` (`index`).
    pub(super) fn midway(
        kind: BranchPointKind,
        before: &PeriodicOrbit,
        after: &PeriodicOrbit,
        index: usize,
        multiplier: Option<C64>,
    ) -> Self {
        BranchPoint {
            kind,
            index,
            mean_speed: 0.5 * (before.mean_speed + after.mean_speed),
            energy: 0.5 * (before.energy + after.energy),
            period: 0.5 * (before.period + after.period),
            lean_amplitude: 0.5 * (before.lean_amplitude + after.lean_amplitude),
            multiplier,
            stable_after: after.stable,
            located: false,
        }
    }

    /// The point at the orbit `at`, where its test function is zero.
    pub(super) fn place_at(&mut self, at: &PeriodicOrbit) {
        self.mean_speed = at.mean_speed;
        self.energy = at.energy;
        self.period = at.period;
        self.lean_amplitude = at.lean_amplitude;
        if self.multiplier.is_some() {
            // The crossing multiplier: the non-trivial one nearest +1, −1 or the circle.
            let distance = |m: &C64| match self.kind {
                BranchPointKind::CyclicFold => (m.re - 1.0).hypot(m.im),
                BranchPointKind::PeriodDoubling => (m.re + 1.0).hypot(m.im),
                _ => (m.re.hypot(m.im) - 1.0).abs(),
            };
            self.multiplier = at.floquet_multipliers[2..]
                .iter()
                .min_by(|a, b| distance(a).total_cmp(&distance(b)))
                .copied();
        }
        self.located = true;
    }
}

/// The test function of a change of stability of kind `kind` at `orbit` (see
/// [`BranchPoint`]).
pub(super) fn crossing_test(kind: BranchPointKind, orbit: &PeriodicOrbit) -> f64 {
    let phi = SMatrix::<f64, 5, 5>::from_fn(|r, c| orbit.monodromy[r][c]);
    let identity = SMatrix::<f64, 5, 5>::identity();
    match kind {
        BranchPointKind::CyclicFold => {
            let a = identity - phi;
            let mut sum = 0.0;
            for i in 0..5 {
                for j in i + 1..5 {
                    for k in j + 1..5 {
                        let idx = [i, j, k];
                        sum += nalgebra::Matrix3::from_fn(|r, c| a[(idx[r], idx[c])]).determinant();
                    }
                }
            }
            sum
        }
        BranchPointKind::PeriodDoubling => (identity + phi).determinant(),
        // Energy folds have their own test function, `Step::test`.
        BranchPointKind::Torus | BranchPointKind::EnergyFold => orbit.floquet_multipliers[2..]
            .iter()
            .filter(|m| m.im != 0.0)
            .map(|m| m.re * m.re + m.im * m.im - 1.0)
            .min_by(|a, b| a.abs().total_cmp(&b.abs()))
            .unwrap_or(f64::NAN),
    }
}

/// The non-trivial multipliers of `orbit` outside the unit circle.
pub(super) fn unstable_multipliers(orbit: &PeriodicOrbit) -> usize {
    orbit.floquet_multipliers[2..]
        .iter()
        .filter(|m| m.re.hypot(m.im) > 1.0)
        .count()
}

/// The change of stability between `before` and `after` (orbit `index` of the branch), if
/// the number of non-trivial multipliers outside the unit circle changes between them.
pub(super) fn stability_point(
    before: &PeriodicOrbit,
    after: &PeriodicOrbit,
    index: usize,
) -> Option<BranchPoint> {
    if unstable_multipliers(before) == unstable_multipliers(after) {
        return None;
    }
    let (kind, multiplier) = stability_change(after);
    Some(BranchPoint::midway(
        kind,
        before,
        after,
        index,
        Some(multiplier),
    ))
}

/// The kind of a change of stability, from the non-trivial multiplier of `orbit` nearest the
/// unit circle (which has just crossed it).
pub(super) fn stability_change(orbit: &PeriodicOrbit) -> (BranchPointKind, C64) {
    let m = *orbit.floquet_multipliers[2..]
        .iter()
        .min_by(|a, b| {
            (a.re.hypot(a.im) - 1.0)
                .abs()
                .total_cmp(&(b.re.hypot(b.im) - 1.0).abs())
        })
        .expect("five multipliers");
    let kind = if m.im.abs() > 1e-6 * m.re.hypot(m.im) {
        BranchPointKind::Torus
    } else if m.re > 0.0 {
        BranchPointKind::CyclicFold
    } else {
        BranchPointKind::PeriodDoubling
    };
    (kind, m)
}

/// One step of the pseudo-arclength continuation: from the solution `last` along the
/// tangent (`row`, weighed) by `ds` to the solution `next`.
pub(super) struct Step<'a> {
    pub(super) problem: &'a Problem<'a>,
    pub(super) scale: &'a EnergyScale,
    pub(super) row: &'a DVector<f64>,
    pub(super) last: &'a DVector<f64>,
    pub(super) next: &'a DVector<f64>,
    pub(super) ds: f64,
    pub(super) steer0: f64,
}

impl Step<'_> {
    /// The solution and orbit at arclength `s` of the step (Newton's method from
    /// `predicted`).
    pub(super) fn orbit_at(
        &self,
        s: f64,
        predicted: DVector<f64>,
    ) -> Result<(DVector<f64>, PeriodicOrbit), BikeError> {
        // Near a branch point (a cyclic fold where the energy does not fold) the Jacobian is
        // nearly singular and round-off leaves corrections of about 1e-9 of the unknowns, so
        // the corrector stops there.
        let tolerance = self.problem.opts.tolerance.max(1e-9);
        let (z, iterations) = self.problem.newton(predicted, tolerance, |y| {
            self.problem
                .arclength_system(y, self.scale, self.row, self.last, s)
        })?;
        let orbit = self
            .problem
            .arclength_orbit(&z, self.scale, iterations, self.steer0)?;
        Ok((z, orbit))
    }

    /// The test function of `kind` (see [`BranchPoint`]) at the solution `z`, orbit `orbit`.
    pub(super) fn test(
        &self,
        kind: BranchPointKind,
        z: &DVector<f64>,
        orbit: &PeriodicOrbit,
    ) -> Result<f64, BikeError> {
        Ok(match kind {
            BranchPointKind::EnergyFold => {
                let tangent = self
                    .problem
                    .branch_tangent(z, self.scale, self.row, self.last)?;
                tangent[z.len() - 1]
            }
            kind => crossing_test(kind, orbit),
        })
    }

    /// The orbit where the test function of `kind` is zero between the step's ends (the
    /// orbits `before` and `after`). Each corrector starts from the interpolation between
    /// the solutions at the ends of the current bracket, so that it starts close even where
    /// the point is a branch point (a cyclic fold where the energy does not fold), at which
    /// the Jacobian itself is singular.
    pub(super) fn locate(
        &self,
        kind: BranchPointKind,
        before: &PeriodicOrbit,
        after: &PeriodicOrbit,
    ) -> Result<Option<PeriodicOrbit>, BikeError> {
        let g0 = self.test(kind, self.last, before)?;
        let g1 = self.test(kind, self.next, after)?;
        let found = illinois::<_, BikeError>(
            self.ds,
            (g0, (self.last.clone(), before.clone())),
            (g1, (self.next.clone(), after.clone())),
            |s, (sa, (za, _)), (sb, (zb, _))| {
                let predicted = za + (zb - za) * ((s - sa) / (sb - sa));
                let (z, orbit) = self.orbit_at(s, predicted)?;
                Ok((self.test(kind, &z, &orbit)?, (z, orbit)))
            },
        )?;
        Ok(found.map(|(_, orbit)| orbit))
    }
}
