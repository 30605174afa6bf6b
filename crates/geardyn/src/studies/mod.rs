//! Gear studies: how the motion of a gear pair changes with speed and with
//! a parameter (a fault size, any model input).
//!
//! This layer joins [`crate::dynamics`] (the 6-DOF model, integrated in its
//! relative rotation, [`crate::dynamics::RelativeDynamics`]) and
//! [`crate::analysis`] (sections, labels, exponents, spectra). It does no
//! I/O: results are [`serde::Serialize`] structs, and progress and
//! cancellation go through [`Hooks`].
//!
//! # Tour
//! - [`StudyParams`], [`SectionClock`]: step, transient, record, section
//!   clock (mesh period, or pinion revolution for a pinion fault), exponent,
//!   classification, and the mode ([`crate::analysis::SweepMode`]).
//! - [`run_case`], [`CaseResult`]: one model at one speed: the section of
//!   `(delta, delta_dot)`, the label with its evidence, the largest Lyapunov
//!   exponent (tangent method, Benettin renormalisation once per period),
//!   the min and max mesh force and DTE and the impact state over the
//!   record (every RK4 step by default).
//! - [`speed_bifurcation`], [`speed_bifurcation_up_down`], [`speed_grid`]:
//!   any speed list, independent (parallel, thread-count independent) or by
//!   continuation up and down.
//! - [`parameter_evolution`], [`fault_evolution`]: the same outputs against
//!   a parameter at a fixed speed; a fault enters as a closure
//!   `Fn(f64) -> Result<MeshStiffness>` (crack percentage, spall length).
//! - [`detail_run`], [`DetailRun`]: the time signals, phase trajectory and
//!   spectrum behind one case.
//!
//! # Why the reduced model
//! The full model keeps both rotations and so a rigid-body mode (zero
//! eigenvalue pair); the largest exponent of a periodic response computed on
//! it reads 0. On the 10-state relative system it is negative, the decay
//! rate of the slowest vibration mode, and the period/quasi-periodic/chaotic
//! decision by the exponent's sign works.
//!
//! # Sweep settings
//! The defaults of [`StudyParams`] (64 RK4 steps per mesh period,
//! 600 mesh periods of transient, 200 section points) come from the step
//! and settling studies in `tests/studies/settings.rs` on the seed pair,
//! against 256 steps and 6000 mesh periods of transient.

mod bifurcation;
mod detail;
mod evolution;
mod lanes;
mod params;
mod run;

pub use self::bifurcation::{
    speed_bifurcation, speed_bifurcation_on, speed_bifurcation_up_down, speed_grid,
};
pub use self::detail::{detail_run, DetailRun};
pub use self::evolution::{fault_evolution, parameter_evolution};
pub use self::params::{SectionClock, StudyParams};
pub use self::run::{
    run_case, run_cases_batched, CaseExponent, CaseResult, Hooks, Study, StudyEngine, UpDownStudy,
};
