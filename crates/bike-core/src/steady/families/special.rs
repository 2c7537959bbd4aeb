//! Notable points inside a family: upright crossings, pivoting, folds in speed and lean,
//! and changes of stability.

use super::*;

impl SteadyTurns {
    pub(super) fn special_points(
        &self,
        nodes: &[Node],
        points: &[SteadyTurn],
    ) -> Vec<SpecialPoint> {
        let mut out = Vec::new();
        let rear_share: Vec<f64> = nodes
            .iter()
            .map(|n| {
                crate::steady::equations::coefficients(self.geometry(), n.p[0], n.p[1], n.pitch)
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
                let guess = a.steer + f * wrap_angle(b.steer - a.steer);
                push(
                    SpecialKind::Upright,
                    self.upright_point(guess, nodes[i].pitch),
                );
            }
            if (rear_share[i] > 0.0) != (rear_share[i + 1] > 0.0) {
                // The rear wheel's share of the (continuous) null vector changes sign.
                let node = bisect(i, &|n: &Node| {
                    let c = crate::steady::equations::coefficients(
                        self.geometry(),
                        n.p[0],
                        n.p[1],
                        n.pitch,
                    )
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
    pub(super) fn upright_point(&self, guess: f64, pitch_guess: f64) -> Option<Node> {
        let mut d = guess;
        for _ in 0..40 {
            let (h, g, _) = self.curve([0.0, d], pitch_guess).ok()?;
            let step = h / g[1];
            d = wrap_angle(d - step);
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
