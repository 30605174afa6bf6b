//! Periodic orbits and basins of attraction: `geardyn continuation` and
//! `geardyn basins` as Python calls, with the GIL released, progress
//! reported and Ctrl-C honoured. The tables are the CLI's
//! (`geardyn_scenario::orbits::branch_columns`, ...), so the numbers are
//! its to the bit.

use geardyn::orbits::{diagram, BasinHooks};
use geardyn_scenario::orbits::{
    attractor_columns, basin_columns, basin_options, bifurcation_columns, branch_columns,
    continuation_options, default_basin_window, gear_basins, orbit_family, Columns,
    INTEGER_COLUMNS,
};
use geardyn_scenario::ScenarioError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::{mat, vec1};
use crate::scenario::{faults_of, PyScenario};
use crate::study::run_polling;
use crate::to_py_err;

/// A table as a dict of arrays: whole-number columns as int64, `stable` as
/// bool, the rest float64.
fn columns_dict<'py>(py: Python<'py>, cols: Columns) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, v) in cols {
        if name == "stable" {
            d.set_item(&name, vec1(py, v.iter().map(|x| *x != 0.0).collect()))?;
        } else if INTEGER_COLUMNS.contains(&name.as_str()) {
            d.set_item(&name, vec1(py, v.iter().map(|x| *x as i64).collect()))?;
        } else {
            d.set_item(&name, vec1(py, v))?;
        }
    }
    Ok(d)
}

/// The diagram of `geardyn continuation` (without its brute-force sweep):
/// `branches` and `points` (the columns of branches.csv and
/// bifurcation_points.csv), the parameter's label and a JSON summary.
#[pyfunction]
#[pyo3(signature = (scenario, from_, to, field, speed_rpm, faults, switch_depth, steps_per_mesh))]
#[allow(clippy::too_many_arguments)]
fn continuation<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    from_: f64,
    to: f64,
    field: Option<String>,
    speed_rpm: Option<f64>,
    faults: Vec<String>,
    switch_depth: usize,
    steps_per_mesh: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = &scenario.inner;
    let (d, label, warnings) = run_polling(py, 0, None, None, |_, _| {
        let faults = faults_of(s, &faults)?;
        let setup = orbit_family(
            s,
            &faults,
            field.as_deref(),
            speed_rpm,
            (from_, to),
            steps_per_mesh,
        )?;
        if switch_depth > 4 {
            return Err(ScenarioError(format!(
                "invalid switch_depth = {switch_depth}: 0 to 4 levels of period doubling"
            ))
            .into());
        }
        let opts = continuation_options(from_, to, switch_depth);
        let d = diagram(&setup.family, from_, to, &opts)?;
        Ok((d, setup.label, setup.warnings))
    })?;
    crate::warn_all(py, &warnings)?;
    let out = PyDict::new(py);
    out.set_item("parameter_label", label)?;
    out.set_item("branches", columns_dict(py, branch_columns(&d))?)?;
    let (kinds, cols) = bifurcation_columns(&d);
    let points = columns_dict(py, cols)?;
    points.set_item("kind", PyList::new(py, kinds)?)?;
    out.set_item("points", points)?;
    let summary = serde_json::json!({
        "branches": d.branches.iter().enumerate().map(|(i, b)| serde_json::json!({
            "branch": i,
            "multiplicity": b.multiplicity,
            "parent": b.parent,
            "points": b.points.len(),
            "stop": b.stop,
        })).collect::<Vec<_>>(),
        "warnings": warnings,
    });
    out.set_item(
        "summary",
        serde_json::to_string(&summary).map_err(|e| to_py_err(py, e.into()))?,
    )?;
    Ok(out)
}

fn range_of(v: Option<(f64, f64)>, scale: f64, name: &str) -> anyhow::Result<Option<(f64, f64)>> {
    match v {
        None => Ok(None),
        Some((lo, hi)) if lo.is_finite() && hi.is_finite() && hi > lo => {
            Ok(Some((lo * scale, hi * scale)))
        }
        Some((lo, hi)) => Err(ScenarioError(format!(
            "invalid {name} = ({lo}, {hi}): two finite values (lo, hi) with lo < hi"
        ))
        .into()),
    }
}

/// The basin map of `geardyn basins`: `labels` and `periods` as `grid x
/// grid` arrays (`[j, i]`: row j of the rate, column i of delta), the
/// axes, the cells (the columns of basins.csv), the attractors (the
/// columns of attractors.csv) and each attractor's section points.
#[pyfunction]
#[pyo3(signature = (scenario, speed_rpm, grid, delta_um, rate_m_s, max_periods, steps_per_mesh, faults, threads, progress))]
#[allow(clippy::too_many_arguments)]
fn basins<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    speed_rpm: f64,
    grid: usize,
    delta_um: Option<(f64, f64)>,
    rate_m_s: Option<(f64, f64)>,
    max_periods: usize,
    steps_per_mesh: Option<usize>,
    faults: Vec<String>,
    threads: Option<usize>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = &scenario.inner;
    let (map, warnings) = run_polling(
        py,
        grid * grid,
        progress.as_ref(),
        threads,
        |cancel, tick| {
            let faults = faults_of(s, &faults)?;
            let setup = orbit_family(
                s,
                &faults,
                None,
                None,
                (speed_rpm, speed_rpm * (1.0 + 1e-9)),
                steps_per_mesh,
            )?;
            let window = default_basin_window(&setup, speed_rpm)?;
            let opts = basin_options(
                grid,
                [
                    range_of(delta_um, 1e-6, "delta_um")?.unwrap_or(window[0]),
                    range_of(rate_m_s, 1.0, "rate_m_s")?.unwrap_or(window[1]),
                ],
                max_periods,
            );
            opts.validate()?;
            let hooks = BasinHooks {
                on_start: Some(tick),
                cancel: Some(cancel),
                ..BasinHooks::default()
            };
            let map = gear_basins(&setup, speed_rpm, &opts, hooks)?;
            Ok((map, setup.warnings))
        },
    )?;
    crate::warn_all(py, &warnings)?;
    if !map.complete {
        // Cancelled without a Python exception pending (cannot happen from
        // Python, where the cancel comes with one).
        return Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(
            "basins: interrupted",
        ));
    }
    let g = map.grid;
    let out = PyDict::new(py);
    out.set_item("speed_rpm", speed_rpm)?;
    out.set_item("grid", g)?;
    out.set_item(
        "delta_um",
        vec1(py, map.a.iter().map(|a| a * 1e6).collect::<Vec<f64>>()),
    )?;
    out.set_item("rate_m_s", vec1(py, map.b.clone()))?;
    let labels = numpy::ndarray::Array2::from_shape_vec((g, g), map.labels.clone())
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("array shape: {e}")))?;
    let periods = numpy::ndarray::Array2::from_shape_vec((g, g), map.periods.clone())
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("array shape: {e}")))?;
    out.set_item("labels", numpy::IntoPyArray::into_pyarray(labels, py))?;
    out.set_item("periods", numpy::IntoPyArray::into_pyarray(periods, py))?;
    out.set_item("cells", columns_dict(py, basin_columns(&map))?)?;
    let (cols, points) = attractor_columns(&map);
    out.set_item("attractors", columns_dict(py, cols)?)?;
    let pts = PyList::empty(py);
    for p in points {
        let n = p.len();
        pts.append(mat(py, n, 2, p.into_iter().flatten().collect())?)?;
    }
    out.set_item("attractor_points", pts)?;
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(continuation, m)?)?;
    m.add_function(wrap_pyfunction!(basins, m)?)?;
    Ok(())
}
