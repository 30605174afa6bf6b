//! `geardyn bench diagnose`: the whole `geardyn diagnose` command (read the
//! WAV, track, average, match, write every output) on a synthetic recording
//! (default 10 s at 50 kHz, a 30 % crack, 20 dB, the held-out housing),
//! first with an empty library cache (cold: the library is simulated), then
//! with the cache it left (warm). `geardyn bench heldout`: the held-out
//! evaluation table (`geardyn_scenario::heldout`).

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use clap::Args;
use geardyn::diagnose::FaultType;
use geardyn::sensor::{RecordingSettings, SpeedProfile};
use geardyn_scenario::diagnose::{library_fault, synth};
use geardyn_scenario::heldout::{heldout_path, HeldOutSettings};
use serde_json::json;

use super::diagnose::DiagnoseArgs;
use crate::output::{num, write_atomic, Csv};
use crate::scenario::Scenario;

/// `geardyn bench diagnose` arguments.
#[derive(Args, Debug, Clone)]
pub struct BenchDiagnoseArgs {
    /// Recording length [s].
    #[arg(long, default_value_t = 10.0)]
    pub duration: f64,
    /// Sample rate [Hz].
    #[arg(long, default_value_t = 50_000.0)]
    pub fs: f64,
    /// Mean pinion speed [rpm].
    #[arg(long, default_value_t = 3000.0)]
    pub speed: f64,
    /// Warm repetitions (the median is reported).
    #[arg(long, default_value_t = 3)]
    pub warm_runs: usize,
}

/// Runs `geardyn bench diagnose`.
pub fn run(scenario: &Scenario, args: &BenchDiagnoseArgs) -> Result<()> {
    let pair = scenario.gear_pair()?;
    let faults = library_fault(&pair, FaultType::Crack, 30.0, 5)?;
    let settings = RecordingSettings {
        sample_rate_hz: args.fs,
        duration_s: args.duration,
        speed: SpeedProfile {
            mean_rpm: args.speed,
            drift_fraction: 0.02,
            fluctuation_fraction: 0.005,
            fluctuation_period_s: 2.0,
        },
        snr_db: Some(20.0),
        seed: 11,
        tacho_pulses_per_revolution: 1,
        start_angle_rad: 1.0,
    };
    let (rec, _) = synth(scenario, &faults, &heldout_path(), &settings)?;
    let tmp = tempfile::tempdir()?;
    let wav = tmp.path().join("recording.wav");
    write_atomic(
        &wav,
        &geardyn_scenario::recording::wav_f32(
            args.fs.round() as u32,
            &[&rec.acceleration, &rec.tacho],
        ),
    )?;
    let cache = tmp.path().join("cache");
    let diag = |out: &str| DiagnoseArgs {
        signal: wav.clone(),
        channel: Some("0".into()),
        fs: None,
        tacho: Some("1".into()),
        speed: None,
        tacho_ppr: 1,
        cache: Some(cache.clone()),
        no_cache: false,
        out: tmp.path().join(out),
    };
    let t0 = Instant::now();
    let cold_d = super::diagnose::run(scenario, &diag("cold"))?;
    let cold = t0.elapsed().as_secs_f64();
    let mut warm = Vec::new();
    let mut warm_d = None;
    for i in 0..args.warm_runs.max(1) {
        let t = Instant::now();
        warm_d = Some(super::diagnose::run(scenario, &diag(&format!("warm{i}")))?);
        warm.push(t.elapsed().as_secs_f64());
    }
    let warm_d = warm_d.expect("one warm run");
    warm.sort_by(f64::total_cmp);
    let median = warm[warm.len() / 2];
    let report = json!({
        "recording_s": args.duration,
        "sample_rate_hz": args.fs,
        "samples": rec.acceleration.len(),
        "speed_rpm": args.speed,
        "threads": rayon::current_num_threads(),
        "cold_s": cold,
        "cold_library_build_s": cold_d.library.seconds,
        "cold_library_hit": cold_d.library.hit,
        "cold_calibration_s": cold_d.calibration.cache.seconds,
        "discrepancy_factor_crack": cold_d.calibration.factor_crack,
        "discrepancy_factor_spall": cold_d.calibration.factor_spall,
        "warm_s": warm,
        "warm_median_s": median,
        "warm_library_read_s": warm_d.library.seconds,
        "warm_library_hit": warm_d.library.hit,
        "tracking_and_indicators_s": warm_d.seconds_tracking,
        "matching_s": warm_d.seconds_matching,
        "targets": {"cold_s": 30.0, "warm_s": 3.0},
        "diagnosis": {"fault_type": warm_d.estimate.fault_type, "severity": warm_d.estimate.severity, "truth_crack_pct": 30.0},
    });
    eprintln!(
        "{} s at {} Hz: cold {cold:.2} s (library built in {:.2} s), warm {median:.2} s (median of {}; library read in {:.3} s)",
        args.duration,
        args.fs,
        cold_d.library.seconds,
        warm.len(),
        warm_d.library.seconds
    );
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}

/// `geardyn bench heldout` arguments.
#[derive(Args, Debug, Clone)]
pub struct HeldoutArgs {
    /// Trials per class (healthy, crack, spall) and SNR.
    #[arg(long, default_value_t = 20)]
    pub trials: usize,
    /// SNRs [dB], comma separated.
    #[arg(long, value_delimiter = ',', default_values_t = [20.0, 10.0, 0.0], allow_hyphen_values = true)]
    pub snr_db: Vec<f64>,
    /// Recording length [s].
    #[arg(long, default_value_t = 4.0)]
    pub duration: f64,
    /// Degree of the gain polynomial per mesh harmonic.
    #[arg(long)]
    pub gain_degree: Option<usize>,
    /// First seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// How the model discrepancy is estimated: per band (band) or pooled over the bands (global).
    #[arg(long)]
    pub discrepancy: Option<String>,
    /// Folder for heldout_trials.csv, heldout_table.csv and .json (none: stdout only).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `geardyn bench heldout`.
pub fn heldout(scenario: &Scenario, args: &HeldoutArgs) -> Result<()> {
    let mut s = HeldOutSettings {
        trials: args.trials,
        snr_db: args.snr_db.clone(),
        duration_s: args.duration,
        seed: args.seed,
        ..HeldOutSettings::default()
    };
    if let Some(d) = args.gain_degree {
        s.estimate.gain_degree = d;
    }
    match args.discrepancy.as_deref() {
        None => {}
        Some("band") => {
            s.estimate.discrepancy_pooling = geardyn::diagnose::DiscrepancyPooling::Band
        }
        Some("global") => {
            s.estimate.discrepancy_pooling = geardyn::diagnose::DiscrepancyPooling::Global
        }
        Some(o) => {
            return Err(crate::UsageError(format!(
                "invalid --discrepancy {o:?}: must be band or global"
            ))
            .into())
        }
    }
    let tmp = tempfile::tempdir()?;
    let t0 = Instant::now();
    let (trials, rows) = geardyn_scenario::heldout::run(scenario, &s, Some(tmp.path()))?;
    let wall = t0.elapsed().as_secs_f64();
    let mut tc = Csv::new(&[
        "snr_db",
        "truth",
        "severity",
        "tooth",
        "fault_type",
        "probability",
        "severity_estimate",
        "severity_low",
        "severity_high",
    ]);
    for t in &trials {
        tc.row(&[
            num(t.snr_db),
            t.truth.name().into(),
            num(t.severity),
            t.tooth.to_string(),
            t.fault_type.name().into(),
            num(t.probability),
            num(t.severity_estimate),
            num(t.severity_low),
            num(t.severity_high),
        ]);
    }
    let mut rc = Csv::new(&[
        "snr_db",
        "truth",
        "trials",
        "detected",
        "correct_type",
        "mean_severity_error_of_range",
        "max_severity_error_of_range",
        "interval_coverage",
        "mean_interval_width_of_range",
    ]);
    println!("| SNR [dB] | truth | trials | diagnosed faulty | right type | mean severity error / range | max | 90 % interval holds truth | mean interval width / range |");
    println!("|---:|---|---:|---:|---:|---:|---:|---:|---:|");
    for r in &rows {
        rc.row(&[
            num(r.snr_db),
            r.truth.name().into(),
            r.trials.to_string(),
            num(r.detected),
            num(r.correct_type),
            num(r.mean_severity_error),
            num(r.max_severity_error),
            num(r.interval_coverage),
            num(r.mean_interval_width),
        ]);
        let sev = |v: f64| {
            if r.truth == FaultType::Healthy {
                "-".to_string()
            } else {
                format!("{:.1} %", 100.0 * v)
            }
        };
        println!(
            "| {} | {} | {} | {:.0} % | {:.0} % | {} | {} | {} | {} |",
            r.snr_db,
            r.truth.name(),
            r.trials,
            100.0 * r.detected,
            100.0 * r.correct_type,
            sev(r.mean_severity_error),
            sev(r.max_severity_error),
            if r.truth == FaultType::Healthy {
                "-".to_string()
            } else {
                format!("{:.0} %", 100.0 * r.interval_coverage)
            },
            sev(r.mean_interval_width)
        );
    }
    eprintln!(
        "{} trials in {wall:.1} s on {} threads",
        trials.len(),
        rayon::current_num_threads()
    );
    if let Some(out) = &args.out {
        tc.write(&out.join("heldout_trials.csv"))?;
        rc.write(&out.join("heldout_table.csv"))?;
        write_atomic(
            &out.join("heldout_table.json"),
            serde_json::to_string_pretty(&json!({"settings": s, "rows": rows, "wall_s": wall}))?
                .as_bytes(),
        )?;
    }
    Ok(())
}
