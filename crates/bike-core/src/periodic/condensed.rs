//! The Newton systems of collocation, solved by condensation, interval by interval.
//!
//! The unknowns are the nodes `X_0, …, X_{Nm−1}` (5 each; node `i` of mesh interval `j` is
//! `X_{jm+i}`, the last interval's end node is `X_0`) and a few border unknowns (the period,
//! the unfolding parameter, the energy). Each interval's `5m` collocation equations involve
//! only its `m + 1` nodes and the border; a few more rows (phase, level, arclength) may
//! involve anything. This is the structure AUTO-07p exploits (Doedel's condensation of
//! parameters and its nested elimination), in two stages, each Gaussian elimination with
//! partial pivoting among the collocation rows:
//!
//! 1. on each interval, the `5(m−1)` unknowns inside it are eliminated, leaving 5 equations
//!    in the mesh nodes at its ends and the border;
//! 2. the mesh nodes `X_m, X_{2m}, …` are eliminated in turn from the chain of those
//!    equations (the 5 kept so far stacked on the next interval's 5), leaving 5 equations in
//!    `X_0` and the border;
//!
//! the extra rows follow every elimination without serving as pivots, and the last small
//! system (`X_0` and the border) is solved densely with pivoting; it holds whatever near
//! singularity the whole has (at a fold, the arclength row keeps it regular). The work grows
//! like the number of intervals, about 0.4 Mflop for 40 intervals of degree 4.

use crate::numerics::linalg::solve_in_place;

/// A collocation Newton system `J d = r` (the residual `r`; `d` is the Newton correction,
/// subtracted from the unknowns).
#[derive(Debug, Clone)]
pub(super) struct Blocks {
    /// Mesh intervals `N`.
    pub intervals: usize,
    /// Polynomial degree `m` (collocation points per interval).
    pub degree: usize,
    /// Border unknowns, after the nodes.
    pub border: usize,
    /// Per interval, its `5m` rows over the `5(m+1)` unknowns of its nodes, then the border:
    /// row-major, `5m × width`.
    pub rows: Vec<f64>,
    /// Per interval, the residuals of its rows.
    pub residuals: Vec<f64>,
    /// Rows over every unknown (`5Nm + border` entries), with their residuals.
    pub extra: Vec<(Vec<f64>, f64)>,
}

impl Blocks {
    /// Zero rows and residuals for `intervals` intervals of degree `degree` and `border`
    /// border unknowns.
    pub fn new(intervals: usize, degree: usize, border: usize) -> Self {
        let width = 5 * (degree + 1) + border;
        Blocks {
            intervals,
            degree,
            border,
            rows: vec![0.0; intervals * 5 * degree * width],
            residuals: vec![0.0; intervals * 5 * degree],
            extra: Vec::new(),
        }
    }

    /// Entries per interval row.
    pub fn width(&self) -> usize {
        5 * (self.degree + 1) + self.border
    }

    /// Every unknown.
    pub fn unknowns(&self) -> usize {
        5 * self.intervals * self.degree + self.border
    }

    /// Row `row` (0..5m) of interval `j`.
    pub fn row_mut(&mut self, j: usize, row: usize) -> &mut [f64] {
        let width = self.width();
        let start = (j * 5 * self.degree + row) * width;
        &mut self.rows[start..start + width]
    }

    /// An extra row of zeros over every unknown.
    pub fn zero_row(&self) -> Vec<f64> {
        vec![0.0; self.unknowns()]
    }
}

/// Eliminate the columns `pivots` of the row-major matrix `a` (`width` entries per row) by
/// Gaussian elimination with partial pivoting among the rows `0..candidates`, the others
/// eliminated too; the chosen rows are swapped into the first places, in pivot order.
/// `None` where a pivot column has no non-zero candidate.
fn eliminate(
    a: &mut [f64],
    width: usize,
    candidates: usize,
    pivots: std::ops::Range<usize>,
) -> Option<()> {
    let rows = a.len() / width;
    let pivots_start = pivots.start;
    for (p, col) in pivots.enumerate() {
        let (best, value) = (p..candidates)
            .map(|r| (r, a[r * width + col].abs()))
            .fold((p, -1.0), |b, x| if x.1 > b.1 { x } else { b });
        if !(value.is_finite() && value > 0.0) {
            return None;
        }
        if best != p {
            for c in 0..width {
                a.swap(p * width + c, best * width + c);
            }
        }
        let (top, below) = a.split_at_mut((p + 1) * width);
        let pivot_row = &top[p * width..];
        let pivot = pivot_row[col];
        for row in below.chunks_exact_mut(width).take(rows - p - 1) {
            let factor = row[col] / pivot;
            if factor != 0.0 {
                // The earlier pivot columns are zero in the pivot row.
                for (x, y) in row[..pivots_start]
                    .iter_mut()
                    .zip(&pivot_row[..pivots_start])
                {
                    *x -= factor * y;
                }
                for (x, y) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                    *x -= factor * y;
                }
            }
        }
    }
    Some(())
}

/// Back substitution: the unknowns of the columns `pivots` from the first `pivots.len()`
/// rows of `a` (upper triangular there after [`eliminate`]), every other column's value
/// given in `known` (`width − 1` entries, those of the pivot columns ignored; the last
/// column of `a` is the right-hand side).
fn substitute(a: &[f64], width: usize, pivots: std::ops::Range<usize>, known: &mut [f64]) {
    let count = pivots.len();
    for p in (0..count).rev() {
        let col = pivots.start + p;
        let row = &a[p * width..(p + 1) * width];
        let mut sum = row[width - 1];
        for c in 0..width - 1 {
            if c != col && !(pivots.start..col + 1).contains(&c) {
                sum -= row[c] * known[c];
            }
        }
        // Columns of later pivots hold their values already.
        known[col] = sum / row[col];
    }
}

/// The sizes of a condensed solve: `n` intervals of degree `m`, `nb` border unknowns and as
/// many extra rows, the nodes, the `5(m − 1)` unknowns inside an interval, and the widths of
/// the stage-1, condensed and stage-2 rows (each with its residual last).
struct Shape {
    n: usize,
    m: usize,
    nb: usize,
    nodes: usize,
    extra: usize,
    inner: usize,
    w1: usize,
    w2: usize,
    w3: usize,
}

/// The solution `d` of `J d = r`, or `None` where the system is singular: stage 1 condenses
/// each interval onto its end nodes, stage 2 eliminates the mesh nodes along the chain, the
/// last system gives `X_0` and the border, and back substitution the rest.
pub(super) fn solve(b: &Blocks) -> Option<Vec<f64>> {
    let (n, m, nb) = (b.intervals, b.degree, b.border);
    let extra = b.extra.len();
    if extra != nb || n == 0 || m == 0 {
        return None;
    }
    let inner = 5 * (m - 1);
    let shape = Shape {
        n,
        m,
        nb,
        nodes: n * m,
        extra,
        inner,
        // Stage 1. Local columns: inside (5(m−1)), start node, end node, border, residual.
        w1: inner + 10 + nb + 1,
        // The condensed equations of each interval: 5 rows over start, end, border, residual.
        w2: 10 + nb + 1,
        // Stage 2. Columns: X_0, X_k, X_{k+1}, border, residual.
        w3: 15 + nb + 1,
    };
    // The extra rows over every unknown, changed as the elimination goes.
    let mut global: Vec<(Vec<f64>, f64)> = b.extra.clone();
    let (stage1, condensed) = condense_intervals(b, &shape, &mut global)?;
    let (stage2, kept) = eliminate_chain(&condensed, &shape, &mut global)?;
    let mut d = solve_last(&kept, &global, &shape, b.unknowns())?;
    substitute_back(&stage1, &stage2, &shape, &mut d);
    Some(d)
}

/// Stage 1: each interval's inside nodes eliminated, interval by interval; its pivot rows
/// (for the back substitution) and its 5 condensed rows over the end nodes and the border.
fn condense_intervals(
    b: &Blocks,
    shape: &Shape,
    global: &mut [(Vec<f64>, f64)],
) -> Option<(Vec<Vec<f64>>, Vec<f64>)> {
    let Shape {
        n,
        m,
        nb,
        nodes,
        extra,
        inner,
        w1,
        w2,
        ..
    } = *shape;
    let width = b.width();
    let rows1 = 5 * m + extra;
    let mut stage1: Vec<Vec<f64>> = Vec::with_capacity(n);
    let mut condensed = vec![0.0; n * 5 * w2];
    let node_column = |i: usize| -> usize {
        if i == 0 {
            inner
        } else if i == m {
            inner + 5
        } else {
            5 * (i - 1)
        }
    };
    for j in 0..n {
        let mut a = vec![0.0; rows1 * w1];
        for r in 0..5 * m {
            let src = &b.rows[(j * 5 * m + r) * width..(j * 5 * m + r + 1) * width];
            let dst = &mut a[r * w1..(r + 1) * w1];
            for i in 0..=m {
                let col = node_column(i);
                dst[col..col + 5].copy_from_slice(&src[5 * i..5 * i + 5]);
            }
            dst[inner + 10..inner + 10 + nb].copy_from_slice(&src[5 * (m + 1)..]);
            dst[w1 - 1] = b.residuals[j * 5 * m + r];
        }
        // The extra rows' entries inside this interval, taken out of them.
        for (e, (row, _)) in global.iter_mut().enumerate() {
            let dst = &mut a[(5 * m + e) * w1..(5 * m + e + 1) * w1];
            for i in 1..m {
                let g = 5 * (j * m + i);
                dst[5 * (i - 1)..5 * i].copy_from_slice(&row[g..g + 5]);
                row[g..g + 5].fill(0.0);
            }
        }
        eliminate(&mut a, w1, 5 * m, 0..inner)?;
        for r in 0..5 {
            let src = &a[(inner + r) * w1 + inner..(inner + r + 1) * w1];
            condensed[(j * 5 + r) * w2..(j * 5 + r + 1) * w2].copy_from_slice(src);
        }
        // What the eliminations left in the extra rows, on the mesh nodes and the border.
        let (start, end) = (5 * j * m, 5 * (((j + 1) * m) % nodes));
        for (e, (row, residual)) in global.iter_mut().enumerate() {
            let src = &a[(5 * m + e) * w1..(5 * m + e + 1) * w1];
            for c in 0..5 {
                row[start + c] += src[inner + c];
                row[end + c] += src[inner + 5 + c];
            }
            for c in 0..nb {
                row[5 * nodes + c] += src[inner + 10 + c];
            }
            *residual += src[w1 - 1];
        }
        a.truncate(inner * w1);
        stage1.push(a);
    }
    Some((stage1, condensed))
}

/// Stage 2: the mesh nodes `X_1, …, X_{N−1}` eliminated along the chain (the 5 rows kept so
/// far on top of interval k's 5, then the extra rows); the pivot rows and the kept rows,
/// over `X_0` and the border.
fn eliminate_chain(
    condensed: &[f64],
    shape: &Shape,
    global: &mut [(Vec<f64>, f64)],
) -> Option<(Vec<Vec<f64>>, Vec<f64>)> {
    let Shape {
        n,
        m,
        nb,
        nodes,
        extra,
        w2,
        w3,
        ..
    } = *shape;
    let mut kept = vec![0.0; 5 * w3];
    for r in 0..5 {
        let src = &condensed[r * w2..(r + 1) * w2];
        let dst = &mut kept[r * w3..(r + 1) * w3];
        dst[0..5].copy_from_slice(&src[0..5]);
        dst[5..10].copy_from_slice(&src[5..10]);
        dst[15..].copy_from_slice(&src[10..]);
    }
    let mut stage2: Vec<Vec<f64>> = Vec::with_capacity(n);
    for k in 1..n {
        let mut a = vec![0.0; (10 + extra) * w3];
        a[..5 * w3].copy_from_slice(&kept);
        for r in 0..5 {
            let src = &condensed[(k * 5 + r) * w2..(k * 5 + r + 1) * w2];
            let dst = &mut a[(5 + r) * w3..(6 + r) * w3];
            dst[5..15].copy_from_slice(&src[0..10]);
            dst[15..].copy_from_slice(&src[10..]);
        }
        let (mk, next) = (5 * k * m, 5 * (((k + 1) * m) % nodes));
        for (e, (row, residual)) in global.iter_mut().enumerate() {
            let dst = &mut a[(10 + e) * w3..(11 + e) * w3];
            dst[5..10].copy_from_slice(&row[mk..mk + 5]);
            row[mk..mk + 5].fill(0.0);
            dst[w3 - 1] = *residual;
        }
        eliminate(&mut a, w3, 10, 5..10)?;
        // The kept rows: rows 5..10 with X_k eliminated, X_{k+1} in the place of X_k.
        for r in 0..5 {
            let src = &a[(5 + r) * w3..(6 + r) * w3];
            let dst = &mut kept[r * w3..(r + 1) * w3];
            dst[0..5].copy_from_slice(&src[0..5]);
            dst[5..10].copy_from_slice(&src[10..15]);
            dst[10..15].fill(0.0);
            dst[15..].copy_from_slice(&src[15..]);
        }
        for (e, (row, residual)) in global.iter_mut().enumerate() {
            let src = &a[(10 + e) * w3..(11 + e) * w3];
            for c in 0..5 {
                row[c] += src[c];
                row[next + c] += src[10 + c];
            }
            for c in 0..nb {
                row[5 * nodes + c] += src[15 + c];
            }
            *residual = src[w3 - 1];
        }
        a.truncate(5 * w3);
        stage2.push(a);
    }
    Some((stage2, kept))
}

/// The last system: `X_0` (the chain's end is `X_0` again) and the border; the solution
/// with those filled in.
fn solve_last(
    kept: &[f64],
    global: &[(Vec<f64>, f64)],
    shape: &Shape,
    unknowns: usize,
) -> Option<Vec<f64>> {
    let Shape { nb, nodes, w3, .. } = *shape;
    let size = 5 + nb;
    let mut last = vec![0.0; size * size];
    let mut rhs = vec![0.0; size];
    for r in 0..5 {
        let src = &kept[r * w3..(r + 1) * w3];
        for c in 0..5 {
            last[r * size + c] = src[c] + src[5 + c];
        }
        last[r * size + 5..(r + 1) * size].copy_from_slice(&src[15..15 + nb]);
        rhs[r] = src[w3 - 1];
    }
    for (e, (row, residual)) in global.iter().enumerate() {
        let r = 5 + e;
        last[r * size..r * size + 5].copy_from_slice(&row[0..5]);
        last[r * size + 5..(r + 1) * size].copy_from_slice(&row[5 * nodes..]);
        rhs[r] = *residual;
    }
    solve_in_place(&mut last, &mut rhs, size)?;
    let mut d = vec![0.0; unknowns];
    d[0..5].copy_from_slice(&rhs[0..5]);
    d[5 * nodes..].copy_from_slice(&rhs[5..]);
    Some(d)
}

/// Back through stage 2 (`X_k` from its pivot rows, `X_{k+1}` known), then stage 1 (the
/// nodes inside each interval).
fn substitute_back(stage1: &[Vec<f64>], stage2: &[Vec<f64>], shape: &Shape, d: &mut [f64]) {
    let Shape {
        n,
        m,
        nodes,
        inner,
        w1,
        w3,
        ..
    } = *shape;
    let mut known = vec![0.0; w3 - 1];
    for k in (1..n).rev() {
        let next = 5 * (((k + 1) * m) % nodes);
        known[0..5].copy_from_slice(&d[0..5]);
        known[10..15].copy_from_slice(&d[next..next + 5]);
        known[15..].copy_from_slice(&d[5 * nodes..]);
        substitute(&stage2[k - 1], w3, 5..10, &mut known);
        d[5 * k * m..5 * k * m + 5].copy_from_slice(&known[5..10]);
    }
    // Back through stage 1: the nodes inside each interval.
    let mut known = vec![0.0; w1 - 1];
    for (j, a) in stage1.iter().enumerate() {
        let (start, end) = (5 * j * m, 5 * (((j + 1) * m) % nodes));
        known[inner..inner + 5].copy_from_slice(&d[start..start + 5]);
        known[inner + 5..inner + 10].copy_from_slice(&d[end..end + 5]);
        known[inner + 10..].copy_from_slice(&d[5 * nodes..]);
        substitute(a, w1, 0..inner, &mut known);
        d[start + 5..start + 5 + inner].copy_from_slice(&known[..inner]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The condensed solve equals a dense LU solve of the same system, for systems of the
    /// collocation's shape with random entries (well conditioned: each interval's own
    /// equations dominate), with two and three border unknowns, one and several intervals,
    /// degrees 1 to 4: to 1e-10 relative (round-off of two pivoted eliminations).
    #[test]
    fn the_condensed_solve_equals_a_dense_one() {
        let mut seed = 12345u64;
        let mut random = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for (n, m, nb) in [(1, 4, 2), (3, 1, 2), (5, 2, 3), (7, 4, 3), (4, 3, 2)] {
            let mut b = Blocks::new(n, m, nb);
            let width = b.width();
            let size = b.unknowns();
            let nodes = n * m;
            let mut dense = nalgebra::DMatrix::<f64>::zeros(size, size);
            let mut rhs = nalgebra::DVector::<f64>::zeros(size);
            for j in 0..n {
                for r in 0..5 * m {
                    let row = b.row_mut(j, r);
                    for (c, v) in row.iter_mut().enumerate() {
                        *v = random();
                        // A derivative-like diagonal on the node of the row's own point.
                        if c == 5 * (r / 5 + 1).min(m) + r % 5 {
                            *v += 8.0;
                        }
                    }
                    let global_row = 5 * (j * m) + r;
                    for (c, v) in row.iter().enumerate().take(width) {
                        let col = if c < 5 * (m + 1) {
                            5 * ((j * m + c / 5) % nodes) + c % 5
                        } else {
                            5 * nodes + c - 5 * (m + 1)
                        };
                        dense[(global_row, col)] += v;
                    }
                    let value = random();
                    b.residuals[j * 5 * m + r] = value;
                    rhs[global_row] = value;
                }
            }
            for e in 0..nb {
                let row: Vec<f64> = (0..size).map(|_| random()).collect();
                let value = random();
                for (c, v) in row.iter().enumerate() {
                    dense[(5 * nodes + e, c)] = *v;
                }
                rhs[5 * nodes + e] = value;
                b.extra.push((row, value));
            }
            let expected = dense.clone().lu().solve(&rhs).expect("regular");
            let d = solve(&b).expect("regular");
            let scale = expected.amax();
            for (a, e) in d.iter().zip(expected.iter()) {
                assert!((a - e).abs() < 1e-10 * scale, "n {n} m {m}: {a} vs {e}");
            }
        }
    }
}
