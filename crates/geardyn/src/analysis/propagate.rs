//! Propagators shared by the Lyapunov and section drivers: the state alone,
//! the state with one tangent vector (variational equations), or the state
//! with a perturbed companion trajectory. Each owns its buffers; a step
//! allocates nothing.

use std::cell::RefCell;

use crate::error::{Error, Result};
use crate::ode::{OdeSystem, Rk4};

use super::lyapunov::{ExponentOptions, LyapunovMethod};

/// The variational system `z = (y, v)`, `dy/dt = f(t, y)`,
/// `dv/dt = J(t, y) v`, with `J v` from [`OdeSystem::rhs_tangent`] where the
/// system provides it, else `J = df/dy` from [`OdeSystem::jacobian`].
///
/// Integrating it with RK4 gives exactly the derivative of the RK4 map of
/// the state (Runge-Kutta methods commute with linearisation: Hairer,
/// Norsett and Wanner, *Solving ODEs I*, sec. II.6, "internal
/// differentiation"), so the tangent vector is the linearised discrete flow
/// wherever the Jacobian is continuous over a step.
pub(crate) struct Variational<'a, S: ?Sized> {
    sys: &'a S,
    n: usize,
    jac: RefCell<Vec<f64>>,
}

impl<'a, S: OdeSystem + ?Sized> Variational<'a, S> {
    pub(crate) fn new(sys: &'a S) -> Self {
        let n = sys.dim();
        Variational {
            sys,
            n,
            jac: RefCell::new(vec![0.0; n * n]),
        }
    }
}

impl<S: OdeSystem + ?Sized> OdeSystem for Variational<'_, S> {
    fn dim(&self) -> usize {
        2 * self.n
    }

    fn rhs(&self, t: f64, z: &[f64], dz: &mut [f64]) {
        let n = self.n;
        let (y, v) = z.split_at(n);
        let (dy, dv) = dz.split_at_mut(n);
        if self.sys.rhs_tangent(t, y, v, dy, dv) {
            return;
        }
        self.sys.rhs(t, y, dy);
        let mut jac = self.jac.borrow_mut();
        self.sys.jacobian(t, y, &mut jac);
        for (i, dvi) in dv.iter_mut().enumerate() {
            let row = &jac[i * n..(i + 1) * n];
            *dvi = row.iter().zip(v).map(|(a, b)| a * b).sum();
        }
    }
}

/// Weighted Euclidean norm `||v||_W = sqrt(sum_i (w_i v_i)^2)`.
#[inline]
pub(crate) fn weighted_norm(v: &[f64], w: Option<&[f64]>) -> f64 {
    match w {
        Some(w) => v
            .iter()
            .zip(w)
            .map(|(a, b)| (a * b) * (a * b))
            .sum::<f64>()
            .sqrt(),
        None => v.iter().map(|a| a * a).sum::<f64>().sqrt(),
    }
}

/// The default initial direction: `e_i = frac((i + 1) phi) + 0.1` with the
/// golden ratio `phi`, normalised. It is deterministic, has no zero entry and
/// no symmetry, so it is almost never orthogonal to the most unstable
/// direction.
pub(crate) fn default_direction(n: usize) -> Vec<f64> {
    let phi = 0.5 * (1.0 + 5f64.sqrt());
    (0..n)
        .map(|i| ((i + 1) as f64 * phi).fract() + 0.1)
        .collect()
}

/// One propagator of the state, and optionally of a separation vector.
pub(crate) enum Propagator<'a, S: ?Sized> {
    /// The state only.
    State { rk: Rk4, y: Vec<f64> },
    /// State and tangent vector, stored as `z = (y, v)`.
    Tangent {
        rk_state: Rk4,
        rk: Rk4,
        var: Variational<'a, S>,
        z: Vec<f64>,
        active: bool,
    },
    /// Reference `y` and companion `yp = y + d`.
    TwoTrajectory {
        rk: Rk4,
        y: Vec<f64>,
        yp: Vec<f64>,
        active: bool,
        d0: f64,
    },
}

/// Checks the options against the dimension `n` and returns the unit initial
/// direction in the weighted norm.
pub(crate) fn initial_direction(n: usize, opts: &ExponentOptions) -> Result<Vec<f64>> {
    if let Some(w) = &opts.weights {
        if w.len() != n {
            return Err(Error::invalid(
                "weights",
                w.len(),
                format!("one weight per state variable ({n})"),
            ));
        }
        if let Some(x) = w.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
            return Err(Error::invalid(
                "weights",
                x,
                "every weight must be finite and positive",
            ));
        }
    }
    let mut e = match &opts.initial_direction {
        Some(d) => {
            if d.len() != n {
                return Err(Error::invalid(
                    "initial_direction",
                    d.len(),
                    format!("one entry per state variable ({n})"),
                ));
            }
            d.clone()
        }
        None => default_direction(n),
    };
    let norm = weighted_norm(&e, opts.weights.as_deref());
    if !(norm.is_finite() && norm > 0.0) {
        return Err(Error::invalid(
            "initial_direction",
            norm,
            "must be a finite, non-zero vector",
        ));
    }
    e.iter_mut().for_each(|x| *x /= norm);
    Ok(e)
}

impl<'a, S: OdeSystem + ?Sized> Propagator<'a, S> {
    /// Builds the propagator for `method` (`None`: state only) from `y0`.
    ///
    /// For the tangent method the system must provide its Jacobian; this is
    /// checked once, at `(t0, y0)`.
    pub(crate) fn new(
        sys: &'a S,
        t0: f64,
        y0: &[f64],
        method: Option<LyapunovMethod>,
        opts: &ExponentOptions,
    ) -> Result<Self> {
        let n = sys.dim();
        if y0.len() != n {
            return Err(Error::invalid(
                "initial state",
                y0.len(),
                format!("one value per state variable ({n})"),
            ));
        }
        if let Some((i, x)) = y0.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(Error::invalid(
                format!("initial state[{i}]"),
                x,
                "must be finite",
            ));
        }
        match method {
            None => Ok(Propagator::State {
                rk: Rk4::new(n),
                y: y0.to_vec(),
            }),
            Some(LyapunovMethod::Tangent) => {
                let mut jac = vec![0.0; n * n];
                if !sys.jacobian(t0, y0, &mut jac) {
                    return Err(Error::invalid(
                        "lyapunov method",
                        "tangent",
                        "the system provides no analytic Jacobian (OdeSystem::jacobian returned false); \
                         use the two-trajectory method",
                    ));
                }
                let e = initial_direction(n, opts)?;
                let mut z = Vec::with_capacity(2 * n);
                z.extend_from_slice(y0);
                z.extend_from_slice(&e);
                Ok(Propagator::Tangent {
                    rk_state: Rk4::new(n),
                    rk: Rk4::new(2 * n),
                    var: Variational::new(sys),
                    z,
                    active: false,
                })
            }
            Some(LyapunovMethod::TwoTrajectory) => {
                if !(opts.d0.is_finite() && opts.d0 > 0.0) {
                    return Err(Error::invalid(
                        "d0",
                        opts.d0,
                        "the initial separation must be finite and positive",
                    ));
                }
                initial_direction(n, opts)?;
                Ok(Propagator::TwoTrajectory {
                    rk: Rk4::new(n),
                    y: y0.to_vec(),
                    yp: y0.to_vec(),
                    active: false,
                    d0: opts.d0,
                })
            }
        }
    }

    /// The current state.
    #[inline]
    pub(crate) fn state(&self) -> &[f64] {
        match self {
            Propagator::State { y, .. } => y,
            Propagator::Tangent { z, rk_state, .. } => &z[..rk_state.dim()],
            Propagator::TwoTrajectory { y, .. } => y,
        }
    }

    /// Starts propagating the separation vector (tangent or companion) from
    /// the initial direction of `opts`, scaled to `d0` for the companion.
    pub(crate) fn activate(&mut self, opts: &ExponentOptions) -> Result<()> {
        match self {
            Propagator::State { .. } => {}
            Propagator::Tangent {
                z,
                active,
                rk_state,
                ..
            } => {
                let n = rk_state.dim();
                let e = initial_direction(n, opts)?;
                z[n..].copy_from_slice(&e);
                *active = true;
            }
            Propagator::TwoTrajectory {
                y, yp, active, d0, ..
            } => {
                let e = initial_direction(y.len(), opts)?;
                for i in 0..y.len() {
                    yp[i] = y[i] + *d0 * e[i];
                }
                *active = true;
            }
        }
        Ok(())
    }

    /// One RK4 step of size `h` from `t` (the caller keeps the clock).
    #[inline]
    pub(crate) fn step(&mut self, sys: &S, t: f64, h: f64) {
        let mut tt = t;
        match self {
            Propagator::State { rk, y } => rk.step(sys, &mut tt, y, h),
            Propagator::Tangent {
                rk_state,
                rk,
                var,
                z,
                active,
            } => {
                if *active {
                    rk.step(var, &mut tt, z, h);
                } else {
                    let n = rk_state.dim();
                    rk_state.step(sys, &mut tt, &mut z[..n], h);
                }
            }
            Propagator::TwoTrajectory {
                rk, y, yp, active, ..
            } => {
                rk.step(sys, &mut tt, y, h);
                if *active {
                    let mut tp = t;
                    rk.step(sys, &mut tp, yp, h);
                }
            }
        }
    }

    /// Benettin renormalisation: returns `ln(||d|| / d_ref)` of the current
    /// separation `d` (tangent vector with `d_ref = 1`, or companion offset
    /// with `d_ref = d0`) and rescales it back to `d_ref`. Returns `None` for
    /// the state-only propagator or before [`Propagator::activate`].
    pub(crate) fn renormalise(&mut self, weights: Option<&[f64]>) -> Option<f64> {
        match self {
            Propagator::State { .. } => None,
            Propagator::Tangent {
                z,
                active,
                rk_state,
                ..
            } => {
                if !*active {
                    return None;
                }
                let n = rk_state.dim();
                let v = &mut z[n..];
                let norm = weighted_norm(v, weights);
                v.iter_mut().for_each(|x| *x /= norm);
                Some(norm.ln())
            }
            Propagator::TwoTrajectory {
                y, yp, active, d0, ..
            } => {
                if !*active {
                    return None;
                }
                let d = match weights {
                    Some(w) => y
                        .iter()
                        .zip(yp.iter())
                        .zip(w)
                        .map(|((a, b), c)| ((b - a) * c).powi(2))
                        .sum::<f64>()
                        .sqrt(),
                    None => y
                        .iter()
                        .zip(yp.iter())
                        .map(|(a, b)| (b - a).powi(2))
                        .sum::<f64>()
                        .sqrt(),
                };
                let s = *d0 / d;
                for i in 0..y.len() {
                    yp[i] = y[i] + s * (yp[i] - y[i]);
                }
                Some((d / *d0).ln())
            }
        }
    }

    /// True when the state (and separation) are all finite.
    pub(crate) fn is_finite(&self) -> bool {
        match self {
            Propagator::State { y, .. } => y.iter().all(|x| x.is_finite()),
            Propagator::Tangent { z, .. } => z.iter().all(|x| x.is_finite()),
            Propagator::TwoTrajectory { y, yp, .. } => {
                y.iter().chain(yp.iter()).all(|x| x.is_finite())
            }
        }
    }
}
