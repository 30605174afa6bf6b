//! The scenario, the faults, and the single runs (geometry, profile,
//! stiffness, simulation).

use anyhow::Context;
use geardyn::faults::Fault;
use geardyn::geometry::Which;
use geardyn::profile::ToothProfile;
use geardyn_scenario::faults::collect_for;
use geardyn_scenario::scenario::FaultToml;
use geardyn_scenario::{run, FieldValue, Scenario, ScenarioError, BUILTIN_TOML};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::arrays::{mat, vec1};
use crate::{detached, guarded};

/// A scenario: the gear pair, material, load, dynamics, stiffness and solver
/// settings and faults, exactly as in a TOML scenario file. Immutable.
#[pyclass(frozen, name = "Scenario", module = "geardyn._native")]
#[derive(Clone)]
pub struct PyScenario {
    pub inner: Scenario,
}

fn to_python<'py>(py: Python<'py>, v: &FieldValue) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::Float(f) => PyFloat::new(py, *f).into_any(),
        toml::Value::Integer(n) => n.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::String(s) => PyString::new(py, s).into_any(),
        toml::Value::Array(a) => {
            let items: Vec<Bound<'py, PyAny>> = a
                .iter()
                .map(|x| to_python(py, x))
                .collect::<PyResult<_>>()?;
            PyList::new(py, items)?.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, to_python(py, x)?)?;
            }
            d.into_any()
        }
        toml::Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
    })
}

fn from_python(path: &str, v: &Bound<'_, PyAny>) -> Result<FieldValue, ScenarioError> {
    let bad = || {
        ScenarioError(format!(
            "invalid `{path}` = {}: must be a number, a string, a boolean or a list of them",
            v.repr()
                .map(|r| r.to_string())
                .unwrap_or_else(|_| "?".into())
        ))
    };
    if v.is_instance_of::<PyBool>() {
        return v
            .extract::<bool>()
            .map(toml::Value::Boolean)
            .map_err(|_| bad());
    }
    if v.is_instance_of::<PyInt>() {
        return v
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|_| bad());
    }
    if v.is_instance_of::<PyString>() {
        return v
            .extract::<String>()
            .map(toml::Value::String)
            .map_err(|_| bad());
    }
    if let Ok(f) = v.extract::<f64>() {
        // Python floats and numpy scalars.
        return Ok(toml::Value::Float(f));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items: Vec<FieldValue> = v
            .try_iter()
            .map_err(|_| bad())?
            .map(|x| x.map_err(|_| bad()).and_then(|x| from_python(path, &x)))
            .collect::<Result<_, _>>()?;
        return Ok(toml::Value::Array(items));
    }
    Err(bad())
}

#[pymethods]
impl PyScenario {
    /// The built-in scenario (the seed paper's pair).
    #[staticmethod]
    fn builtin() -> Self {
        PyScenario {
            inner: Scenario::builtin(),
        }
    }

    /// The built-in scenario's commented TOML text (what `geardyn init` writes).
    #[staticmethod]
    fn builtin_toml() -> &'static str {
        BUILTIN_TOML
    }

    /// Parses scenario TOML text; `origin` names it in error messages.
    #[staticmethod]
    fn parse(py: Python<'_>, text: &str, origin: &str) -> PyResult<Self> {
        guarded(py, || {
            Ok(PyScenario {
                inner: Scenario::parse(text, origin)?,
            })
        })
    }

    /// The scenario as TOML text (every field, defaults filled in).
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// The value at a dotted field path.
    fn field<'py>(&self, py: Python<'py>, path: &str) -> PyResult<Bound<'py, PyAny>> {
        let v = guarded(py, || Ok(self.inner.field(path)?))?;
        to_python(py, &v)
    }

    /// Every dotted path of a leaf field, in file order.
    fn field_paths(&self) -> Vec<String> {
        self.inner.field_paths()
    }

    /// A copy with the `(path, value)` pairs set (`None` removes an optional
    /// key), validated as a whole scenario.
    fn with_fields(
        &self,
        py: Python<'_>,
        changes: Vec<(String, Option<Bound<'_, PyAny>>)>,
    ) -> PyResult<Self> {
        guarded(py, || {
            let changes: Vec<(String, Option<FieldValue>)> = changes
                .iter()
                .map(|(p, v)| {
                    Ok((
                        p.clone(),
                        v.as_ref().map(|v| from_python(p, v)).transpose()?,
                    ))
                })
                .collect::<Result<_, ScenarioError>>()?;
            Ok(PyScenario {
                inner: self.inner.with_fields(&changes)?,
            })
        })
    }

    /// The scenario's `[[fault]]` tables as JSON objects.
    fn fault_tables(&self) -> Vec<String> {
        self.inner
            .faults
            .iter()
            .map(|f| serde_json::to_string(f).expect("a fault table serializes"))
            .collect()
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .extract::<PyRef<'_, PyScenario>>()
            .map(|o| o.inner == self.inner)
            .unwrap_or(false)
    }
}

/// The faults of `scenario` (its tables first) and of the JSON tables.
pub fn faults_of(scenario: &Scenario, tables: &[String]) -> anyhow::Result<Vec<Fault>> {
    let offset = scenario.faults.len();
    let flags: Vec<FaultToml> = tables
        .iter()
        .enumerate()
        .map(|(i, t)| {
            serde_json::from_str::<FaultToml>(t)
                .map_err(|e| ScenarioError(format!("fault[{}]: {e}", offset + i)))
        })
        .collect::<Result<_, _>>()?;
    Ok(collect_for(scenario, &flags)?)
}

/// Checks one fault table (JSON) on its own: its keys, required values for
/// its shape, the unit conversion. Returns the table with every key (the
/// checks that need the gear pair come when it is used).
#[pyfunction]
fn check_fault(py: Python<'_>, table: &str) -> PyResult<String> {
    guarded(py, || {
        let f: FaultToml =
            serde_json::from_str(table).map_err(|e| ScenarioError(format!("fault: {e}")))?;
        geardyn_scenario::faults::to_fault(&f, 0)?;
        Ok(serde_json::to_string(&f)?)
    })
}

/// The derived geometry as JSON (the keys of `geardyn geometry --json`).
#[pyfunction]
fn geometry(py: Python<'_>, scenario: &PyScenario) -> PyResult<String> {
    guarded(py, || {
        let pair = scenario.inner.gear_pair()?;
        Ok(serde_json::to_string(&run::geometry_json(&pair))?)
    })
}

/// The exact transverse profile: `shape` `tooth` (one tooth: x, y, arc
/// length [mm] and segment names) or `gear` (the whole gear's outline).
#[pyfunction]
#[pyo3(signature = (scenario, gear, shape, points))]
fn profile<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    gear: &str,
    shape: &str,
    points: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let (x, y, s, seg) = guarded(py, || {
        let which = match gear {
            "pinion" => Which::Pinion,
            "gear" => Which::Gear,
            _ => {
                return Err(ScenarioError(format!(
                    "invalid gear {gear:?}: must be \"pinion\" or \"gear\""
                ))
                .into())
            }
        };
        run::check_profile_points(points)?;
        let pair = scenario.inner.gear_pair()?;
        let p = ToothProfile::new(&pair, which);
        match shape {
            "tooth" => {
                let pts = p.tooth(points);
                Ok((
                    pts.iter().map(|q| q.x * 1e3).collect::<Vec<_>>(),
                    pts.iter().map(|q| q.y * 1e3).collect::<Vec<_>>(),
                    Some(pts.iter().map(|q| q.s * 1e3).collect::<Vec<_>>()),
                    Some(pts.iter().map(|q| q.segment.name()).collect::<Vec<_>>()),
                ))
            }
            "gear" => {
                let pts = p.gear_outline(points, 0.0);
                Ok((
                    pts.iter().map(|q| q.0 * 1e3).collect(),
                    pts.iter().map(|q| q.1 * 1e3).collect(),
                    None,
                    None,
                ))
            }
            _ => Err(ScenarioError(format!(
                "invalid shape {shape:?}: must be \"tooth\" or \"gear\""
            ))
            .into()),
        }
    })?;
    let d = PyDict::new(py);
    d.set_item("x_mm", vec1(py, x))?;
    d.set_item("y_mm", vec1(py, y))?;
    d.set_item("arc_length_mm", s.map(|s| vec1(py, s)))?;
    d.set_item("segment", seg)?;
    Ok(d)
}

/// The mesh stiffness over one pinion revolution with the faults (JSON
/// tables added to the scenario's), by the scenario's model.
#[pyfunction]
fn stiffness<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    faults: Vec<String>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = &scenario.inner;
    let r = detached(py, || {
        let faults = faults_of(s, &faults)?;
        run::stiffness(s, &faults)
    })?;
    let d = PyDict::new(py);
    let c = &r.curve;
    d.set_item(
        "angle_rad",
        vec1(py, (0..c.len()).map(|i| c.angle(i)).collect()),
    )?;
    d.set_item("stiffness_n_per_m", vec1(py, c.values.clone()))?;
    d.set_item("pairs_in_contact", vec1(py, c.pairs_in_contact.clone()))?;
    d.set_item("largest_share", vec1(py, r.largest_share.clone()))?;
    // Every pair's share, one row per angle, padded to the most pairs at
    // any angle (tooth -1 and share NaN where fewer are in contact).
    let width = r.shares.iter().map(Vec::len).max().unwrap_or(0);
    let n = r.shares.len();
    let (mut pt, mut gt, mut sh) = (
        vec![-1i64; n * width],
        vec![-1i64; n * width],
        vec![f64::NAN; n * width],
    );
    for (i, row) in r.shares.iter().enumerate() {
        for (j, &(p, g, s)) in row.iter().enumerate() {
            pt[i * width + j] = p as i64;
            gt[i * width + j] = g as i64;
            sh[i * width + j] = s;
        }
    }
    let int2 = |v: Vec<i64>| {
        numpy::ndarray::Array2::from_shape_vec((n, width), v)
            .map(|a| numpy::IntoPyArray::into_pyarray(a, py))
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
    };
    d.set_item("share_pinion_tooth", int2(pt)?)?;
    d.set_item("share_gear_tooth", int2(gt)?)?;
    d.set_item("pair_share", mat(py, n, width, sh)?)?;
    d.set_item("paper_n_per_m", vec1(py, r.paper.values.clone()))?;
    d.set_item("healthy_n_per_m", vec1(py, r.healthy_values.clone()))?;
    d.set_item("reduction_pct", vec1(py, r.reduction_pct.clone()))?;
    d.set_item("tangent_n_per_m", vec1(py, r.tangent.clone()))?;
    d.set_item(
        "loaded_ste_um",
        vec1(py, r.loaded_ste.iter().map(|e| e * 1e6).collect()),
    )?;
    let mut table = Vec::with_capacity(c.len() * run::STIFFNESS_COLUMNS.len());
    for i in 0..c.len() {
        table.extend_from_slice(&r.row(i));
    }
    d.set_item("columns", run::STIFFNESS_COLUMNS.to_vec())?;
    d.set_item(
        "table",
        mat(py, c.len(), run::STIFFNESS_COLUMNS.len(), table)?,
    )?;
    d.set_item(
        "summary",
        serde_json::to_string(&r.summary).map_err(|e| crate::to_py_err(py, e.into()))?,
    )?;
    Ok(d)
}

/// The dynamic response at one speed (the scenario's `solver.speed_rpm` when
/// `None`).
#[pyfunction]
#[pyo3(signature = (scenario, speed_rpm, faults))]
fn simulate<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    speed_rpm: Option<f64>,
    faults: Vec<String>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = &scenario.inner;
    let r = detached(py, || {
        let faults = faults_of(s, &faults)?;
        run::simulation(s, &faults, speed_rpm).context("simulation")
    })?;
    crate::warn_all(py, &r.warnings)?;
    let n = r.trajectory.time.len();
    let cols = run::SIMULATION_COLUMNS.len();
    let mut table = Vec::with_capacity(n * cols);
    for i in 0..n {
        table.extend_from_slice(&r.row(i));
    }
    let states: Vec<f64> = r.trajectory.states.iter().flatten().copied().collect();
    let accel: Vec<f64> = r
        .trajectory
        .accelerations
        .iter()
        .flatten()
        .copied()
        .collect();
    let unwrapped = guarded(py, || {
        Ok(geardyn::severity::unwrapped_pinion_angle(&r.trajectory)?)
    })?;
    let d = PyDict::new(py);
    d.set_item("table", mat(py, n, cols, table)?)?;
    d.set_item("unwrapped_pinion_angle_rad", vec1(py, unwrapped))?;
    d.set_item("columns", run::SIMULATION_COLUMNS.to_vec())?;
    d.set_item("states", mat(py, n, states.len() / n.max(1), states)?)?;
    d.set_item("accelerations", mat(py, n, accel.len() / n.max(1), accel)?)?;
    d.set_item(
        "summary",
        serde_json::to_string(&r.summary()).map_err(|e| crate::to_py_err(py, e.into()))?,
    )?;
    Ok(d)
}

/// `speed_grid(from, to, step)`: the speed list of `geardyn bifurcation
/// --from --to --step` [rpm] (the same rounding).
#[pyfunction]
fn speed_grid<'py>(
    py: Python<'py>,
    from: f64,
    to: f64,
    step: f64,
) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
    let v = guarded(py, || Ok(geardyn::studies::speed_grid(from, to, step)?))?;
    Ok(vec1(py, v))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyScenario>()?;
    m.add_function(wrap_pyfunction!(check_fault, m)?)?;
    m.add_function(wrap_pyfunction!(geometry, m)?)?;
    m.add_function(wrap_pyfunction!(profile, m)?)?;
    m.add_function(wrap_pyfunction!(stiffness, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(speed_grid, m)?)?;
    Ok(())
}
