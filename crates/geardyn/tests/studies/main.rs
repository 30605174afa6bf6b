//! Verification of the gear studies (issue 6): the reduced model against the
//! full one, exponents of periodic responses, thread-count independence, and
//! the step and settling studies behind the sweep defaults.

mod common;
mod lanes;
mod relative;
mod settings;
mod sweep;
