//! `geardyn paper`: the whole study of the seed paper on one scenario, as
//! one report: `index.html` (sections in the paper's order, every figure
//! with a caption), `figures/` (PNG, and SVG but for [`PNG_ONLY`]),
//! `data/` (the CSV, NPY and JSON behind every figure, long tables whole in
//! NPY beside a decimated CSV, every file in `data/manifest.json`: see
//! [`compact`]), `report.html` with `--single-file` (the page with its
//! figures embedded), `scenario.toml` (exactly what was run) and
//! `claims.json` (every claim of `shared/seed/CLAIMS.md` beside what
//! geardyn computed, with a verdict from a stated rule, see [`claims`]).
//!
//! The report is assembled in a staging folder next to `--out` and renamed
//! into place only when complete, so a failed or interrupted run never
//! leaves a half-written report under the requested name.
//!
//! Resolutions ([`Resolution`]): `full` (the default), `--quick` (coarser
//! sweeps, a couple of minutes on two cores) and a hidden `--tiny` for the
//! tests. Every figure caption and the report header state the settings.

pub mod claims;
mod compact;
mod html;
pub mod orbits;
mod readings;

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::{Args, Parser};
use geardyn::analysis::SweepMode;
use geardyn::dynamics::rpm_to_rad_s;
use geardyn::faults::{
    crack_cases_study, paper_crack_cases, paper_spall, spall_studies, Fault, FaultStudy,
};
use geardyn::geometry::GearPair;
use geardyn::severity::SeverityStudy;
use geardyn::stiffness::{
    fit_errors, iso6336_stiffness, FitComparison, Iso6336Load, MeshModel, MeshStiffnessResult,
};
use geardyn::studies::{
    detail_run, parameter_evolution, speed_bifurcation, speed_grid, CaseResult, DetailRun, Hooks,
    SectionClock, Study, StudyParams,
};
use serde_json::{json, Value};

use super::study_out::{interrupt_flag, progress_bar, write_detail, write_study, DetailData, Leg};
use crate::faults::{Growing, SeverityModel};
use crate::output::write_atomic;
use crate::plot::{Figure, Series};
use crate::scenario::Scenario;
use crate::UsageError;

/// `geardyn paper` arguments.
#[derive(Args, Debug, Clone)]
pub struct PaperArgs {
    /// Output folder of the report (index.html, figures/, data/, scenario.toml, claims.json).
    #[arg(long, default_value = "geardyn-report")]
    pub out: PathBuf,
    /// Coarser sweeps (stated in the report): a couple of minutes on two cores.
    #[arg(long)]
    pub quick: bool,
    /// Replace an existing report folder.
    #[arg(long)]
    pub force: bool,
    /// Skip the finite element check even when gmsh and ccx are installed.
    #[arg(long)]
    pub no_fe: bool,
    /// Also write DIR/report.html: the page with every figure embedded and the scenario written out, one file to send.
    #[arg(long)]
    pub single_file: bool,
    /// Also run every claim under each alternative reading of the paper (or the comma-separated ones named) and their helpful combination: claims.json gets each claim's verdict per reading, the report a table.
    #[arg(long, num_args = 0..=1, default_missing_value = "all", value_name = "NAMES")]
    pub readings: Option<String>,
    /// Smallest resolution, for tests of the report's structure (numbers not meaningful).
    #[arg(long, hide = true)]
    pub tiny: bool,
}

/// How finely the report samples each study.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Resolution {
    /// `full`, `quick` or `tiny`.
    pub name: &'static str,
    /// Speed step of the healthy bifurcation [rpm].
    pub healthy_step_rpm: f64,
    /// Speed step of the faulty bifurcations [rpm].
    pub fault_step_rpm: f64,
    /// Section points per healthy case (mesh-period clock).
    pub points_mesh: usize,
    /// Section points per faulty case (revolution clock: z1 mesh periods each).
    pub points_revolution: usize,
    /// Transient before each record [mesh periods].
    pub transient_mesh_periods: usize,
    /// Crack percentage step of the evolutions [%].
    pub evolve_crack_step_pct: f64,
    /// Spall length step of the evolutions [mm].
    pub evolve_spall_step_mm: f64,
    /// Positions of the finite element check (0: not run).
    pub fe_positions: usize,
    /// Speed step of the up/down sweeps under the continuation diagram [rpm].
    pub orbit_sweep_step_rpm: f64,
    /// Cells per side of the basin map.
    pub basin_grid: usize,
}

impl Resolution {
    /// The resolution of `args`.
    pub fn of(args: &PaperArgs) -> Resolution {
        if args.tiny {
            Resolution {
                name: "tiny",
                healthy_step_rpm: 3000.0,
                fault_step_rpm: 4500.0,
                points_mesh: 40,
                points_revolution: 40,
                transient_mesh_periods: 120,
                evolve_crack_step_pct: 39.0,
                evolve_spall_step_mm: 35.0,
                fe_positions: 0,
                orbit_sweep_step_rpm: 100.0,
                basin_grid: 12,
            }
        } else if args.quick {
            Resolution {
                name: "quick",
                healthy_step_rpm: 50.0,
                fault_step_rpm: 100.0,
                points_mesh: 120,
                points_revolution: 40,
                transient_mesh_periods: 400,
                evolve_crack_step_pct: 6.5,
                evolve_spall_step_mm: 7.0,
                fe_positions: 0,
                orbit_sweep_step_rpm: 50.0,
                basin_grid: 40,
            }
        } else {
            Resolution {
                name: "full",
                healthy_step_rpm: 10.0,
                fault_step_rpm: 20.0,
                points_mesh: 200,
                points_revolution: 50,
                transient_mesh_periods: 600,
                evolve_crack_step_pct: 3.0,
                evolve_spall_step_mm: 2.5,
                fe_positions: if args.no_fe { 0 } else { 2 },
                orbit_sweep_step_rpm: 10.0,
                basin_grid: 200,
            }
        }
    }

    /// Study settings for a healthy (mesh clock) or faulty (revolution
    /// clock) sweep; everything else at the library's converged defaults.
    pub fn params(&self, faulty: bool) -> StudyParams {
        StudyParams {
            transient_mesh_periods: self.transient_mesh_periods,
            points: if faulty {
                self.points_revolution
            } else {
                self.points_mesh
            },
            clock: if faulty {
                SectionClock::Revolution
            } else {
                SectionClock::MeshPeriod
            },
            mode: SweepMode::Independent,
            ..StudyParams::default()
        }
    }
}

/// One of the three pinion conditions of the dynamics sections.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Condition {
    /// No fault.
    Healthy,
    /// The paper's dynamics crack (or the scenario's).
    Crack,
    /// The paper's spall (or the scenario's).
    Spall,
}

impl Condition {
    /// Name in folders and tables.
    pub fn name(self) -> &'static str {
        match self {
            Condition::Healthy => "healthy",
            Condition::Crack => "crack",
            Condition::Spall => "spall",
        }
    }
}

/// Folder (under `data/` and `figures/`) of the speed bifurcation of `c`.
pub fn bifurcation_dir(c: Condition) -> String {
    format!("bifurcation_{}", c.name())
}

/// Sub-folder of the detail run at `rpm`.
pub fn detail_dir(rpm: f64) -> String {
    format!("detail_{rpm:.0}rpm")
}

/// Folder of the evolution of `kind` at `rpm`.
pub fn evolution_dir(kind: Growing, rpm: f64) -> String {
    format!("evolution_{}_{rpm:.0}rpm", kind.name())
}

/// Folder of the indicator study of `kind` at `rpm` with noise `snr_db`.
pub fn indicators_dir(kind: Growing, rpm: f64, snr_db: Option<f64>) -> String {
    match snr_db {
        None => format!("indicators_{}_{rpm:.0}rpm", kind.name()),
        Some(s) => format!("indicators_{}_{rpm:.0}rpm_snr{s:.0}db", kind.name()),
    }
}

/// Every file under `dir` whose extension is one of `exts`.
fn files_under(dir: &Path, exts: &[&str]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        if !d.exists() {
            continue;
        }
        for entry in std::fs::read_dir(&d)? {
            let path = entry?.path();
            if path.is_dir() {
                stack.push(path);
            } else if path
                .extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| exts.contains(&e))
            {
                out.push(path);
            }
        }
    }
    Ok(out)
}

/// A detailed run at one speed (phase portrait, section, time, spectrum).
pub struct Detail {
    /// The pinion's condition.
    pub condition: Condition,
    /// Speed [rpm].
    pub rpm: f64,
    /// The run.
    pub run: DetailRun,
}

/// A fault evolution at one speed.
pub struct Evolution {
    /// Which fault grows.
    pub kind: Growing,
    /// Speed [rpm].
    pub rpm: f64,
    /// The sweep (parameter = severity in field units).
    pub study: Study,
    /// Detailed runs at the first, middle and last severity.
    pub details: Vec<(f64, DetailRun)>,
}

/// Everything the claims are decided from.
pub struct Results {
    /// The resolution used.
    pub resolution: Resolution,
    /// The pair.
    pub pair: GearPair,
    /// Healthy K with contacts.
    pub healthy: MeshStiffnessResult,
    /// Linear and Fourier fit errors.
    pub fits: FitComparison,
    /// ISO 6336 c_gamma_alpha [N/m].
    pub iso_c_gamma_alpha: f64,
    /// Table 2's crack cases.
    pub crack_cases: FaultStudy,
    /// The four spall studies.
    pub spall_studies: Vec<FaultStudy>,
    /// The faults of the dynamics sections.
    pub crack: Fault,
    /// The spall of the dynamics sections.
    pub spall: Fault,
    /// FE check summary (`summary.json` of fe-check), when run.
    pub fe: Option<Value>,
    /// Why the FE check did not run.
    pub fe_skipped: Option<String>,
    /// Speed bifurcations: healthy, crack, spall.
    pub bifurcations: Vec<(Condition, Study)>,
    /// Case studies at the paper's speeds.
    pub details: Vec<Detail>,
    /// Fault evolutions.
    pub evolutions: Vec<Evolution>,
    /// Indicator studies: (fault, speed, noise SNR, study).
    pub indicators: Vec<(Growing, f64, Option<f64>, SeverityStudy)>,
    /// The healthy pair's periodic orbits (the main report only: the
    /// readings do not rerun them).
    pub orbits: Option<orbits::OrbitsSection>,
    /// Wall time of each stage [s].
    pub timings: Vec<(String, f64)>,
}

impl Results {
    /// The bifurcation of `c`.
    pub fn bifurcation(&self, c: Condition) -> &Study {
        &self
            .bifurcations
            .iter()
            .find(|(k, _)| *k == c)
            .expect("all three conditions are run")
            .1
    }

    /// The detail run of `c` at `rpm`, if one was run.
    pub fn detail(&self, c: Condition, rpm: f64) -> Option<&DetailRun> {
        self.details
            .iter()
            .find(|d| d.condition == c && (d.rpm - rpm).abs() < 1e-9)
            .map(|d| &d.run)
    }

    /// The evolution of `kind` at `rpm`.
    pub fn evolution(&self, kind: Growing, rpm: f64) -> Option<&Evolution> {
        self.evolutions
            .iter()
            .find(|e| e.kind == kind && (e.rpm - rpm).abs() < 1e-9)
    }

    /// The clean indicator study of `kind` at `rpm`.
    pub fn indicator_study(&self, kind: Growing, rpm: f64) -> Option<&SeverityStudy> {
        self.indicators
            .iter()
            .find(|(k, s, n, _)| *k == kind && (s - rpm).abs() < 1e-9 && n.is_none())
            .map(|x| &x.3)
    }
}

/// The study's speeds of the paper's case studies, read from the claims
/// data (they are the paper's study design, not results).
struct CaseSpeeds {
    healthy: Vec<f64>,
    crack: Vec<f64>,
    spall: Vec<f64>,
    crack_evolution: Vec<f64>,
    spall_evolution: Vec<f64>,
    indicators_low_crack: f64,
    indicators_low_spall: f64,
    indicators_high: f64,
}

impl CaseSpeeds {
    fn from_claims(defs: &[claims::ClaimDef]) -> Result<CaseSpeeds> {
        let get = |id: &str, key: &str| -> Result<f64> { claims::find(defs, id)?.number(key) };
        let mut healthy = vec![get("D2", "speed_rpm")?];
        healthy.extend(claims::find(defs, "D3")?.numbers("speeds_rpm")?);
        for id in ["P2", "P3", "P4"] {
            healthy.push(get(id, "speed_rpm")?);
        }
        healthy.sort_by(f64::total_cmp);
        healthy.dedup();
        let c5 = 0.5 * (get("C5", "from_rpm")? + get("C5", "to_rpm")?);
        Ok(CaseSpeeds {
            healthy,
            crack: vec![get("C3", "speed_rpm")?, get("C4", "speed_rpm")?, c5],
            spall: vec![
                get("P2", "speed_rpm")?,
                get("P3", "speed_rpm")?,
                get("P4", "speed_rpm")?,
            ],
            crack_evolution: vec![get("C7", "speed_rpm")?, get("C8", "speed_rpm")?],
            spall_evolution: vec![get("P6", "speed_rpm")?, get("P7", "speed_rpm")?],
            indicators_low_crack: get("C3", "speed_rpm")?,
            indicators_low_spall: get("P2", "speed_rpm")?,
            indicators_high: get("P4", "speed_rpm")?,
        })
    }
}

/// Moves a finished staging folder to `out` (replacing it with `force`).
fn publish(stage: &Path, out: &Path, force: bool) -> Result<()> {
    if out.exists() {
        if !force {
            bail!(UsageError(format!(
                "{} exists; use --force to replace it",
                out.display()
            )));
        }
        std::fs::remove_dir_all(out).with_context(|| format!("removing {}", out.display()))?;
    }
    std::fs::rename(stage, out)
        .with_context(|| format!("moving {} to {}", stage.display(), out.display()))
}

/// Runs `f`, recording its wall time under `name`.
fn timed<T>(
    timings: &mut Vec<(String, f64)>,
    name: &str,
    f: impl FnOnce() -> Result<T>,
) -> Result<T> {
    let t = Instant::now();
    let r = f()?;
    timings.push((name.to_string(), t.elapsed().as_secs_f64()));
    Ok(r)
}

fn check_interrupt(stage: &Path) -> Result<()> {
    if interrupt_flag().load(std::sync::atomic::Ordering::Relaxed) {
        bail!(super::bifurcation::Interrupted(format!(
            "{} (the report was not finished; nothing was written under the requested name)",
            stage.display()
        )));
    }
    Ok(())
}

/// The scenario's first fault of each kind, else the paper's: the crack of
/// the dynamics section (Table 2 case 4: q0 = 8 mm, L_c = 75 mm, 60 deg) and
/// the paper's spall ([`paper_spall`]).
fn dynamics_faults(scenario: &Scenario, pair: &GearPair) -> Result<(Fault, Fault)> {
    let own = crate::faults::from_scenario_and_flags(scenario, &[], &[])?;
    let crack = own
        .iter()
        .find(|f| matches!(f, Fault::Crack(_)))
        .cloned()
        .unwrap_or_else(|| Fault::Crack(paper_crack_cases(0).remove(3).1));
    let spall = own
        .iter()
        .find(|f| matches!(f, Fault::Spall(_)))
        .cloned()
        .unwrap_or_else(|| Fault::Spall(paper_spall(pair)));
    Ok((crack, spall))
}

fn is_tool(name: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join(name).is_file()))
}

/// Runs the command.
pub fn run(scenario: &Scenario, args: &PaperArgs) -> Result<Results> {
    let res = Resolution::of(args);
    if args.out.exists() && !args.force {
        bail!(UsageError(format!(
            "{} exists; use --force to replace it",
            args.out.display()
        )));
    }
    let only = args
        .readings
        .as_deref()
        .map(|l| readings::parse(scenario, l))
        .transpose()?;
    let defs = claims::definitions()?;
    let speeds = CaseSpeeds::from_claims(&defs)?;
    let parent = args
        .out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent)
        .with_context(|| format!("creating folder {}", parent.display()))?;
    let name = args
        .out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "report".into());
    let stage = parent.join(format!(".{name}.partial-{}", std::process::id()));
    if stage.exists() {
        std::fs::remove_dir_all(&stage)?;
    }
    let data = stage.join("data");
    std::fs::create_dir_all(&data)?;
    let started = Instant::now();
    let result = build(scenario, &res, &speeds, &stage, &data);
    match result {
        Ok(mut results) => {
            // The periodic orbits of the healthy pair (no claim of the paper
            // rests on them, so the readings do not rerun them).
            let t = Instant::now();
            eprintln!("paper: periodic orbits, sweeps and basins of the healthy pair");
            let o = orbits::run(scenario, &results.resolution, &stage, &data);
            let o = match o {
                Ok(o) => o,
                Err(e) => {
                    if e.downcast_ref::<super::bifurcation::Interrupted>()
                        .is_none()
                    {
                        let _ = std::fs::remove_dir_all(&stage);
                    }
                    return Err(e);
                }
            };
            results.orbits = Some(o);
            results.timings.push((
                "periodic orbits and basins".into(),
                t.elapsed().as_secs_f64(),
            ));
            let mut verdicts = claims::evaluate(&defs, &results)?;
            let runs = match &only {
                None => Vec::new(),
                Some(only) => {
                    let scratch = parent.join(format!(".{name}.readings-{}", std::process::id()));
                    let r =
                        readings::run(scenario, &res, &speeds, &defs, &verdicts, only, &scratch);
                    let _ = std::fs::remove_dir_all(&scratch);
                    r?
                }
            };
            for c in &mut verdicts {
                for run in &runs {
                    if let Some(o) = run.outcomes.get(&c.id) {
                        c.readings.insert(run.name.clone(), o.verdict);
                    }
                }
                if !runs.is_empty() {
                    c.nearest = readings::nearest(c, &runs);
                }
            }
            let total = started.elapsed().as_secs_f64();
            write_claims(&stage, &verdicts, &results, total, &runs)?;
            organise_figures(&stage)?;
            compact::compact(&data)?;
            write_atomic(
                &stage.join("scenario.toml"),
                toml::to_string(scenario)?.as_bytes(),
            )?;
            html::write(
                &stage,
                scenario,
                &results,
                &verdicts,
                &runs,
                total,
                args.single_file,
            )?;
            publish(&stage, &args.out, args.force)?;
            let counts = claims::counts(&verdicts);
            eprintln!(
                "claims: {} reproduced, {} partly, {} not reproduced, {} not run; {:.0} s\nwrote {}",
                counts[0],
                counts[1],
                counts[2],
                counts[3],
                total,
                args.out.join("index.html").display()
            );
            Ok(results)
        }
        Err(e) => {
            if e.downcast_ref::<super::bifurcation::Interrupted>()
                .is_none()
            {
                let _ = std::fs::remove_dir_all(&stage);
            }
            Err(e)
        }
    }
}

/// Counts the work units of the progress bar.
fn work_units(res: &Resolution, speeds: &CaseSpeeds) -> Result<usize> {
    let h = speed_grid(1000.0, 10000.0, res.healthy_step_rpm)?.len();
    let f = speed_grid(1000.0, 10000.0, res.fault_step_rpm)?.len();
    let ev = |step: f64, to: f64| (to / step).floor() as usize + 1;
    Ok(9 + h
        + 2 * f
        + speeds.healthy.len()
        + speeds.crack.len()
        + speeds.spall.len()
        + 2 * ev(res.evolve_crack_step_pct, 78.0)
        + 2 * ev(res.evolve_spall_step_mm, 70.0)
        + 12
        + 5)
}

fn build(
    scenario: &Scenario,
    res: &Resolution,
    speeds: &CaseSpeeds,
    stage: &Path,
    data: &Path,
) -> Result<Results> {
    let mut timings = Vec::new();
    let bar = progress_bar(work_units(res, speeds)?, "paper");
    bar.set_message("geometry");
    let pair = scenario.gear_pair()?;

    // 1. Geometry and the tooth profile.
    timed(&mut timings, "geometry and profile", || {
        let dir = data.join("geometry");
        write_atomic(
            &dir.join("geometry.json"),
            serde_json::to_string_pretty(&super::geometry::to_json(&pair))?.as_bytes(),
        )?;
        profile_figure(&pair, &dir)
    })?;
    bar.inc(1);

    // 2. Healthy mesh stiffness.
    let params = scenario.stiffness.params();
    let model = MeshModel::new(&pair, &params)?;
    let (healthy, fits, iso) = timed(&mut timings, "healthy mesh stiffness", || {
        super::stiffness::run(scenario, &data.join("stiffness"))?;
        let healthy = model.compute()?;
        let fits = fit_errors(
            &model,
            &healthy.curve,
            scenario.stiffness.fourier_mesh_harmonics,
        )?;
        let (t1, _) = scenario.torques(&pair);
        let iso = iso6336_stiffness(
            &pair,
            &Iso6336Load {
                pinion_torque: Some(t1),
                ..Iso6336Load::default()
            },
        )?;
        Ok((healthy, fits, iso.c_gamma_alpha_n_per_m))
    })?;
    // 2b. geardyn's coupled model of the same pair (validated against the
    // 2D FE; not the paper's model, shown beside it).
    timed(&mut timings, "coupled mesh stiffness", || {
        let mut coupled = scenario.clone();
        coupled.stiffness.model = geardyn::stiffness::StiffnessModel::Coupled;
        super::stiffness_coupled::run(&coupled, &[], &data.join("stiffness_coupled"))
    })?;
    bar.inc(1);

    // 3. Faults in the stiffness.
    let (crack_cases, spall_st) = timed(&mut timings, "fault stiffness studies", || {
        super::fault_study::run(
            scenario,
            super::fault_study::StudyKind::Crack,
            &data.join("fault_stiffness_crack"),
        )?;
        super::fault_study::run(
            scenario,
            super::fault_study::StudyKind::Spall,
            &data.join("fault_stiffness_spall"),
        )?;
        Ok((
            crack_cases_study(
                &pair,
                &model,
                scenario.fault_settings.crack_percentage_reference,
            )?,
            spall_studies(&pair, &model)?,
        ))
    })?;
    bar.inc(2);
    check_interrupt(stage)?;

    // 4. FE check.
    let (fe, fe_skipped) = if res.fe_positions == 0 {
        (
            None,
            Some(format!(
                "not run at the {} resolution (the full report runs it when gmsh and ccx are installed; see also docs/validation/fe2d)",
                res.name
            )),
        )
    } else if !(is_tool("gmsh") && is_tool("ccx")) {
        (
            None,
            Some("gmsh or ccx not installed (Debian packages gmsh, calculix-ccx)".into()),
        )
    } else {
        bar.set_message("finite elements");
        let fe = timed(&mut timings, "finite element check", || {
            let dir = data.join("fe");
            #[derive(Parser)]
            struct W {
                #[command(flatten)]
                a: super::fe_check::FeCheckArgs,
            }
            let positions = res.fe_positions.to_string();
            let out = dir.to_string_lossy().into_owned();
            let w = W::try_parse_from([
                "fe-check",
                "--out",
                &out,
                "--positions",
                &positions,
                "--mesh-size",
                "1.4",
                "--threads",
                "2",
            ])
            .context("fe-check arguments")?;
            super::fe_check::run(scenario, &w.a)?;
            drop_fe_intermediates(&dir)?;
            let text = std::fs::read_to_string(dir.join("summary.json"))?;
            let mut v: Value = serde_json::from_str(&text)?;
            // The signed mean error (the summary's errors are magnitudes).
            let csv = std::fs::read_to_string(dir.join("fe.csv"))?;
            let mut lines = csv.lines();
            let head: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
            let col = head.iter().position(|h| *h == "error_pct");
            let signed: Vec<f64> = lines
                .filter_map(|l| col.and_then(|c| l.split(',').nth(c)?.parse().ok()))
                .collect();
            if !signed.is_empty() {
                v["mean_signed_error_pct"] =
                    json!(signed.iter().sum::<f64>() / signed.len() as f64);
            }
            Ok(v)
        });
        match fe {
            Ok(v) => (Some(v), None),
            Err(e) => (None, Some(format!("the FE check failed: {e:#}"))),
        }
    };
    bar.inc(1);
    check_interrupt(stage)?;

    // 5-7. Bifurcations and case studies.
    let (crack, spall) = dynamics_faults(scenario, &pair)?;
    let mut bifurcations = Vec::new();
    let mut details = Vec::new();
    for (cond, fault, step, case_speeds) in [
        (
            Condition::Healthy,
            None,
            res.healthy_step_rpm,
            &speeds.healthy,
        ),
        (
            Condition::Crack,
            Some(&crack),
            res.fault_step_rpm,
            &speeds.crack,
        ),
        (
            Condition::Spall,
            Some(&spall),
            res.fault_step_rpm,
            &speeds.spall,
        ),
    ] {
        bar.set_message(format!("{} bifurcation", cond.name()));
        // By the scenario's stiffness model (the stiffness sections above
        // are the paper's uncoupled model, as the paper computes them).
        let k = match fault {
            None if scenario.stiffness.model == geardyn::stiffness::StiffnessModel::Paper => {
                healthy.curve.clone()
            }
            None => crate::faults::mesh_stiffness(scenario, &[])?,
            Some(f) => crate::faults::mesh_stiffness(scenario, std::slice::from_ref(f))?,
        };
        let grid = speed_grid(1000.0, 10000.0, step)?;
        let base = scenario.dynamics_model(&pair, &k, grid[0])?;
        let p = res.params(fault.is_some());
        let study = timed(
            &mut timings,
            &format!("{} bifurcation", cond.name()),
            || {
                let on = |_: &CaseResult| bar.inc(1);
                let hooks = Hooks {
                    on_case: Some(&on),
                    cancel: Some(interrupt_flag()),
                };
                Ok(speed_bifurcation(&base, &grid, &p, hooks)?)
            },
        )?;
        check_interrupt(stage)?;
        let dir = data.join(bifurcation_dir(cond));
        write_study(
            &dir,
            "speed_rpm",
            "pinion speed [rpm]",
            &[Leg {
                name: "",
                study: &study,
            }],
        )?;
        timed(
            &mut timings,
            &format!("{} case studies", cond.name()),
            || {
                for &rpm in case_speeds.iter() {
                    let mut m = base.clone();
                    m.set_speed(rpm_to_rad_s(rpm))?;
                    let d = detail_run(&m, None, &p)?;
                    write_detail(&dir.join(detail_dir(rpm)), &d, DetailData::Figures)?;
                    details.push(Detail {
                        condition: cond,
                        rpm,
                        run: d,
                    });
                    bar.inc(1);
                }
                Ok(())
            },
        )?;
        bifurcations.push((cond, study));
        check_interrupt(stage)?;
    }

    // 8. Fault evolution.
    let mut evolutions = Vec::new();
    for (kind, list, step, to) in [
        (
            Growing::Crack,
            &speeds.crack_evolution,
            res.evolve_crack_step_pct,
            78.0,
        ),
        (
            Growing::Spall,
            &speeds.spall_evolution,
            res.evolve_spall_step_mm,
            70.0,
        ),
    ] {
        let sev = SeverityModel::new(scenario, Vec::new(), kind)?;
        // A crack percentage the shape cannot reach under the scenario's
        // reference area (its tip would leave the tooth) is left out.
        let cap = match kind {
            Growing::Crack => sev.max_severity(),
            Growing::Spall => f64::INFINITY,
        };
        let mut values: Vec<f64> = speed_grid(0.0, to, step)
            .unwrap_or_else(|_| vec![0.0])
            .into_iter()
            .filter(|v| *v < cap)
            .collect();
        if to < cap && values.last().is_some_and(|v| *v < to - 1e-9) {
            values.push(to);
        }
        let p = res.params(true);
        for &rpm in list.iter() {
            bar.set_message(format!("{} evolution at {rpm:.0} rpm", kind.name()));
            let model_at = |v: f64| -> geardyn::Result<geardyn::dynamics::GearDynamics> {
                let k = sev.stiffness(v)?;
                scenario
                    .dynamics_model(&sev.pair, &k, rpm)
                    .map_err(|e| geardyn::Error::invalid(kind.field(), v, e.to_string()))
            };
            let study = timed(
                &mut timings,
                &format!("{} evolution at {rpm:.0} rpm", kind.name()),
                || {
                    let on = |_: &CaseResult| bar.inc(1);
                    let hooks = Hooks {
                        on_case: Some(&on),
                        cancel: Some(interrupt_flag()),
                    };
                    Ok(parameter_evolution(&values, rpm, model_at, &p, hooks)?)
                },
            )?;
            check_interrupt(stage)?;
            let dir = data.join(evolution_dir(kind, rpm));
            write_study(
                &dir,
                "parameter",
                kind.axis(),
                &[Leg {
                    name: "",
                    study: &study,
                }],
            )?;
            let mut ds = Vec::new();
            let picks = [
                values[0],
                values[values.len() / 2],
                values[values.len() - 1],
            ];
            for v in picks {
                if ds.iter().any(|(x, _): &(f64, DetailRun)| *x == v) {
                    continue;
                }
                let mut m = model_at(v)?;
                m.set_speed(rpm_to_rad_s(rpm))?;
                let d = detail_run(&m, None, &p)?;
                write_detail(&dir.join(format!("detail_{v}")), &d, DetailData::Figures)?;
                ds.push((v, d));
            }
            evolutions.push(Evolution {
                kind,
                rpm,
                study,
                details: ds,
            });
        }
    }

    // 9. Indicators.
    let mut indicators = Vec::new();
    let mut runs: Vec<(Growing, f64, Option<f64>)> = vec![
        (Growing::Crack, speeds.indicators_low_crack, None),
        (Growing::Spall, speeds.indicators_low_spall, None),
        (Growing::Crack, speeds.indicators_high, None),
        (Growing::Spall, speeds.indicators_high, None),
    ];
    for snr in [20.0, 10.0] {
        runs.push((Growing::Crack, speeds.indicators_low_crack, Some(snr)));
        runs.push((Growing::Spall, speeds.indicators_low_spall, Some(snr)));
    }
    for (kind, rpm, snr) in runs {
        bar.set_message(format!("{} indicators at {rpm:.0} rpm", kind.name()));
        let fk = match kind {
            Growing::Crack => super::indicators::FaultKind::Crack,
            Growing::Spall => super::indicators::FaultKind::Spall,
        };
        let out = data.join(indicators_dir(kind, rpm, snr));
        let a = super::indicators::IndicatorsArgs {
            kind: fk,
            speed_rpm: rpm,
            snr_db: snr,
            seed: 1,
            out: &out,
        };
        let s = timed(
            &mut timings,
            &format!("{} indicators at {rpm:.0} rpm", kind.name()),
            || super::indicators::run(scenario, &a),
        )?;
        indicators.push((kind, rpm, snr, s));
        bar.inc(1);
        check_interrupt(stage)?;
    }
    bar.finish_and_clear();
    Ok(Results {
        resolution: *res,
        pair,
        healthy,
        fits,
        iso_c_gamma_alpha: iso,
        crack_cases,
        spall_studies: spall_st,
        crack,
        spall,
        fe,
        fe_skipped,
        bifurcations,
        details,
        evolutions,
        indicators,
        orbits: None,
        timings,
    })
}

/// The pinion and gear tooth outlines (one tooth each, in the tooth's own
/// frame, mm), with the root, base, pitch and tip circle heights marked.
fn profile_figure(pair: &GearPair, dir: &Path) -> Result<()> {
    use geardyn::geometry::Which;
    use geardyn::profile::ToothProfile;
    let mut csv = crate::output::Csv::new(&["gear", "x_mm", "y_mm", "segment"]);
    let mut figs = Vec::new();
    for which in [Which::Pinion, Which::Gear] {
        let p = ToothProfile::new(pair, which);
        let pts = p.tooth(80);
        for q in &pts {
            csv.row(&[
                which.to_string(),
                crate::output::num(q.x * 1e3),
                crate::output::num(q.y * 1e3),
                format!("{:?}", q.segment).to_lowercase(),
            ]);
        }
        let g = pair.gear_geometry(which);
        let xs: Vec<f64> = pts.iter().map(|q| q.x * 1e3).collect();
        let (x0, x1) = (
            xs.iter().copied().fold(f64::INFINITY, f64::min),
            xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        );
        let mut fig = Figure::new(format!("{which}: exact tooth profile (z = {})", g.teeth))
            .x_label("across the tooth x [mm]")
            .y_label("along the centre line y [mm]")
            .series(Series::line(
                "fillet + involute + tip",
                pts.iter().map(|q| (q.x * 1e3, q.y * 1e3)).collect(),
            ));
        for (label, r, color) in [
            ("root circle", g.root_radius, (120, 120, 120)),
            ("base circle", g.base_radius, (200, 60, 20)),
            ("pitch circle", g.pitch_radius, (20, 140, 60)),
            ("tip circle", g.tip_radius, (120, 60, 160)),
        ] {
            let r = r * 1e3;
            fig.push(
                Series::line(format!("{label}: r = {r:.2} mm"), vec![(x0, r), (x1, r)])
                    .color(color),
            );
        }
        figs.push(fig.size(900, 900));
    }
    csv.write(&dir.join("tooth_profiles.csv"))?;
    let mut grid = crate::plot::Grid::new(1, 2).title("Exact tooth profiles (transverse section)");
    for f in figs {
        grid = grid.panel(f);
    }
    grid.size(1600, 800).save(dir.join("tooth_profiles"))?;
    Ok(())
}

/// Figures whose SVG copy the report leaves out: the detail panels and the
/// three-dimensional phase trajectories, each a trajectory of up to 20 000
/// segments (0.15 to 0.6 MB as SVG, about half of all the report's SVG)
/// that adds size and no detail at the page's resolution. The PNG is the figure and its data is
/// under `data/`; `bifurcation --detail` and `evolve --detail` write both.
pub const PNG_ONLY: &[&str] = &["detail", "phase3d", "basins"];

/// Removes from the report's FE folder what another file already holds or
/// the solver writes for itself: Gmsh's mesh export (`*_mesh.inp`: the
/// CalculiX deck `posNN.inp` holds the same nodes and elements, and the
/// `.geo` file remakes it), CalculiX's listing of the plane elements
/// expanded to 3D (`.12d`) and the SPOOLES solver's log. Kept: the Gmsh
/// input, the deck, the results (`.frd`, `.dat`), the solver's logs and
/// status, and geardyn's tables. `geardyn fe-check` keeps everything.
fn drop_fe_intermediates(dir: &Path) -> Result<()> {
    for e in std::fs::read_dir(dir)? {
        let p = e?.path();
        let name = p
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if name.ends_with("_mesh.inp") || name.ends_with(".12d") || name == "spooles.out" {
            std::fs::remove_file(&p)?;
        }
    }
    Ok(())
}

/// Moves every PNG and SVG under `data/` to the same relative place under
/// `figures/`, leaving out the SVG copies of [`PNG_ONLY`].
fn organise_figures(stage: &Path) -> Result<()> {
    let data = stage.join("data");
    let figures = stage.join("figures");
    for path in files_under(&data, &["png", "svg"])? {
        let rel = path.strip_prefix(&data).expect("under data");
        if path.extension().is_some_and(|e| e == "svg")
            && path
                .file_stem()
                .is_some_and(|s| PNG_ONLY.iter().any(|p| s == *p))
        {
            std::fs::remove_file(&path)?;
            continue;
        }
        let to = figures.join(rel);
        std::fs::create_dir_all(to.parent().expect("has a parent"))?;
        std::fs::rename(&path, &to)?;
    }
    Ok(())
}

fn write_claims(
    stage: &Path,
    verdicts: &[claims::ClaimResult],
    results: &Results,
    total_s: f64,
    runs: &[readings::ReadingRun],
) -> Result<()> {
    let counts = claims::counts(verdicts);
    let doc = json!({
        "generator": format!("geardyn {}", env!("CARGO_PKG_VERSION")),
        "resolution": results.resolution,
        "total_time_s": total_s,
        "timings_s": results.timings.iter().map(|(n, t)| json!({"stage": n, "seconds": t})).collect::<Vec<_>>(),
        "verdict_rule": claims::VERDICT_RULE,
        "counts": {
            "reproduced": counts[0],
            "partly": counts[1],
            "not_reproduced": counts[2],
            "not_run": counts[3],
        },
        "claims": verdicts,
        "readings": runs,
        "readings_unavailable": geardyn_scenario::readings::UNAVAILABLE
            .iter()
            .map(|(n, notes, setting)| json!({"name": n, "notes": notes, "needs": setting}))
            .collect::<Vec<_>>(),
    });
    write_atomic(
        &stage.join("claims.json"),
        serde_json::to_string_pretty(&doc)?.as_bytes(),
    )
}
