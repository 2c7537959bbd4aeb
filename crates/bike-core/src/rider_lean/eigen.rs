//! Eigenvalues of the linear leaning-rider bicycle against speed, their modes and the
//! critical speeds (described in the docs of [`super`], the module `rider_lean`).

use super::linear::RiderLeanModel;
use crate::eigen::{Crossing, StableRange, quadratic_roots};
use crate::error::{BikeError, InputError, NumericalError};
use crate::numerics::linalg::solve_in_place;
use crate::numerics::roots::brent;
use crate::scalar::C64;
use nalgebra::{SMatrix, Schur};
use serde::Serialize;

/// The modes of the leaning-rider bicycle: the Whipple bicycle's weave, capsize and caster
/// (Meijaard et al. 2007, §5), the upper body's lean, and the complex pairs two of them form
/// where they merge.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LeanMode {
    /// Weave mode.
    Weave,
    /// Capsize mode.
    Capsize,
    /// Caster (castor) mode.
    Caster,
    /// The rider's lean relative to the rear frame.
    Lean,
    /// A complex pair formed by the capsize and caster eigenvalues.
    CapsizeCaster,
    /// A complex pair formed by one weave eigenvalue and the capsize eigenvalue.
    WeaveCapsize,
    /// A complex pair formed by one weave eigenvalue and the caster eigenvalue.
    WeaveCaster,
    /// A complex pair formed by one weave eigenvalue and one lean eigenvalue.
    WeaveLean,
    /// A complex pair formed by the capsize eigenvalue and one lean eigenvalue.
    CapsizeLean,
    /// A complex pair formed by the caster eigenvalue and one lean eigenvalue.
    CasterLean,
}

impl LeanMode {
    /// Label: `"weave"`, `"capsize"`, `"caster"`, `"lean"`, or a merged pair such as
    /// `"caster-lean"`.
    pub fn as_str(self) -> &'static str {
        match self {
            LeanMode::Weave => "weave",
            LeanMode::Capsize => "capsize",
            LeanMode::Caster => "caster",
            LeanMode::Lean => "lean",
            LeanMode::CapsizeCaster => "capsize-caster",
            LeanMode::WeaveCapsize => "weave-capsize",
            LeanMode::WeaveCaster => "weave-caster",
            LeanMode::WeaveLean => "weave-lean",
            LeanMode::CapsizeLean => "capsize-lean",
            LeanMode::CasterLean => "caster-lean",
        }
    }

    /// The label of a complex pair whose members belong to modes `a` and `b`: the mode itself
    /// when they agree, the merged pair otherwise (merged labels themselves do not merge
    /// further: the first is kept).
    ///
    /// ```
    /// use bike_core::rider_lean::LeanMode;
    /// assert_eq!(LeanMode::merged(LeanMode::Lean, LeanMode::Caster), LeanMode::CasterLean);
    /// assert_eq!(LeanMode::merged(LeanMode::Lean, LeanMode::Lean), LeanMode::Lean);
    /// ```
    pub fn merged(a: LeanMode, b: LeanMode) -> LeanMode {
        use LeanMode::*;
        match (a, b) {
            _ if a == b => a,
            (Capsize, Caster) | (Caster, Capsize) => CapsizeCaster,
            (Weave, Capsize) | (Capsize, Weave) => WeaveCapsize,
            (Weave, Caster) | (Caster, Weave) => WeaveCaster,
            (Weave, Lean) | (Lean, Weave) => WeaveLean,
            (Capsize, Lean) | (Lean, Capsize) => CapsizeLean,
            (Caster, Lean) | (Lean, Caster) => CasterLean,
            _ => a,
        }
    }
}

impl std::fmt::Display for LeanMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Eigenvalues over a sequence of speeds, each column one continuous branch.
#[derive(Debug, Clone, PartialEq)]
pub struct LeanEigenSweep {
    /// The model that was swept.
    pub model: RiderLeanModel,
    /// Speeds, m/s, in the order given.
    pub speeds: Vec<f64>,
    /// Eigenvalues (1/s) at each speed; column `k` follows one branch continuously.
    pub eigenvalues: Vec<[C64; 6]>,
    /// Mode of each column's branch: weave, weave, capsize, caster, lean, lean.
    pub modes: [LeanMode; 6],
    /// What each column is at each speed: its branch's mode, or the merged label of a complex
    /// pair formed by branches of two modes.
    pub labels: Vec<[LeanMode; 6]>,
    /// Number of steps at which the quadratic factors fell back to a Schur decomposition (a
    /// diagnostic).
    pub fallbacks: usize,
}

/// A speed at which one mode of the leaning-rider bicycle changes stability.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LeanStabilityChange {
    /// Speed, m/s, to 1e-13 m/s.
    pub speed: f64,
    /// Mode whose eigenvalue crosses (a merged label where a pair of two modes crosses).
    pub mode: LeanMode,
    /// Kind of crossing.
    pub crossing: Crossing,
    /// Whether the mode is stable just above this speed.
    pub becomes_stable: bool,
    /// Angular frequency `|Im λ|` at the crossing, rad/s (zero for a real crossing).
    pub frequency: f64,
}

/// Critical speeds of the leaning-rider bicycle in a sweep's speed range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeanCriticalSpeeds {
    /// Every stability change of a mode, by increasing speed.
    pub changes: Vec<LeanStabilityChange>,
    /// Speed intervals in which all six eigenvalues have negative real parts; an end where the
    /// bicycle is still stable at the end of the grid is open.
    pub stable_speed_ranges: Vec<StableRange>,
    /// Lowest speed at which the weave mode becomes stable, m/s.
    pub weave_speed: Option<f64>,
    /// Lowest speed at which the capsize mode becomes unstable, m/s.
    pub capsize_speed: Option<f64>,
}

/// Three real quadratic factors `s² + p s + q` as `[[p1, q1], [p2, q2], [p3, q3]]`.
type Factors = [[f64; 2]; 3];
/// Which branches each factor's two roots belong to.
type Groups = [[usize; 2]; 3];

/// The 15 ways of splitting six branches into three pairs.
const PAIRINGS: [Groups; 15] = {
    let mut out = [[[0usize; 2]; 3]; 15];
    let mut n = 0;
    let mut b = 1;
    while b < 6 {
        // 0 with b; the first of the rest with c; the last two together.
        let mut rest = [0usize; 4];
        let (mut r, mut i) = (0, 1);
        while i < 6 {
            if i != b {
                rest[r] = i;
                r += 1;
            }
            i += 1;
        }
        let mut c = 1;
        while c < 4 {
            let mut last = [0usize; 2];
            let (mut l, mut j) = (0, 1);
            while j < 4 {
                if j != c {
                    last[l] = rest[j];
                    l += 1;
                }
                j += 1;
            }
            out[n] = [[0, b], [rest[0], rest[c]], last];
            n += 1;
            c += 1;
        }
        b += 1;
    }
    out
};

/// Monic characteristic sextic `s⁶ + c5 s⁵ + … + c0` as `[c0, …, c5]`.
fn monic(model: &RiderLeanModel, v: f64) -> [f64; 6] {
    let a = model.characteristic_polynomial(v);
    std::array::from_fn(|i| a[i] / a[6])
}

/// Coefficients `[c0, …, c3]` of the monic quartic `(s² + p s + q)(s² + r s + t)`.
fn quartic([p, q]: [f64; 2], [r, t]: [f64; 2]) -> [f64; 4] {
    [q * t, p * t + q * r, q + t + p * r, p + r]
}

/// The product of the three factors, `[c0, …, c5]` of the monic sextic.
fn product(f: &Factors) -> [f64; 6] {
    let x = quartic(f[0], f[1]);
    let [p, q] = f[2];
    // (x0 + x1 s + x2 s² + x3 s³ + s⁴)(q + p s + s²)
    [
        x[0] * q,
        x[0] * p + x[1] * q,
        x[0] + x[1] * p + x[2] * q,
        x[1] + x[2] * p + x[3] * q,
        x[2] + x[3] * p + q,
        x[3] + p,
    ]
}

/// Newton's method on the factorization `Π (s² + p_i s + q_i) = monic(s)`; quadratically
/// convergent while no two factors share a root. The Jacobian's columns are the coefficients
/// of `s Q_i` and `Q_i`, `Q_i` the product of the other two factors.
fn newton_factors(c: &[f64; 6], start: Factors) -> Option<Factors> {
    let mut f = start;
    let mut previous = f64::NAN;
    for _ in 0..16 {
        let prod = product(&f);
        let mut rhs: [f64; 6] = std::array::from_fn(|k| c[k] - prod[k]);
        let mut jac = [0.0; 36];
        for i in 0..3 {
            let qi = quartic(f[(i + 1) % 3], f[(i + 2) % 3]);
            let full = [qi[0], qi[1], qi[2], qi[3], 1.0];
            for k in 0..5 {
                // d/dp_i: s Q_i, coefficient k + 1; d/dq_i: Q_i, coefficient k.
                jac[(k + 1) * 6 + 2 * i] = full[k];
                jac[k * 6 + 2 * i + 1] = full[k];
            }
        }
        solve_in_place(&mut jac, &mut rhs, 6)?;
        let mut step = 0.0f64;
        for i in 0..3 {
            f[i][0] += rhs[2 * i];
            f[i][1] += rhs[2 * i + 1];
            if !(f[i][0].is_finite() && f[i][1].is_finite()) {
                return None;
            }
            let scale = f[i][0]
                .abs()
                .max(f[i][1].abs().sqrt())
                .max(f64::MIN_POSITIVE);
            step = step
                .max(rhs[2 * i].abs() / scale)
                .max(rhs[2 * i + 1].abs() / (scale * scale));
        }
        if step <= 1e-14 || (step <= 1e-8 && step <= 1e-3 * previous) {
            return Some(f);
        }
        previous = step;
    }
    None
}

/// Whether two branch values can form one real quadratic factor.
fn conjugate_or_real(a: C64, b: C64) -> bool {
    let scale = a.norm_sqr().max(b.norm_sqr()).max(1.0).sqrt();
    let tol = 1e-8 * scale;
    (a.im.abs() <= tol && b.im.abs() <= tol) || (a - b.conj()).norm_sqr() <= tol * tol
}

/// A grouping of `values` into conjugate-or-real pairs, preferring `current`.
fn regroup(values: &[C64; 6], current: Groups) -> Option<Groups> {
    let valid = |g: &Groups| {
        g.iter()
            .all(|[a, b]| conjugate_or_real(values[*a], values[*b]))
    };
    if valid(&current) {
        return Some(current);
    }
    PAIRINGS.iter().copied().find(valid)
}

fn factors_of(values: &[C64; 6], groups: Groups) -> Factors {
    groups.map(|[a, b]| {
        let (x, y) = (values[a], values[b]);
        [-(x + y).re, (x * y).re]
    })
}

/// The roots of each factor placed in its group's columns, each pair ordered to match
/// `predicted` best.
fn place(groups: &Groups, factors: &Factors, predicted: &[C64; 6]) -> [C64; 6] {
    let mut values = [C64::new(0.0, 0.0); 6];
    for (g, &[p, q]) in groups.iter().zip(factors) {
        let [r0, r1] = quadratic_roots(p, q);
        let (x, y) = (predicted[g[0]], predicted[g[1]]);
        let keep = (r0 - x).norm_sqr() + (r1 - y).norm_sqr();
        let swap = (r1 - x).norm_sqr() + (r0 - y).norm_sqr();
        let (a, b) = if keep <= swap { (r0, r1) } else { (r1, r0) };
        values[g[0]] = a;
        values[g[1]] = b;
    }
    values
}

/// `roots` reordered so that `out[k]` is matched to `predicted[k]` with the least total
/// squared distance (a depth-first search over the 720 assignments, pruned by the best so
/// far).
fn match_to(predicted: &[C64; 6], roots: &[C64; 6]) -> [C64; 6] {
    fn search(
        k: usize,
        used: &mut [bool; 6],
        perm: &mut [usize; 6],
        cost: f64,
        d: &[[f64; 6]; 6],
        best: &mut (f64, [usize; 6]),
    ) {
        if cost >= best.0 {
            return;
        }
        if k == 6 {
            *best = (cost, *perm);
            return;
        }
        for j in 0..6 {
            if !used[j] {
                used[j] = true;
                perm[k] = j;
                search(k + 1, used, perm, cost + d[k][j], d, best);
                used[j] = false;
            }
        }
    }
    let d: [[f64; 6]; 6] =
        std::array::from_fn(|k| std::array::from_fn(|j| (roots[j] - predicted[k]).norm_sqr()));
    let mut best = (f64::INFINITY, [0, 1, 2, 3, 4, 5]);
    search(0, &mut [false; 6], &mut [0; 6], 0.0, &d, &mut best);
    best.1.map(|j| roots[j])
}

/// Whether each value is clearly nearest its own prediction (by a margin).
fn clearly_matched(predicted: &[C64; 6], values: &[C64; 6]) -> bool {
    let mut gap = f64::INFINITY;
    for i in 0..6 {
        for j in i + 1..6 {
            gap = gap.min((predicted[i] - predicted[j]).norm_sqr());
        }
    }
    (0..6).all(|k| (values[k] - predicted[k]).norm_sqr() * 16.0 < gap)
}

/// Eigenvalues of the reduced 6×6 `A(v)` by a real Schur decomposition (the transpose tried
/// if the iteration does not converge).
fn schur_eigenvalues(model: &RiderLeanModel, v: f64) -> Result<[C64; 6], NumericalError> {
    let (a, _) = model.reduced_state_space(v);
    if a.iter().any(|x| !x.is_finite()) {
        return Err(NumericalError::EigenNoConvergence { speed: v });
    }
    let schur = |m: SMatrix<f64, 6, 6>| -> Option<[C64; 6]> {
        let ev = Schur::try_new(m, f64::EPSILON, 10_000)?.complex_eigenvalues();
        let out: [C64; 6] = std::array::from_fn(|i| ev[i]);
        out.iter()
            .all(|l| l.re.is_finite() && l.im.is_finite())
            .then_some(out)
    };
    schur(a)
        .or_else(|| schur(a.transpose()))
        .ok_or(NumericalError::EigenNoConvergence { speed: v })
}

/// How one step matched the new values to the branches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Step {
    Clear,
    Ambiguous,
    Fallback,
}

/// The branch follower's state between two speeds.
#[derive(Debug, Clone, Copy)]
struct Tracker {
    groups: Groups,
    factors: Factors,
    values: [C64; 6],
}

impl Tracker {
    /// Start from a Schur decomposition: complex pairs and neighbouring real roots (in
    /// descending order) form the factors, polished by Newton's method.
    fn start(model: &RiderLeanModel, v: f64) -> Result<Self, BikeError> {
        let mut roots = schur_eigenvalues(model, v)?;
        let complex = |x: &C64| x.im.abs() > 1e-8 * x.norm().max(1.0);
        roots.sort_by(|x, y| {
            complex(y)
                .cmp(&complex(x))
                .then(y.re.total_cmp(&x.re))
                .then(y.im.total_cmp(&x.im))
        });
        let first = [[0, 1], [2, 3], [4, 5]];
        let groups = regroup(&roots, first).unwrap_or(first);
        let start = factors_of(&roots, groups);
        let factors = newton_factors(&monic(model, v), start).unwrap_or(start);
        Ok(Tracker {
            groups,
            factors,
            values: place(&groups, &factors, &roots),
        })
    }

    /// Advance to speed `v` given predicted branch values and factors there.
    fn step(
        &mut self,
        model: &RiderLeanModel,
        v: f64,
        predicted: &[C64; 6],
        predicted_factors: Factors,
    ) -> Result<Step, BikeError> {
        let c = monic(model, v);
        if let Some(f) = newton_factors(&c, predicted_factors) {
            let values = place(&self.groups, &f, predicted);
            if clearly_matched(predicted, &values) {
                self.factors = f;
                self.values = values;
                return Ok(Step::Clear);
            }
            let matched = match_to(predicted, &values);
            if matched == values {
                self.factors = f;
                self.values = values;
                return Ok(Step::Ambiguous);
            }
            if let Some(groups) = regroup(&matched, self.groups) {
                self.groups = groups;
                self.factors = factors_of(&matched, groups);
                self.values = matched;
                return Ok(Step::Ambiguous);
            }
        }
        let roots = schur_eigenvalues(model, v)?;
        let matched = match_to(predicted, &roots);
        self.values = matched;
        if let Some(groups) = regroup(&matched, self.groups) {
            self.groups = groups;
            let start = factors_of(&matched, groups);
            self.factors = start;
            if let Some(f) = newton_factors(&c, start) {
                let polished = place(&groups, &f, &matched);
                let close = (0..6)
                    .all(|k| (polished[k] - matched[k]).norm() <= 1e-6 * (1.0 + matched[k].norm()));
                if close {
                    self.factors = f;
                    self.values = polished;
                }
            }
        }
        Ok(Step::Fallback)
    }
}

/// The six eigenvalues at one speed (Schur, then the quadratic factors polished).
pub(super) fn eigenvalues_at(model: &RiderLeanModel, v: f64) -> Result<[C64; 6], BikeError> {
    Ok(Tracker::start(model, v)?.values)
}

/// Largest step of speed, m/s, the branches are followed across at once.
const MAX_TRACK_STEP: f64 = 0.25;
/// Parts a step that swaps branches is split into, and how often a part may be split again.
const SUBSTEPS: usize = 8;
const SPLITS: usize = 2;

/// Whether a step looks like branches swapped: some column lands clearly closer to another
/// column's previous value than to its own.
fn leaps(previous: &[C64; 6], values: &[C64; 6]) -> bool {
    (0..6).any(|k| {
        let own = (values[k] - previous[k]).norm_sqr();
        own > 1e-18 * (1.0 + previous[k].norm_sqr())
            && (0..6)
                .filter(|&j| j != k && previous[j] != previous[k].conj())
                .any(|j| (values[k] - previous[j]).norm_sqr() < 0.25 * own)
    })
}

/// Follow from speed `from` to `to` in `pieces` equal steps, splitting a step that still
/// leaps. Returns the number of Schur fallbacks.
fn refine(
    tracker: &mut Tracker,
    model: &RiderLeanModel,
    (from, to): (f64, f64),
    pieces: usize,
    depth: usize,
) -> Result<usize, BikeError> {
    let mut fallbacks = 0;
    let at = |j: usize| {
        if j == pieces {
            to
        } else {
            from + (to - from) * j as f64 / pieces as f64
        }
    };
    for j in 1..=pieces {
        let before = *tracker;
        let step = tracker.step(model, at(j), &before.values, before.factors)?;
        if depth > 0 && step != Step::Clear && leaps(&before.values, &tracker.values) {
            *tracker = before;
            fallbacks += refine(tracker, model, (at(j - 1), at(j)), SUBSTEPS, depth - 1)?;
        } else if step == Step::Fallback {
            fallbacks += 1;
        }
    }
    Ok(fallbacks)
}

/// Follow the six branches over `speeds` (finite, non-empty), in the order given.
fn track(model: &RiderLeanModel, speeds: &[f64]) -> Result<(Vec<[C64; 6]>, usize), BikeError> {
    let mut tracker = Tracker::start(model, speeds[0])?;
    let mut rows = Vec::with_capacity(speeds.len());
    rows.push(tracker.values);
    let mut previous_factors = tracker.factors;
    let signature = |t: &Tracker| (t.groups, t.values.map(|l| l.im != 0.0));
    let mut previous_signature = signature(&tracker);
    let mut smooth = false;
    let mut fallbacks = 0;
    for i in 1..speeds.len() {
        let v = speeds[i];
        let gap = (v - speeds[i - 1]).abs();
        if gap > MAX_TRACK_STEP {
            let pieces = (gap / MAX_TRACK_STEP).ceil() as usize;
            fallbacks += refine(&mut tracker, model, (speeds[i - 1], v), pieces, SPLITS)?;
            previous_factors = tracker.factors;
            previous_signature = signature(&tracker);
            smooth = false;
            rows.push(tracker.values);
            continue;
        }
        let (predicted, predicted_factors) = if smooth && speeds[i - 1] != speeds[i - 2] {
            let t = (v - speeds[i - 1]) / (speeds[i - 1] - speeds[i - 2]);
            let (l1, l2) = (&rows[i - 1], &rows[i - 2]);
            let pred: [C64; 6] = std::array::from_fn(|k| l1[k] + (l1[k] - l2[k]) * t);
            let f: Factors = std::array::from_fn(|g| {
                std::array::from_fn(|j| {
                    tracker.factors[g][j] + (tracker.factors[g][j] - previous_factors[g][j]) * t
                })
            });
            (pred, f)
        } else {
            (tracker.values, tracker.factors)
        };
        previous_factors = tracker.factors;
        let before = tracker;
        let step = tracker.step(model, v, &predicted, predicted_factors)?;
        let mut fell_back = step == Step::Fallback;
        if step != Step::Clear && leaps(&before.values, &tracker.values) {
            tracker = before;
            let n = refine(&mut tracker, model, (speeds[i - 1], v), SUBSTEPS, SPLITS)?;
            fell_back = n > 0;
            fallbacks += n;
        } else if fell_back {
            fallbacks += 1;
        }
        let now = signature(&tracker);
        smooth = !fell_back && now == previous_signature;
        previous_signature = now;
        rows.push(tracker.values);
    }
    Ok((rows, fallbacks))
}

/// Whether an eigenvalue is complex beyond round-off.
fn is_complex(l: C64) -> bool {
    l.im != 0.0 && l.im.abs() > 1e-12 * (l.re.abs() + l.im.abs())
}

/// Each column's label at one speed: its branch's mode, or the merged label of a complex
/// value and the column of its conjugate.
fn merged_labels(row: &[C64; 6], modes: &[LeanMode; 6]) -> [LeanMode; 6] {
    std::array::from_fn(|k| {
        if !is_complex(row[k]) {
            return modes[k];
        }
        let partner = (0..6).filter(|&j| j != k).min_by(|&a, &b| {
            (row[a] - row[k].conj())
                .norm_sqr()
                .total_cmp(&(row[b] - row[k].conj()).norm_sqr())
        });
        partner.map_or(modes[k], |j| LeanMode::merged(modes[k], modes[j]))
    })
}

impl RiderLeanModel {
    /// The six eigenvalues of the reduced `A(v)` (1/s) at speed `v` (m/s), sorted by
    /// descending real part, then imaginary part; real ones exactly real, complex pairs
    /// exactly conjugate.
    ///
    /// ```
    /// use bike_core::rider_lean::{MooreRiderLean2012, RiderLeanModel};
    /// let model = RiderLeanModel::new(&MooreRiderLean2012::browser_jason()).unwrap();
    /// let ev = model.eigenvalues(5.0).unwrap();
    /// // The free hinge: the upper body falls as an inverted pendulum at every speed.
    /// assert!(ev[0].im == 0.0 && ev[0].re > 7.0);
    /// ```
    pub fn eigenvalues(&self, v: f64) -> Result<[C64; 6], BikeError> {
        if !v.is_finite() {
            return Err(InputError::InvalidSpeed { speed: v }.into());
        }
        let mut values = eigenvalues_at(self, v)?;
        values.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
        Ok(values)
    }

    /// Eigenvalues at each speed (m/s, followed in the order given; a monotone, fine grid
    /// gives the most meaningful branches), as continuous columns with mode labels (module
    /// docs).
    ///
    /// ```
    /// use bike_core::rider_lean::{LeanMode, MooreRiderLean2012, RiderLeanModel};
    /// let model = RiderLeanModel::new(&MooreRiderLean2012::browser_jason()).unwrap();
    /// let speeds: Vec<f64> = (0..=1000).map(|i| i as f64 * 0.01).collect();
    /// let sweep = model.eigen_sweep(&speeds).unwrap();
    /// use LeanMode::*;
    /// assert_eq!(sweep.modes, [Weave, Weave, Capsize, Caster, Lean, Lean]);
    /// let critical = sweep.critical_speeds().unwrap();
    /// assert!(critical.weave_speed.is_some() && critical.stable_speed_ranges.is_empty());
    /// ```
    pub fn eigen_sweep(&self, speeds: &[f64]) -> Result<LeanEigenSweep, BikeError> {
        if speeds.is_empty() {
            return Err(InputError::InvalidSpeedGrid {
                reason: "no speeds".into(),
            }
            .into());
        }
        for &v in speeds {
            if !v.is_finite() {
                return Err(InputError::InvalidSpeed { speed: v }.into());
            }
        }
        let (mut rows, fallbacks) = track(self, speeds)?;
        let (modes, order) = self.label_branches(speeds, &rows)?;
        for row in rows.iter_mut() {
            *row = order.map(|k| row[k]);
        }
        let labels = rows.iter().map(|row| merged_labels(row, &modes)).collect();
        Ok(LeanEigenSweep {
            model: *self,
            speeds: speeds.to_vec(),
            eigenvalues: rows,
            modes,
            labels,
            fallbacks,
        })
    }

    /// The branches' modes and the column order (`order[j]` the branch shown in column `j`):
    /// the locked bicycle's labelled eigenvalues matched at the speed of largest magnitude.
    fn label_branches(
        &self,
        speeds: &[f64],
        rows: &[[C64; 6]],
    ) -> Result<([LeanMode; 6], [usize; 6]), BikeError> {
        let at = (0..speeds.len())
            .max_by(|&a, &b| speeds[a].abs().total_cmp(&speeds[b].abs()))
            .expect("non-empty");
        let whipple = self.locked().eigen_sweep(speeds)?;
        let theirs = whipple.eigenvalues[at];
        let ours = rows[at];
        // The injective assignment of the four locked eigenvalues to branches of least total
        // squared distance (6·5·4·3 = 360 of them).
        let mut best = (f64::INFINITY, [0usize; 4]);
        for a in 0..6 {
            for b in (0..6).filter(|&b| b != a) {
                for c in (0..6).filter(|&c| c != a && c != b) {
                    for d in (0..6).filter(|&d| d != a && d != b && d != c) {
                        let pick = [a, b, c, d];
                        let cost: f64 =
                            (0..4).map(|k| (ours[pick[k]] - theirs[k]).norm_sqr()).sum();
                        if cost < best.0 {
                            best = (cost, pick);
                        }
                    }
                }
            }
        }
        let mut branch_mode = [LeanMode::Lean; 6];
        for (k, &branch) in best.1.iter().enumerate() {
            branch_mode[branch] = match whipple.modes[k] {
                crate::eigen::Mode::Weave => LeanMode::Weave,
                crate::eigen::Mode::Capsize => LeanMode::Capsize,
                _ => LeanMode::Caster,
            };
        }
        let rank = |m: LeanMode| match m {
            LeanMode::Weave => 0,
            LeanMode::Capsize => 1,
            LeanMode::Caster => 2,
            _ => 3,
        };
        let mut order = [0usize, 1, 2, 3, 4, 5];
        order.sort_by_key(|&k| (rank(branch_mode[k]), k));
        Ok((order.map(|k| branch_mode[k]), order))
    }
}

/// A root of the polynomial `a` (ascending coefficients) near `guess`, by Newton's method
/// (complex arithmetic: a real guess of a real polynomial stays real).
fn newton_root(a: &[f64; 7], guess: C64) -> C64 {
    let mut s = guess;
    for _ in 0..60 {
        let (mut p, mut dp) = (C64::new(a[6], 0.0), C64::new(0.0, 0.0));
        for &c in a[..6].iter().rev() {
            dp = dp * s + p;
            p = p * s + c;
        }
        if dp.norm_sqr() == 0.0 {
            break;
        }
        let step = p / dp;
        s -= step;
        if step.norm() <= 1e-15 * s.norm().max(1e-300) {
            break;
        }
    }
    s
}

/// The sign of a real part, round-off (relative to the magnitude) counted as zero.
fn side(l: C64) -> i8 {
    if l.re * l.re <= 1e-24 * l.norm_sqr() {
        0
    } else if l.re > 0.0 {
        1
    } else {
        -1
    }
}

impl LeanEigenSweep {
    /// The critical speeds in the sweep's range (module docs). The speeds must be
    /// non-negative and increasing.
    pub fn critical_speeds(&self) -> Result<LeanCriticalSpeeds, BikeError> {
        let s = &self.speeds;
        if s.iter().any(|v| *v < 0.0) || s.windows(2).any(|w| w[1] <= w[0]) {
            return Err(InputError::InvalidSpeedGrid {
                reason: "the leaning-rider critical speeds need non-negative, increasing speeds"
                    .into(),
            }
            .into());
        }
        let mut changes = Vec::new();
        // (speed, columns that cross, becomes stable)
        let mut events: Vec<(f64, usize, bool)> = Vec::new();
        for k in 0..6 {
            let mut last: Option<(usize, i8)> = None;
            for (i, row) in self.eigenvalues.iter().enumerate() {
                let now = side(row[k]);
                if now == 0 {
                    continue;
                }
                if let Some((j, before)) = last {
                    if before != now {
                        let lower = self.eigenvalues[j][k];
                        let upper = row[k];
                        // A complex pair crosses together: its member of negative imaginary
                        // part counts the second column.
                        let pair = is_complex(lower) && is_complex(upper);
                        if !(pair && upper.im < 0.0) {
                            let (speed, value) = self.crossing((s[j], lower), (s[i], upper));
                            let complex = is_complex(value);
                            let label = if is_complex(upper) == complex {
                                self.labels[i][k]
                            } else {
                                self.labels[j][k]
                            };
                            changes.push(LeanStabilityChange {
                                speed,
                                mode: label,
                                crossing: if complex {
                                    Crossing::Oscillatory
                                } else {
                                    Crossing::Real
                                },
                                becomes_stable: now < 0,
                                frequency: if complex { value.im.abs() } else { 0.0 },
                            });
                            events.push((speed, if pair { 2 } else { 1 }, now < 0));
                        }
                    }
                }
                last = Some((i, now));
            }
        }
        changes.sort_by(|a, b| a.speed.total_cmp(&b.speed));
        events.sort_by(|a, b| a.0.total_cmp(&b.0));
        // Stable ranges: count the columns not stable, from the first speed on.
        let mut unstable = self.eigenvalues[0]
            .iter()
            .filter(|l| side(**l) >= 0)
            .count() as i64;
        let mut ranges = Vec::new();
        let mut from = (unstable == 0).then_some(None);
        for (speed, columns, stable) in events {
            let was = unstable;
            unstable += if stable {
                -(columns as i64)
            } else {
                columns as i64
            };
            if was > 0 && unstable == 0 {
                from = Some(Some(speed));
            } else if was == 0 && unstable > 0 {
                if let Some(start) = from.take() {
                    ranges.push(StableRange {
                        from: start,
                        to: Some(speed),
                    });
                }
            }
        }
        if let Some(start) = from {
            ranges.push(StableRange {
                from: start,
                to: None,
            });
        }
        let lowest = |mode: LeanMode, stable: bool| {
            changes
                .iter()
                .find(|c| c.mode == mode && c.becomes_stable == stable)
                .map(|c| c.speed)
        };
        Ok(LeanCriticalSpeeds {
            weave_speed: lowest(LeanMode::Weave, true),
            capsize_speed: lowest(LeanMode::Capsize, false),
            stable_speed_ranges: ranges,
            changes,
        })
    }

    /// The speed (m/s) and eigenvalue where a branch's real part crosses zero between two
    /// samples `(v0, l0)` and `(v1, l1)`: the branch followed in steps of at most 0.01 m/s by
    /// Newton's method on the sextic (a real branch kept real), then Brent's method in the
    /// step where the sign changes.
    fn crossing(&self, (v0, l0): (f64, C64), (v1, l1): (f64, C64)) -> (f64, C64) {
        let model = &self.model;
        let real = l0.im == 0.0 && l1.im == 0.0;
        let follow = |v: f64, mut guess: C64| {
            if real {
                guess.im = 0.0;
            }
            newton_root(&model.characteristic_polynomial(v), guess)
        };
        let pieces = ((v1 - v0) / 0.01).ceil().clamp(1.0, 1e5) as usize;
        let increment = (l1 - l0) / pieces as f64;
        let (mut a, mut la) = (v0, l0);
        let (mut b, mut lb) = (v1, l1);
        for j in 1..=pieces {
            let (v, l) = if j == pieces {
                (v1, l1)
            } else {
                let v = v0 + (v1 - v0) * j as f64 / pieces as f64;
                (v, follow(v, la + increment))
            };
            if (l.re > 0.0) != (l0.re > 0.0) {
                (b, lb) = (v, l);
                break;
            }
            (a, la) = (v, l);
        }
        let value_at = |v: f64| {
            let t = if b > a { (v - a) / (b - a) } else { 0.0 };
            follow(v, la + (lb - la) * t)
        };
        let speed = brent(|v| value_at(v).re, a, b, 1e-13).unwrap_or(0.5 * (a + b));
        (speed, value_at(speed))
    }
}
