//! Speed bifurcation of a gear model.

use crate::analysis::SweepMode;
use crate::dynamics::{rpm_to_rad_s, GearDynamics};
use crate::error::{Error, Result};

use super::params::StudyParams;
use super::run::{run_cases, run_cases_on, Hooks, Study, StudyEngine, UpDownStudy};

/// Checks a speed list [rpm]: non-empty, every speed finite and positive.
fn check_speeds(speeds_rpm: &[f64]) -> Result<()> {
    if speeds_rpm.is_empty() {
        return Err(Error::invalid("speeds_rpm", 0, "at least one speed"));
    }
    if let Some(s) = speeds_rpm.iter().find(|s| !(s.is_finite() && **s > 0.0)) {
        return Err(Error::invalid(
            "speeds_rpm",
            s,
            "every speed must be finite and positive [rpm]",
        ));
    }
    Ok(())
}

/// The model at `rpm`.
fn at_speed(model: &GearDynamics, rpm: f64) -> Result<GearDynamics> {
    let mut m = model.clone();
    m.set_speed(rpm_to_rad_s(rpm))?;
    Ok(m)
}

/// Speed bifurcation of `model` over `speeds_rpm` (any list) in the mode of
/// `params` (see [`run_cases`](super::run_case) for one case): per speed the
/// section of delta and its rate, the label, the largest exponent, the force
/// and DTE extremes and the impact state. Independent runs start from the
/// static equilibrium and run in parallel; a continuation runs the list in
/// order, each speed from the previous final state.
///
/// # Errors
/// An empty or invalid speed list, invalid settings.
pub fn speed_bifurcation(
    model: &GearDynamics,
    speeds_rpm: &[f64],
    params: &StudyParams,
    hooks: Hooks<'_>,
) -> Result<Study> {
    speed_bifurcation_on(model, speeds_rpm, params, hooks, StudyEngine::Lanes)
}

/// [`speed_bifurcation`] with the engine `engine` for the independent runs
/// ([`StudyEngine::Lanes`], the default, or the scalar reference, for
/// comparisons: both give the same study).
///
/// # Errors
/// As [`speed_bifurcation`].
pub fn speed_bifurcation_on(
    model: &GearDynamics,
    speeds_rpm: &[f64],
    params: &StudyParams,
    hooks: Hooks<'_>,
    engine: StudyEngine,
) -> Result<Study> {
    check_speeds(speeds_rpm)?;
    run_cases_on(
        speeds_rpm,
        &|rpm| at_speed(model, rpm),
        None,
        params,
        hooks,
        false,
        engine,
    )
}

/// Continuation up the speed list from the static equilibrium, then down
/// from the up leg's final state (the `mode` of `params` is ignored): where
/// two attractors coexist the legs differ (hysteresis, jumps).
///
/// # Errors
/// As [`speed_bifurcation`].
pub fn speed_bifurcation_up_down(
    model: &GearDynamics,
    speeds_rpm: &[f64],
    params: &StudyParams,
    hooks: Hooks<'_>,
) -> Result<UpDownStudy> {
    check_speeds(speeds_rpm)?;
    let p = StudyParams {
        mode: SweepMode::Continuation,
        ..params.clone()
    };
    let build = |rpm| at_speed(model, rpm);
    let up = run_cases(speeds_rpm, &build, None, &p, hooks, false)?;
    let start = up
        .cases
        .iter()
        .max_by(|a, b| a.parameter.total_cmp(&b.parameter))
        .filter(|_| up.complete)
        .map(|c| c.final_state.clone());
    let down = if up.complete {
        run_cases(speeds_rpm, &build, start.as_deref(), &p, hooks, true)?
    } else {
        Study {
            mode: SweepMode::Continuation,
            reversed: true,
            complete: false,
            params: p.clone(),
            cases: Vec::new(),
        }
    };
    Ok(UpDownStudy { up, down })
}

/// Most values of a speed (or parameter) grid: a million cases is hours of
/// work on any machine, more is a mistyped step.
pub const MAX_GRID_POINTS: usize = 1_000_000;

/// Evenly spaced speeds `from, from + step, ..., <= to` \[rpm\] (the end is
/// included when it lies on the grid to within 1e-9 of a step).
///
/// # Errors
/// A step that is not positive, an end below the start, a non-finite value.
pub fn speed_grid(from: f64, to: f64, step: f64) -> Result<Vec<f64>> {
    if !(from.is_finite() && to.is_finite() && step.is_finite()) {
        return Err(Error::invalid(
            "speed grid",
            format!("{from}..{to} step {step}"),
            "finite numbers",
        ));
    }
    if step <= 0.0 {
        return Err(Error::invalid("step", step, "a positive speed step [rpm]"));
    }
    if to < from {
        return Err(Error::invalid(
            "to",
            to,
            format!("at least the start speed {from} rpm"),
        ));
    }
    let intervals = ((to - from) / step + 1e-9).floor();
    if intervals >= MAX_GRID_POINTS as f64 {
        return Err(Error::invalid(
            "speed grid",
            format!("{from}..{to} step {step} ({intervals:.3e} values)"),
            format!("at most {MAX_GRID_POINTS} values: a larger step or a narrower range"),
        ));
    }
    let n = intervals as usize;
    Ok((0..=n).map(|i| from + i as f64 * step).collect())
}
