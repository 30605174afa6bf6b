//! Faults at the CLI edge: the `--crack` and `--spall` flags. Parsing,
//! conversion to the library's faults and the growing fault of a severity
//! study are the scenario crate's ([`geardyn_scenario::faults`]), shared
//! with the Python package.

pub use geardyn_scenario::faults::*;
pub use geardyn_scenario::run::mesh_stiffness;

use geardyn::faults::Fault;
use geardyn_scenario::ScenarioError;

/// The `--crack` / `--spall` flags of the commands that take faults.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct FaultFlags {
    /// A root crack, added to the scenario's [[fault]] tables (repeatable):
    /// q0_mm=8,qe_mm=0,lc_mm=75,angle_deg=60[,tooth=0,gear=pinion,shape=non_through|through|tabulated].
    #[arg(long, value_name = "KEY=VALUE,...")]
    pub crack: Vec<String>,
    /// A spall, added to the scenario's [[fault]] tables (repeatable):
    /// length_mm=35,width_mm=4,depth_mm=1.2,start_mm=49.76[,tooth=0,gear=pinion].
    #[arg(long, value_name = "KEY=VALUE,...")]
    pub spall: Vec<String>,
}

impl FaultFlags {
    /// The scenario's faults plus the flags'.
    pub fn faults(
        &self,
        scenario: &crate::scenario::Scenario,
    ) -> Result<Vec<Fault>, ScenarioError> {
        from_scenario_and_flags(scenario, &self.crack, &self.spall)
    }
}
