//! Floquet multipliers, stability and the test functions of the codimension-one
//! bifurcations of periodic orbits.
//!
//! The multipliers `mu_i` are the eigenvalues of the monodromy matrix `M`
//! (faer's dense nonsymmetric eigensolver). A periodic orbit is
//! asymptotically stable when all `|mu_i| < 1`. Along a branch one
//! multiplier leaves the unit circle (Kuznetsov, *Elements of Applied
//! Bifurcation Theory*, 3rd ed., 2004, sec. 4.5 and 10.3):
//!
//! - through `+1`: a fold (saddle-node) of the orbit, where the branch turns
//!   back in the parameter. Its test function is the parameter component of
//!   the branch tangent (it changes sign at the turning point; used by
//!   [`super::continuation`]);
//! - through `-1`: a period doubling, test function
//!   `psi_pd = det(M + I) = prod (mu_i + 1)` (real; a complex pair gives
//!   `|mu + 1|^2 > 0`, so only a real multiplier crossing `-1` changes its
//!   sign);
//! - as a complex pair through `|mu| = 1`: a Neimark-Sacker point, detected
//!   as a change in the number of non-real multipliers outside the unit
//!   circle, with test function `max |mu| - 1` over the non-real ones.
//!
//! The largest multiplier of a stable orbit gives the decay rate of the
//! slowest perturbation, `ln |mu_1| / (k T)`: the largest Lyapunov exponent
//! of the orbit (Parker and Chua, *Practical Numerical Algorithms for Chaotic
//! Systems*, 1989, sec. 2.3).

use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// One Floquet multiplier.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Multiplier {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Multiplier {
    /// `|mu|`.
    pub fn modulus(&self) -> f64 {
        self.re.hypot(self.im)
    }
    /// Non-real (imaginary part above `1e-9 |mu|`).
    pub fn is_complex(&self) -> bool {
        self.im.abs() > 1e-9 * self.modulus().max(1e-300)
    }
}

/// Eigenvalues of the row-major `n x n` matrix `m`, largest modulus first
/// (ties: larger real part, then larger imaginary part).
///
/// # Errors
/// [`Error::Numerical`] when the eigensolver fails.
pub fn multipliers(m: &[f64], n: usize) -> Result<Vec<Multiplier>> {
    let a = Mat::from_fn(n, n, |i, j| m[i * n + j]);
    let ev = a
        .eigenvalues()
        .map_err(|e| Error::Numerical(format!("eigenvalues of the monodromy matrix: {e:?}")))?;
    let mut out: Vec<Multiplier> = ev
        .iter()
        .map(|c| Multiplier { re: c.re, im: c.im })
        .collect();
    out.sort_by(|a, b| {
        b.modulus()
            .total_cmp(&a.modulus())
            .then(b.re.total_cmp(&a.re))
            .then(b.im.total_cmp(&a.im))
    });
    Ok(out)
}

/// Test values of one orbit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TestValues {
    /// `prod (mu_i + 1)` (real part of the product): changes sign at a period doubling.
    pub period_doubling: f64,
    /// Non-real multipliers outside the unit circle (counted singly).
    pub complex_unstable: usize,
    /// `max |mu| - 1` over the non-real multipliers (`-1` without any).
    pub neimark_sacker: f64,
    /// Multipliers outside the unit circle.
    pub unstable: usize,
}

/// The test values of `mu`.
pub fn test_values(mu: &[Multiplier]) -> TestValues {
    // Product of (mu + 1) in complex arithmetic, scaled to avoid overflow:
    // only the sign of the real result matters.
    let (mut pr, mut pi) = (1.0f64, 0.0f64);
    for m in mu {
        let (a, b) = (m.re + 1.0, m.im);
        let (r, i) = (pr * a - pi * b, pr * b + pi * a);
        let s = r.hypot(i).max(1e-300);
        pr = r / s;
        pi = i / s;
    }
    let complex: Vec<&Multiplier> = mu.iter().filter(|m| m.is_complex()).collect();
    TestValues {
        period_doubling: pr,
        complex_unstable: complex.iter().filter(|m| m.modulus() > 1.0).count(),
        neimark_sacker: complex
            .iter()
            .map(|m| m.modulus() - 1.0)
            .fold(-1.0, f64::max),
        unstable: mu.iter().filter(|m| m.modulus() > 1.0).count(),
    }
}

/// The real eigenvector of the row-major `n x n` matrix `m` for its real
/// eigenvalue nearest `target`, unit length (inverse iteration on
/// `m - (target + 1e-8) I`, faer's LU, 8 sweeps).
///
/// # Errors
/// [`Error::Numerical`] for a non-finite result.
pub fn eigenvector_near(m: &[f64], n: usize, target: f64) -> Result<Vec<f64>> {
    use faer::linalg::solvers::Solve;
    let shift = target + 1e-8;
    let a = Mat::from_fn(n, n, |i, j| m[i * n + j] - if i == j { shift } else { 0.0 });
    let lu = a.partial_piv_lu();
    let mut v = Mat::from_fn(n, 1, |i, _| 1.0 + 0.1 * i as f64);
    for _ in 0..8 {
        v = lu.solve(&v);
        let s = (0..n).map(|i| v[(i, 0)] * v[(i, 0)]).sum::<f64>().sqrt();
        if !(s.is_finite() && s > 0.0) {
            return Err(Error::Numerical("inverse iteration failed".into()));
        }
        for i in 0..n {
            v[(i, 0)] /= s;
        }
    }
    Ok((0..n).map(|i| v[(i, 0)]).collect())
}
