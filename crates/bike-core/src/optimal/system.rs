//! A control system `x' = f(x, u)` whose rates are evaluated in any [`Real`] scalar, a
//! running cost beside the effort, and the exact derivatives the collocation needs: the
//! rates' Jacobian by dual numbers (one direction per node variable) and the Hessian of a
//! multiplier-weighted sum of the rates, and of the cost, by hyper-dual numbers (one pair of
//! directions at a time).

use crate::error::BikeError;
use crate::scalar::Real;
use num_dual::{Dual64, HyperDual64};

/// A control system `x' = f(x, u)` whose rates can be evaluated in any [`Real`] scalar (so
/// that their derivatives are exact).
pub trait ControlSystem: Sync {
    /// Number of states.
    fn state_size(&self) -> usize;
    /// Number of inputs (including any algebraic node variables the rates ignore, such as a
    /// path parameter).
    fn input_size(&self) -> usize;
    /// The rates `f(x, u)` (one per state).
    fn rates<T: Real>(&self, x: &[T], u: &[T]) -> Result<Vec<T>, BikeError>;

    /// For each variable of `[x, u]`, whether the rates may depend on it nonlinearly
    /// together with any variable; second derivatives involving the others are zero and are
    /// not evaluated. By default all.
    fn curved(&self) -> Vec<bool> {
        vec![true; self.state_size() + self.input_size()]
    }

    /// The name of each variable of `[x, u]`, for messages. By default `z0, z1, ...`.
    fn names(&self) -> Vec<String> {
        (0..self.state_size() + self.input_size())
            .map(|i| format!("z{i}"))
            .collect()
    }

    /// The rates and their Jacobian at `z = [x, u]` (row-major, `nx × nv`), exact. By default
    /// [`node_jacobian`] (dual numbers, one direction per variable); a system may use its
    /// structure (variables the rates ignore, symmetries), as long as the result is the same.
    fn linearization(&self, z: &[f64]) -> Result<NodeLinearization, BikeError>
    where
        Self: Sized,
    {
        node_jacobian(self, z)
    }

    /// The Hessian (`nv × nv`, row-major) of `μᵀ f` at `z`, exact, given the
    /// [`linearization`](Self::linearization) there. By default [`node_hessian`] (hyper-dual
    /// numbers, one pair of [`curved`](Self::curved) variables at a time); a system may use
    /// its structure, as long as the result is the same.
    fn weighted_hessian(
        &self,
        z: &[f64],
        mu: &[f64],
        linearization: &NodeLinearization,
    ) -> Result<Vec<f64>, BikeError>
    where
        Self: Sized,
    {
        let _ = linearization;
        node_hessian(self, z, mu)
    }
}

/// A running cost `L(x, u)` (per second) beside the effort, differentiated exactly.
pub trait RunningCost: Sync {
    /// The cost rate at one node's variables `z = [x, u]`.
    fn cost<T: Real>(&self, z: &[T]) -> T;
}

/// No running cost beyond the effort.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoRunningCost;

impl RunningCost for NoRunningCost {
    fn cost<T: Real>(&self, _z: &[T]) -> T {
        T::from(0.0)
    }
}

/// The rates and their Jacobian at one node.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeLinearization {
    /// The rates `f(x, u)`, one per state.
    pub rates: Vec<f64>,
    /// Their Jacobian in `[x, u]`, row-major, `nx × (nx + nu)` (empty where not asked for).
    pub jacobian: Vec<f64>,
}

/// Rates and Jacobian (row-major, `nx × (nx + nu)`) at `z = [x, u]`, exact by dual
/// numbers, one direction at a time.
pub fn node_jacobian<S: ControlSystem>(s: &S, z: &[f64]) -> Result<NodeLinearization, BikeError> {
    let (nx, nv) = (s.state_size(), z.len());
    let mut jac = vec![0.0; nx * nv];
    let mut f = vec![0.0; nx];
    for j in 0..nv {
        let d = dual(z, j);
        let r = s.rates(&d[..nx], &d[nx..])?;
        for i in 0..nx {
            jac[i * nv + j] = r[i].eps;
            f[i] = r[i].re;
        }
    }
    Ok(NodeLinearization {
        rates: f,
        jacobian: jac,
    })
}

/// Hessian (`nv × nv`, symmetric, row-major) of `μᵀ f` at `z = [x, u]`, exact by hyper-dual
/// numbers, one pair of directions at a time (pairs with a variable that is not
/// [`curved`](ControlSystem::curved) are zero).
pub fn node_hessian<S: ControlSystem>(s: &S, z: &[f64], mu: &[f64]) -> Result<Vec<f64>, BikeError> {
    let (nx, nv) = (s.state_size(), z.len());
    if mu.iter().all(|&m| m == 0.0) {
        // Zero weights (the first iteration's multipliers): the Hessian is zero.
        return Ok(vec![0.0; nv * nv]);
    }
    let curved = s.curved();
    let mut failure = None;
    let h = pair_hessian(nv, &curved, |a, b| {
        let d = hyper_dual(z, a, b);
        match s.rates(&d[..nx], &d[nx..]) {
            Ok(r) => r.iter().zip(mu).map(|(ri, m)| ri.eps1eps2 * m).sum(),
            Err(e) => {
                failure = Some(e);
                0.0
            }
        }
    });
    match failure {
        Some(e) => Err(e),
        None => Ok(h),
    }
}

/// `z` as dual numbers seeded along variable `j`.
pub(super) fn dual(z: &[f64], j: usize) -> Vec<Dual64> {
    (0..z.len())
        .map(|i| {
            let v = Dual64::from(z[i]);
            if i == j { v.derivative() } else { v }
        })
        .collect()
}

/// `z` as hyper-dual numbers seeded along variables `a` and `b`.
pub(super) fn hyper_dual(z: &[f64], a: usize, b: usize) -> Vec<HyperDual64> {
    (0..z.len())
        .map(|i| {
            HyperDual64::new(
                z[i],
                if i == a { 1.0 } else { 0.0 },
                if i == b { 1.0 } else { 0.0 },
                0.0,
            )
        })
        .collect()
}

/// A symmetric `nv × nv` matrix whose entry `(a, b)`, `a ≤ b`, both curved, is `entry(a, b)`
/// (the others zero).
pub(super) fn pair_hessian(
    nv: usize,
    curved: &[bool],
    mut entry: impl FnMut(usize, usize) -> f64,
) -> Vec<f64> {
    let mut h = vec![0.0; nv * nv];
    for a in 0..nv {
        for b in a..nv {
            if curved[a] && curved[b] {
                let v = entry(a, b);
                h[a * nv + b] = v;
                h[b * nv + a] = v;
            }
        }
    }
    h
}

/// Value, gradient and Hessian (row-major) of the node cost rate `Σ r_i u_i² + L(z)`.
pub(super) fn node_cost<C: RunningCost>(
    cost: &C,
    weights: &[f64],
    nx: usize,
    z: &[f64],
) -> (f64, Vec<f64>, Vec<f64>) {
    let nv = z.len();
    let mut grad = vec![0.0; nv];
    let mut value = cost.cost(z);
    let mut hess = pair_hessian(nv, &vec![true; nv], |a, b| {
        let r = cost.cost(&hyper_dual(z, a, b));
        if a == b {
            grad[a] = r.eps1;
        }
        r.eps1eps2
    });
    for (i, r) in weights.iter().enumerate() {
        let j = nx + i;
        value += r * z[j] * z[j];
        grad[j] += 2.0 * r * z[j];
        hess[j * nv + j] += 2.0 * r;
    }
    (value, grad, hess)
}
