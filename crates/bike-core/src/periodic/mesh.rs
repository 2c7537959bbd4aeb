//! The mesh of the collocation and its tables: mesh points in `τ ∈ [0, 1]`, the nodes of
//! each interval, the Gauss–Legendre points and weights, the Lagrange basis and its
//! derivative at the Gauss points, and a solution carried from one mesh onto another.

use nalgebra::{DMatrix, DVector};

/// `n` equal intervals of `[0, 1]`: their `n + 1` points.
pub(super) fn uniform_mesh(n: usize) -> Vec<f64> {
    (0..=n).map(|j| j as f64 / n as f64).collect()
}

/// `τ` of node `g` of a mesh with polynomials of degree `m` (node `i` of interval `j` is
/// `g = j m + i`, at `i/m` of the interval).
pub(super) fn node_tau(mesh: &[f64], m: usize, g: usize) -> f64 {
    let (j, i) = (g / m, g % m);
    mesh[j] + (mesh[j + 1] - mesh[j]) * i as f64 / m as f64
}

/// A collocation vector `z` (the nodes' states, then the other unknowns) on the mesh `from`
/// carried onto the mesh `to`: the piecewise polynomials of degree `m` evaluated at the new
/// nodes (periodically); the unknowns after the nodes are copied. Linear in `z`, so it
/// carries tangents too.
pub(super) fn remesh(from: &[f64], to: &[f64], m: usize, z: &DVector<f64>) -> DVector<f64> {
    let n = from.len() - 1;
    let nodes = n * m;
    let mut out = z.clone();
    for g in 0..nodes {
        let tau = node_tau(to, m, g);
        let j = from[1..].partition_point(|&x| x <= tau).min(n - 1);
        let h = from[j + 1] - from[j];
        let s = (tau - from[j]) / h;
        for c in 0..5 {
            out[5 * g + c] = (0..=m)
                .map(|i| {
                    let ell: f64 = (0..=m)
                        .filter(|&l| l != i)
                        .map(|l| (s - l as f64 / m as f64) / ((i as f64 - l as f64) / m as f64))
                        .product();
                    ell * z[5 * ((j * m + i) % nodes) + c]
                })
                .sum();
        }
    }
    out
}

/// Gauss–Legendre points of degree `m` on `[0, 1]`, by Newton's method on `P_m`.
pub(super) fn gauss_points(m: usize) -> Vec<f64> {
    (0..m)
        .map(|k| {
            let mut x = -(std::f64::consts::PI * (k as f64 + 0.75) / (m as f64 + 0.5)).cos();
            for _ in 0..100 {
                // P_m and its derivative by the recurrence.
                let (mut p0, mut p1) = (1.0, x);
                for n in 2..=m {
                    let p2 = ((2 * n - 1) as f64 * x * p1 - (n - 1) as f64 * p0) / n as f64;
                    p0 = p1;
                    p1 = p2;
                }
                let (p, dp) = if m == 1 {
                    (x, 1.0)
                } else {
                    (p1, m as f64 * (x * p1 - p0) / (x * x - 1.0))
                };
                let step = p / dp;
                x -= step;
                if step.abs() < 1e-16 {
                    break;
                }
            }
            0.5 * (x + 1.0)
        })
        .collect()
}

/// The Gauss weights on `[0, 1]` of the points `c`: the solution of `Σ_k w_k c_k^p =
/// 1/(p+1)` for `p < len(c)`.
pub(super) fn gauss_weights(c: &[f64]) -> Vec<f64> {
    let m = c.len();
    let a = DMatrix::from_fn(m, m, |p, k| c[k].powi(p as i32));
    let b = DVector::from_fn(m, |p, _| 1.0 / (p + 1) as f64);
    a.lu()
        .solve(&b)
        .map(|w| w.iter().copied().collect())
        .unwrap_or_else(|| vec![1.0 / m as f64; m])
}

/// The collocation matrices: `L[k][i] = ℓ_i(c_k)` and `D[k][i] = ℓ_i'(c_k)` for the Lagrange
/// basis on the nodes `i/m` and the Gauss points `c_k`.
pub(super) fn collocation_matrices(m: usize) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let nodes: Vec<f64> = (0..=m).map(|i| i as f64 / m as f64).collect();
    let c = gauss_points(m);
    let ell = |i: usize, s: f64| -> f64 {
        (0..=m)
            .filter(|&j| j != i)
            .map(|j| (s - nodes[j]) / (nodes[i] - nodes[j]))
            .product()
    };
    let l: Vec<Vec<f64>> = c
        .iter()
        .map(|&s| (0..=m).map(|i| ell(i, s)).collect())
        .collect();
    let d: Vec<Vec<f64>> = c
        .iter()
        .map(|&s| {
            (0..=m)
                .map(|i| {
                    ell(i, s)
                        * (0..=m)
                            .filter(|&j| j != i)
                            .map(|j| 1.0 / (s - nodes[j]))
                            .sum::<f64>()
                })
                .collect()
        })
        .collect();
    (l, d)
}
