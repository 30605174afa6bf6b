//! Speed bifurcations and parameter evolutions, run on rayon with the GIL
//! released, with progress reported to a Python callable and Ctrl-C
//! honoured.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use geardyn::analysis::SweepMode;
use geardyn::studies::{CaseResult, Study};
use geardyn_scenario::run::{
    impact_name, speed_study, Clock, Evolution, EvolveParam, StudyHooks, StudySettings,
};
use geardyn_scenario::ScenarioError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::vec1;
use crate::scenario::{faults_of, PyScenario};
use crate::{panic_message, py_error, to_py_err, ErrorKind};

/// How often the waiting thread wakes to report progress and look for
/// Ctrl-C.
const POLL: Duration = Duration::from_millis(20);

/// Runs `work` on a worker thread (in a rayon pool of `threads` workers, or
/// the global pool) while the calling thread, with the GIL released between
/// polls, reports progress to `progress(done, total)` and checks for signals.
///
/// A `KeyboardInterrupt` (or an exception raised by `progress`) sets the
/// cancel flag: the running cases finish, no new one starts, and the
/// exception is raised once the worker has stopped (within a case's time).
/// A panic in the worker arrives as `geardyn.errors.InternalError`.
pub fn run_detached<T: Send>(
    py: Python<'_>,
    total: usize,
    progress: Option<&Bound<'_, PyAny>>,
    threads: Option<usize>,
    work: impl FnOnce(&StudyHooks<'_>) -> anyhow::Result<T> + Send,
) -> PyResult<T> {
    run_polling(py, total, progress, threads, |cancel, tick| {
        let on = |_: &CaseResult| tick();
        let hooks = StudyHooks {
            on_case: Some(&on),
            cancel: Some(cancel),
        };
        work(&hooks)
    })
}

/// [`run_detached`] for any work: it gets the cancel flag and a `tick`
/// to call after each unit of progress (from any thread).
pub fn run_polling<T: Send>(
    py: Python<'_>,
    total: usize,
    progress: Option<&Bound<'_, PyAny>>,
    threads: Option<usize>,
    work: impl FnOnce(&AtomicBool, &(dyn Fn() + Sync)) -> anyhow::Result<T> + Send,
) -> PyResult<T> {
    let done = AtomicUsize::new(0);
    let cancel = AtomicBool::new(false);
    let finished = AtomicBool::new(false);
    let mut raised: Option<PyErr> = None;
    let result = std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            let tick = || {
                done.fetch_add(1, Ordering::Relaxed);
            };
            let r = catch_unwind(AssertUnwindSafe(|| match threads {
                Some(n) => rayon::ThreadPoolBuilder::new()
                    .num_threads(n.max(1))
                    .build()
                    .map_err(anyhow::Error::from)
                    .and_then(|pool| pool.install(|| work(&cancel, &tick))),
                None => work(&cancel, &tick),
            }));
            finished.store(true, Ordering::Release);
            r
        });
        let mut reported = usize::MAX;
        loop {
            let over = py.detach(|| {
                let start = std::time::Instant::now();
                while start.elapsed() < POLL && !finished.load(Ordering::Acquire) {
                    std::thread::sleep(Duration::from_millis(2));
                }
                finished.load(Ordering::Acquire)
            });
            if raised.is_none() {
                if let Err(e) = py.check_signals() {
                    cancel.store(true, Ordering::Relaxed);
                    raised = Some(e);
                }
            }
            let d = done.load(Ordering::Relaxed);
            if let (Some(cb), None) = (progress, &raised) {
                if d != reported {
                    reported = d;
                    if let Err(e) = cb.call1((d, total)) {
                        cancel.store(true, Ordering::Relaxed);
                        raised = Some(e);
                    }
                }
            }
            if over {
                break;
            }
        }
        py.detach(|| worker.join())
    });
    if let Some(e) = raised {
        return Err(e);
    }
    match result {
        Ok(Ok(Ok(v))) => Ok(v),
        Ok(Ok(Err(e))) => Err(to_py_err(py, e)),
        Ok(Err(p)) | Err(p) => Err(py_error(py, ErrorKind::Internal, panic_message(p))),
    }
}

fn mode_of(mode: &str) -> Result<SweepMode, ScenarioError> {
    match mode {
        "independent" => Ok(SweepMode::Independent),
        "continuation" => Ok(SweepMode::Continuation),
        _ => Err(ScenarioError(format!(
            "invalid mode {mode:?}: must be \"independent\" or \"continuation\""
        ))),
    }
}

fn settings_of(
    clock: Option<&str>,
    steps_per_mesh: Option<usize>,
    transient_mesh_periods: Option<usize>,
    points: Option<usize>,
    exponent: bool,
) -> Result<StudySettings, ScenarioError> {
    let clock = match clock {
        None => None,
        Some("mesh") => Some(Clock::Mesh),
        Some("revolution") => Some(Clock::Revolution),
        Some(c) => {
            return Err(ScenarioError(format!(
                "invalid clock {c:?}: must be \"mesh\", \"revolution\" or None (the default for the faults)"
            )))
        }
    };
    Ok(StudySettings {
        clock,
        steps_per_mesh,
        transient_mesh_periods,
        points,
        no_exponent: !exponent,
    })
}

/// The mode and settings of a study call, checked (an `InputError` names
/// the bad argument).
fn study_inputs(
    py: Python<'_>,
    mode: &str,
    clock: Option<&str>,
    steps_per_mesh: Option<usize>,
    transient_mesh_periods: Option<usize>,
    points: Option<usize>,
    exponent: bool,
) -> PyResult<(SweepMode, StudySettings)> {
    crate::guarded(py, || {
        Ok((
            mode_of(mode)?,
            settings_of(
                clock,
                steps_per_mesh,
                transient_mesh_periods,
                points,
                exponent,
            )?,
        ))
    })
}

/// One leg as a dict of arrays (the columns of `cases.csv` and
/// `section.csv`, same units).
fn leg_dict<'py>(py: Python<'py>, name: &str, study: &Study) -> PyResult<Bound<'py, PyDict>> {
    let c = &study.cases;
    let d = PyDict::new(py);
    let col = |f: &dyn Fn(&CaseResult) -> f64| vec1(py, c.iter().map(f).collect::<Vec<f64>>());
    let nan = f64::NAN;
    d.set_item("leg", name)?;
    d.set_item("complete", study.complete)?;
    d.set_item("parameter", col(&|c| c.parameter))?;
    d.set_item("speed_rpm", col(&|c| c.speed_rpm))?;
    d.set_item("period_s", col(&|c| c.period_s))?;
    d.set_item(
        "label",
        PyList::new(py, c.iter().map(|c| c.label().to_string()))?,
    )?;
    d.set_item(
        "clusters",
        vec1(
            py,
            c.iter()
                .map(|c| c.classification.clusters as u64)
                .collect::<Vec<u64>>(),
        ),
    )?;
    d.set_item(
        "reason",
        PyList::new(py, c.iter().map(|c| c.classification.reason.to_string()))?,
    )?;
    d.set_item(
        "lambda_per_s",
        col(&|c| c.exponent.map_or(nan, |e| e.per_second)),
    )?;
    d.set_item(
        "lambda_std_error_per_s",
        col(&|c| c.exponent.map_or(nan, |e| e.std_error_per_second)),
    )?;
    d.set_item(
        "lambda_per_period",
        col(&|c| c.exponent.map_or(nan, |e| e.per_period)),
    )?;
    d.set_item("mesh_force_min_n", col(&|c| c.mesh_force_min_n))?;
    d.set_item("mesh_force_max_n", col(&|c| c.mesh_force_max_n))?;
    d.set_item("delta_min_um", col(&|c| c.delta_min_m * 1e6))?;
    d.set_item("delta_max_um", col(&|c| c.delta_max_m * 1e6))?;
    d.set_item(
        "impact_state",
        PyList::new(py, c.iter().map(|c| impact_name(c.impact_state)))?,
    )?;
    d.set_item(
        "steps_per_mesh_period",
        vec1(
            py,
            c.iter()
                .map(|c| c.steps_per_mesh_period as u64)
                .collect::<Vec<u64>>(),
        ),
    )?;
    d.set_item(
        "failure",
        PyList::new(py, c.iter().map(|c| c.failure.clone()))?,
    )?;
    let mut case = Vec::new();
    let mut point = Vec::new();
    let mut delta = Vec::new();
    let mut rate = Vec::new();
    for (i, cr) in c.iter().enumerate() {
        for (k, p) in cr.section.iter().enumerate() {
            case.push(i as u64);
            point.push(k as u64);
            delta.push(p[0] * 1e6);
            rate.push(p[1] * 1e3);
        }
    }
    d.set_item("section_case", vec1(py, case))?;
    d.set_item("section_point", vec1(py, point))?;
    d.set_item("section_delta_um", vec1(py, delta))?;
    d.set_item("section_delta_rate_mm_s", vec1(py, rate))?;
    d.set_item(
        "settings",
        serde_json::to_string(&study.params).map_err(|e| to_py_err(py, e.into()))?,
    )?;
    Ok(d)
}

/// The speed bifurcation over `speeds` [rpm]: a list of legs (one for
/// independent runs, `up` and `down` for continuation).
#[pyfunction]
#[pyo3(signature = (scenario, speeds, mode, faults, clock, steps_per_mesh, transient_mesh_periods, points, exponent, threads, progress))]
#[allow(clippy::too_many_arguments)]
fn bifurcation<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    speeds: numpy::PyReadonlyArray1<'py, f64>,
    mode: &str,
    faults: Vec<String>,
    clock: Option<&str>,
    steps_per_mesh: Option<usize>,
    transient_mesh_periods: Option<usize>,
    points: Option<usize>,
    exponent: bool,
    threads: Option<usize>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    let speeds: Vec<f64> = speeds.as_array().to_vec();
    let s = &scenario.inner;
    let (mode, settings) = study_inputs(
        py,
        mode,
        clock,
        steps_per_mesh,
        transient_mesh_periods,
        points,
        exponent,
    )?;
    let legs_n = if mode == SweepMode::Continuation {
        2
    } else {
        1
    };
    let study = run_detached(
        py,
        speeds.len() * legs_n,
        progress.as_ref(),
        threads,
        |hooks| {
            let faults = faults_of(s, &faults)?;
            speed_study(s, &faults, &speeds, mode, &settings, hooks)
        },
    )?;
    crate::warn_all(py, &study.warnings)?;
    let out = PyList::empty(py);
    for l in &study.legs {
        out.append(leg_dict(py, l.name, &l.study)?)?;
    }
    Ok(out)
}

/// The motion at `speed_rpm` against `param` (a numeric field's dotted
/// path, `crack` [%] or `spall` [mm]) over `values`.
#[pyfunction]
#[pyo3(signature = (scenario, param, values, speed_rpm, mode, faults, clock, steps_per_mesh, transient_mesh_periods, points, exponent, threads, progress))]
#[allow(clippy::too_many_arguments)]
fn evolve<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    param: &str,
    values: numpy::PyReadonlyArray1<'py, f64>,
    speed_rpm: f64,
    mode: &str,
    faults: Vec<String>,
    clock: Option<&str>,
    steps_per_mesh: Option<usize>,
    transient_mesh_periods: Option<usize>,
    points: Option<usize>,
    exponent: bool,
    threads: Option<usize>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let values: Vec<f64> = values.as_array().to_vec();
    let s = &scenario.inner;
    let (mode, settings) = study_inputs(
        py,
        mode,
        clock,
        steps_per_mesh,
        transient_mesh_periods,
        points,
        exponent,
    )?;
    let param = EvolveParam::parse(param);
    let label = param.label();
    let study = run_detached(py, values.len(), progress.as_ref(), threads, |hooks| {
        let faults = faults_of(s, &faults)?;
        let evolution = Evolution::new(s, param, faults, &values, speed_rpm)?;
        let (_, study) = evolution.run(&values, mode, &settings, hooks)?;
        Ok((study, evolution.warnings))
    })?;
    let (study, warnings) = study;
    crate::warn_all(py, &warnings)?;
    let d = leg_dict(py, "", &study)?;
    d.set_item("parameter_label", label)?;
    Ok(d)
}

/// The columns of a study's table of cases after the leg and the parameter
/// (those of `cases.csv`).
#[pyfunction]
fn case_columns() -> Vec<&'static str> {
    geardyn_scenario::run::CASE_COLUMNS.to_vec()
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(case_columns, m)?)?;
    m.add_function(wrap_pyfunction!(bifurcation, m)?)?;
    m.add_function(wrap_pyfunction!(evolve, m)?)?;
    Ok(())
}
