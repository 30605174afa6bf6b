//! Verification of the 6-DOF dynamics (issue 5): conservation, linear
//! response, statics, convergence of the integrators, errors.
//!
//! Until the real stiffness module is merged, the nonlinear cases use
//! [`common::contact_pattern`], a piecewise-constant double/triple-contact
//! stiffness of the seed pair's size.

mod common;
mod convergence;
mod damping;
mod energy;
mod errors;
mod lanes;
mod linear;
mod model;
mod statics;
