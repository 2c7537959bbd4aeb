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

use super::{HandlebarSide, SteadyTurn, SteadyTurns, wrap};
use crate::error::{BikeError, InputError};
use crate::kinematics::coordinate::*;
use serde::Serialize;
use std::f64::consts::{FRAC_PI_2, PI};

/// Options of [`SteadyTurns::families`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FamilyOptions {
    /// Largest continuation step in `(lean, steer)`, rad.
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
pub struct Family {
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
struct Bracket {
    a: [f64; 2],
    b: [f64; 2],
    fa: f64,
}

/// A traced point of the hands-free curve.
#[derive(Debug, Clone, Copy)]
struct Node {
    p: [f64; 2],
    pitch: f64,
    s2: f64,
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(wrap(a[1] - b[1]))
}

/// Largest speed-scale squared traced, m²/s² (speeds of 10 km/s): beyond it a curve has
/// reached the infinite-speed limit. It also keeps the tracer off curves where the inertial
/// torques vanish to round-off (on the benchmark, configurations near the edge of the contact
/// domain where the hands-free condition holds at no finite speed).
const MAX_S2: f64 = 1e8;

const TRIVIAL: [[f64; 2]; 2] = [[0.0, 0.0], [0.0, PI]];

impl SteadyTurns {
    /// Compact speed measure `s² / (|s²| + g w)` in `(-1, 1)`.
    fn rho(&self, s2: f64) -> f64 {
        let scale = self.gravity() * self.parameters().w;
        if s2.is_finite() {
            s2 / (s2.abs() + scale)
        } else {
            1.0
        }
    }

    /// Newton correction onto `h = 0` with the condition `t·(x - q) = 0`.
    fn correct(
        &self,
        q: [f64; 2],
        t: [f64; 2],
        pitch_guess: f64,
    ) -> Option<(Node, [f64; 2], usize)> {
        let mut x = q;
        for it in 0..10 {
            let (h, g, c) = self.curve(x, pitch_guess).ok()?;
            let r2 = t[0] * (x[0] - q[0]) + t[1] * wrap(x[1] - q[1]);
            let det = g[0] * t[1] - g[1] * t[0];
            if !det.is_finite() || det == 0.0 {
                return None;
            }
            let dx = (h * t[1] - r2 * g[1]) / det;
            let dy = (r2 * g[0] - h * t[0]) / det;
            x = [x[0] - dx, wrap(x[1] - dy)];
            // Quadratic convergence: after a step below 1e-10 rad the error is at round-off.
            // The gradient, pitch and speed of the last iterate serve the step control only;
            // reported turns are evaluated afresh at `x`.
            if dx.hypot(dy) < 1e-10 {
                let s2 = c.hands_free_s2(self.gravity());
                return Some((
                    Node {
                        p: x,
                        pitch: c.pitch,
                        s2,
                    },
                    g,
                    it + 1,
                ));
            }
        }
        None
    }

    /// Trace the curve from `start` in direction `dir` (±1) until one of its limits.
    fn trace(&self, start: Node, grad: [f64; 2], dir: f64, o: &FamilyOptions) -> (Vec<Node>, End) {
        let tangent = |g: [f64; 2]| {
            let n = g[0].hypot(g[1]);
            [-g[1] / n, g[0] / n]
        };
        let mut t = tangent(grad).map(|v| v * dir);
        let mut nodes = vec![start];
        let mut h = o.max_step * 0.25;
        let min_step = 1e-9;
        loop {
            let last = *nodes.last().expect("start node");
            if nodes.len() >= o.max_points {
                return (nodes, self.plain_end(&last, FamilyEnd::MaxSteps));
            }
            if h < min_step {
                let reason = if self
                    .coefficients(last.p[0] + t[0] * 1e-6, last.p[1] + t[1] * 1e-6)
                    .is_err()
                {
                    FamilyEnd::NoContact
                } else {
                    FamilyEnd::StepTooSmall
                };
                return (nodes, self.plain_end(&last, reason));
            }
            let q = [last.p[0] + h * t[0], wrap(last.p[1] + h * t[1])];
            if q[0].abs() >= FRAC_PI_2 {
                h *= 0.5;
                continue;
            }
            let Some((node, g, iterations)) = self.correct(q, t, last.pitch) else {
                h *= 0.5;
                continue;
            };
            // Stay on the pitch branch of the start (another branch is another bicycle
            // configuration, with its own hands-free curve).
            if (node.pitch - last.pitch).abs() > 0.1 {
                h *= 0.5;
                continue;
            }
            let t_new = tangent(g);
            let cos = t_new[0] * t[0] + t_new[1] * t[1];
            if cos.abs() < 0.95 || dist(node.p, q) > 0.5 * h {
                h *= 0.5;
                continue;
            }
            let t_new = if cos < 0.0 { t_new.map(|v| -v) } else { t_new };
            // The speed changes sign through zero (static) or through infinity.
            if !(0.0..=MAX_S2).contains(&node.s2) && h > 1e-4 {
                // Close in on the limit before ending the family there.
                h *= 0.5;
                continue;
            }
            if !(0.0..=MAX_S2).contains(&node.s2) {
                let (r0, r1) = (self.rho(last.s2), self.rho(node.s2));
                let static_end = node.s2.is_finite() && node.s2 < 0.0 && r0.abs() + r1.abs() < 1.0;
                return if static_end {
                    let f = last.s2 / (last.s2 - node.s2);
                    let guess = [
                        last.p[0] + f * (node.p[0] - last.p[0]),
                        last.p[1] + f * wrap(node.p[1] - last.p[1]),
                    ];
                    let end = self
                        .static_point(guess)
                        .filter(|a| dist(*a, guess) < 4.0 * h);
                    match end {
                        Some(a) => {
                            let radius = self.static_radius(a);
                            nodes.push(Node {
                                p: a,
                                pitch: self
                                    .coefficients(a[0], a[1])
                                    .map(|c| c.pitch)
                                    .unwrap_or(last.pitch),
                                s2: 0.0,
                            });
                            (
                                nodes,
                                End {
                                    label: "A".into(),
                                    reason: FamilyEnd::StaticEquilibrium,
                                    lean: a[0],
                                    steer: a[1],
                                    speed: Some(0.0),
                                    radius_rear_wheel_centre: radius,
                                },
                            )
                        }
                        None => (nodes, self.plain_end(&last, FamilyEnd::StaticEquilibrium)),
                    }
                } else {
                    let guess = [
                        0.5 * (last.p[0] + node.p[0]),
                        wrap(last.p[1] + 0.5 * wrap(node.p[1] - last.p[1])),
                    ];
                    let k = self
                        .zero_gravity_point(guess)
                        .filter(|k| dist(*k, guess) < 4.0 * h);
                    let mut end = self.plain_end(&last, FamilyEnd::InfiniteSpeed);
                    end.label = "K".into();
                    end.speed = None;
                    if let Some(k) = k {
                        end.lean = k[0];
                        end.steer = k[1];
                        end.radius_rear_wheel_centre = self
                            .solve_zero_gravity(k, 1.0)
                            .ok()
                            .map(|t| t.radius_rear_wheel_centre);
                    }
                    (nodes, end)
                };
            }
            if (self.rho(node.s2) - self.rho(last.s2)).abs() > 0.02 && h > 1e-6 {
                h *= 0.5;
                continue;
            }
            // Land in the flat window `(pi/2 - margin, pi/2 - margin/2]`, not beyond: the
            // contact conditioning degrades as cos(lean).
            if node.p[0].abs() > FRAC_PI_2 - 0.5 * o.flat_margin {
                h *= 0.5;
                continue;
            }
            nodes.push(node);
            t = t_new;
            // Straight running: the capsize bifurcations.
            let near = TRIVIAL
                .iter()
                .map(|z| dist(node.p, *z))
                .fold(f64::INFINITY, f64::min);
            if near < 1e-4 {
                return (nodes, self.capsize_end(&node));
            }
            if near < 4.0 * h {
                h = near / 4.0;
                continue;
            }
            if node.p[0].abs() > FRAC_PI_2 - o.flat_margin {
                let end = self.flat_end(&nodes);
                return (nodes, end);
            }
            if nodes.len() > 20 && dist(node.p, start.p) < 1.5 * h {
                nodes.push(start);
                return (nodes, self.plain_end(&start, FamilyEnd::ClosedLoop));
            }
            if iterations <= 3 {
                h = (h * 1.5).min(o.max_step);
            }
        }
    }

    fn plain_end(&self, n: &Node, reason: FamilyEnd) -> End {
        End {
            label: "?".into(),
            reason,
            lean: n.p[0],
            steer: n.p[1],
            speed: self.hands_free_turn(n.p[0], n.p[1]).ok().map(|t| t.speed),
            radius_rear_wheel_centre: None,
        }
    }

    fn capsize_end(&self, n: &Node) -> End {
        let reversed = HandlebarSide::of(n.p[1]) == HandlebarSide::Reversed;
        End {
            label: if reversed { "C" } else { "B" }.into(),
            reason: FamilyEnd::CapsizeBifurcation,
            lean: 0.0,
            steer: if reversed { PI } else { 0.0 },
            speed: self.capsize_speed(reversed).ok().flatten(),
            radius_rear_wheel_centre: None,
        }
    }

    /// Radius of the rear wheel centre's path at a static equilibrium (the limit of the
    /// motion at vanishing speed: the geometry of the rolling directions alone).
    fn static_radius(&self, a: [f64; 2]) -> Option<f64> {
        self.curvature_with_gradient(a).map(|(k, _, _)| 1.0 / k)
    }

    /// The flat end, with the radius extrapolated to `|lean| = pi/2` by a quadratic in the
    /// distance to the flat limit through the last points.
    fn flat_end(&self, nodes: &[Node]) -> End {
        let last = nodes.last().expect("nodes");
        let reversed = HandlebarSide::of(last.p[1]) == HandlebarSide::Reversed;
        let sample: Vec<(f64, f64)> = nodes
            .iter()
            .rev()
            .take(40)
            .filter_map(|n| {
                let t = self.hands_free_turn(n.p[0], n.p[1]).ok()?;
                Some((FRAC_PI_2 - n.p[0].abs(), t.radius_rear_wheel_centre))
            })
            .collect();
        let radius = quadratic_at_zero(&sample);
        End {
            label: if reversed { "E" } else { "F" }.into(),
            reason: FamilyEnd::FlatLimit,
            lean: FRAC_PI_2.copysign(last.p[0]),
            steer: if reversed {
                PI.copysign(last.p[1])
            } else {
                0.0
            },
            speed: None,
            radius_rear_wheel_centre: radius,
        }
    }

    /// `h` and `s²` at a point of the torus (`None` where there is no contact).
    fn scan_value(&self, p: [f64; 2]) -> Option<(f64, f64)> {
        let c = self.coefficients(p[0], p[1]).ok()?;
        let h = super::equations::hands_free_function(&c, p[1]);
        h.is_finite().then(|| (h, c.hands_free_s2(self.gravity())))
    }

    /// Grid edges of the scan across which `h` changes sign.
    fn brackets(&self, o: &FamilyOptions) -> Vec<Bracket> {
        let [nl, ns] = o.grid;
        let margin = 2.0 * o.flat_margin;
        let lean =
            |i: usize| -FRAC_PI_2 + margin + (PI - 2.0 * margin) * (i as f64 + 0.5) / nl as f64;
        let steer = |j: usize| -PI + 2.0 * PI * (j as f64 + 0.5) / ns as f64;
        let values: Vec<Option<f64>> = (0..nl * ns)
            .map(|k| self.scan_value([lean(k / ns), steer(k % ns)]).map(|v| v.0))
            .collect();
        let at = |i: usize, j: usize| values[i * ns + (j % ns)];
        let mut out = Vec::new();
        let mut edge = |a: [f64; 2], b: [f64; 2], fa: f64, fb: f64| {
            if (fa > 0.0) != (fb > 0.0) {
                out.push(Bracket { a, b, fa });
            }
        };
        for i in 0..nl {
            for j in 0..ns {
                let Some(f) = at(i, j) else { continue };
                let p = [lean(i), steer(j)];
                if let Some(fr) = at(i, j + 1) {
                    edge(p, [lean(i), steer(j + 1)], f, fr);
                }
                if i + 1 < nl {
                    if let Some(fu) = at(i + 1, j) {
                        edge(p, [lean(i + 1), steer(j)], f, fu);
                    }
                }
            }
        }
        out
    }

    /// The root of `h` in a bracket by bisection, if the speed there is real.
    fn refine(&self, k: &Bracket) -> Option<[f64; 2]> {
        let (a, b) = (k.a, k.b);
        let point = |t: f64| [a[0] + t * (b[0] - a[0]), wrap(a[1] + t * wrap(b[1] - a[1]))];
        let (mut lo, mut hi, mut flo) = (0.0, 1.0, k.fa);
        for _ in 0..30 {
            let mid = 0.5 * (lo + hi);
            let (f, _) = self.scan_value(point(mid))?;
            if (f > 0.0) == (flo > 0.0) {
                lo = mid;
                flo = f;
            } else {
                hi = mid;
            }
        }
        let p = point(0.5 * (lo + hi));
        let (_, s2) = self.scan_value(p)?;
        (0.0..=MAX_S2).contains(&s2).then_some(p)
    }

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
    pub fn families(&self, o: &FamilyOptions) -> Result<Vec<Family>, BikeError> {
        let bad = |reason: String| -> BikeError { InputError::InvalidOption { reason }.into() };
        if self.gravity() == 0.0 {
            return Err(bad("with zero gravity hands-free turns are isolated points, not families: solve them with solve_zero_gravity".into()));
        }
        if !(o.max_step > 0.0 && o.max_step <= 0.2) {
            return Err(bad(format!(
                "max_step must be in (0, 0.2] rad, got {}",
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
        if o.max_points < 10 || o.min_points > o.max_points {
            return Err(bad(format!(
                "need 10 <= min_points <= max_points, got {} and {}",
                o.min_points, o.max_points
            )));
        }
        let brackets = self.brackets(o);
        let cell = (PI / o.grid[0] as f64).hypot(2.0 * PI / o.grid[1] as f64);
        let mut traced: Vec<(Vec<Node>, [End; 2])> = Vec::new();
        for bracket in &brackets {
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
            let Some(path) = self.trace_both(seed, o, o.max_step) else {
                continue;
            };
            let length =
                |nodes: &[Node]| -> f64 { nodes.windows(2).map(|w| dist(w[0].p, w[1].p)).sum() };
            let path = (self.densify(path.0, o.min_points), path.1);
            // Isolated points where the inertial torques vanish identically (on the benchmark
            // they sit where the pitch puts the steering axis vertical, at the edge of the
            // contact domain) make sign changes of `h` with no curve of extent behind them:
            // fragments shorter than a scan cell are not families.
            if length(&path.0) < cell {
                continue;
            }
            traced.push(path);
        }
        let mut families: Vec<Family> = traced
            .into_iter()
            .map(|(nodes, ends)| self.family(nodes, ends))
            .collect::<Result<_, _>>()?;
        families.sort_by(|a, b| a.label.cmp(&b.label));
        Ok(families)
    }

    fn trace_both(
        &self,
        seed: [f64; 2],
        o: &FamilyOptions,
        step: f64,
    ) -> Option<(Vec<Node>, [End; 2])> {
        let o = FamilyOptions {
            max_step: step,
            ..*o
        };
        let (_, g, c) = self.curve(seed, 0.0).ok()?;
        // Put the seed on the curve (orthogonally to the gradient).
        let n = g[0].hypot(g[1]);
        let start = self.correct(seed, [-g[1] / n, g[0] / n], c.pitch)?;
        let (back, end0) = self.trace(start.0, start.1, -1.0, &o);
        let (fwd, end1) = self.trace(start.0, start.1, 1.0, &o);
        let mut nodes: Vec<Node> = back.into_iter().rev().collect();
        nodes.extend(fwd.into_iter().skip(1));
        Some((nodes, [end0, end1]))
    }

    /// The turns of `family` (and of its mirror image) whose rear wheel centre runs on a
    /// circle of `radius` (m, positive to the right): each sign change of the curvature
    /// error between neighbouring points, refined by [`SteadyTurns::solve`]. Ordered along
    /// the family.
    pub fn on_family(&self, family: &Family, radius: f64) -> Vec<SteadyTurn> {
        let mut out: Vec<SteadyTurn> = Vec::new();
        if !radius.is_finite() || radius == 0.0 {
            return out;
        }
        for mirror in [1.0, -1.0] {
            let target = 1.0 / (mirror * radius);
            for w in family.points.windows(2) {
                let k = |t: &SteadyTurn| 1.0 / t.radius_rear_wheel_centre - target;
                let (k0, k1) = (k(&w[0]), k(&w[1]));
                if !(k0.is_finite() && k1.is_finite()) || (k0 > 0.0) == (k1 > 0.0) {
                    continue;
                }
                let near = if k0.abs() < k1.abs() { &w[0] } else { &w[1] };
                let guess = [mirror * near.lean, wrap(mirror * near.steer)];
                if let Ok(t) = self.solve(radius, guess) {
                    let fresh = out
                        .iter()
                        .all(|o| (o.lean - t.lean).abs() + wrap(o.steer - t.steer).abs() > 1e-8);
                    if fresh && dist([t.lean, t.steer], guess) < 0.1 {
                        out.push(t);
                    }
                }
            }
        }
        out
    }

    /// Every hands-free turn of rear wheel centre radius `radius` (m, positive to the right)
    /// on the families, with the handlebar on `side` if given, ordered by increasing `|lean|`.
    pub fn at_radius(
        &self,
        radius: f64,
        side: Option<HandlebarSide>,
    ) -> Result<Vec<SteadyTurn>, BikeError> {
        if !radius.is_finite() || radius == 0.0 {
            return Err(InputError::InvalidOption {
                reason: format!("radius must be finite and nonzero, got {radius} m"),
            }
            .into());
        }
        let families = self.families(&FamilyOptions::default())?;
        let mut all: Vec<SteadyTurn> = families
            .iter()
            .flat_map(|f| self.on_family(f, radius))
            .filter(|t| side.is_none_or(|s| s == t.handlebar))
            .collect();
        all.sort_by(|a, b| a.lean.abs().total_cmp(&b.lean.abs()));
        Ok(all)
    }

    /// The hands-free turn of rear wheel centre radius `radius` (m, positive to the right):
    /// by Newton's method from the guesses when any is given (a missing lean guess is
    /// upright, a missing steer guess the kinematic `atan(w/R)/cos(lam)`, turned by pi for
    /// the handlebar reversed), else looked up on the families — the one leaning least, on
    /// the handlebar `side` if given.
    pub fn find(
        &self,
        radius: f64,
        lean_guess: Option<f64>,
        steer_guess: Option<f64>,
        side: Option<HandlebarSide>,
    ) -> Result<SteadyTurn, BikeError> {
        if lean_guess.is_none() && steer_guess.is_none() {
            return self
                .at_radius(radius, side)?
                .into_iter()
                .next()
                .ok_or_else(|| {
                    InputError::InvalidOption {
                        reason: format!(
                            "no hands-free turn of radius {radius} m{} on the families",
                            match side {
                                Some(HandlebarSide::Forward) => " with the handlebar forward",
                                Some(HandlebarSide::Reversed) => " with the handlebar reversed",
                                None => "",
                            }
                        ),
                    }
                    .into()
                });
        }
        let p = self.parameters();
        let kinematic = (p.w / radius).atan() / p.lam.cos();
        let steer = steer_guess.unwrap_or(match side {
            Some(HandlebarSide::Reversed) => wrap(kinematic + PI),
            _ => kinematic,
        });
        self.solve(radius, [lean_guess.unwrap_or(0.0), steer])
    }

    /// The zero-gravity hands-free turn (the infinite-speed limit K) at rear contact speed
    /// `speed` (m/s): by Newton's method from `guess = [lean, steer]` (rad) if given, else
    /// from the K ends of the families (gravity as set).
    pub fn find_zero_gravity(
        &self,
        guess: Option<[f64; 2]>,
        speed: f64,
    ) -> Result<SteadyTurn, BikeError> {
        let zero_g = self.clone().with_gravity(0.0)?;
        if let Some(g) = guess {
            return zero_g.solve_zero_gravity(g, speed);
        }
        let with_g = if self.gravity() > 0.0 {
            self.clone()
        } else {
            self.clone().with_gravity(self.parameters().g)?
        };
        let ends: Vec<[f64; 2]> = with_g
            .families(&FamilyOptions::default())?
            .iter()
            .flat_map(|f| f.ends.clone())
            .filter(|e| e.label == "K")
            .map(|e| [e.lean, e.steer])
            .collect();
        ends.iter()
            .find_map(|k| zero_g.solve_zero_gravity(*k, speed).ok())
            .ok_or_else(|| {
                InputError::InvalidOption {
                    reason: "no family of this bicycle ends at infinite speed: give a guess".into(),
                }
                .into()
            })
    }

    /// Insert points of the curve at the midpoints of the longest intervals until there are
    /// `target` points (cheaper than tracing again with a smaller step).
    fn densify(&self, mut nodes: Vec<Node>, target: usize) -> Vec<Node> {
        for _ in 0..8 {
            if nodes.len() >= target || nodes.len() < 2 {
                break;
            }
            let mut order: Vec<(usize, f64)> = nodes
                .windows(2)
                .enumerate()
                .map(|(i, w)| (i, dist(w[0].p, w[1].p)))
                .collect();
            order.sort_by(|a, b| b.1.total_cmp(&a.1));
            let mut split: Vec<usize> = order
                .iter()
                .take(target - nodes.len())
                .map(|&(i, _)| i)
                .collect();
            split.sort_unstable();
            let mut out = Vec::with_capacity(nodes.len() + split.len());
            let mut next = split.iter().peekable();
            for i in 0..nodes.len() {
                out.push(nodes[i]);
                if next.peek() == Some(&&i) {
                    next.next();
                    if let Some(m) = self.between(&nodes[i], &nodes[i + 1], 0.5) {
                        out.push(m);
                    }
                }
            }
            nodes = out;
        }
        nodes
    }

    /// Orient, mirror and evaluate a traced family.
    fn family(&self, mut nodes: Vec<Node>, mut ends: [End; 2]) -> Result<Family, BikeError> {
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
                n.p = [-n.p[0], wrap(-n.p[1])];
            }
            for e in ends.iter_mut() {
                // `+ 0.0` keeps exact zeros positive.
                e.lean = -e.lean + 0.0;
                e.steer = wrap(-e.steer) + 0.0;
                e.radius_rear_wheel_centre = e.radius_rear_wheel_centre.map(|r| -r);
            }
        }
        let points: Vec<SteadyTurn> = nodes
            .iter()
            .map(|n| self.turn_on_curve(n))
            .collect::<Result<_, _>>()?;
        let handlebar = if points.iter().all(|p| p.handlebar == HandlebarSide::Forward) {
            FamilyHandlebar::Forward
        } else if points
            .iter()
            .all(|p| p.handlebar == HandlebarSide::Reversed)
        {
            FamilyHandlebar::Reversed
        } else {
            FamilyHandlebar::Mixed
        };
        let special_points = self.special_points(&nodes, &points);
        Ok(Family {
            label: format!("{}-{}", ends[0].label, ends[1].label),
            handlebar,
            ends,
            points,
            special_points,
        })
    }

    fn turn_on_curve(&self, n: &Node) -> Result<SteadyTurn, BikeError> {
        let c = super::equations::coefficients(self.geometry(), n.p[0], n.p[1], n.pitch)?;
        let s = super::forward_scale(&c, c.hands_free_s2(self.gravity()).max(0.0).sqrt());
        self.describe(n.p[0], n.p[1], &c, s)
    }

    /// The point of the curve on the chord between two nodes at fraction `f`.
    fn between(&self, a: &Node, b: &Node, f: f64) -> Option<Node> {
        let d = [b.p[0] - a.p[0], wrap(b.p[1] - a.p[1])];
        let len = d[0].hypot(d[1]);
        let t = [d[0] / len, d[1] / len];
        let q = [a.p[0] + f * d[0], wrap(a.p[1] + f * d[1])];
        self.correct(q, t, a.pitch).map(|x| x.0)
    }

    fn special_points(&self, nodes: &[Node], points: &[SteadyTurn]) -> Vec<SpecialPoint> {
        let mut out = Vec::new();
        let rear_share: Vec<f64> = nodes
            .iter()
            .map(|n| {
                super::equations::coefficients(self.geometry(), n.p[0], n.p[1], n.pitch)
                    .map(|c| c.n[REAR_WHEEL])
                    .unwrap_or(f64::NAN)
            })
            .collect();
        let bisect = |i: usize, test: &dyn Fn(&Node) -> Option<bool>| -> Option<Node> {
            let (a, b) = (&nodes[i], &nodes[i + 1]);
            let side_a = test(a)?;
            let (mut lo, mut hi) = (0.0, 1.0);
            let mut best = None;
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                let n = self.between(a, b, mid)?;
                if test(&n)? == side_a {
                    lo = mid;
                } else {
                    hi = mid;
                }
                best = Some(n);
            }
            best
        };
        for i in 0..nodes.len().saturating_sub(1) {
            let (a, b) = (&points[i], &points[i + 1]);
            let mut push = |kind: SpecialKind, node: Option<Node>| {
                if let Some(t) = node.and_then(|n| self.turn_on_curve(&n).ok()) {
                    out.push(SpecialPoint {
                        kind,
                        index: i,
                        turn: t,
                    });
                }
            };
            if (a.lean > 0.0) != (b.lean > 0.0) {
                // Upright exactly: Newton on h(0, steer) = 0.
                let f = a.lean / (a.lean - b.lean);
                let guess = a.steer + f * wrap(b.steer - a.steer);
                push(
                    SpecialKind::Upright,
                    self.upright_point(guess, nodes[i].pitch),
                );
            }
            if (rear_share[i] > 0.0) != (rear_share[i + 1] > 0.0) {
                // The rear wheel's share of the (continuous) null vector changes sign.
                let node = bisect(i, &|n: &Node| {
                    let c =
                        super::equations::coefficients(self.geometry(), n.p[0], n.p[1], n.pitch)
                            .ok()?;
                    Some(c.n[REAR_WHEEL] > 0.0)
                });
                push(SpecialKind::Pivot, node);
            }
            if a.stable != b.stable {
                let node = bisect(i, &|n: &Node| self.turn_on_curve(n).ok().map(|t| t.stable));
                push(SpecialKind::StabilityChange, node);
            }
            if i > 0 {
                let p = &points[i - 1];
                if (a.speed - p.speed) * (b.speed - a.speed) < 0.0 {
                    out.push(SpecialPoint {
                        kind: SpecialKind::SpeedFold,
                        index: i,
                        turn: *a,
                    });
                }
                if (a.lean - p.lean) * (b.lean - a.lean) < 0.0 {
                    out.push(SpecialPoint {
                        kind: SpecialKind::LeanFold,
                        index: i,
                        turn: *a,
                    });
                }
            }
        }
        out
    }

    /// The hands-free turn with zero lean nearest steer `guess`.
    fn upright_point(&self, guess: f64, pitch_guess: f64) -> Option<Node> {
        let mut d = guess;
        for _ in 0..40 {
            let (h, g, _) = self.curve([0.0, d], pitch_guess).ok()?;
            let step = h / g[1];
            d = wrap(d - step);
            if step.abs() < 1e-14 {
                let (_, _, c) = self.curve([0.0, d], pitch_guess).ok()?;
                let s2 = c.hands_free_s2(self.gravity());
                return (s2 >= 0.0).then_some(Node {
                    p: [0.0, d],
                    pitch: c.pitch,
                    s2,
                });
            }
        }
        None
    }
}

/// Value at zero of the least-squares quadratic through `(x, y)` samples.
fn quadratic_at_zero(samples: &[(f64, f64)]) -> Option<f64> {
    if samples.len() < 3 {
        return None;
    }
    let mut ata = nalgebra::Matrix3::<f64>::zeros();
    let mut aty = nalgebra::Vector3::<f64>::zeros();
    for &(x, y) in samples {
        let row = nalgebra::Vector3::new(1.0, x, x * x);
        ata += row * row.transpose();
        aty += row * y;
    }
    ata.lu().solve(&aty).map(|c| c[0]).filter(|v| v.is_finite())
}
