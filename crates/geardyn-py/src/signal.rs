//! Condition indicators of a user's signal.

use geardyn::indicators::ShaftPosition;
use geardyn_scenario::{run, ScenarioError};
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::vec1;
use crate::{detached, to_py_err};

/// Indicators of `signal`: shaft positions either uniform (`sample_rate_hz`
/// and `speed_rpm`) or per sample (`angle_rad`, unwrapped, increasing).
#[pyfunction]
#[pyo3(signature = (signal, teeth, points_per_revolution, sample_rate_hz=None, speed_rpm=None, angle_rad=None))]
fn indicators<'py>(
    py: Python<'py>,
    signal: PyReadonlyArray1<'py, f64>,
    teeth: usize,
    points_per_revolution: usize,
    sample_rate_hz: Option<f64>,
    speed_rpm: Option<f64>,
    angle_rad: Option<PyReadonlyArray1<'py, f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let x = signal.as_slice()?;
    let angle = match &angle_rad {
        Some(a) => Some(a.as_slice()?),
        None => None,
    };
    let r = detached(py, || {
        let position =
            match (angle, sample_rate_hz, speed_rpm) {
                (Some(a), None, None) => {
                    if a.len() != x.len() {
                        return Err(ScenarioError(format!(
                            "angle_rad has {} samples, signal {}: give one angle per sample",
                            a.len(),
                            x.len()
                        ))
                        .into());
                    }
                    ShaftPosition::Angle(a)
                }
                (None, Some(fs), Some(rpm)) => {
                    for (name, v) in [("sample_rate_hz", fs), ("speed_rpm", rpm)] {
                        if !(v.is_finite() && v > 0.0) {
                            return Err(ScenarioError(format!(
                                "invalid {name} = {v}: must be a positive number"
                            ))
                            .into());
                        }
                    }
                    ShaftPosition::Uniform {
                        sample_rate_hz: fs,
                        revolution_period_s: 60.0 / rpm,
                    }
                }
                _ => return Err(ScenarioError(
                    "shaft position: give either angle_rad, or both sample_rate_hz and speed_rpm"
                        .into(),
                )
                .into()),
            };
        run::signal_indicators(x, position, teeth, points_per_revolution)
    })?;
    let d = PyDict::new(py);
    d.set_item(
        "indicators",
        serde_json::to_string(&serde_json::json!({
            "paper": r.paper,
            "tsa_metrics": r.tsa_metrics,
            "na4": r.na4.last(),
            "nb4": r.nb4.last(),
            "revolutions": r.revolutions,
        }))
        .map_err(|e| to_py_err(py, e.into()))?,
    )?;
    d.set_item("tsa", vec1(py, r.tsa))?;
    d.set_item("na4_series", vec1(py, r.na4))?;
    d.set_item("nb4_series", vec1(py, r.nb4))?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(indicators, m)?)?;
    Ok(())
}
