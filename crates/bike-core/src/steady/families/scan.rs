//! The scan of the hands-free function over the lean-steer torus: grid edges where it
//! changes sign, refined by bisection where the speed is real.

use super::*;

impl SteadyTurns {
    /// `h` and `s²` at a point of the torus (`None` where there is no contact).
    pub(super) fn scan_value(&self, p: [f64; 2]) -> Option<(f64, f64)> {
        let c = self.coefficients(p[0], p[1]).ok()?;
        let h = crate::steady::equations::hands_free_function(&c, p[1]);
        h.is_finite().then(|| (h, c.hands_free_s2(self.gravity())))
    }

    /// Grid edges of the scan across which `h` changes sign.
    pub(super) fn brackets(&self, o: &FamilyOptions) -> Vec<Bracket> {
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
    pub(super) fn refine(&self, k: &Bracket) -> Option<[f64; 2]> {
        let (a, b) = (k.a, k.b);
        let point = |t: f64| {
            [
                a[0] + t * (b[0] - a[0]),
                wrap_angle(a[1] + t * wrap_angle(b[1] - a[1])),
            ]
        };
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
}
