//! Synthetic recordings and the diagnosis of a recording, from a scenario:
//! the signature library (built at the measured speed and the scenario's
//! load, cached by scenario and speed), order tracking, TSA, every
//! indicator and the model-based estimate. `geardyn synth`, `geardyn
//! diagnose` and `geardyn bench diagnose` run these.
//!
//! # Library
//! The healthy pair, the crack of [`FaultGrowth::paper_crack`] (Table 2's
//! Case 6 shape) at [`LibraryGrid::crack_pct`] and the paper's spall
//! ([`FaultGrowth::paper_spall`]) at [`LibraryGrid::spall_mm`], all on
//! pinion tooth 0, each a run of the scenario's model (its solver settings,
//! load and stiffness model; its own `[[fault]]`s left out) at the library
//! speed: the measured speed rounded to a geometric grid of
//! [`SPEED_GRID_STEP`] (so that recordings at one operating point share a
//! library; the remaining speed error, at most a quarter percent, is one of
//! the estimate's nuisances). Cached as JSON in a folder under a name from
//! a 64-bit FNV-1a hash of the library's scenario, speed, grid and
//! [`LIBRARY_VERSION`] (the key is stored in the file and checked on
//! reading).

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use geardyn::diagnose::{
    angle_from_pulses, calibrate_discrepancy, estimate, perturbed_housings, pulse_times,
    refine_speed, DiscrepancyCalibration, Estimate, EstimateSettings, FaultType, MeasuredOrders,
    Signature, SignatureLibrary, MIN_REVOLUTIONS,
};
use geardyn::faults::{Fault, FaultGrowth};
use geardyn::geometry::GearPair;
use geardyn::indicators::{RevolutionRecords, ShaftPosition, SignalDecomposition, TsaConfig};
use geardyn::sensor::{
    revolution_from_orders, synthesize, ForceOrders, HousingPath, Recording, RecordingSettings,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::run::{
    mesh_stiffness, signal_indicators, simulate_with, SignalIndicators, StarReference,
};
use crate::scenario::{Scenario, ScenarioError};

/// Version of the library's contents; a change of the simulation or the
/// stored form changes it, and old cache files are rebuilt.
pub const LIBRARY_VERSION: &str = "geardyn-signatures-1";

/// Version of the discrepancy calibration's method and stored form.
pub const CALIBRATION_VERSION: &str = "geardyn-discrepancy-2";

/// Perturbed housings of the calibration
/// ([`geardyn::diagnose::calibrate_discrepancy`]).
pub const CALIBRATION_HOUSINGS: usize = 4;

/// Seed of the perturbed housings.
pub const CALIBRATION_SEED: u64 = 1;

/// The share of the calibration's trials whose 90 % interval holds the
/// truth.
pub const CALIBRATION_COVERAGE: f64 = 0.9;

/// Relative step of the geometric grid of library speeds.
pub const SPEED_GRID_STEP: f64 = 0.005;

/// Points per revolution of the diagnosis's TSA.
pub const TSA_POINTS: usize = 1024;

/// Highest frequency of the measurement used, a fraction of the sample
/// rate (the pass band of a measurement chain's anti-alias filter).
pub const PASS_BAND_FRACTION: f64 = 0.4;

/// The severities of the library.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LibraryGrid {
    /// Crack percentages [%].
    pub crack_pct: Vec<f64>,
    /// Spall lengths [mm].
    pub spall_mm: Vec<f64>,
}

impl Default for LibraryGrid {
    /// Cracks 5 to 75 % in steps of 5 % (the paper's crack model reaches
    /// 78 %), spalls 5 to 70 mm in steps of 5 mm (70 mm: the common face
    /// width).
    fn default() -> Self {
        LibraryGrid {
            crack_pct: (1..=15).map(|i| 5.0 * i as f64).collect(),
            spall_mm: (1..=14).map(|i| 5.0 * i as f64).collect(),
        }
    }
}

/// The library speed for a measured speed (module documentation).
pub fn library_speed(rpm: f64) -> f64 {
    let r = (1.0 + SPEED_GRID_STEP).ln();
    ((rpm.ln() / r).round() * r).exp()
}

/// The scenario the library runs: `scenario` without its faults and its
/// `[sensor]` (the bearing forces depend on neither).
fn library_scenario(scenario: &Scenario) -> Scenario {
    let mut s = scenario.clone();
    s.faults.clear();
    s.sensor = None;
    s
}

/// The fault `fault` of `severity` (% or mm) of the library's family on
/// pinion tooth `tooth`.
pub fn library_fault(
    pair: &GearPair,
    fault: FaultType,
    severity: f64,
    tooth: u32,
) -> Result<Vec<Fault>> {
    let (growth, si, field) = match fault {
        FaultType::Healthy => return Ok(Vec::new()),
        FaultType::Crack => (FaultGrowth::paper_crack(), severity, "crack_pct"),
        FaultType::Spall => (
            FaultGrowth::paper_spall(pair),
            severity * 1e-3,
            "spall_length_mm",
        ),
    };
    let mut f = growth.fault(pair, si, field)?;
    if tooth >= pair.pinion.teeth {
        return Err(ScenarioError(format!(
            "invalid tooth = {tooth}: the pinion has teeth 0 to {}",
            pair.pinion.teeth - 1
        ))
        .into());
    }
    match &mut f {
        Fault::Crack(c) => c.tooth = tooth,
        Fault::Spall(s) => s.tooth = tooth,
    }
    Ok(vec![f])
}

/// The bearing forces of the scenario's model with `faults` at `speed_rpm`.
pub fn force_orders(scenario: &Scenario, faults: &[Fault], speed_rpm: f64) -> Result<ForceOrders> {
    let k = mesh_stiffness(scenario, faults)?;
    let (model, traj, _) = simulate_with(scenario, &k, speed_rpm)?;
    Ok(ForceOrders::from_trajectory(model.params(), &traj)?)
}

/// Builds the library at `speed_rpm` (computed in parallel).
pub fn build_library(
    scenario: &Scenario,
    speed_rpm: f64,
    grid: &LibraryGrid,
) -> Result<SignatureLibrary> {
    let s = library_scenario(scenario);
    let pair = s.gear_pair()?;
    let mut cases = vec![(FaultType::Healthy, 0.0)];
    cases.extend(grid.crack_pct.iter().map(|v| (FaultType::Crack, *v)));
    cases.extend(grid.spall_mm.iter().map(|v| (FaultType::Spall, *v)));
    let signatures = cases
        .par_iter()
        .map(|&(fault, severity)| -> Result<Signature> {
            let faults = library_fault(&pair, fault, severity, 0)?;
            let forces = force_orders(&s, &faults, speed_rpm)
                .with_context(|| format!("library signature {} {severity}", fault.name()))?;
            Ok(Signature {
                fault,
                severity,
                forces,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let lib = SignatureLibrary {
        speed_rpm,
        teeth: pair.pinion.teeth as usize,
        signatures,
    };
    lib.validate()?;
    Ok(lib)
}

/// Where a library came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CacheInfo {
    /// The cache file (`None` without a cache folder).
    pub path: Option<PathBuf>,
    /// Read from the cache.
    pub hit: bool,
    /// The key's hash.
    pub key: String,
    /// Seconds to build or read it.
    pub seconds: f64,
}

#[derive(Serialize, Deserialize)]
struct CacheFile {
    key: String,
    library: SignatureLibrary,
}

fn fnv1a(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The default cache folder: `$GEARDYN_CACHE`, else `$XDG_CACHE_HOME/geardyn`,
/// else `$HOME/.cache/geardyn`; `None` when none is set.
pub fn default_cache_dir() -> Option<PathBuf> {
    if let Some(d) = std::env::var_os("GEARDYN_CACHE") {
        return Some(PathBuf::from(d));
    }
    if let Some(d) = std::env::var_os("XDG_CACHE_HOME") {
        return Some(PathBuf::from(d).join("geardyn"));
    }
    std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache").join("geardyn"))
}

/// The library at `speed_rpm` from `cache_dir` when it holds it, else built
/// and stored there (atomically; a cache that cannot be written is only a
/// warning on stderr, the diagnosis goes on).
pub fn cached_library(
    scenario: &Scenario,
    speed_rpm: f64,
    grid: &LibraryGrid,
    cache_dir: Option<&Path>,
) -> Result<(SignatureLibrary, CacheInfo)> {
    let start = Instant::now();
    let key = format!(
        "{LIBRARY_VERSION}\nspeed_rpm={speed_rpm:.9}\ngrid={}\n{}",
        serde_json::to_string(grid)?,
        library_scenario(scenario).to_toml()
    );
    let hash = format!("{:016x}", fnv1a(&key));
    let path = cache_dir.map(|d| d.join(format!("signatures-{hash}.json")));
    if let Some(p) = &path {
        if let Ok(text) = std::fs::read_to_string(p) {
            if let Ok(file) = serde_json::from_str::<CacheFile>(&text) {
                if file.key == key && file.library.validate().is_ok() {
                    return Ok((
                        file.library,
                        CacheInfo {
                            path: path.clone(),
                            hit: true,
                            key: hash,
                            seconds: start.elapsed().as_secs_f64(),
                        },
                    ));
                }
            }
        }
    }
    let library = build_library(scenario, speed_rpm, grid)?;
    if let Some(p) = &path {
        let file = CacheFile { key, library };
        let bytes = serde_json::to_vec(&file)?;
        if let Err(e) = crate::write_atomic(p, &bytes) {
            eprintln!(
                "warning: the signature library could not be cached at {}: {e:#}",
                p.display()
            );
        }
        return Ok((
            file.library,
            CacheInfo {
                path,
                hit: false,
                key: hash,
                seconds: start.elapsed().as_secs_f64(),
            },
        ));
    }
    Ok((
        library,
        CacheInfo {
            path: None,
            hit: false,
            key: hash,
            seconds: start.elapsed().as_secs_f64(),
        },
    ))
}

/// The calibration of the model discrepancy's factor for `library`
/// (`library_key`: its [`CacheInfo::key`]) through the scenario's path at
/// `settings`, from `cache_dir` when it holds it, else computed
/// ([`geardyn::diagnose::calibrate_discrepancy`] on
/// [`CALIBRATION_HOUSINGS`] housings from [`CALIBRATION_SEED`]) and stored
/// there (as the library is).
pub fn cached_calibration(
    scenario: &Scenario,
    library: &SignatureLibrary,
    library_key: &str,
    settings: &EstimateSettings,
    cache_dir: Option<&Path>,
) -> Result<(DiscrepancyCalibration, CacheInfo)> {
    let start = Instant::now();
    let path = crate::sensor::housing_path(scenario);
    let s = EstimateSettings {
        discrepancy_factor_crack: 1.0,
        discrepancy_factor_spall: 1.0,
        ..*settings
    };
    let key = format!(
        "{CALIBRATION_VERSION}\nlibrary={library_key}\nhousings={CALIBRATION_HOUSINGS}\nseed={CALIBRATION_SEED}\ncoverage={CALIBRATION_COVERAGE}\nsettings={}\npath={}",
        serde_json::to_string(&s)?,
        serde_json::to_string(&path)?
    );
    let hash = format!("{:016x}", fnv1a(&key));
    let file = cache_dir.map(|d| d.join(format!("discrepancy-{hash}.json")));
    let info = |hit: bool| CacheInfo {
        path: file.clone(),
        hit,
        key: hash.clone(),
        seconds: start.elapsed().as_secs_f64(),
    };
    if let Some(p) = &file {
        if let Ok(text) = std::fs::read_to_string(p) {
            if let Ok(c) = serde_json::from_str::<CalibrationFile>(&text) {
                if c.key == key {
                    return Ok((c.calibration, info(true)));
                }
            }
        }
    }
    let housings = perturbed_housings(&path, CALIBRATION_HOUSINGS, CALIBRATION_SEED);
    let calibration = calibrate_discrepancy(library, &path, &housings, &s, CALIBRATION_COVERAGE)?;
    if let Some(p) = &file {
        let c = CalibrationFile { key, calibration };
        if let Err(e) = crate::write_atomic(p, &serde_json::to_vec(&c)?) {
            eprintln!(
                "warning: the discrepancy calibration could not be cached at {}: {e:#}",
                p.display()
            );
        }
        return Ok((c.calibration, info(false)));
    }
    Ok((calibration, info(false)))
}

#[derive(Serialize, Deserialize)]
struct CalibrationFile {
    key: String,
    calibration: DiscrepancyCalibration,
}

/// The model discrepancy's factors a diagnosis used, and where they came
/// from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CalibrationInfo {
    /// `kappa` of the cracks.
    pub factor_crack: f64,
    /// `kappa` of the spalls.
    pub factor_spall: f64,
    /// Share of the calibration's crack trials whose 90 % interval held the
    /// truth at `factor_crack`.
    pub coverage_crack: f64,
    /// The same for the spalls.
    pub coverage_spall: f64,
    /// Calibration trials.
    pub trials: usize,
    /// The cache.
    pub cache: CacheInfo,
}

/// The true fault of a synthetic recording.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Truth {
    /// `healthy`, `crack` or `spall` (of the first fault; all are listed).
    pub fault_type: FaultType,
    /// Its severity: crack percentage [%] or spall length [mm] (0 healthy).
    pub severity: f64,
    /// Unit of the severity.
    pub unit: String,
    /// Every fault, in words.
    pub faults: Vec<String>,
}

/// The truth of `faults` on `pair`.
pub fn truth(pair: &GearPair, faults: &[Fault]) -> Truth {
    let describe = |f: &Fault| {
        match f {
        Fault::Crack(c) => format!(
            "crack on {:?} tooth {}: {:.2} % ({:?})",
            c.gear,
            c.tooth,
            c.percentage(pair),
            c.profile
        ),
        Fault::Spall(s) => format!(
            "spall on {:?} tooth {}: length {:.3} mm, width {:.3} mm, depth {:.3} mm, start {:.3} mm",
            s.gear,
            s.tooth,
            s.length * 1e3,
            s.width * 1e3,
            s.depth * 1e3,
            s.start * 1e3
        ),
    }
    };
    let (fault_type, severity) = match faults.first() {
        None => (FaultType::Healthy, 0.0),
        Some(Fault::Crack(c)) => (FaultType::Crack, c.percentage(pair)),
        Some(Fault::Spall(s)) => (FaultType::Spall, s.length * 1e3),
    };
    Truth {
        fault_type,
        severity,
        unit: fault_type.unit().into(),
        faults: faults.iter().map(describe).collect(),
    }
}

/// A synthetic recording of the scenario with `faults` through `path`.
pub fn synth(
    scenario: &Scenario,
    faults: &[Fault],
    path: &HousingPath,
    settings: &RecordingSettings,
) -> Result<(Recording, Truth)> {
    let pair = scenario.gear_pair()?;
    crate::limits::check_speeds(scenario, &pair, &[settings.speed.mean_rpm])?;
    let forces = force_orders(scenario, faults, settings.speed.mean_rpm)?;
    let rec = synthesize(&forces, path, pair.pinion.teeth as usize, settings)?;
    Ok((rec, truth(&pair, faults)))
}

/// Where the shaft angle of a recording comes from.
#[derive(Debug, Clone, Copy)]
pub enum SpeedSource<'a> {
    /// A tacho channel of the same length and rate as the signal.
    Tacho {
        /// The tacho samples.
        signal: &'a [f64],
        /// Pulses per pinion revolution.
        pulses_per_revolution: usize,
    },
    /// A constant nominal speed [rpm], refined on the mesh line.
    Speed(f64),
}

/// Everything a diagnosis gives.
#[derive(Debug, Clone, Serialize)]
pub struct Diagnosis {
    /// The estimate.
    pub estimate: Estimate,
    /// Mean pinion speed measured [rpm].
    pub speed_rpm: f64,
    /// Lowest and highest pulse-to-pulse speed [rpm].
    pub speed_range_rpm: (f64, f64),
    /// Speed of the library's runs [rpm].
    pub library_speed_rpm: f64,
    /// Where the speed came from: `tacho` or `speed`.
    pub speed_source: String,
    /// Revolutions averaged.
    pub revolutions: usize,
    /// Every indicator of the signal and its TSA.
    #[serde(skip)]
    pub indicators: SignalIndicators,
    /// The TSA, [`TSA_POINTS`] angles.
    #[serde(skip)]
    pub tsa: Vec<f64>,
    /// The TSA limited to the matched bands.
    #[serde(skip)]
    pub tsa_bands: Vec<f64>,
    /// The best fit in those bands.
    #[serde(skip)]
    pub best_fit: Vec<f64>,
    /// The TSA's residual signal (shaft orders and mesh harmonics removed).
    #[serde(skip)]
    pub residual: Vec<f64>,
    /// The library's origin.
    pub library: CacheInfo,
    /// The model discrepancy's calibration.
    pub calibration: CalibrationInfo,
    /// Seconds of order tracking and averaging, and of matching.
    pub seconds_tracking: f64,
    /// Seconds of matching.
    pub seconds_matching: f64,
}

/// Diagnoses `signal` sampled at `sample_rate_hz` on the scenario's pair.
///
/// Errors (each naming the value and what is allowed): an empty signal or a
/// non-finite sample, a bad sample rate or one too low for the first mesh
/// harmonic, a tacho of another length, with missing or extra pulses, too
/// few revolutions for the averaging, no mesh line at a given speed.
pub fn diagnose(
    scenario: &Scenario,
    signal: &[f64],
    sample_rate_hz: f64,
    source: SpeedSource<'_>,
    cache_dir: Option<&Path>,
    grid: &LibraryGrid,
    settings: &EstimateSettings,
) -> Result<Diagnosis> {
    let start = Instant::now();
    if signal.is_empty() {
        return Err(ScenarioError("invalid signal: it has no samples".into()).into());
    }
    if let Some(i) = signal.iter().position(|v| !v.is_finite()) {
        return Err(ScenarioError(format!(
            "invalid signal[{i}] = {}: every sample must be finite ({} of {} samples are not); a diagnosis of a broken recording would be a guess",
            signal[i],
            signal.iter().filter(|v| !v.is_finite()).count(),
            signal.len()
        ))
        .into());
    }
    if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
        return Err(ScenarioError(format!(
            "invalid sample rate {sample_rate_hz} Hz: must be a positive number"
        ))
        .into());
    }
    let pair = scenario.gear_pair()?;
    let z = pair.pinion.teeth as usize;
    let n = signal.len();
    let (first, angle, speed, range, src) = match source {
        SpeedSource::Tacho {
            signal: tacho,
            pulses_per_revolution,
        } => {
            if tacho.len() != n {
                return Err(ScenarioError(format!(
                    "invalid tacho: {} samples against the signal's {n}; both must be sampled together",
                    tacho.len()
                ))
                .into());
            }
            if pulses_per_revolution == 0 {
                return Err(ScenarioError(
                    "invalid tacho_pulses_per_revolution = 0: must be at least 1".into(),
                )
                .into());
            }
            let pulses = pulse_times(tacho, sample_rate_hz)?;
            let a = angle_from_pulses(&pulses, pulses_per_revolution, n, sample_rate_hz)?;
            (
                a.first_sample,
                a.angle,
                a.mean_speed_rpm,
                a.speed_range_rpm,
                "tacho",
            )
        }
        SpeedSource::Speed(rpm) => {
            if !(rpm.is_finite() && rpm > 0.0) {
                return Err(ScenarioError(format!(
                    "invalid speed {rpm} rpm: must be a positive number"
                ))
                .into());
            }
            let r = refine_speed(signal, sample_rate_hz, rpm, z)?;
            let w = std::f64::consts::TAU * r / 60.0;
            let angle = (0..n).map(|i| w * i as f64 / sample_rate_hz).collect();
            (0, angle, r, (r, r), "speed")
        }
    };
    crate::limits::check_speeds(scenario, &pair, &[speed])?;
    let f_top = range.1 / 60.0;
    let max_order = (PASS_BAND_FRACTION * sample_rate_hz / f_top).floor() as usize;
    let w = (z - 1) / 2;
    if max_order < z + w {
        return Err(ScenarioError(format!(
            "wrong sample rate {sample_rate_hz} Hz for {speed:.1} rpm: the first mesh harmonic and its sidebands reach {:.0} Hz, which needs a sample rate of at least {:.0} Hz (the band below {PASS_BAND_FRACTION} f_s is used)",
            (z + w) as f64 * f_top,
            (z + w) as f64 * f_top / PASS_BAND_FRACTION
        ))
        .into());
    }
    let seg = &signal[first..first + angle.len()];
    let cfg = TsaConfig {
        points_per_revolution: TSA_POINTS,
        ..TsaConfig::default()
    };
    let revs_available = (angle[angle.len() - 1] - angle[0]) / std::f64::consts::TAU;
    if revs_available < MIN_REVOLUTIONS as f64 {
        return Err(ScenarioError(format!(
            "too few revolutions: the recording spans {revs_available:.1} pinion revolutions at {speed:.1} rpm ({:.3} s); the averaging needs at least {MIN_REVOLUTIONS} ({:.3} s at this speed)",
            angle.len() as f64 / sample_rate_hz,
            MIN_REVOLUTIONS as f64 * 60.0 / speed
        ))
        .into());
    }
    let records = RevolutionRecords::from_signal(seg, ShaftPosition::Angle(&angle), cfg)?;
    let k_hi = (max_order.min(TSA_POINTS / 2 - 1)).min(settings.max_mesh_harmonics * z + w);
    let measured = MeasuredOrders::from_records(&records, (z - w, k_hi))?;
    let indicators = signal_indicators(
        seg,
        ShaftPosition::Angle(&angle),
        z,
        TSA_POINTS,
        &scenario.indicators,
        StarReference::default(),
    )?;
    let residual =
        SignalDecomposition::new(&indicators.tsa, &scenario.indicators.mesh(z))?.residual;
    let seconds_tracking = start.elapsed().as_secs_f64();
    let lib_speed = library_speed(speed);
    let (library, cache) = cached_library(scenario, lib_speed, grid, cache_dir)?;
    let (cal, cal_cache) = cached_calibration(scenario, &library, &cache.key, settings, cache_dir)?;
    let t1 = Instant::now();
    let path = crate::sensor::housing_path(scenario);
    let settings = EstimateSettings {
        discrepancy_factor_crack: cal.factor_crack,
        discrepancy_factor_spall: cal.factor_spall,
        ..*settings
    };
    let est = estimate(&measured, &library, &path, speed, max_order, &settings)?;
    let mut in_bands = vec![realfft::num_complex::Complex64::new(0.0, 0.0); measured.orders.len()];
    for &(lo, hi) in &est.bands {
        in_bands[lo..=hi].copy_from_slice(&measured.orders[lo..=hi]);
    }
    let tsa_bands = revolution_from_orders(&in_bands, TSA_POINTS);
    let best_fit = revolution_from_orders(&est.best_fit_orders, TSA_POINTS);
    Ok(Diagnosis {
        speed_rpm: speed,
        speed_range_rpm: range,
        library_speed_rpm: lib_speed,
        speed_source: src.into(),
        revolutions: measured.revolutions,
        tsa: indicators.tsa.clone(),
        indicators,
        tsa_bands,
        best_fit,
        residual,
        library: cache,
        calibration: CalibrationInfo {
            factor_crack: cal.factor_crack,
            factor_spall: cal.factor_spall,
            coverage_crack: cal.coverage_crack,
            coverage_spall: cal.coverage_spall,
            trials: cal.trials.len(),
            cache: cal_cache,
        },
        seconds_tracking,
        seconds_matching: t1.elapsed().as_secs_f64(),
        estimate: est,
    })
}
