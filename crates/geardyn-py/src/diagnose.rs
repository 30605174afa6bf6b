//! `synth` and `diagnose`: a synthetic housing recording, and the diagnosis
//! of a signal, through the scenario crate's rules
//! (`geardyn_scenario::synth`, `geardyn_scenario::diagnose`), so the
//! recording is the CLI's `recording.npy` and the summary its
//! `summary.json` to the bit. Both run with the GIL released and honour
//! Ctrl-C ([`crate::study::run_detached`]: the exception is raised once
//! the running step returns).

use geardyn::diagnose::EstimateSettings;
use geardyn_scenario::diagnose::{
    default_cache_dir, diagnose as run_diagnose, LibraryGrid, SpeedSource,
};
use geardyn_scenario::synth::{indicators_json, summary, synth_recording, Housing, SynthRequest};
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::vec1;
use crate::scenario::PyScenario;
use crate::study::run_detached;
use crate::to_py_err;

/// A synthetic recording: `time_s`, `acceleration_m_per_s2`, `tacho_v`
/// (numpy arrays), `sample_rate_hz`, and `meta` (the CLI's
/// `recording.json`, as JSON text).
#[pyfunction]
#[pyo3(signature = (scenario, crack_pct, spall_mm, tooth, speed_rpm, snr_db, seed, duration_s, sample_rate_hz, speed_drift_pct, speed_fluctuation_pct, fluctuation_period_s, tacho_ppr, housing))]
#[allow(clippy::too_many_arguments)]
fn synth<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    crack_pct: Option<f64>,
    spall_mm: Option<f64>,
    tooth: u32,
    speed_rpm: f64,
    snr_db: Option<f64>,
    seed: u64,
    duration_s: f64,
    sample_rate_hz: f64,
    speed_drift_pct: f64,
    speed_fluctuation_pct: f64,
    fluctuation_period_s: f64,
    tacho_ppr: usize,
    housing: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let s = &scenario.inner;
    let housing = housing.to_string();
    let out = run_detached(py, 1, None, None, |_| {
        let request = SynthRequest {
            crack_pct,
            spall_mm,
            tooth,
            speed_rpm,
            snr_db,
            seed,
            duration_s,
            sample_rate_hz,
            speed_drift_pct,
            speed_fluctuation_pct,
            fluctuation_period_s,
            tacho_ppr,
            housing: Housing::parse(&housing)?,
        };
        synth_recording(s, &[], &request)
    })?;
    let rec = out.recording;
    let n = rec.acceleration.len();
    let fs = rec.sample_rate_hz;
    let d = PyDict::new(py);
    d.set_item(
        "time_s",
        vec1(
            py,
            (0..n)
                .map(|i| geardyn_scenario::synth::sample_time(i, fs))
                .collect(),
        ),
    )?;
    d.set_item("acceleration_m_per_s2", vec1(py, rec.acceleration))?;
    d.set_item("tacho_v", vec1(py, rec.tacho))?;
    d.set_item("sample_rate_hz", fs)?;
    d.set_item(
        "meta",
        serde_json::to_string(&out.meta).map_err(|e| to_py_err(py, e.into()))?,
    )?;
    Ok(d)
}

/// The diagnosis of `signal` at `fs_hz`, from a `tacho` channel (same
/// length) or a constant `speed_rpm`: `summary` (the CLI's summary.json as
/// JSON text, `signal` set to `signal_name`), `indicators` (JSON text), and
/// the evidence arrays `tsa`, `tsa_bands`, `best_fit`, `residual` (1024
/// angles of a pinion revolution), `fit_fault` (names), `fit_severity`,
/// `fit_log_likelihood`, `fit_log_likelihood_at_record_noise`.
#[pyfunction]
#[pyo3(signature = (scenario, signal, fs_hz, tacho, speed_rpm, tacho_ppr, cache, use_cache, signal_name, channel))]
#[allow(clippy::too_many_arguments)]
fn diagnose<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    signal: PyReadonlyArray1<'py, f64>,
    fs_hz: f64,
    tacho: Option<PyReadonlyArray1<'py, f64>>,
    speed_rpm: Option<f64>,
    tacho_ppr: usize,
    cache: Option<String>,
    use_cache: bool,
    signal_name: String,
    channel: String,
) -> PyResult<Bound<'py, PyDict>> {
    let x = signal.as_slice()?;
    let t = match &tacho {
        Some(t) => Some(t.as_slice()?),
        None => None,
    };
    let s = &scenario.inner;
    let cache_dir = if use_cache {
        cache
            .map(std::path::PathBuf::from)
            .or_else(default_cache_dir)
    } else {
        None
    };
    let settings = EstimateSettings::default();
    let (d, sm, ind) = run_detached(py, 1, None, None, |_| {
        let source = match (t, speed_rpm) {
            (Some(t), None) => SpeedSource::Tacho {
                signal: t,
                pulses_per_revolution: tacho_ppr,
            },
            (None, Some(rpm)) => SpeedSource::Speed(rpm),
            _ => {
                return Err(geardyn_scenario::ScenarioError(
                    "speed source: give either tacho or speed_rpm".into(),
                )
                .into())
            }
        };
        let d = run_diagnose(
            s,
            x,
            fs_hz,
            source,
            cache_dir.as_deref(),
            &LibraryGrid::default(),
            &settings,
        )?;
        let sm = summary(
            &d,
            &signal_name,
            &channel,
            fs_hz,
            &settings,
            s.load.torque_nm,
        );
        let ind = indicators_json(&d);
        Ok((d, sm, ind))
    })?;
    let out = PyDict::new(py);
    let js = |v: &serde_json::Value| serde_json::to_string(v).map_err(|e| to_py_err(py, e.into()));
    out.set_item("summary", js(&sm)?)?;
    out.set_item("indicators", js(&ind)?)?;
    out.set_item("tsa", vec1(py, d.tsa))?;
    out.set_item("tsa_bands", vec1(py, d.tsa_bands))?;
    out.set_item("best_fit", vec1(py, d.best_fit))?;
    out.set_item("residual", vec1(py, d.residual))?;
    let fits = &d.estimate.fits;
    out.set_item(
        "fit_fault",
        fits.iter().map(|f| f.fault.name()).collect::<Vec<_>>(),
    )?;
    out.set_item(
        "fit_severity",
        vec1(py, fits.iter().map(|f| f.severity).collect()),
    )?;
    out.set_item(
        "fit_log_likelihood",
        vec1(py, fits.iter().map(|f| f.log_likelihood).collect()),
    )?;
    out.set_item(
        "fit_log_likelihood_at_record_noise",
        vec1(py, fits.iter().map(|f| f.log_likelihood_noise).collect()),
    )?;
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(synth, m)?)?;
    m.add_function(wrap_pyfunction!(diagnose, m)?)?;
    Ok(())
}
