//! `geardyn synth`: a synthetic recording of the scenario's gearbox with a
//! fault: the housing acceleration (the bearing forces through the
//! scenario's `[sensor]` housing, or another), measurement noise at a
//! chosen SNR, a slow speed drift and fluctuation, and a tacho channel;
//! `recording.wav`, `.csv`, `.npy` and `recording.json` (sample rate,
//! channel names, the true fault and speed).

use std::path::PathBuf;

use anyhow::Result;
use clap::{Args, ValueEnum};
use geardyn_scenario::synth::{sample_time, synth_recording, Housing, SynthOutput, SynthRequest};

use crate::faults::FaultFlags;
use crate::npy::npy_f64_2d;
use crate::output::{num, Csv};
use crate::scenario::Scenario;
use crate::UsageError;
use geardyn_scenario::recording::{check_set_folder, write_set};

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

pub use geardyn_scenario::synth::{CHANNELS, RECORDING_FILES};

/// Runs `geardyn synth`.
pub fn run(scenario: &Scenario, args: &SynthArgs) -> Result<()> {
    check_set_folder(&args.out, &RECORDING_FILES)?;
    let faults = args.faults.faults(scenario)?;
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
    let request = SynthRequest {
        crack_pct: args.crack_pct,
        spall_mm: args.spall_mm,
        tooth: args.tooth,
        speed_rpm: args.speed,
        snr_db: (!args.no_noise).then_some(args.snr_db),
        seed: args.seed,
        duration_s: args.duration,
        sample_rate_hz: args.fs,
        speed_drift_pct: args.speed_drift_pct,
        speed_fluctuation_pct: args.speed_fluctuation_pct,
        fluctuation_period_s: args.fluctuation_period_s,
        tacho_ppr: args.tacho_ppr,
        housing: match args.housing {
            HousingArg::Scenario => Housing::Scenario,
            HousingArg::Heldout => Housing::Heldout,
        },
    };
    let SynthOutput {
        recording: rec,
        meta,
    } = synth_recording(scenario, &faults, &request)?;
    let n = rec.acceleration.len();
    let mut csv = Csv::new(&CHANNELS);
    let mut flat = Vec::with_capacity(3 * n);
    for (i, (a, t)) in rec.acceleration.iter().zip(&rec.tacho).enumerate() {
        let row = [sample_time(i, rec.sample_rate_hz), *a, *t];
        csv.row(&row.map(num));
        flat.extend_from_slice(&row);
    }
    // Everything is computed: now the files, as one set (all or none).
    let wav =
        geardyn_scenario::recording::wav_f32(args.fs as u32, &[&rec.acceleration, &rec.tacho]);
    let npy = npy_f64_2d(n, 3, &flat);
    let json_text = serde_json::to_string_pretty(&meta)?;
    let out = &args.out;
    write_set(out, &RECORDING_FILES, |name| {
        Ok(match name {
            "recording.wav" => wav.clone(),
            "recording.csv" => csv.as_bytes().to_vec(),
            "recording.npy" => npy.clone(),
            _ => json_text.as_bytes().to_vec(),
        })
    })?;
    eprintln!(
        "{n} samples at {} Hz: {} {} {} at {} rpm, SNR {}",
        rec.sample_rate_hz,
        meta["truth"]["fault_type"].as_str().unwrap_or(""),
        num(meta["truth"]["severity"].as_f64().unwrap_or(0.0)),
        meta["truth"]["unit"].as_str().unwrap_or(""),
        args.speed,
        request.snr_db.map_or("none".into(), |s| format!("{s} dB"))
    );
    eprintln!("wrote {}", out.display());
    Ok(())
}
