//! One case of a study (a model at one speed and parameter), and the drivers
//! that run a list of cases independently (parallel) or by continuation.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::analysis::{
    sweep, Classification, ClassifyParams, LyapunovMethod, MotionLabel, ObserveFn, SectionParams,
    SectionRun, SweepCase, SweepMode, SweepParams, SweepPoint, Trajectory,
};
use crate::dynamics::{
    summarize, GearDynamics, ImpactState, RelativeDynamics, Summary, RELATIVE_STATES,
};
use crate::error::Result;

use super::params::StudyParams;
use crate::ode::lanes::{lane_isa, LANES};

/// The largest Lyapunov exponent of a case, in SI and per section period.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CaseExponent {
    /// `lambda_1` [1/s].
    pub per_second: f64,
    /// Its batch-means standard error [1/s].
    pub std_error_per_second: f64,
    /// `lambda_1 T` for the section period `T` [-] (the log of the largest
    /// multiplier per period).
    pub per_period: f64,
}

/// The result of one case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// The study's parameter (the speed in rpm for a speed bifurcation).
    pub parameter: f64,
    /// Pinion speed \[rpm\].
    pub speed_rpm: f64,
    /// Section period \[s\].
    pub period_s: f64,
    /// Section points `(delta [m], delta rate [m/s])`, one per period.
    pub section: Vec<[f64; 2]>,
    /// Motion label and its evidence.
    pub classification: Classification,
    /// Largest exponent (tangent method on the reduced model), when asked for.
    pub exponent: Option<CaseExponent>,
    /// Smallest mesh force over the record \[N\] (NaN after a failure).
    pub mesh_force_min_n: f64,
    /// Largest mesh force over the record \[N\].
    pub mesh_force_max_n: f64,
    /// Smallest dynamic transmission error \[m\].
    pub delta_min_m: f64,
    /// Largest dynamic transmission error \[m\].
    pub delta_max_m: f64,
    /// Contact regime from delta against the half backlash (the rule of
    /// [`crate::dynamics::summarize`]); `None` after a failure.
    pub impact_state: Option<ImpactState>,
    /// RK4 steps per mesh period used.
    pub steps_per_mesh_period: usize,
    /// Why the run failed (a diverged state), or `None`.
    pub failure: Option<String>,
    /// Reduced dimensionless state at the start (see [`RelativeDynamics`]).
    pub initial_state: Vec<f64>,
    /// Reduced dimensionless state at the end (a section time).
    pub final_state: Vec<f64>,
}

impl CaseResult {
    /// The label.
    pub fn label(&self) -> MotionLabel {
        self.classification.label
    }
}

/// What a study reports while it runs and how it is stopped.
#[derive(Clone, Copy, Default)]
pub struct Hooks<'a> {
    /// Called after each finished case (from a worker thread, in any order
    /// for independent runs).
    pub on_case: Option<&'a (dyn Fn(&CaseResult) + Sync)>,
    /// When set, cases not yet started are skipped and the study returns
    /// the finished ones with `complete = false`.
    pub cancel: Option<&'a AtomicBool>,
}

impl Hooks<'_> {
    fn cancelled(&self) -> bool {
        self.cancel.is_some_and(|c| c.load(Ordering::Relaxed))
    }
    fn report(&self, c: &CaseResult) {
        if let Some(f) = self.on_case {
            f(c)
        }
    }
}

/// The results of a study, in the order of the parameter list.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Study {
    /// Independent or continuation.
    pub mode: SweepMode,
    /// True for the down leg of a continuation (run from the last parameter
    /// to the first; the cases are still in list order).
    pub reversed: bool,
    /// False when the study was cancelled: `cases` holds the finished ones.
    pub complete: bool,
    /// The settings.
    pub params: StudyParams,
    /// The cases.
    pub cases: Vec<CaseResult>,
}

/// Up and down legs of a continuation study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UpDownStudy {
    /// First parameter to last, from the start state.
    pub up: Study,
    /// Last to first, from the up leg's final state (cases in list order).
    pub down: Study,
}

/// Classification scale `[b_s, b_s omega_m]` unless the caller gave one.
fn classify_params(params: &ClassifyParams, model: &GearDynamics) -> ClassifyParams {
    let mut c = params.clone();
    if c.scale.is_none() {
        let b = model.length_scale();
        c.scale = Some(vec![b, b * model.mesh_frequency()]);
    }
    c
}

/// Runs one case of `model` from the reduced state `start` (the static
/// equilibrium when `None`); a numerical failure gives a case with `failure`
/// set and the label `Unresolved`.
///
/// The record is integrated on [`RelativeDynamics`] with RK4 at
/// `h = T_m / m` (`m` from [`StudyParams::steps_for`]); after the transient
/// ([`StudyParams::transient_periods`]) the section takes delta and its rate
/// once per clock period, the tangent exponent is renormalised once per
/// period, and every `sample_stride`-th step gives the samples of the force
/// and DTE extremes.
///
/// # Errors
/// Invalid settings ([`crate::Error::InvalidInput`]), also a case that
/// would take more than [`crate::dynamics::MAX_RK4_STEPS`] steps
/// ([`StudyParams::check_case`]: a speed too low for the model).
pub fn run_case(
    model: &GearDynamics,
    parameter: f64,
    start: Option<&[f64]>,
    params: &StudyParams,
) -> Result<CaseResult> {
    Ok(run_case_with(model, parameter, start, params, false)?.0)
}

/// [`run_case`] for each of `models` at `parameters` (the value recorded
/// in each case), from each model's static state: consecutive cases with
/// the same steps per mesh period run four at a time in SIMD lanes
/// (`studies::lanes`; the same grouping as the lane engine of the speed
/// bifurcation), the others alone. Each result equals [`run_case`]'s to the
/// bit, whatever the grouping. Sequential: the caller parallelises over
/// batches (a grid's chunks).
pub fn run_cases_batched(
    models: &[GearDynamics],
    parameters: &[f64],
    params: &StudyParams,
) -> Vec<Result<CaseResult>> {
    assert_eq!(models.len(), parameters.len(), "one parameter per model");
    let isa = lane_isa();
    let keys: Vec<Option<usize>> = models.iter().map(|m| Some(params.steps_for(m))).collect();
    let mut out = Vec::with_capacity(models.len());
    for r in lane_groups(&keys) {
        let (ms, ps) = (&models[r.clone()], &parameters[r.clone()]);
        match super::lanes::run_group(ms, ps, None, params, isa) {
            Some(cases) => out.extend(cases),
            None => out.extend(r.map(|k| run_case(&models[k], parameters[k], None, params))),
        }
    }
    out
}

/// The lane groups of cases whose steps per mesh period are `keys` (`None`:
/// a model that cannot be built): runs of up to [`LANES`] consecutive cases
/// with the same count, a case without one a group of its own.
fn lane_groups(keys: &[Option<usize>]) -> Vec<std::ops::Range<usize>> {
    let mut groups = Vec::with_capacity(keys.len().div_ceil(LANES));
    let mut i = 0;
    while i < keys.len() {
        let mut j = i + 1;
        while j < keys.len() && j - i < LANES && keys[i].is_some() && keys[j] == keys[i] {
            j += 1;
        }
        groups.push(i..j);
        i = j;
    }
    groups
}

/// [`run_case`], and with `keep` the stored record (every `sample_stride`-th
/// step of the reduced state, times in `tau`).
pub(crate) fn run_case_with(
    model: &GearDynamics,
    parameter: f64,
    start: Option<&[f64]>,
    params: &StudyParams,
    keep: bool,
) -> Result<(CaseResult, Option<Trajectory>)> {
    let plan = CasePlan::new(model, start, params)?;
    let build = |_: &f64| {
        Ok(SweepCase {
            system: plan.sys.clone(),
            period: plan.period_tau,
        })
    };
    let summary = |_: &f64, s: &RelativeDynamics, run: &SectionRun| case_summary(s, run, keep);
    let swept = sweep(
        &[parameter],
        &plan.y0,
        &plan.sweep,
        build,
        &case_observable(),
        summary,
    )?;
    let Some(pt) = swept.points.into_iter().next() else {
        return Err(crate::Error::Numerical(
            "the sweep of one case returned no point".into(),
        ));
    };
    Ok(plan.finish(model, parameter, pt))
}

/// The section observable of a case: delta and its rate in SI.
#[allow(clippy::type_complexity)]
pub(crate) fn case_observable() -> ObserveFn<fn(&RelativeDynamics, f64, &[f64], &mut [f64])> {
    fn observe(s: &RelativeDynamics, t: f64, y: &[f64], out: &mut [f64]) {
        out[0] = s.delta(t, y);
        out[1] = s.delta_rate(t, y);
    }
    ObserveFn::new(2, observe)
}

/// The summary of a case's run: the extremes and impact state of its
/// stored samples, and the record itself with `keep`.
pub(crate) fn case_summary(
    s: &RelativeDynamics,
    run: &SectionRun,
    keep: bool,
) -> (Summary, Option<Trajectory>) {
    let (mut delta, mut force) = (Vec::new(), Vec::new());
    if let Some(tr) = &run.trajectory {
        delta.reserve(tr.len());
        force.reserve(tr.len());
        for (t, y) in tr.samples() {
            delta.push(s.delta(t, y));
            force.push(s.mesh_force(t, y));
        }
    }
    let kept = if keep { run.trajectory.clone() } else { None };
    (summarize(s.model(), &delta, &force), kept)
}

/// What one case integrates, checked: the reduced system, the steps per
/// mesh period, the section period and settings, the start state.
pub(crate) struct CasePlan {
    pub(crate) sys: RelativeDynamics,
    pub(crate) m: usize,
    pub(crate) period_tau: f64,
    pub(crate) y0: Vec<f64>,
    pub(crate) sweep: SweepParams,
}

impl CasePlan {
    /// The plan of `model` from `start` (the static state when `None`).
    pub(crate) fn new(
        model: &GearDynamics,
        start: Option<&[f64]>,
        params: &StudyParams,
    ) -> Result<Self> {
        params.validate()?;
        let z1 = model.params().pinion_teeth as usize;
        let per = params.mesh_periods_per_point(z1);
        params.check_case(model)?;
        let m = params.steps_for(model);
        let sys = RelativeDynamics::new(model.clone());
        let period_tau = model.mesh_period_tau() * per as f64;
        let y0 = match start {
            Some(s) => s.to_vec(),
            None => sys.static_state().to_vec(),
        };
        let sweep = SweepParams {
            section: SectionParams {
                period: period_tau,
                steps_per_period: m * per,
                transient_periods: params.transient_periods(z1),
                points: params.points,
                t0: 0.0,
                store_stride: params.sample_stride,
                exponent: params.exponent.then_some(LyapunovMethod::Tangent),
                exponent_options: params.exponent_options.clone(),
            },
            classify: classify_params(&params.classify, model),
            mode: SweepMode::Independent,
        };
        Ok(CasePlan {
            sys,
            m,
            period_tau,
            y0,
            sweep,
        })
    }

    /// The case of the point `pt` of this plan's run.
    pub(crate) fn finish(
        &self,
        model: &GearDynamics,
        parameter: f64,
        pt: SweepPoint<f64, (Summary, Option<Trajectory>)>,
    ) -> (CaseResult, Option<Trajectory>) {
        let (m, period_tau) = (self.m, self.period_tau);
        let omega_n = model.natural_frequency();
        let period_s = model.time_si(period_tau);
        let exponent = pt.exponent.as_ref().map(|e| CaseExponent {
            per_second: e.exponent * omega_n,
            std_error_per_second: e.std_error * omega_n,
            per_period: e.exponent * period_tau,
        });
        let (summary, trajectory) = match pt.summary {
            Some((s, t)) => (Some(s), t),
            None => (None, None),
        };
        let (fmin, fmax, dmin, dmax, impact) = match &summary {
            Some(s) => (
                s.mesh_force_min_n,
                s.mesh_force_max_n,
                s.dte_min_um * 1e-6,
                s.dte_max_um * 1e-6,
                Some(s.impact_state),
            ),
            None => (f64::NAN, f64::NAN, f64::NAN, f64::NAN, None),
        };
        // A record whose extremes overflowed is no result either: the case
        // fails (NaN extremes, no impact state) rather than report infinities.
        let mut failure = pt.failure;
        let finite = [fmin, fmax, dmin, dmax].iter().all(|v| v.is_finite());
        let (fmin, fmax, dmin, dmax, impact) = if failure.is_none() && !finite {
            failure = Some(format!(
                "the mesh force or DTE extremes of the record at {:.1} rpm overflowed (not finite)",
                model.pinion_speed_rpm()
            ));
            (f64::NAN, f64::NAN, f64::NAN, f64::NAN, None)
        } else {
            (fmin, fmax, dmin, dmax, impact)
        };
        let case = CaseResult {
            parameter,
            speed_rpm: model.pinion_speed_rpm(),
            period_s,
            section: pt.section.points().map(|p| [p[0], p[1]]).collect(),
            classification: pt.classification,
            exponent,
            mesh_force_min_n: fmin,
            mesh_force_max_n: fmax,
            delta_min_m: dmin,
            delta_max_m: dmax,
            impact_state: impact,
            steps_per_mesh_period: m,
            failure,
            initial_state: pt.initial_state,
            final_state: pt.final_state,
        };
        (case, trajectory)
    }
}

/// Runs the cases `parameters`, the model of each built by `build`, in the
/// mode of `params`: independent runs from `start` in parallel on the current
/// rayon pool (bit-identical whatever the thread count: each case is a
/// sequential computation of its own and the results are collected in list
/// order), or a continuation from `start` in list order (`reversed`: from
/// the last to the first), each case from the previous final state and from
/// `start` again after a failed case.
pub(crate) fn run_cases<B>(
    parameters: &[f64],
    build: &B,
    start: Option<&[f64]>,
    params: &StudyParams,
    hooks: Hooks<'_>,
    reversed: bool,
) -> Result<Study>
where
    B: Fn(f64) -> Result<GearDynamics> + Sync,
{
    run_cases_on(
        parameters,
        build,
        start,
        params,
        hooks,
        reversed,
        StudyEngine::Lanes,
    )
}

/// How the independent cases of a study are integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StudyEngine {
    /// Four consecutive cases together in SIMD lanes (AVX2 where the CPU
    /// has it), the default; the same results as [`StudyEngine::Scalar`]
    /// in every field (see [`crate::dynamics::GearLanes`] and the
    /// `studies::lanes` module for the cases run alone all the same).
    Lanes,
    /// Every case alone, by the scalar step (the reference).
    Scalar,
}

/// [`run_cases`] with the engine `engine` for the independent runs (groups
/// of four consecutive cases in lanes, in parallel over the groups, or each
/// case alone in parallel over the cases).
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_cases_on<B>(
    parameters: &[f64],
    build: &B,
    start: Option<&[f64]>,
    params: &StudyParams,
    hooks: Hooks<'_>,
    reversed: bool,
    engine: StudyEngine,
) -> Result<Study>
where
    B: Fn(f64) -> Result<GearDynamics> + Sync,
{
    params.validate()?;
    let one = |p: f64, s: Option<&[f64]>| -> Result<CaseResult> {
        let model = build(p)?;
        let c = run_case(&model, p, s, params)?;
        hooks.report(&c);
        Ok(c)
    };
    // A group of consecutive cases in lanes, or each alone where the group
    // is not for lanes (a model that cannot be built among them included:
    // its error is then the one the case alone gives).
    let group = |ps: &[f64]| -> Vec<Result<CaseResult>> {
        let isa = lane_isa();
        let models: Option<Vec<GearDynamics>> = ps.iter().map(|&p| build(p).ok()).collect();
        let lanes = models.and_then(|m| super::lanes::run_group(&m, ps, start, params, isa));
        match lanes {
            Some(cases) => {
                for c in cases.iter().flatten() {
                    hooks.report(c);
                }
                cases
            }
            None => ps.iter().map(|&p| one(p, start)).collect(),
        }
    };
    let mut cases = match params.mode {
        SweepMode::Independent if !reversed && engine == StudyEngine::Lanes => {
            // Groups of up to four consecutive cases with the same steps
            // per mesh period (below about 1900 rpm for the seed pair the
            // step rules give each speed its own); a case whose model
            // cannot be built is a group of its own.
            let keys: Vec<Option<usize>> = parameters
                .par_iter()
                .map(|&p| build(p).ok().map(|m| params.steps_for(&m)))
                .collect();
            let groups: Vec<&[f64]> = lane_groups(&keys)
                .into_iter()
                .map(|r| &parameters[r])
                .collect();
            let out: Vec<Option<Vec<Result<CaseResult>>>> = groups
                .par_iter()
                .map(|ps| (!hooks.cancelled()).then(|| group(ps)))
                .collect();
            out.into_iter()
                .flatten()
                .flatten()
                .collect::<Result<Vec<_>>>()?
        }
        SweepMode::Independent if !reversed => {
            let out: Vec<Option<Result<CaseResult>>> = parameters
                .par_iter()
                .map(|&p| (!hooks.cancelled()).then(|| one(p, start)))
                .collect();
            out.into_iter().flatten().collect::<Result<Vec<_>>>()?
        }
        _ => {
            let mut out = Vec::with_capacity(parameters.len());
            let mut state: Option<Vec<f64>> = start.map(<[f64]>::to_vec);
            let order: Box<dyn Iterator<Item = &f64>> = if reversed {
                Box::new(parameters.iter().rev())
            } else {
                Box::new(parameters.iter())
            };
            for &p in order {
                if hooks.cancelled() {
                    break;
                }
                let c = one(p, state.as_deref())?;
                state = if c.failure.is_some() {
                    start.map(<[f64]>::to_vec)
                } else {
                    Some(c.final_state.clone())
                };
                out.push(c);
            }
            out
        }
    };
    if reversed {
        cases.reverse();
    }
    let complete = cases.len() == parameters.len();
    debug_assert!(cases.iter().all(|c| c.final_state.len() == RELATIVE_STATES));
    Ok(Study {
        mode: params.mode,
        reversed,
        complete,
        params: params.clone(),
        cases,
    })
}
