//! Every family of hands-free steady turns, by a scan of the lean–steer torus and
//! pseudo-arclength continuation (Basu-Mandal et al. 2007, §7).
//!
//! Hands-free turns are the zero set of `h(lean, steer)`
//! ([`hands_free_function`](super::equations::hands_free_function)) where the speed it implies,
//! `s² = -g (a·b)/(a·a)`, is real. A scan of `h` on a grid of the torus
//! `(-pi/2, pi/2) × (-pi, pi]` brackets every curve; each is traced from a bracketed root in
//! both directions by predictor (tangent `∇h⊥`) and corrector (Newton on `h = 0` and the
//! arclength condition) with step-size control, until one of the limits of the paper:
//!
//! - **capsize bifurcation** (B with the handlebar forward, C reversed): the curve reaches
//!   straight running at `(0, 0)` or `(0, pi)`; the speed tends to the capsize speed of the
//!   linearized equations;
//! - **static equilibrium** (A): `s² → 0` (then negative);
//! - **infinite speed** (K): `s² → ∞`, where the inertial torques `a` vanish (the zero-gravity
//!   solution);
//! - **flat limit** (F forward, E reversed): lean reaches the ground, `|lean| → pi/2`; the
//!   radius of the limit is extrapolated;
//!
//! or a closed loop, a lost contact, a step too small, too many points. Each family and its
//! mirror image `(lean, steer) → (-lean, -steer)` are the same motions mirrored; one of each
//! pair is reported: the one leaning right where it leans most. Every motion can also be run
//! backwards (all speeds reversed): the reported motions roll the rear wheel forward, which
//! is why the direction of motion flips where a family passes through pivoting about the rear
//! contact (the rear wheel stops).

//!
//! The code follows those steps: [`scan`](self) brackets the curves on a grid of the torus,
//! `trace` follows each, `ends` classifies where it stops, `special` finds the notable points
//! inside a family, and `lookup` finds the turns of a given radius on the families.

mod ends;
mod lookup;
mod scan;
mod special;
mod trace;

use super::{SteadyTurn, SteadyTurns};
use crate::error::{BikeError, InputError};
use crate::kinematics::Handlebar;
use crate::kinematics::coordinate::*;
use crate::units::wrap_angle;
use serde::Serialize;
use std::f64::consts::{FRAC_PI_2, PI};

/// Options of [`SteadyTurns::families`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FamilyOptions {
    /// Largest continuation step in `(lean, steer)`, rad, in
    /// [[`FamilyOptions::MIN_STEP`], 0.2]. For families sampled more finely, raise
    /// `min_points` instead: the traced curve is then resampled.
    pub max_step: f64,
    /// Fewest points per family: a family traced with fewer is traced again with a step that
    /// gives this many.
    pub min_points: usize,
    /// Most points per family.
    pub max_points: usize,
    /// Scan grid `[lean nodes, steer nodes]`.
    pub grid: [usize; 2],
    /// The flat limit is declared this close to `|lean| = pi/2`, rad.
    pub flat_margin: f64,
}

impl FamilyOptions {
    /// The smallest `max_step` accepted, rad. Below it the longest families of the benchmark
    /// bicycle need more than `max_points` steps to reach their ends; fine sampling comes
    /// from `min_points`, which resamples the traced curve at no loss of accuracy.
    pub const MIN_STEP: f64 = 1e-3;
}

impl Default for FamilyOptions {
    fn default() -> Self {
        FamilyOptions {
            max_step: 0.01,
            min_points: 500,
            max_points: 20_000,
            grid: [64, 128],
            flat_margin: 2e-2,
        }
    }
}

/// Why a family ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FamilyEnd {
    /// Bifurcation from straight running at the capsize speed (points B, C).
    CapsizeBifurcation,
    /// The speed vanishes: a static equilibrium (point A).
    StaticEquilibrium,
    /// The speed grows without bound (point K; the zero-gravity solution).
    InfiniteSpeed,
    /// Lean reaches the ground (points E, F).
    FlatLimit,
    /// The family closes on itself.
    ClosedLoop,
    /// No contact configuration beyond this point.
    NoContact,
    /// The continuation step fell below its minimum.
    StepTooSmall,
    /// The most points were reached.
    MaxSteps,
}

/// In words, for people (the serialized name without its hyphens).
impl std::fmt::Display for FamilyEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.as_str().replace('-', " "))
    }
}

impl FamilyEnd {
    /// The kebab-case name, as serialized (`capsize-bifurcation`, …).
    pub fn as_str(&self) -> &'static str {
        match self {
            FamilyEnd::CapsizeBifurcation => "capsize-bifurcation",
            FamilyEnd::StaticEquilibrium => "static-equilibrium",
            FamilyEnd::InfiniteSpeed => "infinite-speed",
            FamilyEnd::FlatLimit => "flat-limit",
            FamilyEnd::ClosedLoop => "closed-loop",
            FamilyEnd::NoContact => "no-contact",
            FamilyEnd::StepTooSmall => "step-too-small",
            FamilyEnd::MaxSteps => "max-steps",
        }
    }
}

/// One end of a family.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct End {
    /// The paper's letter: B, C (capsize), A (static), K (infinite speed), E, F (flat, handlebar
    /// reversed or forward); `?` otherwise.
    pub label: String,
    /// Why the family ends.
    pub reason: FamilyEnd,
    /// Lean at the end (the limit where it is known), rad.
    pub lean: f64,
    /// Steer at the end, rad.
    pub steer: f64,
    /// Speed of the rear contact at the end, m/s: the capsize speed of the linearized
    /// equations at B and C, zero at A, `None` where it is unbounded or unknown.
    pub speed: Option<f64>,
    /// Radius of the rear wheel centre's path at the end, m: exact at A and K, extrapolated at
    /// E and F, `None` at B and C (infinite).
    pub radius_rear_wheel_centre: Option<f64>,
}

/// Which handlebar side a family lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FamilyHandlebar {
    /// Every point has `|steer| < pi/2`.
    Forward,
    /// Every point has `|steer| >= pi/2`.
    Reversed,
    /// The family crosses `|steer| = pi/2`.
    Mixed,
}

/// In words, for people (the serialized name without its hyphens).
impl std::fmt::Display for FamilyHandlebar {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.as_str().replace('-', " "))
    }
}

impl FamilyHandlebar {
    /// `forward`, `reversed` or `mixed`, as serialized.
    pub fn as_str(&self) -> &'static str {
        match self {
            FamilyHandlebar::Forward => "forward",
            FamilyHandlebar::Reversed => "reversed",
            FamilyHandlebar::Mixed => "mixed",
        }
    }
}

/// The kinds of notable points inside a family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpecialKind {
    /// Lean zero (G/H of the paper).
    Upright,
    /// The rear wheel stops: pivoting about the rear contact; the reported direction of
    /// motion flips there.
    Pivot,
    /// The speed has a local extremum along the family.
    SpeedFold,
    /// The lean has a local extremum along the family.
    LeanFold,
    /// Stability changes.
    StabilityChange,
}

/// In words, for people (the serialized name without its hyphens).
impl std::fmt::Display for SpecialKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.as_str().replace('-', " "))
    }
}

impl SpecialKind {
    /// The kebab-case name, as serialized (`upright`, `pivot`, …).
    pub fn as_str(&self) -> &'static str {
        match self {
            SpecialKind::Upright => "upright",
            SpecialKind::Pivot => "pivot",
            SpecialKind::SpeedFold => "speed-fold",
            SpecialKind::LeanFold => "lean-fold",
            SpecialKind::StabilityChange => "stability-change",
        }
    }
}

/// A notable point inside a family.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpecialPoint {
    /// What is notable there.
    pub kind: SpecialKind,
    /// Index of the family point just before it.
    pub index: usize,
    /// The steady turn there (exact for `upright`, `pivot` and `stability-change`, the
    /// nearest point for folds).
    pub turn: SteadyTurn,
}

/// One family of hands-free steady turns.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TurnFamily {
    /// The letters of its ends, `"B-A"`.
    pub label: String,
    /// Handlebar side.
    pub handlebar: FamilyHandlebar,
    /// Its two ends, in the order of the points.
    pub ends: [End; 2],
    /// The steady turns along it.
    pub points: Vec<SteadyTurn>,
    /// Upright crossings, pivots, folds and stability changes.
    pub special_points: Vec<SpecialPoint>,
}

/// A grid edge of the scan across which `h` changes sign (`fa` its value at `a`).
pub(super) struct Bracket {
    a: [f64; 2],
    b: [f64; 2],
    fa: f64,
}

/// A traced point of the hands-free curve.
#[derive(Debug, Clone, Copy)]
pub(super) struct Node {
    p: [f64; 2],
    pitch: f64,
    s2: f64,
}

pub(super) fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(wrap_angle(a[1] - b[1]))
}

/// Largest speed-scale squared traced, m²/s² (speeds of 10 km/s): beyond it a curve has
/// reached the infinite-speed limit. It also keeps the tracer off curves where the inertial
/// torques vanish to round-off (on the benchmark, configurations near the edge of the contact
/// domain where the hands-free condition holds at no finite speed).
pub(super) const MAX_S2: f64 = 1e8;

/// Most points a family may hold ([`FamilyOptions::max_points`]).
pub const MAX_POINTS: usize = 1_000_000;

pub(super) const TRIVIAL: [[f64; 2]; 2] = [[0.0, 0.0], [0.0, PI]];

impl SteadyTurns {
    /// Every family of hands-free steady turns (one of each mirror pair), with stability.
    ///
    /// ```
    /// use bike_core::{Parameters, steady::{FamilyOptions, SteadyTurns}};
    /// let turns = SteadyTurns::new(&Parameters::benchmark())?;
    /// let families = turns.families(&FamilyOptions::default())?;
    /// let labels: Vec<&str> = families.iter().map(|f| f.label.as_str()).collect();
    /// assert_eq!(labels, ["B-A", "C-E", "F-K"]);
    /// # Ok::<(), bike_core::BikeError>(())
    /// ```
    pub fn families(&self, o: &FamilyOptions) -> Result<Vec<TurnFamily>, BikeError> {
        self.families_with(o, None)
    }

    /// [`SteadyTurns::families`], stopped with [`BikeError::Interrupted`] soon after
    /// `cancel` is set (it is checked every 256 continuation steps).
    pub fn families_with(
        &self,
        o: &FamilyOptions,
        cancel: Option<&std::sync::atomic::AtomicBool>,
    ) -> Result<Vec<TurnFamily>, BikeError> {
        let cancelled = || cancel.is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed));
        let bad = |reason: String| -> BikeError { InputError::InvalidOption { reason }.into() };
        if self.gravity() == 0.0 {
            return Err(bad("with zero gravity hands-free turns are isolated points, not families: solve them with solve_zero_gravity".into()));
        }
        if !(o.max_step >= FamilyOptions::MIN_STEP && o.max_step <= 0.2) {
            return Err(bad(format!(
                "max_step must be in [{}, 0.2] rad, got {} (for finer sampling raise min_points)",
                FamilyOptions::MIN_STEP,
                o.max_step
            )));
        }
        if o.grid[0] < 4 || o.grid[1] < 8 || o.grid[0] * o.grid[1] > 4_000_000 {
            return Err(bad(format!(
                "scan grid must be at least 4 x 8 and at most 4e6 nodes, got {:?}",
                o.grid
            )));
        }
        if !(o.flat_margin > 0.0 && o.flat_margin < 0.5) {
            return Err(bad(format!(
                "flat_margin must be in (0, 0.5) rad, got {}",
                o.flat_margin
            )));
        }
        if o.max_points < 10 || o.min_points > o.max_points || o.max_points > MAX_POINTS {
            return Err(bad(format!(
                "need 10 <= min_points <= max_points <= {MAX_POINTS}, got {} and {}",
                o.min_points, o.max_points
            )));
        }
        let brackets = self.brackets(o);
        let cell = (PI / o.grid[0] as f64).hypot(2.0 * PI / o.grid[1] as f64);
        let mut traced: Vec<(Vec<Node>, [End; 2])> = Vec::new();
        for bracket in &brackets {
            if cancelled() {
                return Err(BikeError::Interrupted);
            }
            let covered = traced.iter().any(|(nodes, _)| {
                nodes.iter().any(|n| {
                    dist(n.p, bracket.a) < 1.5 * cell
                        || dist([-n.p[0], -n.p[1]], bracket.a) < 1.5 * cell
                })
            });
            if covered {
                continue;
            }
            let Some(seed) = self.refine(bracket) else {
                continue;
            };
            let Some(path) = self.trace_both(seed, o, o.max_step, cancel) else {
                continue;
            };
            let length =
                |nodes: &[Node]| -> f64 { nodes.windows(2).map(|w| dist(w[0].p, w[1].p)).sum() };
            let path = (self.densify(path.0, o.min_points, cancel), path.1);
            // Isolated points where the inertial torques vanish identically (on the benchmark
            // they sit where the pitch puts the steering axis vertical, at the edge of the
            // contact domain) make sign changes of `h` with no curve of extent behind them:
            // fragments shorter than a scan cell are not families.
            if length(&path.0) < cell {
                continue;
            }
            traced.push(path);
        }
        let mut families: Vec<TurnFamily> = traced
            .into_iter()
            .map(|(nodes, ends)| {
                if cancelled() {
                    return Err(BikeError::Interrupted);
                }
                self.family(nodes, ends, cancel)
            })
            .collect::<Result<_, _>>()?;
        families.sort_by(|a, b| a.label.cmp(&b.label));
        Ok(families)
    }

    /// Orient, mirror and evaluate a traced family.
    pub(super) fn family(
        &self,
        mut nodes: Vec<Node>,
        mut ends: [End; 2],
        cancel: Option<&std::sync::atomic::AtomicBool>,
    ) -> Result<TurnFamily, BikeError> {
        // Ends in the paper's order of letters.
        let rank = |l: &str| "BCFEAK".find(l).unwrap_or(9);
        if rank(&ends[1].label) < rank(&ends[0].label) {
            nodes.reverse();
            ends.swap(0, 1);
        }
        // The mirror image leaning right where the lean is largest.
        let deepest = nodes
            .iter()
            .max_by(|a, b| a.p[0].abs().total_cmp(&b.p[0].abs()))
            .map(|n| n.p[0])
            .unwrap_or(0.0);
        if deepest < 0.0 {
            for n in nodes.iter_mut() {
                n.p = [-n.p[0], wrap_angle(-n.p[1])];
            }
            for e in ends.iter_mut() {
                // `+ 0.0` keeps exact zeros positive.
                e.lean = -e.lean + 0.0;
                e.steer = wrap_angle(-e.steer) + 0.0;
                e.radius_rear_wheel_centre = e.radius_rear_wheel_centre.map(|r| -r);
            }
        }
        let points: Vec<SteadyTurn> = nodes
            .iter()
            .enumerate()
            .map(|(i, n)| {
                if i % 1024 == 0
                    && cancel.is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed))
                {
                    return Err(BikeError::Interrupted);
                }
                self.turn_on_curve(n)
            })
            .collect::<Result<_, _>>()?;
        let handlebar = if points.iter().all(|p| p.handlebar == Handlebar::Forward) {
            FamilyHandlebar::Forward
        } else if points.iter().all(|p| p.handlebar == Handlebar::Reversed) {
            FamilyHandlebar::Reversed
        } else {
            FamilyHandlebar::Mixed
        };
        let special_points = self.special_points(&nodes, &points);
        Ok(TurnFamily {
            label: format!("{}-{}", ends[0].label, ends[1].label),
            handlebar,
            ends,
            points,
            special_points,
        })
    }

    pub(super) fn turn_on_curve(&self, n: &Node) -> Result<SteadyTurn, BikeError> {
        let c = crate::steady::equations::coefficients(self.geometry(), n.p[0], n.p[1], n.pitch)?;
        let s = crate::steady::forward_scale(&c, c.hands_free_s2(self.gravity()).max(0.0).sqrt());
        self.describe(n.p[0], n.p[1], &c, s)
    }
}
