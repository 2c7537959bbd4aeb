//! Following the four eigenvalue branches across speed.

use super::{C64, Mode, check_speed, schur_eigenvalues};
use crate::error::{BikeError, InputError};
use crate::linear::LinearModel;
use nalgebra::Vector4;

/// Eigenvalues over a sequence of speeds, with each column one continuous branch.
#[derive(Debug, Clone, PartialEq)]
pub struct EigenSweep {
    /// The model that was swept.
    pub model: LinearModel,
    /// Speeds, m/s, in the order given.
    pub speeds: Vec<f64>,
    /// Eigenvalues (1/s) at each speed; column `k` follows one branch continuously.
    pub eigenvalues: Vec<[C64; 4]>,
    /// Mode of each column's branch (the same at every speed). Columns are ordered weave,
    /// weave, capsize, caster where the sweep shows one oscillatory pair.
    pub modes: [Mode; 4],
    /// What each column is at each speed: its branch's mode, or the merged label of a
    /// complex pair formed by branches of two modes ([`Mode::CapsizeCaster`], …) where they
    /// have merged.
    pub labels: Vec<[Mode; 4]>,
    /// Number of speeds at which the quadratic-factor step fell back to a Schur
    /// decomposition (a diagnostic; zero for the benchmark on a fine grid).
    pub fallbacks: usize,
}

/// Monic characteristic polynomial `s⁴ + b3 s³ + b2 s² + b1 s + b0` as `[b3, b2, b1, b0]`.
fn monic(model: &LinearModel, v: f64) -> [f64; 4] {
    let a = model.characteristic_polynomial(v);
    [a[3] / a[4], a[2] / a[4], a[1] / a[4], a[0] / a[4]]
}

/// Two real quadratic factors `s² + p s + q` as `[[p1, q1], [p2, q2]]`.
pub(crate) type Factors = [[f64; 2]; 2];

/// Newton's method on the factorization `(s² + p1 s + q1)(s² + p2 s + q2) = monic(s)`.
/// Quadratically convergent while the two factors have no common root.
pub(crate) fn newton_factors(b: &[f64; 4], start: Factors) -> Option<Factors> {
    let [[mut p1, mut q1], [mut p2, mut q2]] = start;
    let mut previous = f64::NAN; // no evidence of quadratic convergence before two steps
    for _ in 0..16 {
        let r = Vector4::new(
            p1 + p2 - b[0],
            q1 + q2 + p1 * p2 - b[1],
            p1 * q2 + p2 * q1 - b[2],
            q1 * q2 - b[3],
        );
        let d = solve_factor_jacobian(p1, q1, p2, q2, &r)?;
        p1 += d[0];
        q1 += d[1];
        p2 += d[2];
        q2 += d[3];
        if !(p1.is_finite() && q1.is_finite() && p2.is_finite() && q2.is_finite()) {
            return None;
        }
        // Size of the correction relative to each factor's scale (p ~ a root, q ~ its square).
        let s1 = p1.abs().max(q1.abs().sqrt()).max(f64::MIN_POSITIVE);
        let s2 = p2.abs().max(q2.abs().sqrt()).max(f64::MIN_POSITIVE);
        let step = (d[0].abs() / s1)
            .max(d[1].abs() / (s1 * s1))
            .max(d[2].abs() / s2)
            .max(d[3].abs() / (s2 * s2));
        // Done when the correction is at round-off, or small and shrinking quadratically
        // (the error left after it is then of the order of its square, below round-off).
        if step <= 1e-14 || (step <= 1e-8 && step <= 1e-3 * previous) {
            return Some([[p1, q1], [p2, q2]]);
        }
        previous = step;
    }
    None
}

/// The Newton correction `d = -J⁻¹ r` of the factorization, `J` the Jacobian of the residual
/// `r` with respect to `(p1, q1, p2, q2)`:
///
/// ```text
/// J = | 1   0   1   0  |
///     | p2  1   p1  1  |
///     | q2  p2  q1  p1 |
///     | 0   q2  0   q1 |
/// ```
///
/// Eliminating `d2 = -r0 - d0` leaves a 3×3 system whose determinant is the resultant
/// `(p2 - p1)(p2 q1 - p1 q2) + (q2 - q1)²` of the two factors, zero when they share a root;
/// it is solved by Cramer's rule. `None` when the resultant vanishes.
fn solve_factor_jacobian(p1: f64, q1: f64, p2: f64, q2: f64, r: &Vector4<f64>) -> Option<[f64; 4]> {
    let e = -r[0];
    // Rows of the reduced system in (d0, d1, d3): [a 1 1 | f1], [b p2 p1 | f2], [0 q2 q1 | f3].
    let (a, b) = (p2 - p1, q2 - q1);
    let f1 = -r[1] - p1 * e;
    let f2 = -r[2] - q1 * e;
    let f3 = -r[3];
    let minor = p2 * q1 - p1 * q2;
    let det = a * minor + b * (q2 - q1);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let d0 = (f1 * minor - (f2 * q1 - p1 * f3) + (f2 * q2 - p2 * f3)) / det;
    let d1 = (a * (f2 * q1 - p1 * f3) - f1 * (b * q1) + (b * f3)) / det;
    let d3 = (a * (p2 * f3 - f2 * q2) - (b * f3) + f1 * (b * q2)) / det;
    Some([d0, d1, e - d0, d3])
}

/// Roots of `s² + p s + q`: exactly real, or an exactly conjugate pair (positive imaginary
/// part first).
pub(crate) fn quadratic_roots(p: f64, q: f64) -> [C64; 2] {
    let disc = p * p - 4.0 * q;
    if disc >= 0.0 {
        let t = -0.5 * (p + disc.sqrt().copysign(p));
        if t == 0.0 {
            [C64::new(0.0, 0.0); 2]
        } else {
            [C64::new(t, 0.0), C64::new(q / t, 0.0)]
        }
    } else {
        let im = 0.5 * (-disc).sqrt();
        [C64::new(-0.5 * p, im), C64::new(-0.5 * p, -im)]
    }
}

/// Whether two branch values can form one real quadratic factor.
fn conjugate_or_real(a: C64, b: C64) -> bool {
    let scale = a.norm_sqr().max(b.norm_sqr()).max(1.0).sqrt();
    let tol = 1e-8 * scale;
    (a.im.abs() <= tol && b.im.abs() <= tol) || (a - b.conj()).norm_sqr() <= tol * tol
}

/// The three ways of splitting four branches into two groups of two.
const GROUPINGS: [[[usize; 2]; 2]; 3] = [[[0, 1], [2, 3]], [[0, 2], [1, 3]], [[0, 3], [1, 2]]];

fn factors_of(values: &[C64; 4], groups: [[usize; 2]; 2]) -> Factors {
    groups.map(|[a, b]| {
        let (x, y) = (values[a], values[b]);
        [-(x + y).re, (x * y).re]
    })
}

/// The first grouping of `values` into conjugate-or-real pairs and the pairs' quadratic
/// factors, if there is one.
pub(crate) fn pair_factors(values: &[C64; 4]) -> Option<([[usize; 2]; 2], Factors)> {
    let groups = regroup(values, GROUPINGS[0])?;
    Some((groups, factors_of(values, groups)))
}

/// A grouping into conjugate-or-real pairs, preferring `current` when it is valid.
fn regroup(values: &[C64; 4], current: [[usize; 2]; 2]) -> Option<[[usize; 2]; 2]> {
    let valid = |g: &[[usize; 2]; 2]| {
        g.iter()
            .all(|[a, b]| conjugate_or_real(values[*a], values[*b]))
    };
    if valid(&current) {
        return Some(current);
    }
    GROUPINGS.iter().copied().find(valid)
}

/// All 24 permutations of four items.
const PERMUTATIONS: [[usize; 4]; 24] = {
    let mut out = [[0usize; 4]; 24];
    let mut n = 0;
    let mut a = 0;
    while a < 4 {
        let mut b = 0;
        while b < 4 {
            let mut c = 0;
            while c < 4 {
                if a != b && a != c && b != c {
                    out[n] = [a, b, c, 6 - a - b - c];
                    n += 1;
                }
                c += 1;
            }
            b += 1;
        }
        a += 1;
    }
    out
};

/// Reorder `roots` so that `out[k]` is the root closest (in total squared distance) to
/// `predicted[k]`.
pub(crate) fn match_to(predicted: &[C64; 4], roots: &[C64; 4]) -> [C64; 4] {
    let cost = |perm: &[usize; 4]| -> f64 {
        (0..4)
            .map(|k| (roots[perm[k]] - predicted[k]).norm_sqr())
            .sum()
    };
    let best = PERMUTATIONS
        .iter()
        .min_by(|a, b| cost(a).total_cmp(&cost(b)))
        .expect("24 permutations");
    best.map(|i| roots[i])
}

/// Whether each value is closer to its own prediction than to any other, by a margin: then
/// the identity is the best matching and no permutation search is needed.
fn clearly_matched(predicted: &[C64; 4], values: &[C64; 4]) -> bool {
    let mut gap = f64::INFINITY;
    for i in 0..4 {
        for j in i + 1..4 {
            gap = gap.min((predicted[i] - predicted[j]).norm_sqr());
        }
    }
    (0..4).all(|k| (values[k] - predicted[k]).norm_sqr() * 16.0 < gap)
}

/// How one step of the branch follower matched the new values to the branches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Step {
    /// Each value is clearly nearest its own branch's prediction.
    Clear,
    /// The quadratic factors converged, but the values are not clearly nearest their own
    /// predictions (branches close together, or several events within the step).
    Ambiguous,
    /// The factorization failed and a Schur decomposition was matched to the predictions.
    Fallback,
}

/// Steps a step that [`leaps`] is split into, and how often a part may be split again.
const SUBSTEPS: usize = 8;
const SPLITS: usize = 2;

/// Largest step of speed, m/s, the branches are followed across at once: a coarser grid is
/// crossed in equal steps no longer than this (the eigenvalues of a bicycle change on a
/// scale of 1 m/s, and a coarse grid must not swap a real root of one mode with a member of
/// another's pair).
const MAX_TRACK_STEP: f64 = 0.25;

/// State of the branch follower between two speeds.
#[derive(Debug, Clone, Copy)]
struct Tracker {
    groups: [[usize; 2]; 2],
    factors: Factors,
    values: [C64; 4],
}

impl Tracker {
    /// Start at one speed from a Schur decomposition: conjugate pairs form groups, real roots
    /// are paired with their neighbours in sorted order (the pairs that can coalesce).
    fn start(model: &LinearModel, v: f64) -> Result<Self, BikeError> {
        let (a, _) = model.state_space(v);
        let mut roots = schur_eigenvalues(&a, v)?;
        // Complex roots first (by descending imaginary part within a pair, pairs adjacent),
        // then real roots descending.
        roots.sort_by(|x, y| {
            let cx = x.im.abs() > 1e-8 * x.norm().max(1.0);
            let cy = y.im.abs() > 1e-8 * y.norm().max(1.0);
            cy.cmp(&cx)
                .then(y.re.total_cmp(&x.re))
                .then(y.im.total_cmp(&x.im))
        });
        let groups = regroup(&roots, GROUPINGS[0]).unwrap_or(GROUPINGS[0]);
        let start = factors_of(&roots, groups);
        let b = monic(model, v);
        let factors = newton_factors(&b, start).unwrap_or(start);
        let mut values = roots;
        for (g, [p, q]) in groups.iter().zip(factors) {
            let r = quadratic_roots(p, q);
            values[g[0]] = r[0];
            values[g[1]] = r[1];
        }
        Ok(Tracker {
            groups,
            factors,
            values,
        })
    }

    /// Advance to speed `v`, given predicted branch values and factors there. Returns how the
    /// new values were matched to the branches.
    fn step(
        &mut self,
        model: &LinearModel,
        v: f64,
        predicted: &[C64; 4],
        predicted_factors: Factors,
    ) -> Result<Step, BikeError> {
        let b = monic(model, v);
        if let Some(f) = newton_factors(&b, predicted_factors) {
            let mut values = [C64::new(0.0, 0.0); 4];
            for (g, [p, q]) in self.groups.iter().zip(f) {
                let [r0, r1] = quadratic_roots(p, q);
                let (x, y) = (predicted[g[0]], predicted[g[1]]);
                let keep = (r0 - x).norm_sqr() + (r1 - y).norm_sqr();
                let swap = (r1 - x).norm_sqr() + (r0 - y).norm_sqr();
                let (a, c) = if keep <= swap { (r0, r1) } else { (r1, r0) };
                values[g[0]] = a;
                values[g[1]] = c;
            }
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
            // The factorization converged to a pairing that swaps branches: regroup.
            if let Some(groups) = regroup(&matched, self.groups) {
                self.groups = groups;
                self.factors = factors_of(&matched, groups);
                self.values = matched;
                return Ok(Step::Ambiguous);
            }
        }
        // Fallback: Schur, matched to the predictions, then regrouped and polished.
        let (a, _) = model.state_space(v);
        let roots = schur_eigenvalues(&a, v)?;
        let matched = match_to(predicted, &roots);
        self.values = matched;
        if let Some(groups) = regroup(&matched, self.groups) {
            self.groups = groups;
            let start = factors_of(&matched, groups);
            self.factors = start;
            if let Some(f) = newton_factors(&b, start) {
                let mut polished = matched;
                let mut ok = true;
                for (g, [p, q]) in groups.iter().zip(f) {
                    let [r0, r1] = quadratic_roots(p, q);
                    let (x, y) = (matched[g[0]], matched[g[1]]);
                    let keep = (r0 - x).norm_sqr() + (r1 - y).norm_sqr();
                    let swap = (r1 - x).norm_sqr() + (r0 - y).norm_sqr();
                    let (a, c) = if keep <= swap { (r0, r1) } else { (r1, r0) };
                    ok &= (a - x).norm() + (c - y).norm() <= 1e-6 * (1.0 + x.norm() + y.norm());
                    polished[g[0]] = a;
                    polished[g[1]] = c;
                }
                if ok {
                    self.factors = f;
                    self.values = polished;
                }
            }
        }
        Ok(Step::Fallback)
    }
}

/// Eigenvalues at one speed, each real root exactly real and each complex pair exactly
/// conjugate (Schur, then Newton polish of the quadratic factors).
pub(super) fn factored_eigenvalues(model: &LinearModel, v: f64) -> Result<[C64; 4], BikeError> {
    Ok(Tracker::start(model, v)?.values)
}

/// Whether a step looks like branches swapped: some column lands clearly closer (by half) to
/// another column's previous value than to its own, and by more than round-off.
fn leaps(previous: &[C64; 4], values: &[C64; 4]) -> bool {
    (0..4).any(|k| {
        let own = (values[k] - previous[k]).norm_sqr();
        own > 1e-18 * (1.0 + previous[k].norm_sqr())
            && (0..4)
                .filter(|&j| j != k && previous[j] != previous[k].conj())
                .any(|j| (values[k] - previous[j]).norm_sqr() < 0.25 * own)
    })
}

/// Advance `tracker` from speed `from` to `to` in `pieces` equal steps predicted by the
/// last values, splitting a step that still [`leaps`] into [`SUBSTEPS`] up to `depth` more
/// times. Returns the number of Schur fallbacks.
fn refine(
    tracker: &mut Tracker,
    model: &LinearModel,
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

fn extrapolate<const N: usize>(x1: [f64; N], x2: [f64; N], t: f64) -> [f64; N] {
    let mut out = x1;
    for i in 0..N {
        out[i] = x1[i] + (x1[i] - x2[i]) * t;
    }
    out
}

impl LinearModel {
    /// Eigenvalues at each speed (m/s), followed continuously as columns, with mode labels.
    ///
    /// Speeds may be in any order, but branches are followed in the order given, so a
    /// monotone, reasonably fine grid gives the most meaningful branches.
    ///
    /// Negative speeds are riding backwards: `A(-v)` is similar to `-A(v)` (time reversal),
    /// so the eigenvalues at `-v` are the negatives of those at `v`, and each keeps the mode
    /// of its forward counterpart (the same motion run backwards). The branches are followed
    /// in `|v|` and mirrored.
    ///
    /// ```
    /// use bike_core::{LinearModel, Mode, Parameters};
    /// let model = LinearModel::new(&Parameters::benchmark()).unwrap();
    /// let speeds: Vec<f64> = (0..=1000).map(|i| i as f64 * 0.01).collect();
    /// let sweep = model.eigen_sweep(&speeds).unwrap();
    /// assert_eq!(sweep.modes, [Mode::Weave, Mode::Weave, Mode::Capsize, Mode::Caster]);
    /// let back = model.eigen_sweep(&[-5.0, 5.0]).unwrap();
    /// assert!((back.eigenvalues[0][2] + back.eigenvalues[1][2]).norm() < 1e-12);
    /// ```
    pub fn eigen_sweep(&self, speeds: &[f64]) -> Result<EigenSweep, BikeError> {
        self.eigen_sweep_with(speeds, None)
    }

    /// [`LinearModel::eigen_sweep`], stopped with [`BikeError::Interrupted`] soon after
    /// `cancel` is set (it is checked every 4096 speeds).
    pub fn eigen_sweep_with(
        &self,
        speeds: &[f64],
        cancel: Option<&std::sync::atomic::AtomicBool>,
    ) -> Result<EigenSweep, BikeError> {
        if speeds.is_empty() {
            return Err(InputError::InvalidSpeedGrid {
                reason: "no speeds".into(),
            }
            .into());
        }
        for &v in speeds {
            check_speed(v)?;
        }
        let forward: Vec<f64> = speeds.iter().map(|v| v.abs()).collect();
        let (mut eigenvalues, fallbacks) = track_branches(self, &forward, None, cancel)?;
        let (modes, order) = label_modes(&eigenvalues);
        for (row, &v) in eigenvalues.iter_mut().zip(speeds) {
            *row = order.map(|k| row[k]);
            if v < 0.0 {
                // Negated and conjugated, so each pair keeps its positive member first.
                *row = row.map(|l| -l.conj());
            }
        }
        let labels = eigenvalues
            .iter()
            .map(|row| merged_labels(row, &modes))
            .collect();
        Ok(EigenSweep {
            model: *self,
            speeds: speeds.to_vec(),
            eigenvalues,
            modes,
            labels,
            fallbacks,
        })
    }
}

/// Whether an eigenvalue is complex beyond round-off.
pub(super) fn is_complex(l: C64) -> bool {
    l.im != 0.0 && l.im.abs() > 1e-12 * (l.re.abs() + l.im.abs())
}

/// The label of each column at one speed: its branch's mode, or, for a complex value whose
/// conjugate sits in a column of another mode, the merged label of the two.
fn merged_labels(row: &[C64; 4], modes: &[Mode; 4]) -> [Mode; 4] {
    std::array::from_fn(|k| {
        if !is_complex(row[k]) {
            return modes[k];
        }
        let partner = (0..4).filter(|&j| j != k).min_by(|&a, &b| {
            (row[a] - row[k].conj())
                .norm_sqr()
                .total_cmp(&(row[b] - row[k].conj()).norm_sqr())
        });
        match partner {
            Some(j) => Mode::merged(modes[k], modes[j]),
            None => modes[k],
        }
    })
}

/// Follow the four branches over `speeds` (finite, non-empty). With `start`, the columns
/// at the first speed are matched to it; `cancel` stops the tracking with
/// [`BikeError::Interrupted`]. Returns the rows and the number of Schur fallbacks.
pub(super) fn track_branches(
    model: &LinearModel,
    speeds: &[f64],
    start: Option<&[C64; 4]>,
    cancel: Option<&std::sync::atomic::AtomicBool>,
) -> Result<(Vec<[C64; 4]>, usize), BikeError> {
    let this = model;
    {
        let mut tracker = Tracker::start(this, speeds[0])?;
        if let Some(row) = start {
            let matched = match_to(row, &tracker.values);
            if let Some(groups) = regroup(&matched, GROUPINGS[0]) {
                tracker = Tracker {
                    groups,
                    factors: factors_of(&matched, groups),
                    values: matched,
                };
            }
        }
        let mut eigenvalues = Vec::with_capacity(speeds.len());
        eigenvalues.push(tracker.values);
        let mut previous_factors = tracker.factors;
        // Extrapolate from the last two speeds only when nothing changed structurally between
        // them (same grouping, same real/complex pattern): across a coalescence or a regroup
        // a linear predictor points nowhere useful, and the last values are the better guess.
        let signature = |t: &Tracker| (t.groups, t.values.map(|l| l.im != 0.0));
        let mut previous_signature = signature(&tracker);
        let mut smooth = false;
        let mut fallbacks = 0;
        for i in 1..speeds.len() {
            if i % 4096 == 0 && cancel.is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed))
            {
                return Err(BikeError::Interrupted);
            }
            let v = speeds[i];
            let gap = (v - speeds[i - 1]).abs();
            if gap > MAX_TRACK_STEP {
                // A coarse grid: follow the branches through steps of at most MAX_TRACK_STEP.
                let pieces = (gap / MAX_TRACK_STEP).ceil() as usize;
                let n = refine(&mut tracker, this, (speeds[i - 1], v), pieces, SPLITS)?;
                fallbacks += n;
                previous_factors = tracker.factors;
                previous_signature = signature(&tracker);
                smooth = false;
                eigenvalues.push(tracker.values);
                continue;
            }
            let (predicted, predicted_factors) = if smooth && speeds[i - 1] != speeds[i - 2] {
                let t = (v - speeds[i - 1]) / (speeds[i - 1] - speeds[i - 2]);
                let (l1, l2) = (&eigenvalues[i - 1], &eigenvalues[i - 2]);
                let pred: [C64; 4] = std::array::from_fn(|k| l1[k] + (l1[k] - l2[k]) * t);
                let f = [
                    extrapolate(tracker.factors[0], previous_factors[0], t),
                    extrapolate(tracker.factors[1], previous_factors[1], t),
                ];
                (pred, f)
            } else {
                (tracker.values, tracker.factors)
            };
            previous_factors = tracker.factors;
            let before = tracker;
            let step = tracker.step(this, v, &predicted, predicted_factors)?;
            let mut fell_back = step == Step::Fallback;
            if step != Step::Clear && leaps(&before.values, &tracker.values) {
                // Several events within the step (a pair splitting while another forms):
                // follow the branches through finer steps instead.
                tracker = before;
                let n = refine(&mut tracker, this, (speeds[i - 1], v), SUBSTEPS, SPLITS)?;
                fell_back = n > 0;
                fallbacks += n;
            } else if fell_back {
                fallbacks += 1;
            }
            let now = signature(&tracker);
            smooth = !fell_back && now == previous_signature;
            previous_signature = now;
            eigenvalues.push(tracker.values);
        }
        Ok((eigenvalues, fallbacks))
    }
}

/// Label each branch from its history and return the labels in output order together with
/// the column order (`order[j]` is the branch shown in column `j`).
///
/// The two branches with the largest imaginary part anywhere in the sweep are the weave
/// pair; if no branch is ever complex, the two with the largest real part at the last speed
/// are (at low speed the weave pair is two unstable real eigenvalues). Of the other two, the
/// one with the larger real part at the last speed is capsize, the other caster.
fn label_modes(values: &[[C64; 4]]) -> ([Mode; 4], [usize; 4]) {
    let last = values.last().expect("non-empty sweep");
    let mut score = [0.0f64; 4];
    for row in values {
        for k in 0..4 {
            let s = row[k].im.abs() / (row[k].re.abs() + row[k].im.abs()).max(1.0);
            score[k] = score[k].max(s);
        }
    }
    let mut by_score = [0usize, 1, 2, 3];
    by_score.sort_by(|&a, &b| score[b].total_cmp(&score[a]));
    let mut order: [usize; 4];
    if score[by_score[1]] > 1e-8 {
        let (w0, w1) = (by_score[0], by_score[1]);
        let mut rest: Vec<usize> = (0..4).filter(|k| *k != w0 && *k != w1).collect();
        rest.sort_by(|&a, &b| last[b].re.total_cmp(&last[a].re));
        let (w0, w1) = if w0 < w1 { (w0, w1) } else { (w1, w0) };
        order = [w0, w1, rest[0], rest[1]];
    } else {
        order = [0, 1, 2, 3];
        order.sort_by(|&a, &b| last[b].re.total_cmp(&last[a].re));
    }
    (
        [Mode::Weave, Mode::Weave, Mode::Capsize, Mode::Caster],
        order,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadratic_roots_are_exact_structures() {
        let [a, b] = quadratic_roots(-3.0, 2.0);
        assert_eq!((a.re, b.re, a.im, b.im), (2.0, 1.0, 0.0, 0.0));
        let [a, b] = quadratic_roots(2.0, 5.0);
        assert_eq!(a, b.conj());
        assert_eq!(a, C64::new(-1.0, 2.0));
    }

    #[test]
    fn newton_recovers_a_factorization() {
        // (s² - 3 s + 2)(s² + 2 s + 5) = s⁴ - s³ + s² - 11 s + 10
        let b = [-1.0, 1.0, -11.0, 10.0];
        let f = newton_factors(&b, [[-2.9, 2.1], [2.1, 4.8]]).unwrap();
        assert!((f[0][0] + 3.0).abs() < 1e-14 && (f[0][1] - 2.0).abs() < 1e-14);
        assert!((f[1][0] - 2.0).abs() < 1e-14 && (f[1][1] - 5.0).abs() < 1e-14);
    }

    /// The closed-form Newton correction solves the Jacobian system as an LU factorization
    /// does, to round-off of its condition.
    #[test]
    fn the_factor_jacobian_is_solved_as_lu_solves_it() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 20.0 - 10.0
        };
        for _ in 0..1000 {
            let [p1, q1, p2, q2] = [uniform(), uniform(), uniform(), uniform()];
            let r = Vector4::new(uniform(), uniform(), uniform(), uniform());
            #[rustfmt::skip]
            let j = nalgebra::Matrix4::new(
                1.0, 0.0, 1.0, 0.0,
                p2, 1.0, p1, 1.0,
                q2, p2, q1, p1,
                0.0, q2, 0.0, q1,
            );
            let lu = j.lu().solve(&(-r)).unwrap();
            let ours = solve_factor_jacobian(p1, q1, p2, q2, &r).unwrap();
            let condition = j.norm() * j.try_inverse().unwrap().norm();
            let scale = lu.norm();
            for k in 0..4 {
                assert!(
                    (ours[k] - lu[k]).abs() <= 1e-13 * condition * scale,
                    "{k}: {} vs {} (condition {condition:e})",
                    ours[k],
                    lu[k]
                );
            }
        }
        // Factors with a common root: no correction.
        assert!(solve_factor_jacobian(-3.0, 2.0, -3.0, 2.0, &Vector4::zeros()).is_none());
    }

    #[test]
    fn permutations_are_distinct() {
        let mut all = PERMUTATIONS.to_vec();
        all.sort();
        all.dedup();
        assert_eq!(all.len(), 24);
    }
}
