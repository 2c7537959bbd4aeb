//! Tracing a hands-free curve by pseudo-arclength continuation: Newton corrections onto
//! `h = 0`, steps adapted to the corrector's effort, both directions from a seed, and
//! densification of a traced curve.

use super::*;
use std::sync::atomic::{AtomicBool, Ordering};

impl SteadyTurns {
    /// Compact speed measure `s² / (|s²| + g w)` in `(-1, 1)`.
    pub(super) fn rho(&self, s2: f64) -> f64 {
        let scale = self.gravity() * self.parameters().w;
        if s2.is_finite() {
            s2 / (s2.abs() + scale)
        } else {
            1.0
        }
    }

    /// Newton correction onto `h = 0` with the condition `t·(x - q) = 0`.
    pub(super) fn correct(
        &self,
        q: [f64; 2],
        t: [f64; 2],
        pitch_guess: f64,
    ) -> Option<(Node, [f64; 2], usize)> {
        let mut x = q;
        for it in 0..10 {
            let (h, g, c) = self.curve(x, pitch_guess).ok()?;
            let r2 = t[0] * (x[0] - q[0]) + t[1] * wrap_angle(x[1] - q[1]);
            let det = g[0] * t[1] - g[1] * t[0];
            if !det.is_finite() || det == 0.0 {
                return None;
            }
            let dx = (h * t[1] - r2 * g[1]) / det;
            let dy = (r2 * g[0] - h * t[0]) / det;
            x = [x[0] - dx, wrap_angle(x[1] - dy)];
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
    pub(super) fn trace(
        &self,
        start: Node,
        grad: [f64; 2],
        dir: f64,
        o: &FamilyOptions,
        cancel: Option<&AtomicBool>,
    ) -> Option<(Vec<Node>, End)> {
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
            if nodes.len() % 256 == 0 && cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                return None;
            }
            if nodes.len() >= o.max_points {
                return Some((nodes, self.plain_end(&last, FamilyEnd::MaxSteps)));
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
                return Some((nodes, self.plain_end(&last, reason)));
            }
            let q = [last.p[0] + h * t[0], wrap_angle(last.p[1] + h * t[1])];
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
                return Some(self.speed_limit_end(nodes, &last, &node, h));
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
                return Some((nodes, self.capsize_end(&node)));
            }
            if near < 4.0 * h {
                h = near / 4.0;
                continue;
            }
            if node.p[0].abs() > FRAC_PI_2 - o.flat_margin {
                let end = self.flat_end(&nodes);
                return Some((nodes, end));
            }
            if nodes.len() > 20 && dist(node.p, start.p) < 1.5 * h {
                nodes.push(start);
                return Some((nodes, self.plain_end(&start, FamilyEnd::ClosedLoop)));
            }
            if iterations <= 3 {
                h = (h * 1.5).min(o.max_step);
            }
        }
    }

    /// The end of a family where the speed passes through zero (the static equilibrium,
    /// point A, located between `last` and `node`) or through infinity (point K, the
    /// zero-gravity turn): the nodes with the end's, and the end. `h` is the last step.
    fn speed_limit_end(
        &self,
        mut nodes: Vec<Node>,
        last: &Node,
        node: &Node,
        h: f64,
    ) -> (Vec<Node>, End) {
        let (r0, r1) = (self.rho(last.s2), self.rho(node.s2));
        let static_end = node.s2.is_finite() && node.s2 < 0.0 && r0.abs() + r1.abs() < 1.0;
        if static_end {
            let f = last.s2 / (last.s2 - node.s2);
            let guess = [
                last.p[0] + f * (node.p[0] - last.p[0]),
                last.p[1] + f * wrap_angle(node.p[1] - last.p[1]),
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
                None => (nodes, self.plain_end(last, FamilyEnd::StaticEquilibrium)),
            }
        } else {
            let guess = [
                0.5 * (last.p[0] + node.p[0]),
                wrap_angle(last.p[1] + 0.5 * wrap_angle(node.p[1] - last.p[1])),
            ];
            let k = self
                .zero_gravity_point(guess)
                .filter(|k| dist(*k, guess) < 4.0 * h);
            let mut end = self.plain_end(last, FamilyEnd::InfiniteSpeed);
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
        }
    }

    pub(super) fn trace_both(
        &self,
        seed: [f64; 2],
        o: &FamilyOptions,
        step: f64,
        cancel: Option<&AtomicBool>,
    ) -> Option<(Vec<Node>, [End; 2])> {
        let o = FamilyOptions {
            max_step: step,
            ..*o
        };
        let (_, g, c) = self.curve(seed, 0.0).ok()?;
        // Put the seed on the curve (orthogonally to the gradient).
        let n = g[0].hypot(g[1]);
        let start = self.correct(seed, [-g[1] / n, g[0] / n], c.pitch)?;
        let (back, end0) = self.trace(start.0, start.1, -1.0, &o, cancel)?;
        let (fwd, end1) = self.trace(start.0, start.1, 1.0, &o, cancel)?;
        let mut nodes: Vec<Node> = back.into_iter().rev().collect();
        nodes.extend(fwd.into_iter().skip(1));
        Some((nodes, [end0, end1]))
    }

    /// Insert points of the curve at the midpoints of the longest intervals until there are
    /// `target` points (cheaper than tracing again with a smaller step).
    pub(super) fn densify(
        &self,
        mut nodes: Vec<Node>,
        target: usize,
        cancel: Option<&AtomicBool>,
    ) -> Vec<Node> {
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
                if i % 1024 == 0 && cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                    return nodes;
                }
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

    /// The point of the curve on the chord between two nodes at fraction `f`.
    pub(super) fn between(&self, a: &Node, b: &Node, f: f64) -> Option<Node> {
        let d = [b.p[0] - a.p[0], wrap_angle(b.p[1] - a.p[1])];
        let len = d[0].hypot(d[1]);
        let t = [d[0] / len, d[1] / len];
        let q = [a.p[0] + f * d[0], wrap_angle(a.p[1] + f * d[1])];
        self.correct(q, t, a.pitch).map(|x| x.0)
    }
}
