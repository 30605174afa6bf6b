//! The front ends' `synth` and `diagnose`: a synthetic recording from a
//! request in field units (its checks, its `recording.json` metadata) and
//! the diagnosis's `summary.json`, one rule for the CLI and Python.

use anyhow::Result;
use geardyn::diagnose::{EstimateSettings, FaultType};
use geardyn::faults::Fault;
use geardyn::sensor::{HousingPath, Recording, RecordingSettings, SpeedProfile};
use serde_json::{json, Value};

use crate::diagnose::{library_fault, synth, Diagnosis, LibraryGrid};
use crate::heldout::{heldout_path, severity_range};
use crate::scenario::{Scenario, ScenarioError};
use crate::sensor::{housing_path, SensorToml};

/// The files of a recording, written as a set
/// ([`crate::recording::write_set`]).
pub const RECORDING_FILES: [&str; 4] = [
    "recording.wav",
    "recording.csv",
    "recording.npy",
    "recording.json",
];

/// Channel names of the files, in column order (`time_s` not in the WAV).
pub const CHANNELS: [&str; 3] = ["time_s", "acceleration_m_per_s2", "tacho_v"];

/// Which housing a synthetic recording passes through.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Housing {
    /// The scenario's `[sensor]` housing (or the default).
    Scenario,
    /// The held-out housing of the evaluation ([`heldout_path`]).
    Heldout,
}

impl Housing {
    /// `scenario` or `heldout`.
    pub fn name(self) -> &'static str {
        match self {
            Housing::Scenario => "scenario",
            Housing::Heldout => "heldout",
        }
    }

    /// Parses `scenario` or `heldout`.
    pub fn parse(s: &str) -> Result<Housing> {
        match s {
            "scenario" => Ok(Housing::Scenario),
            "heldout" => Ok(Housing::Heldout),
            _ => Err(ScenarioError(format!(
                "invalid housing = {s:?}: must be \"scenario\" or \"heldout\""
            ))
            .into()),
        }
    }
}

/// A synthetic recording's request, in field units.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthRequest {
    /// A crack of the library's family of this percentage [%] on `tooth`.
    pub crack_pct: Option<f64>,
    /// A spall of the library's family of this length [mm] on `tooth`.
    pub spall_mm: Option<f64>,
    /// Pinion tooth of the crack or spall.
    pub tooth: u32,
    /// Mean pinion speed [rpm].
    pub speed_rpm: f64,
    /// SNR [dB]; `None`: no noise.
    pub snr_db: Option<f64>,
    /// Seed of the noise.
    pub seed: u64,
    /// Length [s].
    pub duration_s: f64,
    /// Sample rate [Hz], a whole number.
    pub sample_rate_hz: f64,
    /// Linear speed drift over the recording [% of the mean].
    pub speed_drift_pct: f64,
    /// Amplitude of the sinusoidal speed fluctuation [%].
    pub speed_fluctuation_pct: f64,
    /// Period of the fluctuation [s].
    pub fluctuation_period_s: f64,
    /// Tacho pulses per pinion revolution.
    pub tacho_ppr: usize,
    /// The housing.
    pub housing: Housing,
}

impl Default for SynthRequest {
    /// `geardyn synth`'s defaults: healthy, 3000 rpm, 20 dB, seed 1, 10 s at
    /// 50 kHz, no drift, a 0.5 % fluctuation of period 2 s, one tacho pulse
    /// per revolution, the scenario's housing.
    fn default() -> Self {
        SynthRequest {
            crack_pct: None,
            spall_mm: None,
            tooth: 0,
            speed_rpm: 3000.0,
            snr_db: Some(20.0),
            seed: 1,
            duration_s: 10.0,
            sample_rate_hz: 50_000.0,
            speed_drift_pct: 0.0,
            speed_fluctuation_pct: 0.5,
            fluctuation_period_s: 2.0,
            tacho_ppr: 1,
            housing: Housing::Scenario,
        }
    }
}

/// A synthetic recording with its metadata (`recording.json`).
#[derive(Debug, Clone)]
pub struct SynthOutput {
    /// The recording.
    pub recording: Recording,
    /// `recording.json`.
    pub meta: Value,
}

/// Makes the recording of `request` on `scenario` with its faults and
/// `extra` (the CLI's `--crack`/`--spall` geometries).
///
/// Errors: a crack and a spall both given, a sample rate that is not a
/// whole number of Hz (a WAV header holds an integer rate), and every error
/// of the fault, the speed and the recording settings.
pub fn synth_recording(
    scenario: &Scenario,
    extra: &[Fault],
    request: &SynthRequest,
) -> Result<SynthOutput> {
    let r = request;
    let pair = scenario.gear_pair()?;
    if r.crack_pct.is_some() && r.spall_mm.is_some() {
        return Err(
            ScenarioError("invalid fault: give crack_pct or spall_mm, not both".into()).into(),
        );
    }
    let mut faults = extra.to_vec();
    if let Some(p) = r.crack_pct {
        faults.extend(library_fault(&pair, FaultType::Crack, p, r.tooth)?);
    }
    if let Some(l) = r.spall_mm {
        faults.extend(library_fault(&pair, FaultType::Spall, l, r.tooth)?);
    }
    let fs = r.sample_rate_hz;
    if !(fs.is_finite() && (1.0..=4_294_967_295.0).contains(&fs) && fs.fract() == 0.0) {
        return Err(ScenarioError(format!(
            "invalid sample_rate_hz = {fs}: must be a whole number of Hz (a WAV header holds an integer rate)"
        ))
        .into());
    }
    let path: HousingPath = match r.housing {
        Housing::Scenario => housing_path(scenario),
        Housing::Heldout => heldout_path(),
    };
    let settings = RecordingSettings {
        sample_rate_hz: fs,
        duration_s: r.duration_s,
        speed: SpeedProfile {
            mean_rpm: r.speed_rpm,
            drift_fraction: r.speed_drift_pct / 100.0,
            fluctuation_fraction: r.speed_fluctuation_pct / 100.0,
            fluctuation_period_s: r.fluctuation_period_s,
        },
        snr_db: r.snr_db,
        seed: r.seed,
        tacho_pulses_per_revolution: r.tacho_ppr,
        start_angle_rad: 0.0,
    };
    let (rec, truth) = synth(scenario, &faults, &path, &settings)?;
    let n = rec.acceleration.len();
    let range = severity_range(&LibraryGrid::default(), truth.fault_type);
    let meta = json!({
        "sample_rate_hz": rec.sample_rate_hz,
        "samples": n,
        "duration_s": n as f64 / rec.sample_rate_hz,
        "channels": CHANNELS,
        "wav_channels": &CHANNELS[1..],
        "units": {"time_s": "s", "acceleration_m_per_s2": "m/s^2", "tacho_v": "V"},
        "tacho_pulses_per_revolution": r.tacho_ppr,
        "truth": {
            "fault_type": truth.fault_type,
            "severity": truth.severity,
            "unit": truth.unit,
            "faults": truth.faults,
            "library_severity_range": if truth.fault_type == FaultType::Healthy { Value::Null } else { json!([0.0, range]) },
            "speed_rpm": {
                "mean": r.speed_rpm,
                "drift_pct": r.speed_drift_pct,
                "fluctuation_pct": r.speed_fluctuation_pct,
                "fluctuation_period_s": r.fluctuation_period_s,
                "min": rec.speed_rpm.iter().copied().fold(f64::INFINITY, f64::min),
                "max": rec.speed_rpm.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            },
        },
        "snr_db": settings.snr_db,
        "noise_std_m_per_s2": rec.noise_std,
        "seed": r.seed,
        "max_order": rec.max_order,
        "housing": r.housing.name(),
        "sensor": SensorToml::from_path(&path),
        "load_torque_nm": scenario.load.torque_nm,
    });
    Ok(SynthOutput {
        recording: rec,
        meta,
    })
}

/// The time of sample `i` at `sample_rate_hz` [s] (the files' `time_s`).
pub fn sample_time(i: usize, sample_rate_hz: f64) -> f64 {
    i as f64 / sample_rate_hz
}

/// The diagnosis's `summary.json` (the same keys whatever the answer):
/// `signal` names where the samples came from (a file, or `array` from
/// Python), `channel` the channel used, `sample_rate_hz` the rate.
pub fn summary(
    d: &Diagnosis,
    signal: &str,
    channel: &str,
    sample_rate_hz: f64,
    settings: &EstimateSettings,
    torque_nm: f64,
) -> Value {
    let e = &d.estimate;
    json!({
        "fault_type": e.fault_type,
        "probabilities": e.probabilities,
        "severity": e.severity,
        "severity_if_crack": e.severity_if_crack,
        "severity_if_spall": e.severity_if_spall,
        "speed_rpm": d.speed_rpm,
        "speed_range_rpm": [d.speed_range_rpm.0, d.speed_range_rpm.1],
        "speed_source": d.speed_source,
        "library_speed_rpm": d.library_speed_rpm,
        "load_torque_nm": torque_nm,
        "revolutions": d.revolutions,
        "signal": signal,
        "channel": channel,
        "sample_rate_hz": sample_rate_hz,
        "mesh_harmonic_bands": e.bands,
        "noise_variance_per_order_records": e.noise_variance_records,
        "noise_variance_per_order_used": e.noise_variance,
        "noise_variance_per_order_by_band": e.band_noise_variance,
        "model_discrepancy": d.calibration,
        "library": d.library,
        "seconds": {"tracking_and_indicators": d.seconds_tracking, "library": d.library.seconds, "matching": d.seconds_matching},
        "settings": EstimateSettings {
            discrepancy_factor_crack: d.calibration.factor_crack,
            discrepancy_factor_spall: d.calibration.factor_spall,
            ..*settings
        },
        "method": "TSA orders near each mesh harmonic matched to simulated housing accelerations (healthy, cracks by percentage, spalls by length, at the library speed); nuisance: a complex gain polynomial per mesh harmonic (transfer path), the fault's angle (integrated by Laplace's method), the noise level (records' scatter per band plus the model discrepancy: the best fit's residual there beyond the noise times the calibrated factor); priors 1/3 per type, uniform in severity; severity = posterior median, low/high = 5 %/95 % quantiles",
        "evidence": {
            "figure": "evidence.png",
            "tsa": "tsa.csv",
            "likelihood": "fits.csv",
            "indicators": "indicators.json",
        },
    })
}

/// The indicators' JSON of a diagnosis (`indicators.json`).
pub fn indicators_json(d: &Diagnosis) -> Value {
    json!({
        "paper": d.indicators.paper,
        "tsa_metrics": d.indicators.tsa_metrics,
        "na4": d.indicators.na4.last(),
        "nb4": d.indicators.nb4.last(),
        "na4_star": d.indicators.na4_star.last(),
        "nb4_star": d.indicators.nb4_star.last(),
        "revolutions": d.indicators.revolutions,
        "note": "NA4* and NB4* against the recording's own running average (no healthy reference recording given)",
    })
}
