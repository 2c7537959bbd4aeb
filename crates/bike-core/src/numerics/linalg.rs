//! Dense linear solves generic over [`Real`] scalars.
//!
//! Gaussian elimination with partial pivoting on the real part, so that the same code runs on
//! `f64` and on dual numbers (whose derivative parts then follow exactly). Used for the small
//! systems of the nonlinear model (5×5 dependent speeds, 13×13 Lagrange, 29×29 Newton–Euler).

use crate::scalar::{Real, re};

/// Solve `a x = b` in place (`a` is `n × n`, row-major; `b` has `n` entries and receives `x`).
/// Returns `None` when a pivot is zero or smaller than `1e-14` times the largest entry of
/// `a` in absolute value (numerically singular).
pub fn solve_in_place<T: Real>(a: &mut [T], b: &mut [T], n: usize) -> Option<()> {
    debug_assert_eq!(a.len(), n * n);
    debug_assert_eq!(b.len(), n);
    let scale = a.iter().map(|x| re(*x).abs()).fold(0.0, f64::max);
    if !scale.is_finite() || scale == 0.0 {
        return None;
    }
    for col in 0..n {
        let (pivot_row, pivot) = (col..n)
            .map(|r| (r, re(a[r * n + col]).abs()))
            .fold((col, -1.0), |best, x| if x.1 > best.1 { x } else { best });
        if pivot.is_nan() || pivot <= 1e-14 * scale {
            return None;
        }
        if pivot_row != col {
            for j in 0..n {
                a.swap(col * n + j, pivot_row * n + j);
            }
            b.swap(col, pivot_row);
        }
        let inv = a[col * n + col].recip();
        for r in col + 1..n {
            let f = a[r * n + col] * inv;
            for j in col + 1..n {
                let v = a[col * n + j];
                a[r * n + j] -= f * v;
            }
            let v = b[col];
            b[r] -= f * v;
        }
    }
    for col in (0..n).rev() {
        let mut s = b[col];
        for j in col + 1..n {
            s -= a[col * n + j] * b[j];
        }
        b[col] = s / a[col * n + col];
    }
    Some(())
}

/// Solve a 3×3 system `a x = b` (row-major) by Cramer's rule, for small well-conditioned
/// systems such as a reduced mass matrix. `None` when `|det|` is below `1e-14` times the
/// product of the row norms.
#[inline(always)]
pub fn solve3<T: Real>(a: &[T; 9], b: &[T; 3]) -> Option<[T; 3]> {
    let c00 = a[4] * a[8] - a[5] * a[7];
    let c01 = a[5] * a[6] - a[3] * a[8];
    let c02 = a[3] * a[7] - a[4] * a[6];
    let det = a[0] * c00 + a[1] * c01 + a[2] * c02;
    let row = |i: usize| {
        (re(a[3 * i]).powi(2) + re(a[3 * i + 1]).powi(2) + re(a[3 * i + 2]).powi(2)).sqrt()
    };
    let scale = row(0) * row(1) * row(2);
    if re(det).is_nan() || re(det).abs() <= 1e-14 * scale {
        return None;
    }
    let inv = det.recip();
    let x0 = (b[0] * c00 + b[1] * (a[2] * a[7] - a[1] * a[8]) + b[2] * (a[1] * a[5] - a[2] * a[4]))
        * inv;
    let x1 = (b[0] * c01 + b[1] * (a[0] * a[8] - a[2] * a[6]) + b[2] * (a[2] * a[3] - a[0] * a[5]))
        * inv;
    let x2 = (b[0] * c02 + b[1] * (a[1] * a[6] - a[0] * a[7]) + b[2] * (a[0] * a[4] - a[1] * a[3]))
        * inv;
    Some([x0, x1, x2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    #[test]
    fn solves_and_differentiates() {
        let mut a: Vec<f64> = vec![0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let mut b: Vec<f64> = vec![5.0, 3.0, 6.0];
        solve_in_place(&mut a, &mut b, 3).unwrap();
        // x = (1.4, 1.6, 1.8) solves [[0,2,1],[1,1,0],[3,0,1]] x = (5, 3, 6)
        let x = [1.4, 1.6, 1.8];
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14);
        }
        // d/dt of the solution of (A + t I) x = b at t = 0 is -A^{-1} x.
        let t = Dual64::from(0.0).derivative();
        let a0 = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let mut a: Vec<Dual64> = a0.iter().map(|&v| Dual64::from(v)).collect();
        for i in 0..3 {
            a[i * 3 + i] += t;
        }
        let mut b: Vec<Dual64> = [5.0, 3.0, 6.0].iter().map(|&v| Dual64::from(v)).collect();
        solve_in_place(&mut a, &mut b, 3).unwrap();
        let mut a2 = a0.to_vec();
        let mut dx = x.to_vec();
        solve_in_place(&mut a2, &mut dx, 3).unwrap();
        for i in 0..3 {
            assert!(
                (b[i].eps + dx[i]).abs() < 1e-13,
                "{} {} {}",
                b[i].re,
                b[i].eps,
                dx[i]
            );
        }
    }

    #[test]
    fn cramer_matches_elimination() {
        let a: [f64; 9] = [4.0, 1.0, -2.0, 1.0, 3.0, 0.5, -2.0, 0.5, 5.0];
        let b = [1.0, -2.0, 3.0];
        let x = solve3(&a, &b).unwrap();
        let mut m = a.to_vec();
        let mut y = b.to_vec();
        solve_in_place(&mut m, &mut y, 3).unwrap();
        for i in 0..3 {
            assert!((x[i] - y[i]).abs() < 1e-15);
        }
        assert!(solve3(&[1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 1.0], &b).is_none());
    }

    #[test]
    fn rejects_singular() {
        let mut a = vec![1.0, 2.0, 2.0, 4.0];
        let mut b = vec![1.0, 1.0];
        assert!(solve_in_place(&mut a, &mut b, 2).is_none());
    }
}
