//! Nonlinear analysis of periodically forced systems: sections, motion
//! labels, Lyapunov exponents, spectra and bifurcation sweeps.
//!
//! This layer knows an [`OdeSystem`](crate::ode::OdeSystem) (and the
//! [`Rk4`](crate::ode::Rk4) integrator), never a gear: a dynamic model plugs
//! in by implementing `OdeSystem`, with its analytic `jacobian` for the
//! tangent-space exponent.
//!
//! # Tour
//!
//! - **Sections** ([`stroboscopic_section`], [`SectionParams`],
//!   [`Observable`], [`Components`], [`ObserveFn`], [`Section`]): the
//!   stroboscopic map `y(t0 + kT) -> y(t0 + (k+1)T)` sampled once per period
//!   `T` of an observable `g(t, y)`, integrated with RK4 at `h = T / m` so
//!   that every section time is a step end.
//! - **Lyapunov exponent** ([`largest_lyapunov`], [`lyapunov_tangent`],
//!   [`lyapunov_two_trajectory`], [`LyapunovParams`], [`LyapunovEstimate`]):
//!   `lambda_1 = lim (1/t) ln ||d(t)|| / ||d(0)||` by Benettin's
//!   renormalisation, `lambda_1 ~ (1 / K tau) sum_k ln ||d_k||`, with the
//!   separation `d` from the variational equations `dv/dt = J v` or from a
//!   companion trajectory (Benettin, Galgani, Giorgilli and Strelcyn 1980,
//!   *Meccanica* 15:9; Wolf et al. 1985, *Physica D* 16:285). Standard error
//!   by batch means.
//! - **Classification** ([`classify`], [`ClassifyParams`],
//!   [`Classification`], [`MotionLabel`]): period-n when the section repeats
//!   after n iterates, `max_k ||s_{k+n} - s_k|| <= rel_tol` in scaled units;
//!   otherwise chaotic when `lambda_1 T` is positive beyond a band, and
//!   quasi-periodic when it is about zero and the Grassberger-Procaccia
//!   correlation dimension says "a curve" (`D2 <= 1.5`).
//! - **Spectrum** ([`amplitude_spectrum`], [`Spectrum`], [`Window`],
//!   [`Peak`], [`Sidebands`]): `A_k = c_k |X_k| / sum w_n` from the real FFT,
//!   so that a sine of amplitude `A` reads `A`; axis in Hz or in orders;
//!   peaks; sidebands at `f_m +- k f_s`.
//! - **Sweeps** ([`sweep`], [`sweep_up_down`], [`SweepParams`],
//!   [`SweepCase`], [`SweepPoint`], [`Sweep`]): per parameter the section,
//!   the label, the exponent and a caller's summary of the run; parallel and
//!   thread-count independent from one initial state, or sequential
//!   continuation up and down for hysteresis.
//!
//! # References
//!
//! - G. Benettin, L. Galgani, A. Giorgilli, J.-M. Strelcyn (1980), Lyapunov
//!   characteristic exponents for smooth dynamical systems and for
//!   Hamiltonian systems; a method for computing all of them, *Meccanica*
//!   15:9-20 and 21-30.
//! - A. Wolf, J. B. Swift, H. L. Swinney, J. A. Vastano (1985), Determining
//!   Lyapunov exponents from a time series, *Physica D* 16:285-317.
//! - P. Grassberger, I. Procaccia (1983), Measuring the strangeness of strange
//!   attractors, *Physica D* 9:189-208.
//! - G. Heinzel, A. Rudiger, R. Schilling (2002), Spectrum and spectral
//!   density estimation by the Discrete Fourier transform (DFT), including a
//!   comprehensive list of window functions, Max Planck Institute report.
//! - J. Guckenheimer, P. Holmes (1983), *Nonlinear Oscillations, Dynamical
//!   Systems, and Bifurcations of Vector Fields*, Springer.

mod classify;
mod lyapunov;
mod propagate;
mod section;
mod spectrum;
mod sweep;

pub use self::classify::{classify, Classification, ClassifyParams, ExponentEvidence, MotionLabel};
pub use self::lyapunov::{
    largest_lyapunov, lyapunov_tangent, lyapunov_two_trajectory, ExponentOptions, LyapunovEstimate,
    LyapunovMethod, LyapunovParams,
};
pub(crate) use self::lyapunov::{non_finite, GrowthAccumulator};
pub(crate) use self::propagate::{initial_direction, weighted_norm};
pub use self::section::{
    stroboscopic_section, Components, Observable, ObserveFn, Section, SectionParams, SectionRun,
    Trajectory,
};
pub use self::spectrum::{
    amplitude_spectrum, Peak, PeakParams, Sidebands, SpectralLine, Spectrum, Window,
};
pub(crate) use self::sweep::point_of_run;
pub use self::sweep::{
    sweep, sweep_up_down, Extremes, Sweep, SweepCase, SweepMode, SweepParams, SweepPoint, UpDown,
};
