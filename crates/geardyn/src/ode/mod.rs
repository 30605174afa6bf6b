//! Ordinary differential equations: the system interface and integrators.
//!
//! A system is anything that implements [`OdeSystem`]: a state dimension and a
//! right-hand side `dy/dt = f(t, y)` written into a caller-owned buffer. The
//! integrators own their scratch buffers, so a step allocates nothing.
//!
//! - [`Rk4`]: the classic fixed-step fourth-order Runge-Kutta method
//!   (Butcher tableau 0, 1/2, 1/2, 1 with weights 1/6, 1/3, 1/3, 1/6;
//!   Hairer, Norsett and Wanner, *Solving ODEs I*, sec. II.1), the integrator
//!   of the seed paper; [`rk4_step`] is the same step on stack arrays for
//!   systems whose dimension is known at compile time, and
//!   [`rk4_step_forced`] the same again for a [`ForcedSystem`], evaluating
//!   its time-only part once per distinct time.
//! - [`integrate_adaptive`]: embedded Dormand-Prince pairs (DOPRI5, DOP853)
//!   with error control, from the `differential-equations` crate, to
//!   cross-check the fixed-step results.

mod adaptive;
pub mod lanes;
mod rk4;

pub use self::adaptive::{integrate_adaptive, AdaptiveMethod, AdaptiveParams, AdaptiveStats};
pub use self::rk4::{rk4_step, rk4_step_forced, Rk4};

/// A first-order system of ordinary differential equations `dy/dt = f(t, y)`.
pub trait OdeSystem {
    /// Number of state variables.
    fn dim(&self) -> usize;

    /// Writes `f(t, y)` into `dydt` (both of length [`OdeSystem::dim`]).
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]);

    /// Writes the Jacobian `df/dy` at `(t, y)` into `jac`, row-major
    /// (`jac[i * dim + j] = d f_i / d y_j`), and returns `true`; systems
    /// without an analytic Jacobian keep the default, which returns `false`.
    fn jacobian(&self, _t: f64, _y: &[f64], _jac: &mut [f64]) -> bool {
        false
    }

    /// The right-hand side of the variational equations in one call: writes
    /// `f(t, y)` into `dydt` and the Jacobian-vector product `J(t, y) v` into
    /// `jv` and returns `true`. A system whose Jacobian has structure (the
    /// gear model's is a rank-one update of a diagonal, so `J v` costs
    /// `O(n)` instead of `O(n^2)`, and the forcing is evaluated once for
    /// both) implements it; the default returns `false`, and the tangent
    /// Lyapunov method then forms `J v` from [`OdeSystem::rhs`] and the
    /// dense [`OdeSystem::jacobian`]. Both must give the same `J v`.
    fn rhs_tangent(
        &self,
        _t: f64,
        _y: &[f64],
        _v: &[f64],
        _dydt: &mut [f64],
        _jv: &mut [f64],
    ) -> bool {
        false
    }
}

/// A system whose right-hand side splits into a part that depends on time
/// only and a part that depends on the state, `f(t, y) = g(p(t), y)` (a
/// forced system: the forcing `p(t)` is, for the gear model, the mesh
/// stiffness and the transmission error).
///
/// RK4 needs `p` at `t`, `t + h/2` (twice) and `t + h`, and the end of one
/// step is the start of the next, so [`rk4_step_forced`] evaluates it twice
/// per step rather than four times; the results are those of [`rk4_step`]
/// as long as `rhs_forced(&forcing(t), y, dydt)` is what `rhs(t, y, dydt)`
/// computes (implement `rhs` that way).
pub trait ForcedSystem: OdeSystem {
    /// The time-only part `p(t)`.
    type Forcing: Copy;

    /// `p(t)`.
    fn forcing(&self, t: f64) -> Self::Forcing;

    /// Writes `g(p, y)` into `dydt` (both of length [`OdeSystem::dim`]).
    fn rhs_forced(&self, p: &Self::Forcing, y: &[f64], dydt: &mut [f64]);
}

impl<S: OdeSystem + ?Sized> OdeSystem for &S {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        (**self).rhs(t, y, dydt)
    }
    fn jacobian(&self, t: f64, y: &[f64], jac: &mut [f64]) -> bool {
        (**self).jacobian(t, y, jac)
    }
}
