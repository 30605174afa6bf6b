//! Periodic orbits of a scenario's gear pair: the rules the front ends share
//! for `continuation` and `basins` (the parameter, its scaling, the default
//! basin window).

use anyhow::Result;
use geardyn::faults::Fault;
use geardyn::orbits::{ContinuationOptions, GearFamily, OrbitFamily};

use crate::run::{scenario_model, speed_warnings, Evolution, EvolveParam};
use crate::scenario::{Scenario, ScenarioError};

/// Steps per mesh period of the orbit integrations unless given (the
/// studies' default, with at least 16 per period of the highest natural
/// frequency).
pub const DEFAULT_STEPS_PER_MESH_PERIOD: usize = 64;

/// A scenario's gear pair as an orbit family, with the parameter's axis label.
pub struct OrbitSetup<'a> {
    /// The family (speed in rpm, or a field at a fixed speed).
    pub family: GearFamily<'a>,
    /// Axis label of the parameter, with its unit.
    pub label: String,
    /// True for the pinion speed, false for a scenario field.
    pub is_speed: bool,
    /// Physical-limit warnings.
    pub warnings: Vec<String>,
}

/// The family of `scenario` with `faults`: in the pinion speed [rpm] when
/// `field` is `None`, else in the numeric scenario field `field` (a dotted
/// path) at `speed_rpm` (default the scenario's `solver.speed_rpm`). The
/// forcing period is the mesh period for a healthy pair and the pinion
/// revolution with a fault. `range` is checked here (both ends build a model).
///
/// # Errors
/// An unknown field or a value the scenario refuses, a non-positive speed.
pub fn orbit_family<'a>(
    scenario: &'a Scenario,
    faults: &[Fault],
    field: Option<&str>,
    speed_rpm: Option<f64>,
    range: (f64, f64),
    steps_per_mesh_period: Option<usize>,
) -> Result<OrbitSetup<'a>> {
    let (from, to) = range;
    if !(from.is_finite() && to.is_finite() && from != to) {
        return Err(ScenarioError(format!(
            "invalid range --from {from} --to {to}: two different finite values"
        ))
        .into());
    }
    let steps = steps_per_mesh_period.unwrap_or(DEFAULT_STEPS_PER_MESH_PERIOD);
    if !(4..=4096).contains(&steps) {
        return Err(ScenarioError(format!(
            "invalid steps_per_mesh_period = {steps}: 4 to 4096 RK4 steps per mesh period"
        ))
        .into());
    }
    let per = |z1: u32| if faults.is_empty() { 1 } else { z1 as usize };
    match field {
        None => {
            if from <= 0.0 || to <= 0.0 {
                return Err(ScenarioError(format!(
                    "invalid speed range {from}..{to} rpm: both ends must be positive"
                ))
                .into());
            }
            let warnings = speed_warnings(scenario, &[from, to])?;
            let (model, _) = scenario_model(scenario, faults, from)?;
            let z1 = model.params().pinion_teeth;
            let mut family = GearFamily::speed(model, per(z1));
            family.steps_per_mesh_period = steps;
            family.system(to)?;
            Ok(OrbitSetup {
                family,
                label: "pinion speed [rpm]".into(),
                is_speed: true,
                warnings,
            })
        }
        Some(path) => {
            let speed = speed_rpm.unwrap_or(scenario.solver.speed_rpm);
            let evo = Evolution::new(
                scenario,
                EvolveParam::Field(path.to_string()),
                faults.to_vec(),
                &[from, to],
                speed,
            )?;
            let warnings = evo.warnings.clone();
            let z1 = evo.model_at(from)?.params().pinion_teeth;
            evo.model_at(to)?;
            let family = GearFamily::new(Box::new(move |v| evo.model_at(v)), per(z1), steps, 16);
            Ok(OrbitSetup {
                family,
                label: format!("{path} (at {speed} rpm)"),
                is_speed: false,
                warnings,
            })
        }
    }
}

/// Continuation settings scaled to the range `from..to` (width `w`): the
/// arclength's parameter scale `w / 9` (1000 rpm over 1000..10000 rpm), at
/// most `w / 180` per step (50 rpm there) and the bifurcation points located
/// to `1e-6 w` (0.009 rpm there); Newton to 1e-10; branch switching at
/// period doublings to `switch_depth` levels.
pub fn continuation_options(from: f64, to: f64, switch_depth: usize) -> ContinuationOptions {
    let w = (to - from).abs();
    ContinuationOptions {
        parameter_scale: w / 9.0,
        max_parameter_step: w / 180.0,
        locate_tol: 1e-6 * w,
        switch_depth,
        ..ContinuationOptions::default()
    }
}

/// The default basin window at the model's static state: delta from `-b`
/// to `2 delta_s + b` \[m\] (both contact sides and the gap, centred on the
/// static deflection `delta_s`), its rate within `+-b omega_m` \[m/s\] (the
/// half backlash at the mesh frequency; `b` is the length scale when the
/// backlash is zero).
pub fn default_basin_window(setup: &OrbitSetup<'_>, parameter: f64) -> Result<[(f64, f64); 2]> {
    let sys = setup.family.system(parameter)?;
    let model = sys.sys.model();
    let b = model.length_scale();
    let ds = model.delta(0.0, &model.static_state());
    let rate = b * model.mesh_frequency();
    Ok([(-b, 2.0 * ds + b), (-rate, rate)])
}
