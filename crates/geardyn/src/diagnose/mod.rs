//! Diagnosis of a measured housing vibration: order tracking, the
//! time-synchronous average, and a model-based estimate of the fault type,
//! its size and how sure that is.
//!
//! - [`pulse_times`], [`angle_from_pulses`]: the shaft angle of every sample
//!   from a tacho (computed order tracking), with missing and extra pulses
//!   refused; [`refine_speed`] for a recording without tacho at a constant
//!   speed;
//! - [`MeasuredOrders`]: the TSA's orders and the noise left on them;
//! - [`SignatureLibrary`]: simulated bearing forces of the healthy pair, of
//!   cracks and of spalls at one speed ([`Signature`], [`FaultType`]);
//! - [`estimate`]: the match with the transfer path's gain and phase per
//!   mesh harmonic, the fault's angle and the noise level as nuisance
//!   parameters, and the posterior over type and severity ([`Estimate`]);
//! - [`calibrate_discrepancy`]: the model discrepancy's factor from the
//!   library's own signatures through perturbed housings.
//!
//! The scenario crate builds the library from a scenario and caches it; the
//! front ends read files and write the summary.

mod calibrate;
mod estimate;
mod library;
mod measured;
mod tacho;

pub use self::calibrate::{
    calibrate_discrepancy, perturbed_housings, CalibrationTrial, DiscrepancyCalibration,
    MAX_DISCREPANCY_FACTOR,
};
pub use self::estimate::{
    estimate, CandidateFit, DiscrepancyPooling, Estimate, EstimateSettings, Probabilities,
    SeverityEstimate,
};
pub use self::library::{FaultType, Signature, SignatureLibrary};
pub use self::measured::{MeasuredOrders, MIN_REVOLUTIONS};
pub use self::tacho::{
    angle_from_pulses, pulse_times, refine_speed, ShaftAngle, MISSING_PULSE_RATIO,
};
