//! Scalar root finding on a bracket: Brent–Dekker ([`brent`]) for a plain function, and
//! the Illinois variant of regula falsi ([`illinois`]) for a function whose evaluations
//! carry a payload (a solution continued along a branch) and may fail.

/// Find a root of `f` in `[a, b]` where `f(a)` and `f(b)` differ in sign, to an absolute
/// tolerance `xtol` (plus `4 eps |x|`), by Brent's method: inverse quadratic interpolation
/// and secant steps safeguarded by bisection (Brent 1973, *Algorithms for Minimization
/// without Derivatives*, ch. 4). Returns `None` when the bracket is not a sign change or
/// `f` returns a non-finite value.
pub fn brent<F: FnMut(f64) -> f64>(mut f: F, a: f64, b: f64, xtol: f64) -> Option<f64> {
    let (mut a, mut b) = (a, b);
    let (mut fa, mut fb) = (f(a), f(b));
    if !fa.is_finite() || !fb.is_finite() {
        return None;
    }
    if fa == 0.0 {
        return Some(a);
    }
    if fb == 0.0 {
        return Some(b);
    }
    if (fa > 0.0) == (fb > 0.0) {
        return None;
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 4.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Some(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
        if !fb.is_finite() {
            return None;
        }
    }
    Some(b)
}

/// The zero of a function `g` on `[0, width]` from its values at the ends, `(g0, p0)` and
/// `(g1, p1)` of opposite signs (with what each point carries), by the Illinois variant of
/// regula falsi, until the bracket is below `1e-6 width`. `eval(s, a, b)` gives `g(s)` and
/// what the point carries, from the two ends of the bracket `a` and `b` (each `(s, what it
/// carries)`, for a predictor); the last point is returned (`None` where `g0` and `g1` do
/// not bracket a zero, or `g` is not finite inside). Where an evaluation fails with the
/// bracket already below `1e-4 width`, the last point found is returned.
pub fn illinois<P, E>(
    width: f64,
    (g0, p0): (f64, P),
    (g1, p1): (f64, P),
    mut eval: impl FnMut(f64, (f64, &P), (f64, &P)) -> Result<(f64, P), E>,
) -> Result<Option<P>, E> {
    let product = g0 * g1;
    if product.is_nan() || product >= 0.0 {
        return Ok(None);
    }
    let (mut a, mut ga, mut pa) = (0.0, g0, p0);
    let (mut b, mut gb, mut pb) = (width, g1, p1);
    for _ in 0..40 {
        let s = (a * gb - b * ga) / (gb - ga);
        let (g, p) = match eval(s, (a, &pa), (b, &pb)) {
            Ok(found) => found,
            Err(_) if (b - a).abs() <= 1e-4 * width => return Ok(Some(pb)),
            Err(e) => return Err(e),
        };
        if !g.is_finite() {
            // No value of the test function there (a torus test with no complex pair): no
            // zero to report.
            return Ok(None);
        }
        if g == 0.0 {
            return Ok(Some(p));
        }
        if g * gb < 0.0 {
            (a, ga, pa) = (b, gb, pb);
        } else {
            ga *= 0.5;
        }
        (b, gb, pb) = (s, g, p);
        if (b - a).abs() <= 1e-6 * width {
            break;
        }
    }
    Ok(Some(pb))
}

#[cfg(test)]
mod tests {
    use super::{brent, illinois};

    #[test]
    fn finds_roots_to_tolerance() {
        let r = brent(|x| x * x - 2.0, 0.0, 2.0, 1e-15).unwrap();
        assert!((r - 2f64.sqrt()).abs() < 1e-14);
        let r = brent(|x| (x - 1.0).powi(3), -3.0, 7.0, 1e-13).unwrap();
        assert!((r - 1.0).abs() < 1e-12);
        let r = brent(|x: f64| x.cos() - x, 0.0, 1.0, 1e-15).unwrap();
        assert!((r.cos() - r).abs() < 1e-15);
    }

    /// The Illinois iteration on `[0, width]` carries each point's payload (here the point
    /// itself, shifted) and ends within `1e-6 width` of the root of `x³ - x - 2` (1.5213797…,
    /// the real root of the cubic, by Cardano's formula).
    #[test]
    fn illinois_finds_the_zero_and_carries_the_payload() {
        // x³ + p x + q with p = -1, q = -2: x = ∛(-q/2 + √D) + ∛(-q/2 - √D), D = q²/4 + p³/27.
        let root = {
            let d = (1.0f64 - 1.0 / 27.0).sqrt();
            (1.0 + d).cbrt() + (1.0 - d).cbrt()
        };
        let g = |s: f64| {
            let x = 1.0 + s;
            x * x * x - x - 2.0
        };
        let found = illinois::<f64, ()>(1.0, (g(0.0), 1.0), (g(1.0), 2.0), |s, _, _| {
            Ok((g(s), 1.0 + s))
        })
        .unwrap()
        .unwrap();
        assert!((found - root).abs() < 1e-6, "{found} against {root}");
        // No sign change: no zero; a failed evaluation is passed on.
        let none = illinois::<f64, ()>(1.0, (1.0, 0.0), (2.0, 1.0), |s, _, _| Ok((s, s)));
        assert_eq!(none, Ok(None));
        let failed = illinois::<f64, &str>(1.0, (-1.0, 0.0), (1.0, 1.0), |_, _, _| Err("no"));
        assert_eq!(failed, Err("no"));
    }

    #[test]
    fn rejects_non_brackets() {
        assert!(brent(|x| x * x + 1.0, -1.0, 1.0, 1e-12).is_none());
        assert!(brent(|_| f64::NAN, -1.0, 1.0, 1e-12).is_none());
    }
}
