//! # geardyn
//!
//! From a helical gear pair's design data and a fault description to its
//! time-varying mesh stiffness, nonlinear dynamic response, vibration
//! signatures and condition indicators.
//!
//! The modules follow the chain of the computation, and a module uses only
//! those before it:
//!
//! 1. [`geometry`]: the gear pair (ISO 21771 terms) and its derived geometry;
//! 2. [`profile`]: the exact rack-generated transverse tooth profile;
//! 3. [`stiffness`]: time-varying mesh stiffness, and [`fe`] its finite
//!    element verification (Gmsh and CalculiX models as text; the front end
//!    runs the tools);
//! 4. [`faults`]: root cracks and spalls in the mesh stiffness;
//! 5. [`dynamics`]: the nonlinear 6-DOF model of the pair and runs at one speed;
//! 6. [`ode`]: the ODE interface and integrators used by the dynamics and the
//!    analyses;
//! 7. [`analysis`]: sections, motion labels, Lyapunov exponents, spectra and
//!    bifurcation sweeps of any ODE system;
//! 8. [`indicators`]: condition indicators of a vibration signal (the seed
//!    paper's five with its Methods 1 and 2, time-synchronous averaging and
//!    the standard gear metrics, seeded measurement noise);
//! 9. [`studies`]: speed bifurcations and parameter (fault) evolutions of a
//!    gear model, joining the dynamics and the analyses;
//! 10. [`severity`]: the top layer, fault-severity studies: healthy and faulty
//!     runs over a list of fault sizes at one speed, every indicator against
//!     the severity, Spearman monotonicity scores and the paper's sensitivity
//!     table computed by a stated rule;
//! 11. [`orbits`]: periodic orbits by shooting, their pseudo-arclength
//!     continuation with Floquet stability and bifurcation points, and basins
//!     of attraction.
//!
//! Inside the library every quantity is in SI units (m, rad, N, kg, s);
//! conversion to the field's units (mm, deg, rpm) happens at the edges.

#![warn(missing_docs)]

pub mod analysis;
pub mod diagnose;
pub mod dynamics;
pub mod error;
pub mod faults;
pub mod fe;
pub mod geometry;
pub mod indicators;
pub mod ode;
pub mod orbits;
pub mod profile;
pub mod sensor;
pub mod severity;
pub mod stiffness;
pub mod studies;

pub use error::{Error, Result};
