//! `geardyn diagnose`: from a housing vibration recording to the fault, its
//! size and how sure that is (`geardyn_scenario::diagnose`): order
//! tracking from the tacho (or a constant speed refined on the mesh line),
//! TSA over the pinion's revolutions, residual and difference signals and
//! every indicator, then the model-based estimate against the cached
//! signature library. Writes `summary.json`, `indicators.json`, `fits.csv`
//! (the likelihood over severity), `tsa.csv`, the evidence figure and
//! `index.html`; nothing is written when any step fails.

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::Args;
use geardyn::diagnose::{EstimateSettings, FaultType};
use geardyn_scenario::diagnose::{
    default_cache_dir, diagnose, Diagnosis, LibraryGrid, SpeedSource, TSA_POINTS,
};
use geardyn_scenario::recording::{read_signals, Signals};

use crate::output::{num, write_atomic, Csv};
use crate::plot::{Figure, Grid, Series};
use crate::scenario::Scenario;
use crate::UsageError;

/// `geardyn diagnose` arguments.
#[derive(Args, Debug, Clone)]
pub struct DiagnoseArgs {
    /// The recording: .wav, .csv or .npy (names and rate from a JSON sidecar of the same stem when there is one).
    #[arg(long)]
    pub signal: PathBuf,
    /// The acceleration channel, by name or 0-based number; default the first channel not named like a tacho.
    #[arg(long)]
    pub channel: Option<String>,
    /// Sample rate [Hz]; required when the file has none, and checked against the file's when both are given.
    #[arg(long)]
    pub fs: Option<f64>,
    /// The tacho: a channel of the signal file (name or number) or a file of its own.
    #[arg(long, conflicts_with = "speed", required_unless_present = "speed")]
    pub tacho: Option<String>,
    /// A constant pinion speed [rpm] instead of a tacho (refined on the mesh line).
    #[arg(long)]
    pub speed: Option<f64>,
    /// Tacho pulses per pinion revolution.
    #[arg(long, default_value_t = 1)]
    pub tacho_ppr: usize,
    /// Folder of the cached signature library; default $GEARDYN_CACHE, $XDG_CACHE_HOME/geardyn or ~/.cache/geardyn.
    #[arg(long)]
    pub cache: Option<PathBuf>,
    /// Build the library without reading or writing a cache.
    #[arg(long, conflicts_with = "cache")]
    pub no_cache: bool,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

fn is_tacho_name(n: &str) -> bool {
    let l = n.to_ascii_lowercase();
    l.contains("tacho") || l.contains("tach") || l.contains("keyphasor") || l.contains("rpm")
}

/// The signal channel, its rate and the speed source's samples.
fn inputs(args: &DiagnoseArgs) -> Result<(Signals, String, f64, Option<Vec<f64>>)> {
    let sig = read_signals(&args.signal)?;
    let name = match &args.channel {
        Some(c) => {
            if sig.channel(c).is_none() {
                return Err(UsageError(format!(
                    "invalid --channel {c:?}: {} has the channels {:?} (or give a number from 0)",
                    args.signal.display(),
                    sig.names()
                ))
                .into());
            }
            c.clone()
        }
        None => sig
            .channels
            .iter()
            .find(|(n, _)| !is_tacho_name(n))
            .map(|(n, _)| n.clone())
            .ok_or_else(|| {
                UsageError(format!(
                    "{}: every channel looks like a tacho; name the signal with --channel",
                    args.signal.display()
                ))
            })?,
    };
    let fs = match (args.fs, sig.sample_rate_hz) {
        (Some(given), Some(file)) if (given - file).abs() > 1e-6 * file => {
            return Err(UsageError(format!(
                "wrong sample rate: --fs {given} Hz, but {} says {file} Hz; give the file's rate or leave --fs out",
                args.signal.display()
            ))
            .into())
        }
        (Some(given), _) => given,
        (None, Some(file)) => file,
        (None, None) => {
            return Err(UsageError(format!(
                "{} has no sample rate (no WAV header, time_s column or JSON sidecar): give --fs",
                args.signal.display()
            ))
            .into())
        }
    };
    if !(fs.is_finite() && fs > 0.0) {
        return Err(UsageError(format!(
            "invalid --fs {fs}: must be a positive number of Hz"
        ))
        .into());
    }
    let tacho = match &args.tacho {
        None => None,
        Some(t) => match sig.channel(t) {
            Some(v) if Path::new(t).extension().is_none() => Some(v.to_vec()),
            _ => {
                let p = Path::new(t);
                if !p.exists() {
                    return Err(UsageError(format!(
                        "invalid --tacho {t:?}: neither a channel of {} ({:?}) nor a file",
                        args.signal.display(),
                        sig.names()
                    ))
                    .into());
                }
                let ts = read_signals(p)?;
                if let Some(r) = ts.sample_rate_hz {
                    if (r - fs).abs() > 1e-6 * fs {
                        return Err(UsageError(format!(
                            "wrong sample rate: the tacho file {t} is at {r} Hz, the signal at {fs} Hz; both must be sampled together"
                        ))
                        .into());
                    }
                }
                let ch = ts
                    .channels
                    .iter()
                    .find(|(n, _)| is_tacho_name(n))
                    .or(ts.channels.first())
                    .map(|(_, v)| v.clone());
                ch
            }
        },
    };
    Ok((sig, name, fs, tacho))
}

/// Runs `geardyn diagnose`.
pub fn run(scenario: &Scenario, args: &DiagnoseArgs) -> Result<Diagnosis> {
    let (sig, name, fs, tacho) = inputs(args)?;
    let signal = sig.channel(&name).expect("checked").to_vec();
    let source = match (&tacho, args.speed) {
        (Some(t), _) => SpeedSource::Tacho {
            signal: t,
            pulses_per_revolution: args.tacho_ppr,
        },
        (None, Some(rpm)) => SpeedSource::Speed(rpm),
        (None, None) => return Err(UsageError("give --tacho or --speed".into()).into()),
    };
    let cache = if args.no_cache {
        None
    } else {
        args.cache.clone().or_else(default_cache_dir)
    };
    let grid = LibraryGrid::default();
    let settings = EstimateSettings::default();
    let d = diagnose(
        scenario,
        &signal,
        fs,
        source,
        cache.as_deref(),
        &grid,
        &settings,
    )?;
    write(
        &d,
        args,
        &Written {
            channel: &name,
            fs,
            grid: &grid,
            settings: &settings,
            torque_nm: scenario.load.torque_nm,
        },
    )?;
    let e = &d.estimate;
    eprintln!(
        "{}: P(healthy) = {:.3}, P(crack) = {:.3}, P(spall) = {:.3}; severity {} [{}, {}] {} at {:.1} rpm over {} revolutions (library {} in {:.2} s)",
        e.fault_type.name(),
        e.probabilities.healthy,
        e.probabilities.crack,
        e.probabilities.spall,
        short(e.severity.estimate),
        short(e.severity.low),
        short(e.severity.high),
        e.severity.unit,
        d.speed_rpm,
        d.revolutions,
        if d.library.hit { "read from the cache" } else { "built" },
        d.library.seconds
    );
    eprintln!("wrote {}", args.out.display());
    Ok(d)
}

fn short(v: f64) -> String {
    format!("{v:.1}")
}

/// The summary's JSON (the same keys whatever the answer:
/// [`geardyn_scenario::synth::summary`]).
pub fn summary(
    d: &Diagnosis,
    args: &DiagnoseArgs,
    channel: &str,
    fs: f64,
    settings: &EstimateSettings,
    torque_nm: f64,
) -> serde_json::Value {
    geardyn_scenario::synth::summary(
        d,
        &args.signal.display().to_string(),
        channel,
        fs,
        settings,
        torque_nm,
    )
}

struct Written<'a> {
    channel: &'a str,
    fs: f64,
    grid: &'a LibraryGrid,
    settings: &'a EstimateSettings,
    torque_nm: f64,
}

fn write(d: &Diagnosis, args: &DiagnoseArgs, w: &Written<'_>) -> Result<()> {
    let (channel, fs, grid) = (w.channel, w.fs, w.grid);
    let e = &d.estimate;
    let s = summary(d, args, channel, fs, w.settings, w.torque_nm);
    // tsa.csv
    let mut tsa = Csv::new(&[
        "pinion_angle_deg",
        "tsa_m_per_s2",
        "tsa_bands_m_per_s2",
        "best_fit_m_per_s2",
        "residual_m_per_s2",
    ]);
    for i in 0..TSA_POINTS {
        tsa.row(&[
            num(360.0 * i as f64 / TSA_POINTS as f64),
            num(d.tsa[i]),
            num(d.tsa_bands[i]),
            num(d.best_fit[i]),
            num(d.residual[i]),
        ]);
    }
    let mut fits = Csv::new(&[
        "fault_type",
        "severity",
        "unit",
        "log_likelihood",
        "log_likelihood_at_record_noise",
        "rss_m2_per_s4",
        "phase_deg",
    ]);
    for f in &e.fits {
        fits.row(&[
            f.fault.name().to_string(),
            num(f.severity),
            f.fault.unit().to_string(),
            num(f.log_likelihood),
            num(f.log_likelihood_noise),
            num(f.rss),
            num(f.phase_rad.to_degrees()),
        ]);
    }
    let ind = geardyn_scenario::synth::indicators_json(d);
    let angle: Vec<f64> = (0..TSA_POINTS)
        .map(|i| 360.0 * i as f64 / TSA_POINTS as f64)
        .collect();
    // The TSA around the residual's largest excursion (the faulty tooth's
    // mesh, for a local fault), four mesh periods either side.
    let peak = d
        .residual
        .iter()
        .enumerate()
        .fold(
            (0, 0.0f64),
            |b, (i, v)| if v.abs() > b.1 { (i, v.abs()) } else { b },
        )
        .0;
    let teeth = e.bands.first().map_or(29, |b| (b.0 + b.1) / 2);
    let half = 4.0 * 360.0 / teeth as f64;
    let centre = angle[peak];
    let window = |v: &[f64]| -> Vec<(f64, f64)> {
        (0..TSA_POINTS)
            .map(|i| {
                let mut a = angle[i] - centre;
                if a > 180.0 {
                    a -= 360.0;
                }
                if a < -180.0 {
                    a += 360.0;
                }
                (a + centre, v[i])
            })
            .filter(|(a, _)| (a - centre).abs() <= half)
            .collect::<Vec<_>>()
    };
    let sorted = |mut v: Vec<(f64, f64)>| {
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    };
    let lmax = e
        .fits
        .iter()
        .map(|f| f.log_likelihood)
        .fold(f64::NEG_INFINITY, f64::max);
    let floor = -500.0;
    let curve = |f: FaultType| -> Vec<(f64, f64)> {
        e.fits
            .iter()
            .filter(|c| c.fault == f)
            .map(|c| (c.severity, (c.log_likelihood - lmax).max(floor)))
            .collect()
    };
    let healthy_ll = e
        .fits
        .iter()
        .find(|c| c.fault == FaultType::Healthy)
        .map_or(0.0, |c| (c.log_likelihood - lmax).max(floor));
    let level = |top: f64| vec![(0.0, healthy_ll), (top, healthy_ll)];
    let grid_fig = Grid::new(2, 2)
        .title(format!(
            "{}: P = {:.3}, severity {:.1} [{:.1}, {:.1}] {} (90 %), {:.1} rpm, {} revolutions",
            e.fault_type.name(),
            e.probabilities.of(e.fault_type),
            e.severity.estimate,
            e.severity.low,
            e.severity.high,
            e.severity.unit,
            d.speed_rpm,
            d.revolutions
        ))
        .panel(
            Figure::new("TSA in the matched bands: measured, best fit")
                .x_label("pinion angle [deg]")
                .y_label("acceleration [m/s^2]")
                .series(Series::line("measured", sorted(window(&d.tsa_bands))))
                .series(Series::line("best fit", sorted(window(&d.best_fit)))),
        )
        .panel(
            Figure::new("Residual signal of the TSA")
                .x_label("pinion angle [deg]")
                .y_label("acceleration [m/s^2]")
                .series(Series::from_xy(
                    crate::plot::SeriesKind::Line,
                    "",
                    &angle,
                    &d.residual,
                )),
        )
        .panel(
            Figure::new("Log likelihood over crack size")
                .x_label("crack percentage [%]")
                .y_label("log likelihood - max [-]")
                .series(Series::line("crack", curve(FaultType::Crack)))
                .series(Series::line(
                    "healthy",
                    level(grid.crack_pct.last().copied().unwrap_or(75.0)),
                )),
        )
        .panel(
            Figure::new("Log likelihood over spall size")
                .x_label("spall length [mm]")
                .y_label("log likelihood - max [-]")
                .series(Series::line("spall", curve(FaultType::Spall)))
                .series(Series::line(
                    "healthy",
                    level(grid.spall_mm.last().copied().unwrap_or(70.0)),
                )),
        );
    let png = grid_fig.render_png()?;
    let svg = grid_fig.render_svg()?;
    let html = html_page(d, channel, fs, &s);
    let out = &args.out;
    write_atomic(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&s)?.as_bytes(),
    )?;
    write_atomic(
        &out.join("indicators.json"),
        serde_json::to_string_pretty(&ind)?.as_bytes(),
    )?;
    tsa.write(&out.join("tsa.csv"))?;
    fits.write(&out.join("fits.csv"))?;
    write_atomic(&out.join("evidence.png"), &png)?;
    write_atomic(&out.join("evidence.svg"), svg.as_bytes())?;
    write_atomic(&out.join("index.html"), html.as_bytes())?;
    Ok(())
}

fn html_page(d: &Diagnosis, channel: &str, fs: f64, s: &serde_json::Value) -> String {
    let e = &d.estimate;
    let p = &e.probabilities;
    let sev = if e.fault_type == FaultType::Healthy {
        "no tooth fault found".to_string()
    } else {
        format!(
            "{:.1} {} (90 % interval {:.1} to {:.1})",
            e.severity.estimate,
            if e.fault_type == FaultType::Crack {
                "% crack"
            } else {
                "mm spall length"
            },
            e.severity.low,
            e.severity.high
        )
    };
    let m = &d.indicators.tsa_metrics;
    format!(
        r#"<!doctype html>
<html><head><meta charset="utf-8"><title>geardyn diagnosis</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto}}td,th{{padding:2px 10px;text-align:left}}</style></head>
<body>
<h1>Diagnosis: {ft}</h1>
<p><b>{sev}</b></p>
<table>
<tr><th>fault type</th><th>probability</th></tr>
<tr><td>healthy</td><td>{ph:.4}</td></tr>
<tr><td>crack</td><td>{pc:.4}</td></tr>
<tr><td>spall</td><td>{ps:.4}</td></tr>
</table>
<p>Signal <code>{sig}</code>, channel <code>{channel}</code>, {fs} Hz; speed {speed:.2} rpm from the {src} ({lo:.1} to {hi:.1} rpm), {revs} revolutions averaged; library at {lib:.2} rpm ({cache}).</p>
<img src="evidence.png" alt="evidence" style="width:100%">
<h2>Indicators of the TSA</h2>
<table>
<tr><td>FM0</td><td>{fm0:.4}</td></tr><tr><td>FM4</td><td>{fm4:.4}</td></tr>
<tr><td>M6A</td><td>{m6a:.4}</td></tr><tr><td>M8A</td><td>{m8a:.4}</td></tr>
<tr><td>energy ratio</td><td>{er:.4}</td></tr><tr><td>sideband level factor</td><td>{slf:.4}</td></tr>
<tr><td>sideband index</td><td>{si:.4}</td></tr><tr><td>energy operator kurtosis</td><td>{eo:.4}</td></tr>
<tr><td>NA4 (last record)</td><td>{na4}</td></tr><tr><td>NB4 (last record)</td><td>{nb4}</td></tr>
</table>
<p>Every number: <a href="summary.json">summary.json</a>, <a href="indicators.json">indicators.json</a>, <a href="fits.csv">fits.csv</a> (likelihood over severity), <a href="tsa.csv">tsa.csv</a>.</p>
<p><small>{method}</small></p>
</body></html>
"#,
        ft = e.fault_type.name(),
        ph = p.healthy,
        pc = p.crack,
        ps = p.spall,
        sig = html_escape(s["signal"].as_str().unwrap_or("")),
        channel = html_escape(channel),
        speed = d.speed_rpm,
        src = d.speed_source,
        lo = d.speed_range_rpm.0,
        hi = d.speed_range_rpm.1,
        revs = d.revolutions,
        lib = d.library_speed_rpm,
        cache = if d.library.hit {
            "read from the cache"
        } else {
            "built"
        },
        fm0 = m.fm0,
        fm4 = m.fm4,
        m6a = m.m6a,
        m8a = m.m8a,
        er = m.energy_ratio,
        slf = m.sideband_level_factor,
        si = m.sideband_index,
        eo = m.energy_operator,
        na4 = d
            .indicators
            .na4
            .last()
            .map_or("-".into(), |v| format!("{v:.4}")),
        nb4 = d
            .indicators
            .nb4
            .last()
            .map_or("-".into(), |v| format!("{v:.4}")),
        method = html_escape(s["method"].as_str().unwrap_or("")),
    )
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
