//! Bifurcation sweeps over a parameter.
//!
//! For each parameter `p` of a list, a caller's closure builds the system
//! and its section period, [`stroboscopic_section`] records the section of
//! an observable (with the largest exponent when asked), [`classify`] labels
//! the motion and a second closure reduces the run (section, exponent,
//! stored trajectory) to whatever per-run summary the caller wants (the
//! extremes of the mesh force, an impact state).
//!
//! Two modes:
//!
//! - [`SweepMode::Independent`]: every parameter starts from the same
//!   initial state. The runs are independent and go in parallel on the
//!   current rayon pool; the result is in parameter order and bit-identical
//!   whatever the number of threads, because each run is a sequential
//!   computation of its own (no shared state, no random numbers) and rayon's
//!   indexed `collect` keeps the order.
//! - [`SweepMode::Continuation`]: each parameter starts from the previous
//!   one's final state (numerical continuation of the attractor, which
//!   follows a branch until it vanishes and so shows jumps). It is
//!   sequential by nature. [`sweep_up_down`] runs it up the list and then
//!   down from the last state, so that coexisting attractors (hysteresis)
//!   show as a difference between the two.
//!
//! Every run ends after a whole number of periods, so the final state is at
//! the section phase and the next parameter's run starts from it at the same
//! `t0`; a forcing written as a function of `(t - t0) / T` keeps its phase.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::ode::OdeSystem;

use super::classify::{classify, Classification, ClassifyParams, ExponentEvidence};
use super::lyapunov::LyapunovEstimate;
use super::section::{stroboscopic_section, Observable, Section, SectionParams, SectionRun};

/// How the runs of a sweep start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum SweepMode {
    /// Same initial state for every parameter; parallel.
    Independent,
    /// Each run starts from the previous final state; sequential.
    Continuation,
}

/// A system built for one parameter, with its section period.
#[derive(Debug, Clone)]
pub struct SweepCase<S> {
    /// The system.
    pub system: S,
    /// Section period `T` \[s\] for this parameter (the mesh period at this
    /// speed, for instance).
    pub period: f64,
}

/// Settings of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepParams {
    /// Section settings; `period` is replaced by each case's period.
    pub section: SectionParams,
    /// Classification settings.
    pub classify: ClassifyParams,
    /// Start of each run.
    pub mode: SweepMode,
}

/// The result at one parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint<P, E> {
    /// The parameter.
    pub parameter: P,
    /// Section period used \[s\].
    pub period: f64,
    /// The section points (empty after a failure).
    pub section: Section,
    /// The label and its evidence.
    pub classification: Classification,
    /// The largest exponent, when asked for and the run succeeded.
    pub exponent: Option<LyapunovEstimate>,
    /// The caller's summary of the run (`None` after a failure).
    pub summary: Option<E>,
    /// State the run started from.
    pub initial_state: Vec<f64>,
    /// State at the end (the start state after a failure).
    pub final_state: Vec<f64>,
    /// Why the run failed (non-finite state), or `None`.
    pub failure: Option<String>,
}

/// The results of a sweep, one per parameter, in the order of the
/// parameter list.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sweep<P, E> {
    /// The mode that produced it.
    pub mode: SweepMode,
    /// True when the runs went from the last parameter to the first (the
    /// down leg of [`sweep_up_down`]); the points are still in list order.
    pub reversed: bool,
    /// The points.
    pub points: Vec<SweepPoint<P, E>>,
}

/// The up and down legs of a continuation sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UpDown<P, E> {
    /// From the first parameter to the last, from the given initial state.
    pub up: Sweep<P, E>,
    /// From the last parameter to the first, from the up leg's final state
    /// (points in list order).
    pub down: Sweep<P, E>,
}

/// Minimum and maximum of a quantity over a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Extremes {
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl Extremes {
    /// The extremes of `values` (`min = +inf`, `max = -inf` when empty; NaN
    /// values are skipped).
    pub fn of(values: impl IntoIterator<Item = f64>) -> Self {
        values.into_iter().fold(
            Extremes {
                min: f64::INFINITY,
                max: f64::NEG_INFINITY,
            },
            |e, x| Extremes {
                min: e.min.min(x),
                max: e.max.max(x),
            },
        )
    }
}

impl<P: std::fmt::Display, E> std::fmt::Display for Sweep<P, E> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "{:>14}  {:<16} {:>14} {:>10}",
            "parameter", "motion", "lambda [1/s]", "clusters"
        )?;
        for p in &self.points {
            let lam = p
                .exponent
                .as_ref()
                .map_or("-".to_string(), |e| format!("{:.5e}", e.exponent));
            writeln!(
                f,
                "{:>14}  {:<16} {:>14} {:>10}",
                p.parameter.to_string(),
                p.classification.label.to_string(),
                lam,
                p.classification.clusters
            )?;
        }
        Ok(())
    }
}

/// One run: build, section, classify, summarise. A build error is returned;
/// a numerical failure becomes a point with `failure` set.
fn run_one<P, S, O, B, X, E>(
    p: &P,
    y0: &[f64],
    params: &SweepParams,
    build: &B,
    observable: &O,
    summary: &X,
) -> Result<SweepPoint<P, E>>
where
    P: Clone,
    S: OdeSystem,
    O: Observable<S> + ?Sized,
    B: Fn(&P) -> Result<SweepCase<S>>,
    X: Fn(&P, &S, &SectionRun) -> E,
{
    let case = build(p)?;
    let sp = SectionParams {
        period: case.period,
        ..params.section.clone()
    };
    sp.validate()?;
    let run = stroboscopic_section(&case.system, y0, &sp, observable);
    point_of_run(p, &case, y0, &sp, observable.dim(), run, params, summary)
}

/// The point of one run's result `run` (of `case` from `y0` with the section
/// settings `sp`, an observable of `observable_dim` values): the label and
/// summary of a finished run, or a failed point for a numerical failure;
/// other errors are returned. Shared by [`sweep`] and the lane runs of the
/// studies, so that both make the same point of the same run.
#[allow(clippy::too_many_arguments)]
pub(crate) fn point_of_run<P, S, X, E>(
    p: &P,
    case: &SweepCase<S>,
    y0: &[f64],
    sp: &SectionParams,
    observable_dim: usize,
    run: Result<SectionRun>,
    params: &SweepParams,
    summary: &X,
) -> Result<SweepPoint<P, E>>
where
    P: Clone,
    X: Fn(&P, &S, &SectionRun) -> E,
{
    match run {
        Ok(run) => {
            let ev = run
                .exponent
                .as_ref()
                .map(|e| ExponentEvidence::from_rate(e.exponent, e.std_error, case.period));
            let classification = classify(&run.section, ev, &params.classify)?;
            let s = summary(p, &case.system, &run);
            Ok(SweepPoint {
                parameter: p.clone(),
                period: case.period,
                classification,
                summary: Some(s),
                initial_state: y0.to_vec(),
                final_state: run.final_state,
                section: run.section,
                exponent: run.exponent,
                failure: None,
            })
        }
        Err(e @ crate::Error::Numerical(_)) => {
            let section = Section {
                dim: observable_dim.max(1),
                period: case.period,
                t_first: sp.t0,
                values: Vec::new(),
            };
            let mut classification = classify(&section, None, &params.classify)?;
            classification.reason = e.to_string();
            Ok(SweepPoint {
                parameter: p.clone(),
                period: case.period,
                section,
                classification,
                exponent: None,
                summary: None,
                initial_state: y0.to_vec(),
                final_state: y0.to_vec(),
                failure: Some(e.to_string()),
            })
        }
        Err(e) => Err(e),
    }
}

/// Runs the sweep over `parameters` from `y0` (see the module
/// documentation): `build(p)` makes the system and its period, `observable`
/// is what the section records, and `summary(p, system, run)` reduces each
/// run (set `params.section.store_stride > 0` to get the trajectory in
/// `run.trajectory`; it is dropped after the summary).
///
/// Errors: the first build error or invalid setting, in parameter order. A
/// run whose state turns non-finite is kept as a point with `failure` set
/// and the label `Unresolved`; a continuation restarts from `y0` after it.
pub fn sweep<P, S, O, B, X, E>(
    parameters: &[P],
    y0: &[f64],
    params: &SweepParams,
    build: B,
    observable: &O,
    summary: X,
) -> Result<Sweep<P, E>>
where
    P: Clone + Send + Sync,
    S: OdeSystem,
    O: Observable<S> + Sync + ?Sized,
    B: Fn(&P) -> Result<SweepCase<S>> + Sync,
    X: Fn(&P, &S, &SectionRun) -> E + Sync,
    E: Send,
{
    match params.mode {
        SweepMode::Independent => {
            let points: Vec<Result<SweepPoint<P, E>>> = parameters
                .par_iter()
                .map(|p| run_one(p, y0, params, &build, observable, &summary))
                .collect();
            let points = points.into_iter().collect::<Result<Vec<_>>>()?;
            Ok(Sweep {
                mode: SweepMode::Independent,
                reversed: false,
                points,
            })
        }
        SweepMode::Continuation => {
            let points = continuation(parameters.iter(), y0, params, &build, observable, &summary)?;
            Ok(Sweep {
                mode: SweepMode::Continuation,
                reversed: false,
                points,
            })
        }
    }
}

fn continuation<'a, P, S, O, B, X, E>(
    parameters: impl Iterator<Item = &'a P>,
    y0: &[f64],
    params: &SweepParams,
    build: &B,
    observable: &O,
    summary: &X,
) -> Result<Vec<SweepPoint<P, E>>>
where
    P: Clone + 'a,
    S: OdeSystem,
    O: Observable<S> + ?Sized,
    B: Fn(&P) -> Result<SweepCase<S>>,
    X: Fn(&P, &S, &SectionRun) -> E,
{
    let mut start = y0.to_vec();
    let mut out = Vec::new();
    for p in parameters {
        let pt = run_one(p, &start, params, build, observable, summary)?;
        start = if pt.failure.is_some() {
            y0.to_vec()
        } else {
            pt.final_state.clone()
        };
        out.push(pt);
    }
    Ok(out)
}

/// Continuation up the list from `y0`, then down from the up leg's final
/// state (the `mode` of `params` is ignored; both legs are sequential).
/// Both legs list their points in parameter order, so `up.points[i]` and
/// `down.points[i]` belong to the same parameter and differ where two
/// attractors coexist.
pub fn sweep_up_down<P, S, O, B, X, E>(
    parameters: &[P],
    y0: &[f64],
    params: &SweepParams,
    build: B,
    observable: &O,
    summary: X,
) -> Result<UpDown<P, E>>
where
    P: Clone,
    S: OdeSystem,
    O: Observable<S> + ?Sized,
    B: Fn(&P) -> Result<SweepCase<S>>,
    X: Fn(&P, &S, &SectionRun) -> E,
{
    let up = continuation(parameters.iter(), y0, params, &build, observable, &summary)?;
    let start = up
        .last()
        .map_or_else(|| y0.to_vec(), |p| p.final_state.clone());
    let mut down = continuation(
        parameters.iter().rev(),
        &start,
        params,
        &build,
        observable,
        &summary,
    )?;
    down.reverse();
    Ok(UpDown {
        up: Sweep {
            mode: SweepMode::Continuation,
            reversed: false,
            points: up,
        },
        down: Sweep {
            mode: SweepMode::Continuation,
            reversed: true,
            points: down,
        },
    })
}
