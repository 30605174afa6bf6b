//! Periodic orbits by single shooting: Newton's method on the stroboscopic map.
//!
//! A period-`k` orbit of a system forced with period `T` is a fixed point of
//! the `k`-th iterate of the stroboscopic map `P(x) = y(t0 + T; t0, x)`:
//! `G(x) = P^k(x) - x = 0`. Newton's method solves
//! `(M - I) dx = -G(x)`, `x <- x + dx`, with `M = dP^k/dx` the monodromy
//! matrix of the variational equations ([`super::flow`]); it converges
//! quadratically near a hyperbolic orbit (Seydel 2010, sec. 7.1; Nayfeh and
//! Balachandran, *Applied Nonlinear Dynamics*, 1995, sec. 3.2.4). A step that
//! raises the residual is halved (at most 20 times), which keeps the
//! iteration from running away from a poor first guess.
//!
//! The eigenvalues of `M` are the Floquet multipliers ([`super::floquet`]).

use faer::linalg::solvers::Solve;
use faer::Mat;
use serde::{Deserialize, Serialize};

use super::floquet::{multipliers, Multiplier};
use super::flow::{integrate, FlowOptions, FlowWork, Switching};
use crate::error::{Error, Result};
use crate::ode::OdeSystem;

/// Settings of the Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NewtonOptions {
    /// Convergence: Euclidean norm of `G(x) = P^k(x) - x` below this. Default 1e-10.
    pub tol: f64,
    /// Most Newton iterations. Default 30.
    pub max_iter: usize,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions {
            tol: 1e-10,
            max_iter: 30,
        }
    }
}

/// A converged periodic orbit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeriodicOrbit {
    /// State at the section time `t0`.
    pub state: Vec<f64>,
    /// Section time.
    pub t0: f64,
    /// Forcing period `T` (system time).
    pub period: f64,
    /// Multiplicity `k`: the orbit's period is `k T`.
    pub multiplicity: usize,
    /// Monodromy matrix `dP^k/dx`, row-major.
    pub monodromy: Vec<f64>,
    /// Floquet multipliers, largest modulus first.
    pub multipliers: Vec<Multiplier>,
    /// `|G|` before each Newton step and at the end (the last entry is the final residual).
    pub residuals: Vec<f64>,
}

impl PeriodicOrbit {
    /// Largest multiplier modulus.
    pub fn spectral_radius(&self) -> f64 {
        self.multipliers.first().map_or(0.0, |m| m.modulus())
    }
    /// Asymptotically stable: every multiplier inside the unit circle.
    pub fn is_stable(&self) -> bool {
        self.spectral_radius() < 1.0
    }
    /// Final residual `|P^k(x) - x|`.
    pub fn residual(&self) -> f64 {
        self.residuals.last().copied().unwrap_or(f64::NAN)
    }
}

/// `P^k(x)` and, with `monodromy`, `dP^k/dx` (row-major).
///
/// # Errors
/// [`Error::Numerical`] for a non-finite state.
#[allow(clippy::too_many_arguments)]
pub fn map<S: OdeSystem + Switching + ?Sized>(
    sys: &S,
    t0: f64,
    period: f64,
    k: usize,
    opts: &FlowOptions,
    x: &[f64],
    monodromy: Option<&mut [f64]>,
    work: &mut FlowWork,
) -> Result<Vec<f64>> {
    let n = x.len();
    let mut y = x.to_vec();
    match monodromy {
        Some(v) => {
            v.fill(0.0);
            for i in 0..n {
                v[i * n + i] = 1.0;
            }
            integrate(sys, t0, period, k, opts, &mut y, Some(v), work)?;
        }
        None => integrate(sys, t0, period, k, opts, &mut y, None, work)?,
    }
    Ok(y)
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

/// Solves `a x = b` for the row-major `n x n` matrix `a` (LU with partial pivoting, faer).
pub(crate) fn solve_dense(a: &[f64], b: &[f64]) -> Result<Vec<f64>> {
    let n = b.len();
    let m = Mat::from_fn(n, n, |i, j| a[i * n + j]);
    let rhs = Mat::from_fn(n, 1, |i, _| b[i]);
    let x = m.partial_piv_lu().solve(&rhs);
    let out: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
    if out.iter().all(|v| v.is_finite()) {
        Ok(out)
    } else {
        Err(Error::Numerical(
            "singular Newton matrix (a multiplier at +1: a fold or a degenerate orbit)".into(),
        ))
    }
}

/// Newton's method for the period-`k` orbit near `guess` (see the module
/// documentation).
///
/// # Errors
/// [`Error::Numerical`] when the iteration does not reach `newton.tol` in
/// `newton.max_iter` steps, the state turns non-finite or `M - I` is singular.
pub fn shoot<S: OdeSystem + Switching + ?Sized>(
    sys: &S,
    t0: f64,
    period: f64,
    k: usize,
    flow: &FlowOptions,
    newton: &NewtonOptions,
    guess: &[f64],
) -> Result<PeriodicOrbit> {
    let n = guess.len();
    let mut work = FlowWork::new(n, sys.switch_count());
    let mut x = guess.to_vec();
    let mut m = vec![0.0; n * n];
    let mut residuals = Vec::new();
    for _ in 0..=newton.max_iter {
        let px = map(sys, t0, period, k, flow, &x, Some(&mut m), &mut work)?;
        let g: Vec<f64> = px.iter().zip(&x).map(|(a, b)| a - b).collect();
        let r = norm(&g);
        residuals.push(r);
        if r < newton.tol {
            return Ok(PeriodicOrbit {
                multipliers: multipliers(&m, n)?,
                state: x,
                t0,
                period,
                multiplicity: k,
                monodromy: m,
                residuals,
            });
        }
        let mut a = m.clone();
        for i in 0..n {
            a[i * n + i] -= 1.0;
        }
        let neg: Vec<f64> = g.iter().map(|v| -v).collect();
        let dx = solve_dense(&a, &neg)?;
        // Halve a step that raises the residual.
        let mut lam = 1.0;
        let mut next = x.clone();
        for _ in 0..20 {
            for i in 0..n {
                next[i] = x[i] + lam * dx[i];
            }
            let ok = map(sys, t0, period, k, flow, &next, None, &mut work)
                .ok()
                .map(|p| norm(&p.iter().zip(&next).map(|(a, b)| a - b).collect::<Vec<_>>()));
            if ok.is_some_and(|rn| rn < r) {
                break;
            }
            lam *= 0.5;
        }
        x = next;
    }
    Err(Error::Numerical(format!(
        "shooting did not converge in {} Newton steps (residual {:.3e}, tolerance {:.1e})",
        newton.max_iter,
        residuals.last().copied().unwrap_or(f64::NAN),
        newton.tol
    )))
}
