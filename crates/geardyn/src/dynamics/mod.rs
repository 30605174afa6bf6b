//! The nonlinear 6-DOF dynamics of a helical gear pair.
//!
//! The seed paper's lumped-mass model (sec. 2): translations y (along the
//! transverse line of action) and z (axial) and the rotation of pinion and
//! gear on their bearings, coupled by one mesh element with time-varying
//! stiffness `K(theta)`, backlash, mesh damping and a harmonic transmission
//! error, driven by balanced input and load torques. The form implemented
//! is the physically consistent one of `shared/seed/NOTES.md` ("Dynamics"):
//! one projection vector `v` gives both the dynamic transmission error
//! `delta = v . q - e_p(t)` and the generalized mesh forces `-v_i F`.
//!
//! - [`DynamicsParams`]: masses, inertias, bearings, backlash, damping
//!   ratio, transmission error and load, in SI units, validated;
//! - [`GearDynamics`]: the model at one speed; an [`OdeSystem`](crate::ode::OdeSystem)
//!   of 12 dimensionless states (time `tau = omega_n t`, displacements over
//!   the half backlash, the paper's dimensionless form) with an analytic
//!   Jacobian, and conversions of everything to SI;
//! - [`RelativeDynamics`]: the same model in the relative rotation
//!   `P1 - P2` (10 states, no rigid-body mode), for Lyapunov exponents;
//! - [`simulate`]: one run at one speed, transient discarded by a settling
//!   test, a recorded [`Trajectory`] and its [`Summary`];
//! - [`Rk4Benchmark`]: the fixed case of the RK4 step benchmark.
//!
//! # Example
//! ```
//! use geardyn::dynamics::{rpm_to_rad_s, simulate, DynamicsParams, GearDynamics, SimulationParams};
//! use geardyn::geometry::GearPair;
//! use geardyn::stiffness::{MeshStiffness, StiffnessFitKind};
//!
//! let pair = GearPair::seed_paper();
//! let params = DynamicsParams::seed_paper(&pair);
//! // A constant 1e9 N/m over the revolution (use the computed K(theta) in practice).
//! let k = MeshStiffness::constant(1e9, 29, 29 * 64)?;
//! let model = GearDynamics::new(params, &k, StiffnessFitKind::Linear, rpm_to_rad_s(3000.0))?;
//! let sim = SimulationParams { record_revolutions: 2, ..SimulationParams::default() };
//! let run = simulate(&model, &sim)?;
//! assert!(run.settling.settled);
//! // Drive-side contact throughout: the mean deflection is b + F_s / k to within the TE response.
//! let static_um = (params.half_backlash + params.static_mesh_force() / 1e9) * 1e6;
//! assert!((run.summary.dte_mean_um - static_um).abs() < 1e-3 * static_um);
//! println!("{}", run.summary);
//! # Ok::<(), geardyn::Error>(())
//! ```
//!
//! # Contact regime and the sign of the force
//! [`ImpactState`] is decided by the dynamic transmission error against
//! the half backlash (equivalently by the sign of the elastic force
//! `K f(delta)`), not by the sign of the total force: the mesh damping
//! `c_m delta_dot` acts across the gap as the paper writes `F`, so `F` can be
//! negative for a moment after the teeth separate without any back-side
//! contact (the nonlinear seed case at 5000 rpm: `F_min` = -2.4 kN,
//! single-sided).
//!
//! # Step size of the fixed-step RK4
//! [`DEFAULT_POINTS_PER_MESH_PERIOD`] = 256 comes from the study in
//! `tests/dynamics/convergence.rs` (`step_size_study`): the nonlinear seed
//! case (Table 3, backlash, a stepped double/triple-contact stiffness with
//! 64 samples per mesh period, linear interpolation), RK4 against DOPRI5 at
//! rtol 1e-10 (step limit 1/64 mesh period), largest relative error of DTE
//! RMS, maximum and minimum mesh force (the latter over the maximum):
//!
//! | points / mesh period | 5000 rpm | 10000 rpm |
//! |---:|---:|---:|
//! | 32   | 7.5e-4 | 1.0e-3 |
//! | 64   | 2.4e-4 | 4.3e-6 |
//! | 128  | 3.1e-5 | 8.3e-7 |
//! | 256  | 7.6e-6 | 5.2e-7 |
//! | 512  | 4.0e-6 | 1.2e-7 |
//! | 1024 | 5.1e-7 | 9.5e-8 |
//!
//! The convergence is below fourth order (the stiffness ramps and the
//! backlash switching make the right-hand side non-smooth); 256 points keep
//! every error under 1e-5 and give four steps to each ramp of a curve
//! sampled at 64 points per mesh period. At very low speed a second rule
//! ([`Integrator::Rk4`]) keeps the step below a fraction of the highest
//! natural period. The smooth case shows RK4's fourth order (observed
//! 4.11, 4.06, 4.03 from 48 to 384 points per mesh period).
//!
//! # References
//! - The seed paper, sec. 2 (dynamic equations, backlash function, mesh
//!   damping, transmission error, dimensionless form) and Table 3.
//! - `shared/seed/NOTES.md`, "Dynamics": signs, damping formula, inertias,
//!   half backlash, load.
//! - A. Kahraman, R. Singh, "Non-linear dynamics of a spur gear pair",
//!   J. Sound Vib. 142 (1990) 49-75: the dead-zone mesh element and its
//!   dimensionless form.

mod benchmark;
mod lanes;
mod model;
mod params;
mod relative;
mod simulate;

pub use self::benchmark::{Rk4Benchmark, Rk4LaneBenchmark, BENCHMARK_RPM, LANE_BENCHMARK_RPM};
pub use self::lanes::{GearLanes, LaneClock, LaneExcitation, TANGENT_STATES};
pub use self::model::{
    Energy, GearDynamics, LinearMatrices, MeshExcitation, DOF, FALLBACK_LENGTH_SCALE, STATES,
};
pub use self::params::{
    hollow_cylinder_inertia, AxialSign, BearingParams, DampingGap, DampingStiffness,
    DynamicsParams, TeProjection,
};
pub use self::relative::{RelativeDynamics, RELATIVE_STATES};
pub use self::simulate::{
    check_rk4_steps, rk4_points_per_mesh_period, rpm_to_rad_s, simulate, summarize, ImpactState,
    InitialState, Integrator, SettlingParams, SettlingReport, SimulationParams, Summary,
    Trajectory, DEFAULT_POINTS_PER_MESH_PERIOD, DEFAULT_POINTS_PER_NATURAL_PERIOD,
    DIVERGENCE_LIMIT, MAX_DAMPED_STEP, MAX_RK4_STEPS,
};
