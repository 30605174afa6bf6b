//! Periodic orbits of periodically forced systems: shooting, pseudo-arclength
//! continuation, Floquet stability, bifurcation points and basins of
//! attraction.
//!
//! The brute-force sweep of [`crate::analysis::sweep`] shows the motions a
//! run happens to settle on. The tools here follow a periodic orbit through
//! its stable and unstable stretches:
//!
//! - [`flow`]: the stroboscopic map and its monodromy matrix (RK4 on the
//!   variational equations), with the crossings of the backlash surfaces
//!   located;
//! - [`shooting`]: Newton's method on the map (a period-`k` orbit as a fixed
//!   point of `P^k`);
//! - [`floquet`]: multipliers, stability and test functions;
//! - [`continuation`]: pseudo-arclength continuation in a parameter with
//!   step control, fold, period-doubling and Neimark-Sacker detection and
//!   location, and branch switching at a period doubling;
//! - [`basins`]: a grid of initial states labelled by the attractor each
//!   settles on, in parallel;
//! - [`systems`]: the families this works on (the gear pair in speed or
//!   any parameter; the Duffing oscillator and the single-degree-of-freedom
//!   spur pair with backlash of Kahraman and Singh (1990), which validate it).

pub mod basins;
pub mod continuation;
pub mod floquet;
pub mod flow;
pub mod shooting;
pub mod systems;

pub use basins::{basins, Attractor, BasinHooks, BasinMap, BasinOptions, RowHook, StartOutcome};
pub use continuation::{
    continue_branch, diagram, BifurcationKind, BifurcationPoint, Branch, BranchPoint,
    ContinuationOptions, Diagram, StopReason,
};
pub use floquet::{multipliers, test_values, Multiplier, TestValues};
pub use flow::{FlowOptions, FlowWork, Switching};
pub use shooting::{map, shoot, NewtonOptions, PeriodicOrbit};
pub use systems::{Duffing, GearFamily, GearOrbitSystem, KahramanSingh, OrbitFamily};
