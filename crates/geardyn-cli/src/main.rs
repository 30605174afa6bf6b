//! `geardyn`: the command-line front end of the geardyn library.
//!
//! The binary is thin: it reads the scenario, builds library objects, calls
//! the library and writes files. Exit codes: 0 success, 2 bad input (a
//! scenario or flag value out of range, a malformed file), 1 anything else.

mod commands;
mod export;
mod faults;
mod npy;
mod output;
mod palette;
mod plot;

use geardyn_scenario::scenario;

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::{Parser, Subcommand, ValueEnum};
use geardyn::geometry::Which;

use crate::scenario::Scenario;

/// A user error (bad flag value, file exists, ...): exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

#[derive(Parser)]
#[command(
    name = "geardyn",
    version,
    about = "Helical gear pair: geometry, mesh stiffness, faults, nonlinear dynamics and condition indicators"
)]
struct Cli {
    /// Scenario file (TOML); without it the built-in scenario (the seed paper's pair) is used.
    #[arg(long, global = true, value_name = "FILE")]
    config: Option<PathBuf>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum GearArg {
    Pinion,
    Gear,
}

impl From<GearArg> for Which {
    fn from(g: GearArg) -> Which {
        match g {
            GearArg::Pinion => Which::Pinion,
            GearArg::Gear => Which::Gear,
        }
    }
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum ShapeArg {
    /// One tooth.
    Tooth,
    /// The whole gear.
    Gear,
    /// Both gears in mesh at --angle-deg.
    Mesh,
}

#[derive(Clone, Copy, ValueEnum)]
enum FaultStudyArg {
    /// Table 2's crack cases and the crack percentage sweep.
    Crack,
    /// The spall length, width, depth and start position studies.
    Spall,
}

#[derive(Clone, Copy, ValueEnum)]
enum FaultArg {
    /// Root crack, severity the crack percentage [%] (Table 2 cases and 0..78 %).
    Crack,
    /// Spall, severity the spall length [mm] (0..70 mm).
    Spall,
    /// The synthetic stand-in fault (one tooth's contact window weakened).
    Synthetic,
}

#[derive(Subcommand)]
enum Command {
    /// Reproduce the whole seed paper: report with figures (index.html), data, scenario.toml and claims.json.
    Paper(commands::paper::PaperArgs),
    /// Write the built-in scenario as a commented TOML file to start from.
    Init {
        /// Where to write it.
        #[arg(default_value = "geardyn.toml")]
        path: PathBuf,
        /// Overwrite an existing file.
        #[arg(long)]
        force: bool,
    },
    /// Print the derived gear-pair geometry (radii, pitches, contact ratios).
    Geometry {
        /// JSON for scripts instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Export the exact tooth profile (fillet, involute, tip) as CSV, SVG or DXF.
    Profile {
        /// Which gear.
        #[arg(long, value_enum, default_value = "pinion")]
        gear: GearArg,
        /// Output file: .csv (points, or h(y) with --half-thickness), .svg or .dxf.
        #[arg(long)]
        out: PathBuf,
        /// One tooth, the whole gear, or the meshing pair.
        #[arg(long, value_enum, default_value = "tooth")]
        shape: ShapeArg,
        /// Points per profile segment.
        #[arg(long, default_value_t = 60)]
        points: usize,
        /// Pinion rotation for --shape mesh [deg].
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        angle_deg: f64,
        /// CSV: write the section half-thickness h(y) along the centre line.
        #[arg(long)]
        half_thickness: bool,
    },
    /// Dynamic response at one pinion speed: time series, summary, plots.
    Simulate {
        /// Pinion speed [rpm]; default the scenario's `solver.speed_rpm`.
        #[arg(long)]
        speed: Option<f64>,
        /// Output folder: timeseries.csv/.npy, summary.json, response.png/.svg.
        #[arg(long)]
        out: PathBuf,
        /// Faults, added to the scenario's [[fault]] tables.
        #[command(flatten)]
        faults: faults::FaultFlags,
    },
    /// Every condition indicator against the fault's severity at one speed: tables, sensitivity table, plots.
    Indicators {
        /// The fault that grows.
        #[arg(value_enum)]
        fault: FaultArg,
        /// Pinion speed [rpm].
        #[arg(long)]
        speed: f64,
        /// Add seeded measurement noise of this signal-to-noise ratio [dB].
        #[arg(long, allow_hyphen_values = true)]
        snr_db: Option<f64>,
        /// Seed of the measurement noise.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output folder: indicators.csv/.json, sensitivity.csv/.md, plots (PNG and SVG).
        #[arg(long)]
        out: PathBuf,
    },
    /// Time-varying mesh stiffness over a pinion revolution (potential energy, slices), with ISO 6336 and the fit errors.
    Stiffness {
        /// Output folder: stiffness.csv, summary.json, plots (PNG and SVG).
        #[arg(long)]
        out: PathBuf,
        /// Faults, added to the scenario's [[fault]] tables. Spall `start_mm` is the roll
        /// distance of its lower edge from the base-circle tangent point.
        #[command(flatten)]
        faults: faults::FaultFlags,
    },
    /// The seed paper's fault studies on the mesh stiffness: curves (CSV), plots and summary.json.
    FaultStudy {
        /// crack: Table 2's six cases and the crack percentage sweep; spall: the four spall parameter studies.
        #[arg(value_enum)]
        kind: FaultStudyArg,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
    /// Speed bifurcation: section points, labels, Lyapunov exponents, force extremes and impact zones.
    Bifurcation(commands::bifurcation::BifurcationArgs),
    /// The motion at a fixed speed against a parameter (a numeric scenario field, crack percentage or spall length).
    Evolve(commands::evolve::EvolveArgs),
    /// A grid of runs (speed x fault size x any scenario field) into a resumable Parquet store; `sweep status|merge|export`.
    Sweep(commands::sweep::SweepArgs),
    /// Periodic orbits by shooting and pseudo-arclength continuation in speed or a field: branches, Floquet stability, folds and period doublings.
    Continuation(commands::orbits::ContinuationArgs),
    /// Basins of attraction at one speed: which initial (delta, rate) settles on which attractor.
    Basins(commands::orbits::BasinsArgs),
    /// Benchmarks (`geardyn bench bifurcation`).
    Bench {
        #[command(subcommand)]
        what: commands::bench::BenchWhat,
    },
    /// Finite element check of the mesh stiffness with Gmsh and CalculiX (2D plane strain).
    FeCheck(commands::fe_check::FeCheckArgs),
    /// A synthetic housing-accelerometer recording with a tacho: recording.wav/.csv/.npy and recording.json.
    Synth(commands::synth::SynthArgs),
    /// From a vibration recording to the fault type, its size and how sure: summary.json, evidence, index.html.
    Diagnose(commands::diagnose::DiagnoseArgs),
}

fn run(cli: Cli) -> Result<()> {
    let load = || Scenario::load(cli.config.as_deref());
    match &cli.command {
        Command::Init { path, force } => commands::init::run(path, *force),
        Command::Geometry { json } => commands::geometry::run(&load()?.gear_pair()?, *json),
        Command::Simulate { speed, out, faults } => {
            let scenario = load()?;
            let faults = faults.faults(&scenario)?;
            let run = geardyn_scenario::run::simulation(&scenario, &faults, *speed)?;
            for w in &run.warnings {
                eprintln!("warning: {w}");
            }
            commands::simulate::write(&run, out)?;
            eprintln!("{}\nwrote {}", run.trajectory.summary, out.display());
            Ok(())
        }
        Command::Stiffness { out, faults } => {
            commands::fault_study::run_stiffness(&load()?, &faults.crack, &faults.spall, out)
        }
        Command::FaultStudy { kind, out } => {
            let kind = match kind {
                FaultStudyArg::Crack => commands::fault_study::StudyKind::Crack,
                FaultStudyArg::Spall => commands::fault_study::StudyKind::Spall,
            };
            commands::fault_study::run(&load()?, kind, out)
        }
        Command::Paper(args) => commands::paper::run(&load()?, args).map(|_| ()),
        Command::Bifurcation(args) => commands::bifurcation::run(&load()?, args),
        Command::Evolve(args) => commands::evolve::run(&load()?, args),
        Command::Continuation(args) => commands::orbits::run_continuation(&load()?, args),
        Command::Basins(args) => commands::orbits::run_basins(&load()?, args),
        Command::Bench { what } => commands::bench::run(&load()?, what),
        Command::Sweep(args) => commands::sweep::run(load, args),
        Command::FeCheck(args) => commands::fe_check::run(&load()?, args),
        Command::Synth(args) => commands::synth::run(&load()?, args),
        Command::Diagnose(args) => commands::diagnose::run(&load()?, args).map(|_| ()),
        Command::Indicators {
            fault,
            speed,
            snr_db,
            seed,
            out,
        } => {
            let kind = match fault {
                FaultArg::Crack => commands::indicators::FaultKind::Crack,
                FaultArg::Spall => commands::indicators::FaultKind::Spall,
                FaultArg::Synthetic => commands::indicators::FaultKind::Synthetic,
            };
            let args = commands::indicators::IndicatorsArgs {
                kind,
                speed_rpm: *speed,
                snr_db: *snr_db,
                seed: *seed,
                out,
            };
            let study = commands::indicators::run(&load()?, &args)?;
            eprintln!(
                "{}wrote {}",
                commands::indicators::sensitivity_markdown(&study, kind),
                out.display()
            );
            Ok(())
        }
        Command::Profile {
            gear,
            out,
            shape,
            points,
            angle_deg,
            half_thickness,
        } => {
            let pair = load()?.gear_pair()?;
            let shape = match shape {
                ShapeArg::Tooth => commands::profile::Shape::Tooth,
                ShapeArg::Gear => commands::profile::Shape::Gear,
                ShapeArg::Mesh => commands::profile::Shape::Mesh,
            };
            commands::profile::run(
                &pair,
                &commands::profile::ProfileArgs {
                    which: (*gear).into(),
                    out,
                    shape,
                    points_per_segment: *points,
                    pinion_angle: angle_deg.to_radians(),
                    half_thickness: *half_thickness,
                },
            )
        }
    }
}

/// Is this error the user's input (exit 2) rather than a failure (exit 1)?
fn is_input_error(e: &anyhow::Error) -> bool {
    e.chain().any(|c| c.downcast_ref::<UsageError>().is_some())
        || geardyn_scenario::is_input_error(e)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e)
            if e.downcast_ref::<commands::bifurcation::Interrupted>()
                .is_some()
                || e.downcast_ref::<commands::sweep::Interrupted>().is_some() =>
        {
            eprintln!("{e}");
            ExitCode::from(130)
        }
        Err(e) => {
            eprintln!("error: {e}");
            for cause in e.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            if is_input_error(&e) {
                ExitCode::from(2)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}
