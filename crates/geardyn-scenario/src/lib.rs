//! geardyn's scenario model, shared by its front ends (the `geardyn` CLI and
//! the Python package): one copy of every rule that sits between a user's
//! input and the library.
//!
//! - [`Scenario`]: the TOML scenario file with units in the key names, its
//!   defaults and its validation, converted to the library's SI types;
//!   [`Scenario::field`] and [`Scenario::with_fields`] read and set fields by
//!   dotted path.
//! - [`faults`]: crack and spall tables and `key=value` flags in field units
//!   (mm, deg) to the library's faults, and the growing fault of a severity
//!   study ([`faults::SeverityModel`]).
//! - [`run`]: the runs built from a scenario (stiffness by either model with
//!   one summary, simulation, speed and parameter studies, the geometry
//!   summary), so that both front ends compute the same numbers to the bit;
//!   [`severity`]: the indicators against a fault's size;
//!   [`sensor`], [`recording`] and [`diagnose`]: the `[sensor]` housing,
//!   recording files (WAV, CSV, NPY with a JSON sidecar), synthetic
//!   recordings and the diagnosis with its cached signature library.
//! - [`is_input_error`]: which errors are the user's input (CLI exit code 2,
//!   a Python `ValueError`).

pub mod basin_store;
pub mod diagnose;
pub mod faults;
mod field;
pub mod heldout;
pub mod limits;
pub mod orbits;
pub mod readings;
pub mod recording;
pub mod run;
pub mod scenario;
pub mod sensor;
pub mod severity;
pub mod sweep;
pub mod synth;

pub use field::FieldValue;
pub use scenario::{Scenario, ScenarioError, BUILTIN_TOML};
pub use sweep::store::write_atomic;

/// Is this error the user's input (a scenario or argument value out of range,
/// a malformed file) rather than a failure of the computation?
pub fn is_input_error(e: &anyhow::Error) -> bool {
    e.chain().any(is_input_cause)
}

/// [`is_input_error`] for one error of a chain.
pub fn is_input_cause(c: &(dyn std::error::Error + 'static)) -> bool {
    c.downcast_ref::<ScenarioError>().is_some()
        || matches!(
            c.downcast_ref::<geardyn::Error>(),
            Some(geardyn::Error::InvalidInput { .. } | geardyn::Error::Geometry(_))
        )
}
