//! A primal-dual interior-point method for nonlinear programs with a bordered block-diagonal
//! Hessian: `min J(z)` subject to `c(z) = 0` and `l ≤ z ≤ u`, where the Hessian of the
//! Lagrangian is a sequence of dense diagonal blocks plus, optionally, one dense last unknown
//! (the shape of a direct-collocation problem: one block per node, a free duration last).
//!
//! Bounds are kept by the barrier `-μ Σ ln(z - l) - μ Σ ln(u - z)` with the bound
//! multipliers as unknowns, the fraction-to-the-boundary rule and a monotonically falling
//! `μ` (Nocedal & Wright 2006, ch. 19; Wächter & Biegler 2006). Each Newton step of the
//! Karush–Kuhn–Tucker conditions solves the sparse saddle-point system
//! `[H + Σ + δI, Aᵀ; A, 0]` (`Σ` from the bounds, `δ` a regularization raised until the
//! step passes the curvature test of Chiang & Zavala 2016), factored by faer's sparse LU with
//! the symbolic factorization made once; the dense last unknown is eliminated by a bordered
//! solve. A backtracking line search on the ℓ1 merit function, with one second-order
//! correction, accepts the step. Without bounds this is sequential quadratic programming
//! with the exact Hessian.

use crate::error::{BikeError, NumericalError};
use faer::Mat;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::lu::{LuSymbolicParams, NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::{Argsort, Pair, SparseColMat, SymbolicSparseColMat, Triplet};
use faer::{Conj, Par};

/// The Hessian of the Lagrangian `σ J + λᵀ c` (`σ = 1`) at an iterate: dense diagonal blocks
/// of `block` unknowns each (block `k` covers unknowns `k block ..`, row-major), and with
/// [`border`](Self::border) the row of a dense last unknown against all the others (its own
/// diagonal entry is zero).
pub(crate) struct LagrangianHessian {
    /// Unknowns per diagonal block.
    pub block: usize,
    /// The blocks, row-major.
    pub blocks: Vec<Vec<f64>>,
    /// The last unknown's row (all unknowns but itself), where it is dense.
    pub border: Option<Vec<f64>>,
}

/// A nonlinear program for [`solve`]; `Point` is what one evaluation at `z` keeps (function
/// values and, when asked, derivatives) for the other methods at the same `z`.
pub(crate) trait Program {
    /// What an evaluation keeps.
    type Point;
    /// Numbers of unknowns and of equality constraints.
    fn sizes(&self) -> (usize, usize);
    /// Lower bounds of the unknowns (`-∞` where none).
    fn lower(&self) -> &[f64];
    /// Upper bounds of the unknowns (`+∞` where none).
    fn upper(&self) -> &[f64];
    /// The starting point, strictly inside the bounds.
    fn start(&self) -> Vec<f64>;
    /// Evaluate at `z`, with the derivatives or without (for a line search).
    fn evaluate(&self, z: &[f64], derivatives: bool) -> Result<Self::Point, BikeError>;
    /// The objective `J(z)`.
    fn objective(&self, z: &[f64], point: &Self::Point) -> f64;
    /// The gradient `∇J(z)` (needs the derivatives).
    fn gradient(&self, z: &[f64], point: &Self::Point) -> Vec<f64>;
    /// The constraints `c(z)`.
    fn constraints(&self, z: &[f64], point: &Self::Point) -> Vec<f64>;
    /// The constraints' Jacobian as (row, column, value), every structural entry written in
    /// the same order at every `z` (needs the derivatives).
    fn jacobian(&self, z: &[f64], point: &Self::Point) -> Vec<(usize, usize, f64)>;
    /// The Hessian of the Lagrangian `J + λᵀ c` (needs the derivatives).
    fn hessian(
        &self,
        z: &[f64],
        point: &Self::Point,
        lambda: &[f64],
    ) -> Result<LagrangianHessian, BikeError>;
}

/// When to stop, and what a singular system is called in errors.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Settings {
    /// Most Newton iterations.
    pub max_iterations: usize,
    /// Converged when the stationarity residual, the constraint violation and the
    /// complementarity are all below this.
    pub tolerance: f64,
    /// The name of the KKT system in the error where it is singular.
    pub system: &'static str,
}

/// How an interior-point solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolverEnd {
    /// Every residual fell below the tolerance.
    Converged,
    /// The most iterations were made first.
    IterationLimit,
    /// No step was accepted: the line search failed at every regularization tried.
    NoAcceptableStep,
}

/// The last iterate and its residuals.
pub(crate) struct Outcome {
    /// How the solve ended.
    pub end: SolverEnd,
    /// Newton iterations made.
    pub iterations: usize,
    /// The unknowns.
    pub z: Vec<f64>,
    /// The constraints' multipliers.
    pub lambda: Vec<f64>,
    /// The objective.
    pub objective: f64,
    /// Largest |c|.
    pub max_constraint_violation: f64,
    /// Largest |∇J + Aᵀλ - z_L + z_U|.
    pub stationarity: f64,
    /// Largest complementarity product of a bound and its multiplier.
    pub complementarity: f64,
}

fn inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

fn l1(c: &[f64]) -> f64 {
    c.iter().map(|x| x.abs()).sum::<f64>()
}

/// The bounds, the unknowns that have one, and the barrier terms and steps they give.
struct Bounds<'a> {
    lo: &'a [f64],
    hi: &'a [f64],
    bounded: Vec<usize>,
}

/// Steps of the bound multipliers for a step `dz`, and the largest steps that keep 1 - τ of
/// the distance to the bounds and of the multipliers (fraction to the boundary).
struct BoundSteps {
    primal: f64,
    dual: f64,
    dzl: Vec<f64>,
    dzu: Vec<f64>,
}

impl Bounds<'_> {
    fn gap_lo(&self, z: &[f64], j: usize) -> f64 {
        z[j] - self.lo[j]
    }

    fn gap_hi(&self, z: &[f64], j: usize) -> f64 {
        self.hi[j] - z[j]
    }

    /// The barrier `-μ Σ ln(z - l) - μ Σ ln(u - z)`.
    fn barrier(&self, z: &[f64], mu: f64) -> f64 {
        self.bounded
            .iter()
            .map(|&j| {
                let mut b = 0.0;
                if self.lo[j].is_finite() {
                    b -= mu * self.gap_lo(z, j).ln();
                }
                if self.hi[j].is_finite() {
                    b -= mu * self.gap_hi(z, j).ln();
                }
                b
            })
            .sum()
    }

    /// The largest complementarity residual `(z - l) z_L - μ`, `(u - z) z_U - μ`.
    fn complementarity(&self, z: &[f64], zl: &[f64], zu: &[f64], mu: f64) -> f64 {
        self.bounded.iter().fold(0.0f64, |acc, &j| {
            let mut a = acc;
            if self.lo[j].is_finite() {
                a = a.max((self.gap_lo(z, j) * zl[j] - mu).abs());
            }
            if self.hi[j].is_finite() {
                a = a.max((self.gap_hi(z, j) * zu[j] - mu).abs());
            }
            a
        })
    }

    fn steps(&self, z: &[f64], zl: &[f64], zu: &[f64], dz: &[f64], mu: f64) -> BoundSteps {
        let nz = z.len();
        let tau = (1.0 - mu).max(0.99);
        let mut alpha_max = 1.0f64;
        let mut alpha_dual = 1.0f64;
        let mut dzl = vec![0.0; nz];
        let mut dzu = vec![0.0; nz];
        for &j in &self.bounded {
            if self.lo[j].is_finite() {
                let g = self.gap_lo(z, j);
                dzl[j] = mu / g - zl[j] - zl[j] / g * dz[j];
                if dz[j] < 0.0 {
                    alpha_max = alpha_max.min(-tau * g / dz[j]);
                }
                if dzl[j] < 0.0 {
                    alpha_dual = alpha_dual.min(-tau * zl[j] / dzl[j]);
                }
            }
            if self.hi[j].is_finite() {
                let g = self.gap_hi(z, j);
                dzu[j] = mu / g - zu[j] + zu[j] / g * dz[j];
                if dz[j] > 0.0 {
                    alpha_max = alpha_max.min(tau * g / dz[j]);
                }
                if dzu[j] < 0.0 {
                    alpha_dual = alpha_dual.min(-tau * zu[j] / dzu[j]);
                }
            }
        }
        BoundSteps {
            primal: alpha_max,
            dual: alpha_dual,
            dzl,
            dzu,
        }
    }
}

/// Constraints, gradient, Jacobian, the dual residual `|∇J + Aᵀλ - z_L + z_U|∞` and the
/// largest complementarity at an iterate.
struct Residuals {
    c: Vec<f64>,
    grad: Vec<f64>,
    jac: Vec<(usize, usize, f64)>,
    stationarity: f64,
    complementarity: f64,
}

/// The iterate: unknowns, multipliers, the barrier parameter and the step's state.
struct Iterate {
    z: Vec<f64>,
    lambda: Vec<f64>,
    zl: Vec<f64>,
    zu: Vec<f64>,
    mu: f64,
    regularization: f64,
    rho: f64,
}

/// The KKT factorization's pattern and symbolic part, made at the first iteration and
/// reused (the pattern is the same at every iterate).
struct Factorization {
    symbolic: Option<SymbolicLu<usize>>,
    numeric: NumericLu<usize, f64>,
    pattern: Option<(SymbolicSparseColMat<usize>, Argsort<usize>)>,
}

struct Solver<'a, P: Program> {
    program: &'a P,
    settings: &'a Settings,
    bounds: Bounds<'a>,
    nz: usize,
    m: usize,
}

/// Solve `program` from its starting point.
pub(crate) fn solve<P: Program>(program: &P, settings: &Settings) -> Result<Outcome, BikeError> {
    let (nz, m) = program.sizes();
    let (lo, hi) = (program.lower(), program.upper());
    let bounds = Bounds {
        lo,
        hi,
        bounded: (0..nz)
            .filter(|&j| lo[j].is_finite() || hi[j].is_finite())
            .collect(),
    };
    let solver = Solver {
        program,
        settings,
        bounds,
        nz,
        m,
    };
    solver.run()
}

impl<P: Program> Solver<'_, P> {
    fn singular(&self) -> NumericalError {
        NumericalError::Singular {
            system: self.settings.system,
        }
    }

    fn residuals(&self, it: &Iterate, e: &P::Point, mu: f64) -> Residuals {
        let (z, lambda) = (&it.z, &it.lambda);
        let c = self.program.constraints(z, e);
        let grad = self.program.gradient(z, e);
        let jac = self.program.jacobian(z, e);
        // Aᵀ λ.
        let mut at_l = vec![0.0; self.nz];
        for &(r, col, v) in &jac {
            at_l[col] += v * lambda[r];
        }
        let dual: Vec<f64> = (0..self.nz)
            .map(|j| grad[j] + at_l[j] - it.zl[j] + it.zu[j])
            .collect();
        let complementarity = self.bounds.complementarity(z, &it.zl, &it.zu, mu);
        Residuals {
            c,
            grad,
            jac,
            stationarity: inf(&dual),
            complementarity,
        }
    }

    fn run(&self) -> Result<Outcome, BikeError> {
        let (nz, m) = (self.nz, self.m);
        let b = &self.bounds;
        let z = self.program.start();
        // The barrier parameter and the bound multipliers.
        let mu = if b.bounded.is_empty() { 0.0 } else { 0.1 };
        let zl: Vec<f64> = (0..nz)
            .map(|j| {
                if b.lo[j].is_finite() {
                    mu / b.gap_lo(&z, j)
                } else {
                    0.0
                }
            })
            .collect();
        let zu: Vec<f64> = (0..nz)
            .map(|j| {
                if b.hi[j].is_finite() {
                    mu / b.gap_hi(&z, j)
                } else {
                    0.0
                }
            })
            .collect();
        let mut it = Iterate {
            z,
            lambda: vec![0.0; m],
            zl,
            zu,
            mu,
            regularization: 0.0,
            rho: 1.0,
        };
        let mut factorization = Factorization {
            symbolic: None,
            numeric: NumericLu::<usize, f64>::new(),
            pattern: None,
        };
        let mut eval = self.program.evaluate(&it.z, true)?;
        let mut iterations = 0;
        let tolerance = self.settings.tolerance;
        let end = loop {
            let r = self.residuals(&it, &eval, 0.0);
            if r.stationarity <= tolerance
                && inf(&r.c) <= tolerance
                && r.complementarity <= tolerance
            {
                break SolverEnd::Converged;
            }
            // Lower μ while the barrier problem is solved to within 10 μ.
            while it.mu > 0.0 {
                let comp = self.residuals(&it, &eval, it.mu).complementarity;
                let error = r.stationarity.max(inf(&r.c)).max(comp);
                let floor = tolerance / 10.0;
                if error > 10.0 * it.mu || it.mu <= floor {
                    break;
                }
                it.mu = floor.max((0.2 * it.mu).min(it.mu.powf(1.5)));
            }
            if iterations >= self.settings.max_iterations {
                break SolverEnd::IterationLimit;
            }
            iterations += 1;
            let hessian = self.program.hessian(&it.z, &eval, &it.lambda)?;
            if !self.step(&mut it, &eval, &r, &hessian, &mut factorization)? {
                break SolverEnd::NoAcceptableStep;
            }
            eval = self.program.evaluate(&it.z, true)?;
        };
        let r = self.residuals(&it, &eval, 0.0);
        Ok(Outcome {
            end,
            iterations,
            objective: self.program.objective(&it.z, &eval),
            max_constraint_violation: inf(&r.c),
            stationarity: r.stationarity,
            complementarity: r.complementarity,
            z: it.z,
            lambda: it.lambda,
        })
    }

    /// One Newton step from `it`: the KKT system regularized until the step passes the
    /// curvature test and the line search accepts it (at most 12 tries). Returns whether a
    /// step was taken.
    fn step(
        &self,
        it: &mut Iterate,
        eval: &P::Point,
        r: &Residuals,
        hessian: &LagrangianHessian,
        factorization: &mut Factorization,
    ) -> Result<bool, BikeError> {
        let nz = self.nz;
        let b = &self.bounds;
        let (z, mu) = (&it.z, it.mu);
        let sigma: Vec<f64> = (0..nz)
            .map(|j| {
                let mut s = 0.0;
                if b.lo[j].is_finite() {
                    s += it.zl[j] / b.gap_lo(z, j);
                }
                if b.hi[j].is_finite() {
                    s += it.zu[j] / b.gap_hi(z, j);
                }
                s
            })
            .collect();
        // The barrier's gradient, -μ/(z - l) + μ/(u - z).
        let barrier_grad: Vec<f64> = (0..nz)
            .map(|j| {
                let mut g = 0.0;
                if b.lo[j].is_finite() {
                    g -= mu / b.gap_lo(z, j);
                }
                if b.hi[j].is_finite() {
                    g += mu / b.gap_hi(z, j);
                }
                g
            })
            .collect();
        let phi_grad: Vec<f64> = r
            .grad
            .iter()
            .zip(&barrier_grad)
            .map(|(a, b)| a + b)
            .collect();
        let rz: Vec<f64> = phi_grad.iter().map(|g| -g).collect();
        let rc: Vec<f64> = r.c.iter().map(|v| -v).collect();
        for _attempt in 0..12 {
            let kkt = self.factor(it.regularization, &sigma, r, hessian, factorization)?;
            let mut kkt_solve = kkt.solver();
            let rhs = kkt_solve(&rz, &rc);
            let dz: Vec<f64> = rhs[..nz].to_vec();
            let lambda_new: Vec<f64> = rhs[nz..].to_vec();
            if !dz.iter().chain(&lambda_new).all(|v| v.is_finite()) {
                it.regularization = (it.regularization * 10.0).max(1e-6);
                continue;
            }
            // The curvature test of the inertia-free interior-point method (Chiang & Zavala
            // 2016): the step must see the regularized Hessian as positive,
            // `dzᵀ (H + Σ + δI) dz ≥ 1e-8 |dz|²`; otherwise regularize and solve again.
            let norm2: f64 = dz.iter().map(|d| d * d).sum();
            if curvature(hessian, &sigma, it.regularization, &dz) < 1e-8 * norm2 {
                it.regularization = (it.regularization * 10.0).max(1e-4);
                continue;
            }
            // Backtracking on the ℓ1 merit J + barrier + ρ |c|₁ (ρ never falls).
            it.rho = it.rho.max(2.0 * inf(&lambda_new) + 1.0);
            let rho = it.rho;
            let c = &r.c;
            let merit0 = self.program.objective(&it.z, eval) + b.barrier(&it.z, mu) + rho * l1(c);
            let slope: f64 =
                phi_grad.iter().zip(&dz).map(|(g, d)| g * d).sum::<f64>() - rho * l1(c);
            if slope > 0.0 && inf(c) <= self.settings.tolerance {
                // Not a descent direction: the Hessian is not positive on the constraints'
                // tangent space; regularize and try again.
                it.regularization = (it.regularization * 10.0).max(1e-6);
                continue;
            }
            let steps = b.steps(&it.z, &it.zl, &it.zu, &dz, mu);
            let search = LineSearch {
                merit0,
                slope,
                rho,
                mu,
            };
            if let Some((z, lambda, steps)) =
                self.line_search(it, &search, &dz, lambda_new, steps, c, &rz, &mut kkt_solve)
            {
                it.z = z;
                it.lambda = lambda;
                // The bound multipliers, kept within a factor 1e10 of μ / gap.
                for &j in &b.bounded {
                    if b.lo[j].is_finite() {
                        let g = b.gap_lo(&it.z, j);
                        let v = it.zl[j] + steps.dual * steps.dzl[j];
                        it.zl[j] = v.clamp(mu / (1e10 * g), 1e10 * mu / g);
                    }
                    if b.hi[j].is_finite() {
                        let g = b.gap_hi(&it.z, j);
                        let v = it.zu[j] + steps.dual * steps.dzu[j];
                        it.zu[j] = v.clamp(mu / (1e10 * g), 1e10 * mu / g);
                    }
                }
                it.regularization *= 0.1;
                if it.regularization < 1e-9 {
                    it.regularization = 0.0;
                }
                return Ok(true);
            }
            it.regularization = (it.regularization * 10.0).max(1e-6);
        }
        Ok(false)
    }

    /// Backtracking from the fraction-to-the-boundary step along `dz`, with one second-order
    /// correction of the full step: the accepted unknowns, multipliers and bound steps, or
    /// `None`.
    #[allow(clippy::too_many_arguments)]
    fn line_search(
        &self,
        it: &Iterate,
        search: &LineSearch,
        dz: &[f64],
        lambda_new: Vec<f64>,
        steps: BoundSteps,
        c: &[f64],
        rz: &[f64],
        kkt_solve: &mut impl FnMut(&[f64], &[f64]) -> Vec<f64>,
    ) -> Option<(Vec<f64>, Vec<f64>, BoundSteps)> {
        let (nz, m, b) = (self.nz, self.m, &self.bounds);
        let LineSearch {
            merit0,
            slope,
            rho,
            mu,
        } = *search;
        let z = &it.z;
        let alpha_max = steps.primal;
        let mut alpha = alpha_max;
        let mut corrected = false;
        for _ in 0..40 {
            let trial: Vec<f64> = z.iter().zip(dz).map(|(a, d)| a + alpha * d).collect();
            if let Ok(te) = self.program.evaluate(&trial, false) {
                let ct = self.program.constraints(&trial, &te);
                let merit =
                    self.program.objective(&trial, &te) + b.barrier(&trial, mu) + rho * l1(&ct);
                if merit <= merit0 + 1e-4 * alpha * slope.min(0.0)
                    || alpha < 1e-3 * alpha_max && merit < merit0
                {
                    return Some((trial, lambda_new, steps));
                }
                if !corrected && l1(&ct) >= l1(c) {
                    // A second-order correction of the full step (the constraints' curvature
                    // would otherwise cut it short): the same system with the constraint part
                    // `α c(z) + c(z + α dz)`.
                    corrected = true;
                    let rc: Vec<f64> = (0..m).map(|i| -(alpha * c[i] + ct[i])).collect();
                    let rhs = kkt_solve(rz, &rc);
                    let ds: Vec<f64> = rhs[..nz].to_vec();
                    let corrected_steps = b.steps(z, &it.zl, &it.zu, &ds, mu);
                    let amax = corrected_steps.primal;
                    let trial: Vec<f64> = z.iter().zip(&ds).map(|(a, d)| a + amax * d).collect();
                    if let Ok(te) = self.program.evaluate(&trial, false) {
                        let ct = self.program.constraints(&trial, &te);
                        let merit = self.program.objective(&trial, &te)
                            + b.barrier(&trial, mu)
                            + rho * l1(&ct);
                        if merit <= merit0 + 1e-4 * alpha * slope.min(0.0) {
                            let steps = BoundSteps {
                                primal: steps.primal,
                                ..corrected_steps
                            };
                            return Some((trial, rhs[nz..].to_vec(), steps));
                        }
                    }
                }
            }
            alpha *= 0.5;
        }
        None
    }

    /// The KKT matrix `[H + Σ + δI, Aᵀ; A, 0]` factored (the pattern fixed: every structural
    /// entry is written, zero or not, so the symbolic factorization is reused). A dense last
    /// unknown's row and column are kept out of the factorization and eliminated by the
    /// bordered solve of [`Kkt::solver`].
    fn factor<'f>(
        &self,
        regularization: f64,
        sigma: &[f64],
        r: &Residuals,
        hessian: &'f LagrangianHessian,
        factorization: &'f mut Factorization,
    ) -> Result<Kkt<'f>, BikeError> {
        let (nz, m) = (self.nz, self.m);
        let singular = || self.singular();
        let nv = hessian.block;
        let free = hessian.border.is_some();
        let nzf = nz - usize::from(free);
        let size = nzf + m;
        let mut trip: Vec<Triplet<usize, usize, f64>> =
            Vec::with_capacity(hessian.blocks.len() * nv * nv + 2 * r.jac.len());
        for (k, hk) in hessian.blocks.iter().enumerate() {
            for a in 0..nv {
                for b in 0..nv {
                    let mut v = hk[a * nv + b];
                    if a == b {
                        v += regularization + sigma[k * nv + a];
                    }
                    trip.push(Triplet::new(k * nv + a, k * nv + b, v));
                }
            }
        }
        // The last unknown's column (in the reduced ordering) and diagonal.
        let mut t_column = vec![0.0; if free { size } else { 0 }];
        if let Some(row) = &hessian.border {
            t_column[..nzf].copy_from_slice(row);
        }
        for &(row, col, v) in &r.jac {
            if free && col == nz - 1 {
                t_column[nzf + row] = v;
                continue;
            }
            trip.push(Triplet::new(nzf + row, col, v));
            trip.push(Triplet::new(col, nzf + row, v));
        }
        let t_diagonal = if free {
            regularization + sigma[nz - 1]
        } else {
            0.0
        };
        // The pattern and the order of the values in it are the same at every iteration:
        // sorted once.
        if factorization.pattern.is_none() {
            let pairs: Vec<Pair<usize, usize>> =
                trip.iter().map(|t| Pair::new(t.row, t.col)).collect();
            factorization.pattern = Some(
                SymbolicSparseColMat::try_new_from_indices(size, size, &pairs)
                    .map_err(|_| singular())?,
            );
        }
        let (structure, order) = factorization.pattern.as_ref().expect("made above");
        let values: Vec<f64> = trip.iter().map(|t| t.val).collect();
        let kkt = SparseColMat::new_from_argsort(structure.clone(), order, &values)
            .map_err(|_| singular())?;
        if factorization.symbolic.is_none() {
            // The supernodal factorization: the KKT systems of collocation are banded with
            // dense node blocks, where it takes half the simplicial one's work.
            let params = LuSymbolicParams {
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                ..Default::default()
            };
            factorization.symbolic =
                Some(factorize_symbolic_lu(kkt.symbolic(), params).map_err(|_| singular())?);
        }
        let sym = factorization.symbolic.as_ref().expect("made above");
        let mut scratch =
            MemBuffer::new(sym.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()));
        let lu = sym
            .factorize_numeric_lu(
                &mut factorization.numeric,
                kkt.as_ref(),
                Par::Seq,
                MemStack::new(&mut scratch),
                Default::default(),
            )
            .map_err(|_| singular())?;
        let solve_scratch = MemBuffer::new(sym.solve_in_place_scratch::<f64>(2, Par::Seq));
        Ok(Kkt {
            lu,
            solve_scratch,
            t_column,
            t_diagonal,
            free,
            nz,
            m,
        })
    }
}

/// What the line search compares against.
#[derive(Clone, Copy)]
struct LineSearch {
    merit0: f64,
    slope: f64,
    rho: f64,
    mu: f64,
}

/// `dzᵀ (H + Σ + δI) dz` for the regularization `δ`.
fn curvature(hessian: &LagrangianHessian, sigma: &[f64], regularization: f64, dz: &[f64]) -> f64 {
    let nz = dz.len();
    let nv = hessian.block;
    let mut curvature = 0.0;
    for (k, hk) in hessian.blocks.iter().enumerate() {
        let d = &dz[k * nv..(k + 1) * nv];
        for a in 0..nv {
            let row: f64 = (0..nv).map(|b| hk[a * nv + b] * d[b]).sum();
            curvature += d[a] * (row + (regularization + sigma[k * nv + a]) * d[a]);
        }
    }
    if let Some(t_row) = &hessian.border {
        let dt = dz[nz - 1];
        let cross: f64 = t_row.iter().zip(dz).map(|(a, b)| a * b).sum();
        curvature += 2.0 * dt * cross + (regularization + sigma[nz - 1]) * dt * dt;
    }
    curvature
}

/// A factored KKT system.
struct Kkt<'f> {
    lu: faer::sparse::linalg::lu::LuRef<'f, usize, f64>,
    solve_scratch: MemBuffer,
    t_column: Vec<f64>,
    t_diagonal: f64,
    free: bool,
    nz: usize,
    m: usize,
}

impl Kkt<'_> {
    /// The solve of the whole system for a right-hand side `(r_z, r_c)` (the unknowns with
    /// the dense one last, then the constraints): with a dense last unknown `T`, by block
    /// elimination, `x = K⁻¹ (b - c dT)` and `dT = (b_T - cᵀ K⁻¹ b) / (d - cᵀ K⁻¹ c)`.
    fn solver(self) -> impl FnMut(&[f64], &[f64]) -> Vec<f64> {
        let Kkt {
            lu,
            mut solve_scratch,
            t_column,
            t_diagonal,
            free,
            nz,
            m,
        } = self;
        let nzf = nz - usize::from(free);
        let size = nzf + m;
        move |rz: &[f64], rc: &[f64]| -> Vec<f64> {
            let columns = if free { 2 } else { 1 };
            let mut rhs = Mat::<f64>::from_fn(size, columns, |i, j| match j {
                0 if i < nzf => rz[i],
                0 => rc[i - nzf],
                _ => t_column[i],
            });
            lu.solve_in_place_with_conj(
                Conj::No,
                rhs.as_mut(),
                Par::Seq,
                MemStack::new(&mut solve_scratch),
            );
            let mut out = vec![0.0; nz + m];
            let mut dt = 0.0;
            if free {
                let cb: f64 = (0..size).map(|i| t_column[i] * rhs[(i, 0)]).sum();
                let cc: f64 = (0..size).map(|i| t_column[i] * rhs[(i, 1)]).sum();
                dt = (rz[nz - 1] - cb) / (t_diagonal - cc);
                out[nz - 1] = dt;
            }
            for i in 0..size {
                let x = rhs[(i, 0)] - if free { rhs[(i, 1)] * dt } else { 0.0 };
                out[if i < nzf { i } else { i + usize::from(free) }] = x;
            }
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `min ½ |z - a|² + w z_last` (the last term only with a dense last unknown) subject to
    /// `Σ z = 1` and bounds: a quadratic program whose solution is known in closed form.
    struct Projection {
        a: Vec<f64>,
        lower: Vec<f64>,
        upper: Vec<f64>,
        /// The weight `w` of a dense last unknown (linear in the objective), or `None`.
        last: Option<f64>,
    }

    impl Program for Projection {
        type Point = ();
        fn sizes(&self) -> (usize, usize) {
            (self.lower.len(), 1)
        }
        fn lower(&self) -> &[f64] {
            &self.lower
        }
        fn upper(&self) -> &[f64] {
            &self.upper
        }
        fn start(&self) -> Vec<f64> {
            vec![0.25; self.lower.len()]
        }
        fn evaluate(&self, _z: &[f64], _derivatives: bool) -> Result<(), BikeError> {
            Ok(())
        }
        fn objective(&self, z: &[f64], _: &()) -> f64 {
            let quadratic: f64 = self
                .a
                .iter()
                .zip(z)
                .map(|(a, z)| 0.5 * (z - a).powi(2))
                .sum();
            quadratic + self.last.map_or(0.0, |w| w * z[z.len() - 1])
        }
        fn gradient(&self, z: &[f64], _: &()) -> Vec<f64> {
            let mut g: Vec<f64> = self.a.iter().zip(z).map(|(a, z)| z - a).collect();
            if let Some(w) = self.last {
                g.push(w);
            }
            g
        }
        fn constraints(&self, z: &[f64], _: &()) -> Vec<f64> {
            vec![z.iter().sum::<f64>() - 1.0]
        }
        fn jacobian(&self, z: &[f64], _: &()) -> Vec<(usize, usize, f64)> {
            (0..z.len()).map(|j| (0, j, 1.0)).collect()
        }
        fn hessian(&self, _z: &[f64], _: &(), _l: &[f64]) -> Result<LagrangianHessian, BikeError> {
            Ok(LagrangianHessian {
                block: 1,
                blocks: vec![vec![1.0]; self.a.len()],
                border: self.last.map(|_| vec![0.0; self.a.len()]),
            })
        }
    }

    const SETTINGS: Settings = Settings {
        max_iterations: 100,
        tolerance: 1e-10,
        system: "test system",
    };

    /// The projection of `a = (0.9, 0.2, -0.5)` onto `{Σ z = 1, 0 ≤ z ≤ 0.6}` is
    /// `clamp(a - τ, 0, 0.6)` with `τ = -0.2`: `(0.6, 0.4, 0)`, an upper and a lower bound
    /// active (strictly: their multipliers 0.5 and 0.3), `λ = τ`, and the objective
    /// `½ |z - a|² = 0.19`.
    #[test]
    fn a_bounded_projection_is_found() {
        let p = Projection {
            a: vec![0.9, 0.2, -0.5],
            lower: vec![0.0; 3],
            upper: vec![0.6; 3],
            last: None,
        };
        let out = solve(&p, &SETTINGS).unwrap();
        assert_eq!(out.end, SolverEnd::Converged);
        for (z, want) in out.z.iter().zip([0.6, 0.4, 0.0]) {
            assert!((z - want).abs() < 1e-8, "{:?}", out.z);
        }
        assert!((out.lambda[0] + 0.2).abs() < 1e-8, "{:?}", out.lambda);
        assert!((out.objective - 0.19).abs() < 1e-8, "{}", out.objective);
    }

    /// With a dense last unknown `z2 ∈ [0, 1]` of cost `0.1 z2` beside `a = (0.9, 0.6)`: the
    /// KKT conditions `z0 - 0.9 + λ = z1 - 0.6 + λ = 0`, `0.1 + λ = z_L ≥ 0` put `z2` on its
    /// bound and give `λ = 0.25`, `z = (0.65, 0.35, 0)` and the objective `½ (0.25² + 0.25²)
    /// = 0.0625` (the bordered solve).
    #[test]
    fn a_dense_last_unknown_is_eliminated_by_the_bordered_solve() {
        let p = Projection {
            a: vec![0.9, 0.6],
            lower: vec![f64::NEG_INFINITY, f64::NEG_INFINITY, 0.0],
            upper: vec![f64::INFINITY, f64::INFINITY, 1.0],
            last: Some(0.1),
        };
        let out = solve(&p, &SETTINGS).unwrap();
        assert_eq!(out.end, SolverEnd::Converged);
        for (z, want) in out.z.iter().zip([0.65, 0.35, 0.0]) {
            assert!((z - want).abs() < 1e-8, "{:?}", out.z);
        }
        assert!((out.lambda[0] - 0.25).abs() < 1e-8, "{:?}", out.lambda);
        assert!((out.objective - 0.0625).abs() < 1e-8, "{}", out.objective);
    }

    /// Too few iterations end with the limit, not as converged.
    #[test]
    fn the_iteration_limit_is_an_end() {
        let p = Projection {
            a: vec![0.9, 0.3, -0.2],
            lower: vec![0.0; 3],
            upper: vec![0.5; 3],
            last: None,
        };
        let settings = Settings {
            max_iterations: 1,
            ..SETTINGS
        };
        let out = solve(&p, &settings).unwrap();
        assert_eq!((out.end, out.iterations), (SolverEnd::IterationLimit, 1));
    }
}
