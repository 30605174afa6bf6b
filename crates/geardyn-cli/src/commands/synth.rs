//! `geardyn synth`: a synthetic recording of the scenario's gearbox with a
//! fault: the housing acceleration (the bearing forces through the
//! scenario's `[sensor]` housing, or another), measurement noise at a
//! chosen SNR, a slow speed drift and fluctuation, and a tacho channel;
//! `recording.wav`, `.csv`, `.npy` and `recording.json` (sample rate,
//! channel names, the true fault and speed).

use std::path::PathBuf;

use anyhow::Result;
use clap::{Args, ValueEnum};
use geardyn::diagnose::FaultType;
use geardyn::sensor::{RecordingSettings, SpeedProfile};
use geardyn_scenario::diagnose::{library_fault, synth, LibraryGrid};
use geardyn_scenario::sensor::{housing_path, SensorToml};
use serde_json::json;

use crate::faults::FaultFlags;
use crate::npy::npy_f64_2d;
use crate::output::{num, write_atomic, Csv};
use crate::scenario::Scenario;
use crate::UsageError;

/// Which housing the recording passes through.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum HousingArg {
    /// The scenario's `[sensor]` housing (or the default).
    Scenario,
    /// The held-out housing of the evaluation (modes the library does not use).
    Heldout,
}

/// `geardyn synth` arguments.
#[derive(Args, Debug, Clone)]
pub struct SynthArgs {
    /// Faults by their geometry, added to the scenario's [[fault]] tables.
    #[command(flatten)]
    pub faults: FaultFlags,
    /// A crack of the library's family (Table 2's Case 6 shape) of this crack percentage [%] on pinion tooth --tooth.
    #[arg(long, conflicts_with = "spall_mm")]
    pub crack_pct: Option<f64>,
    /// A spall of the library's family (the paper's) of this length [mm] on pinion tooth --tooth.
    #[arg(long)]
    pub spall_mm: Option<f64>,
    /// Pinion tooth of --crack-pct / --spall-mm.
    #[arg(long, default_value_t = 0)]
    pub tooth: u32,
    /// Mean pinion speed [rpm]; default 3000.
    #[arg(long, default_value_t = 3000.0)]
    pub speed: f64,
    /// Measurement noise SNR against the acceleration's power [dB] (any finite value; omit --snr-db for 20 dB).
    #[arg(long, default_value_t = 20.0, allow_hyphen_values = true)]
    pub snr_db: f64,
    /// No measurement noise.
    #[arg(long, conflicts_with = "snr_db")]
    pub no_noise: bool,
    /// Seed of the noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Length [s].
    #[arg(long, default_value_t = 10.0)]
    pub duration: f64,
    /// Sample rate [Hz].
    #[arg(long, default_value_t = 50_000.0)]
    pub fs: f64,
    /// Linear speed drift over the recording [% of the mean].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub speed_drift_pct: f64,
    /// Amplitude of the sinusoidal speed fluctuation [% of the mean].
    #[arg(long, default_value_t = 0.5)]
    pub speed_fluctuation_pct: f64,
    /// Period of the fluctuation [s].
    #[arg(long, default_value_t = 2.0)]
    pub fluctuation_period_s: f64,
    /// Tacho pulses per pinion revolution.
    #[arg(long, default_value_t = 1)]
    pub tacho_ppr: usize,
    /// The housing the signal passes through.
    #[arg(long, value_enum, default_value = "scenario")]
    pub housing: HousingArg,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

/// Channel names of the files, in column order (`time_s` not in the WAV).
pub const CHANNELS: [&str; 3] = ["time_s", "acceleration_m_per_s2", "tacho_v"];

/// Runs `geardyn synth`.
pub fn run(scenario: &Scenario, args: &SynthArgs) -> Result<()> {
    let pair = scenario.gear_pair()?;
    let mut faults = args.faults.faults(scenario)?;
    if let Some(p) = args.crack_pct {
        faults.extend(library_fault(&pair, FaultType::Crack, p, args.tooth)?);
    }
    if let Some(l) = args.spall_mm {
        faults.extend(library_fault(&pair, FaultType::Spall, l, args.tooth)?);
    }
    if !(args.fs.is_finite()
        && args.fs >= 1.0
        && args.fs <= 4_294_967_295.0
        && args.fs.fract() == 0.0)
    {
        return Err(UsageError(format!(
            "invalid --fs {}: must be a whole number of Hz (a WAV header holds an integer rate)",
            args.fs
        ))
        .into());
    }
    let path = match args.housing {
        HousingArg::Scenario => housing_path(scenario),
        HousingArg::Heldout => geardyn_scenario::heldout::heldout_path(),
    };
    let settings = RecordingSettings {
        sample_rate_hz: args.fs,
        duration_s: args.duration,
        speed: SpeedProfile {
            mean_rpm: args.speed,
            drift_fraction: args.speed_drift_pct / 100.0,
            fluctuation_fraction: args.speed_fluctuation_pct / 100.0,
            fluctuation_period_s: args.fluctuation_period_s,
        },
        snr_db: (!args.no_noise).then_some(args.snr_db),
        seed: args.seed,
        tacho_pulses_per_revolution: args.tacho_ppr,
        start_angle_rad: 0.0,
    };
    let (rec, truth) = synth(scenario, &faults, &path, &settings)?;
    let n = rec.acceleration.len();
    let mut csv = Csv::new(&CHANNELS);
    let mut flat = Vec::with_capacity(3 * n);
    for (i, (a, t)) in rec.acceleration.iter().zip(&rec.tacho).enumerate() {
        let row = [i as f64 / rec.sample_rate_hz, *a, *t];
        csv.row(&row.map(num));
        flat.extend_from_slice(&row);
    }
    let range =
        geardyn_scenario::heldout::severity_range(&LibraryGrid::default(), truth.fault_type);
    let meta = json!({
        "sample_rate_hz": rec.sample_rate_hz,
        "samples": n,
        "duration_s": n as f64 / rec.sample_rate_hz,
        "channels": CHANNELS,
        "wav_channels": &CHANNELS[1..],
        "units": {"time_s": "s", "acceleration_m_per_s2": "m/s^2", "tacho_v": "V"},
        "tacho_pulses_per_revolution": args.tacho_ppr,
        "truth": {
            "fault_type": truth.fault_type,
            "severity": truth.severity,
            "unit": truth.unit,
            "faults": truth.faults,
            "library_severity_range": if truth.fault_type == FaultType::Healthy { serde_json::Value::Null } else { json!([0.0, range]) },
            "speed_rpm": {
                "mean": args.speed,
                "drift_pct": args.speed_drift_pct,
                "fluctuation_pct": args.speed_fluctuation_pct,
                "fluctuation_period_s": args.fluctuation_period_s,
                "min": rec.speed_rpm.iter().copied().fold(f64::INFINITY, f64::min),
                "max": rec.speed_rpm.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            },
        },
        "snr_db": settings.snr_db,
        "noise_std_m_per_s2": rec.noise_std,
        "seed": args.seed,
        "max_order": rec.max_order,
        "housing": match args.housing { HousingArg::Scenario => "scenario", HousingArg::Heldout => "heldout" },
        "sensor": SensorToml::from_path(&path),
        "load_torque_nm": scenario.load.torque_nm,
    });
    // Everything is computed: now the files.
    let out = &args.out;
    write_atomic(
        &out.join("recording.wav"),
        &geardyn_scenario::recording::wav_f32(args.fs as u32, &[&rec.acceleration, &rec.tacho]),
    )?;
    csv.write(&out.join("recording.csv"))?;
    write_atomic(&out.join("recording.npy"), &npy_f64_2d(n, 3, &flat))?;
    write_atomic(
        &out.join("recording.json"),
        serde_json::to_string_pretty(&meta)?.as_bytes(),
    )?;
    eprintln!(
        "{n} samples at {} Hz: {} {} {} at {} rpm, SNR {}",
        rec.sample_rate_hz,
        truth.fault_type.name(),
        num(truth.severity),
        truth.unit,
        args.speed,
        settings.snr_db.map_or("none".into(), |s| format!("{s} dB"))
    );
    eprintln!("wrote {}", out.display());
    Ok(())
}
