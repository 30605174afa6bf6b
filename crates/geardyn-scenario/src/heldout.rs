//! The held-out evaluation of the diagnosis: synthetic recordings made with
//! settings the signature library does not use (another transfer path,
//! measurement noise of 0 to 20 dB SNR, a speed drift of 2 % with a
//! fluctuation, the fault on any tooth at sizes between the library's grid
//! points, a random tacho phase), diagnosed with the scenario's default
//! path, and the detection, false-alarm and severity-error rates per SNR.

use std::path::Path;

use anyhow::Result;
use geardyn::diagnose::{EstimateSettings, FaultType};
use geardyn::sensor::{HousingMode, HousingPath, RecordingSettings, SpeedProfile};
use rayon::prelude::*;
use serde::Serialize;

use crate::diagnose::{diagnose, force_orders, library_fault, LibraryGrid, SpeedSource};
use crate::Scenario;

/// The held-out path: three modes other than the default's, at other
/// frequencies, dampings and gains (a sensor elsewhere on another housing).
pub fn heldout_path() -> HousingPath {
    HousingPath {
        modes: vec![
            HousingMode {
                frequency_hz: 2600.0,
                damping_ratio: 0.06,
                gains_per_kg: [1.0 / 30.0, 1.0 / 25.0, 1.0 / 20.0, 1.0 / 80.0],
            },
            HousingMode {
                frequency_hz: 5600.0,
                damping_ratio: 0.025,
                gains_per_kg: [1.0 / 45.0, 1.0 / 60.0, 1.0 / 15.0, 1.0 / 40.0],
            },
            HousingMode {
                frequency_hz: 11000.0,
                damping_ratio: 0.04,
                gains_per_kg: [1.0 / 50.0, 1.0 / 20.0, 1.0 / 30.0, 1.0 / 25.0],
            },
        ],
    }
}

/// Settings of the evaluation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HeldOutSettings {
    /// SNRs [dB].
    pub snr_db: Vec<f64>,
    /// Trials per class (healthy, crack, spall) and SNR.
    pub trials: usize,
    /// Mean speed [rpm].
    pub speed_rpm: f64,
    /// Recording length [s].
    pub duration_s: f64,
    /// Sample rate [Hz].
    pub sample_rate_hz: f64,
    /// Speed drift over a recording (fraction).
    pub drift_fraction: f64,
    /// Smallest crack and spall of the trials (% and mm); the largest are
    /// the library's range's top less 5 units.
    pub smallest: (f64, f64),
    /// First seed.
    pub seed: u64,
    /// The recordings' transfer path ([`heldout_path`]).
    pub path: HousingPath,
    /// Settings of the estimate.
    pub estimate: EstimateSettings,
}

impl Default for HeldOutSettings {
    /// 20, 10 and 0 dB, 20 trials per class, 3000 rpm, 4 s at 50 kHz, 2 %
    /// drift, cracks from 20 % and spalls from 10 mm.
    fn default() -> Self {
        HeldOutSettings {
            snr_db: vec![20.0, 10.0, 0.0],
            trials: 20,
            speed_rpm: 3000.0,
            duration_s: 4.0,
            sample_rate_hz: 50_000.0,
            drift_fraction: 0.02,
            smallest: (20.0, 10.0),
            seed: 1,
            path: heldout_path(),
            estimate: EstimateSettings::default(),
        }
    }
}

/// One trial.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trial {
    /// SNR [dB].
    pub snr_db: f64,
    /// True fault.
    pub truth: FaultType,
    /// True severity.
    pub severity: f64,
    /// Faulty tooth.
    pub tooth: u32,
    /// Diagnosed fault.
    pub fault_type: FaultType,
    /// Its probability.
    pub probability: f64,
    /// Severity estimate (of the true type's posterior).
    pub severity_estimate: f64,
    /// 90 % interval of it.
    pub severity_low: f64,
    /// See `severity_low`.
    pub severity_high: f64,
}

/// One row of the table: a class at an SNR.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// SNR [dB].
    pub snr_db: f64,
    /// True class.
    pub truth: FaultType,
    /// Trials.
    pub trials: usize,
    /// Share diagnosed faulty (for healthy: the false alarm rate).
    pub detected: f64,
    /// Share diagnosed as the true type.
    pub correct_type: f64,
    /// Mean |severity error| over the range (faults only).
    pub mean_severity_error: f64,
    /// Largest |severity error| over the range.
    pub max_severity_error: f64,
    /// Share of trials whose 90 % interval holds the truth.
    pub interval_coverage: f64,
    /// Mean width of the 90 % interval over the range.
    pub mean_interval_width: f64,
}

/// The library's severity range of a fault type (0 to its largest).
pub fn severity_range(grid: &LibraryGrid, f: FaultType) -> f64 {
    match f {
        FaultType::Healthy => 1.0,
        FaultType::Crack => grid.crack_pct.last().copied().unwrap_or(1.0),
        FaultType::Spall => grid.spall_mm.last().copied().unwrap_or(1.0),
    }
}

/// Runs the evaluation (trials in parallel; the library from `cache_dir`).
pub fn run(
    scenario: &Scenario,
    settings: &HeldOutSettings,
    cache_dir: Option<&Path>,
) -> Result<(Vec<Trial>, Vec<Row>)> {
    let grid = LibraryGrid::default();
    let pair = scenario.gear_pair()?;
    let z = pair.pinion.teeth;
    let golden = 0.618_033_988_749_895;
    let mut truths = Vec::new();
    for f in FaultType::ALL {
        for i in 0..settings.trials {
            let u = ((i as f64 + 1.0) * golden + settings.seed as f64 * 0.1).fract();
            let sev = match f {
                FaultType::Healthy => 0.0,
                FaultType::Crack => {
                    settings.smallest.0 + u * (severity_range(&grid, f) - 5.0 - settings.smallest.0)
                }
                FaultType::Spall => {
                    settings.smallest.1 + u * (severity_range(&grid, f) - 5.0 - settings.smallest.1)
                }
            };
            // Any tooth but the library's tooth 0.
            truths.push((f, sev, 1 + ((i * 7 + 3) as u32) % (z - 1), i));
        }
    }
    // Build (or read) the library once before the trials run in parallel.
    let lib_speed = crate::diagnose::library_speed(settings.speed_rpm);
    let (library, info) = crate::diagnose::cached_library(scenario, lib_speed, &grid, cache_dir)?;
    crate::diagnose::cached_calibration(
        scenario,
        &library,
        &info.key,
        &settings.estimate,
        cache_dir,
    )?;
    let path = settings.path.clone();
    let est = settings.estimate;
    let trials: Vec<Vec<Trial>> = truths
        .par_iter()
        .map(|&(f, sev, tooth, i)| -> Result<Vec<Trial>> {
            let faults = library_fault(&pair, f, sev, tooth)?;
            let forces = force_orders(scenario, &faults, settings.speed_rpm)?;
            let mut out = Vec::new();
            for (j, &snr) in settings.snr_db.iter().enumerate() {
                let seed = settings.seed * 1_000_003 + (i as u64) * 101 + j as u64 + 7 * f as u64;
                let rs = RecordingSettings {
                    sample_rate_hz: settings.sample_rate_hz,
                    duration_s: settings.duration_s,
                    speed: SpeedProfile {
                        mean_rpm: settings.speed_rpm,
                        drift_fraction: settings.drift_fraction,
                        fluctuation_fraction: 0.005,
                        fluctuation_period_s: 1.7,
                    },
                    snr_db: Some(snr),
                    seed,
                    tacho_pulses_per_revolution: 1,
                    start_angle_rad: (seed as f64 * golden).fract() * std::f64::consts::TAU,
                };
                let rec = geardyn::sensor::synthesize(&forces, &path, z as usize, &rs)?;
                let d = diagnose(
                    scenario,
                    &rec.acceleration,
                    rec.sample_rate_hz,
                    SpeedSource::Tacho {
                        signal: &rec.tacho,
                        pulses_per_revolution: 1,
                    },
                    cache_dir,
                    &grid,
                    &est,
                )?;
                let e = &d.estimate;
                let s = match f {
                    FaultType::Spall => &e.severity_if_spall,
                    _ => &e.severity_if_crack,
                };
                out.push(Trial {
                    snr_db: snr,
                    truth: f,
                    severity: sev,
                    tooth,
                    fault_type: e.fault_type,
                    probability: e.probabilities.of(e.fault_type),
                    severity_estimate: s.estimate,
                    severity_low: s.low,
                    severity_high: s.high,
                });
            }
            Ok(out)
        })
        .collect::<Result<_>>()?;
    let trials: Vec<Trial> = trials.into_iter().flatten().collect();
    let mut rows = Vec::new();
    for &snr in &settings.snr_db {
        for f in FaultType::ALL {
            let t: Vec<&Trial> = trials
                .iter()
                .filter(|t| t.snr_db == snr && t.truth == f)
                .collect();
            let n = t.len().max(1) as f64;
            let range = severity_range(&grid, f);
            let errs: Vec<f64> = if f == FaultType::Healthy {
                vec![0.0]
            } else {
                t.iter()
                    .map(|t| (t.severity_estimate - t.severity).abs() / range)
                    .collect()
            };
            rows.push(Row {
                snr_db: snr,
                truth: f,
                trials: t.len(),
                detected: t
                    .iter()
                    .filter(|t| t.fault_type != FaultType::Healthy)
                    .count() as f64
                    / n,
                correct_type: t.iter().filter(|t| t.fault_type == f).count() as f64 / n,
                mean_severity_error: errs.iter().sum::<f64>() / errs.len() as f64,
                max_severity_error: errs.iter().copied().fold(0.0, f64::max),
                mean_interval_width: if f == FaultType::Healthy {
                    f64::NAN
                } else {
                    t.iter()
                        .map(|t| (t.severity_high - t.severity_low) / range)
                        .sum::<f64>()
                        / n
                },
                interval_coverage: if f == FaultType::Healthy {
                    f64::NAN
                } else {
                    t.iter()
                        .filter(|t| t.severity_low <= t.severity && t.severity <= t.severity_high)
                        .count() as f64
                        / n
                },
            });
        }
    }
    Ok((trials, rows))
}
