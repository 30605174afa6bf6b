//! What a sensor on the gearbox housing measures.
//!
//! - [`HousingPath`]: the transfer path from the bearing forces of both
//!   gears ([`bearing_forces`]) to an acceleration at a housing point, a
//!   linear modal model whose modes, damping ratios and gains the scenario
//!   sets ([`HousingPath::default`] documents the default);
//! - [`ForceOrders`]: a steady run's bearing forces as Fourier series in the
//!   pinion angle, and the housing acceleration's orders through a path;
//! - [`synthesize`]: a synthetic [`Recording`] (acceleration with
//!   measurement noise at a chosen SNR, a slow speed drift and fluctuation,
//!   and a tacho channel) for tests of a diagnosis.

mod housing;
mod orders;
mod recording;

pub use self::housing::{
    bearing_forces, HousingMode, HousingPath, BEARING_FORCES, BEARING_FORCE_NAMES,
};
pub use self::orders::{revolution_from_orders, ForceOrders};
pub use self::recording::{
    synthesize, Recording, RecordingSettings, SpeedProfile, BLOCK, TACHO_HIGH_V,
};
