//! `geardyn continuation` and `geardyn basins`: periodic orbits of the
//! scenario's pair by shooting and pseudo-arclength continuation, with
//! Floquet stability and bifurcation points, and basins of attraction.

use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::Instant;

use anyhow::{bail, Result};
use clap::Args;
use geardyn::analysis::SweepMode;
use geardyn::orbits::{diagram, BasinHooks, BasinMap, BifurcationKind, Diagram, StopReason};
use geardyn_scenario::basin_store::BasinStore;
use geardyn_scenario::orbits::{
    attractor_columns, basin_columns, basin_options, bifurcation_columns, branch_columns,
    continuation_options, default_basin_window, gear_basins, orbit_family, Columns,
    INTEGER_COLUMNS,
};
use geardyn_scenario::run::{speed_study, StudyHooks, StudySettings};
use geardyn_scenario::write_atomic;
use serde_json::json;

use super::bifurcation::Interrupted;
use super::study_out::{interrupt_flag, progress_bar};
use crate::faults::FaultFlags;
use crate::output::num;
use crate::plot::{Figure, Series, SeriesKind, PALETTE};
use crate::scenario::Scenario;

/// `geardyn continuation` arguments.
#[derive(Args, Debug, Clone)]
pub struct ContinuationArgs {
    /// Start of the parameter range (the pinion speed [rpm], or the --field value).
    #[arg(long, default_value_t = 1000.0, allow_hyphen_values = true)]
    pub from: f64,
    /// End of the range.
    #[arg(long, default_value_t = 10000.0, allow_hyphen_values = true)]
    pub to: f64,
    /// Continue in this numeric scenario field (dotted path, e.g. dynamics.mesh_damping_ratio) at --speed instead of the speed.
    #[arg(long)]
    pub field: Option<String>,
    /// Pinion speed for --field [rpm; default the scenario's solver.speed_rpm].
    #[arg(long)]
    pub speed: Option<f64>,
    /// Levels of branch switching at period doublings (0 none, 1 the period-2 branches, 2 also period 4).
    #[arg(long, default_value_t = 1)]
    pub switch_depth: usize,
    /// RK4 steps per mesh period of the orbit integrations [default 64].
    #[arg(long)]
    pub steps_per_mesh: Option<usize>,
    /// Step of the brute-force up/down sweep drawn under the branches [default: range / 180; 0 skips it].
    #[arg(long)]
    pub sweep_step: Option<f64>,
    /// Output folder: branches.csv, bifurcation_points.csv, summary.json, continuation.png/.svg.
    #[arg(long, default_value = "continuation")]
    pub out: PathBuf,
    /// Faults (added to the scenario's [[fault]] tables); the orbit period is then one pinion revolution.
    #[command(flatten)]
    pub faults: FaultFlags,
}

/// `geardyn basins` arguments.
#[derive(Args, Debug, Clone)]
pub struct BasinsArgs {
    /// Pinion speed [rpm].
    #[arg(long)]
    pub speed: f64,
    /// Cells per side of the grid of initial states.
    #[arg(long, default_value_t = 200)]
    pub grid: usize,
    /// Range of the initial dynamic transmission error delta [um], as LO,HI [default: -b to 2 delta_static + b].
    #[arg(long, value_delimiter = ',', num_args = 2, allow_hyphen_values = true)]
    pub delta_um: Option<Vec<f64>>,
    /// Range of its initial rate [m/s], as LO,HI [default: +-b omega_mesh].
    #[arg(long, value_delimiter = ',', num_args = 2, allow_hyphen_values = true)]
    pub rate_m_s: Option<Vec<f64>>,
    /// Most mesh periods (forcing periods with a fault) per start.
    #[arg(long, default_value_t = 2000)]
    pub max_periods: usize,
    /// RK4 steps per mesh period [default 64].
    #[arg(long)]
    pub steps_per_mesh: Option<usize>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Output folder: basins.csv, attractors.csv, summary.json, basins.png/.svg (finished rows are kept in OUT/.basins-partial until the map is done).
    #[arg(long, default_value = "basins")]
    pub out: PathBuf,
    /// Continue the interrupted map in --out (the same scenario and settings): its finished rows are kept.
    #[arg(long)]
    pub resume: bool,
    /// Discard an interrupted map in --out and start over.
    #[arg(long)]
    pub force: bool,
    /// Stop (as if interrupted) once this many rows are stored (for tests).
    #[arg(long, hide = true)]
    pub stop_after_rows: Option<usize>,
    /// Faults (added to the scenario's [[fault]] tables).
    #[command(flatten)]
    pub faults: FaultFlags,
}

/// A table of named columns as CSV text: whole-number columns
/// ([`INTEGER_COLUMNS`]) without a fraction, `stable` as true/false, every
/// other number in the shortest text that reads back to the same `f64`;
/// `text` columns (name, cells) first.
fn columns_csv(text: &[(&str, Vec<String>)], cols: &Columns) -> String {
    let mut s = String::new();
    let names: Vec<&str> = text
        .iter()
        .map(|(n, _)| *n)
        .chain(cols.iter().map(|(n, _)| n.as_str()))
        .collect();
    s.push_str(&names.join(","));
    s.push('\n');
    let rows = cols.first().map_or(0, |c| c.1.len());
    for r in 0..rows {
        let mut cells: Vec<String> = text.iter().map(|(_, v)| v[r].clone()).collect();
        for (name, v) in cols {
            let x = v[r];
            cells.push(if name == "stable" {
                (x != 0.0).to_string()
            } else if INTEGER_COLUMNS.contains(&name.as_str()) {
                format!("{}", x as i64)
            } else {
                num(x)
            });
        }
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// branches.csv ([`branch_columns`]).
fn branches_csv(d: &Diagram) -> String {
    columns_csv(&[], &branch_columns(d))
}

/// bifurcation_points.csv ([`bifurcation_columns`], the kind second).
fn bifurcations_csv(d: &Diagram) -> String {
    let (kinds, mut cols) = bifurcation_columns(d);
    let rest = cols.split_off(1);
    let first = columns_csv(&[], &cols);
    let second = columns_csv(
        &[("kind", kinds.iter().map(|k| k.to_string()).collect())],
        &rest,
    );
    first
        .lines()
        .zip(second.lines())
        .map(|(a, b)| format!("{a},{b}\n"))
        .collect()
}

fn stop_name(s: &StopReason) -> String {
    match s {
        StopReason::EndOfRange => "end_of_range".into(),
        StopReason::MaxPoints => "max_points".into(),
        StopReason::ClosedLoop => "closed_loop".into(),
        StopReason::StepTooSmall(e) => format!("step_too_small: {e}"),
    }
}

/// Splits a polyline into dashes (for unstable branches): runs of about
/// 1.2 % of the axes' diagonal, gaps of 0.8 %, separated by NaN points
/// (where a line series breaks).
fn dashed(points: &[(f64, f64)], xr: f64, yr: f64) -> Vec<(f64, f64)> {
    let (on, off) = (0.012f64, 0.008f64);
    let mut out = Vec::new();
    let mut phase = 0.0f64;
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = ((b.0 - a.0) / xr).hypot((b.1 - a.1) / yr);
        if !(len.is_finite() && len > 0.0) {
            continue;
        }
        let mut s = 0.0;
        while s < len {
            let in_dash = phase < on;
            let left = if in_dash {
                on - phase
            } else {
                on + off - phase
            };
            let step = left.min(len - s);
            let p0 = (a.0 + (b.0 - a.0) * s / len, a.1 + (b.1 - a.1) * s / len);
            let s1 = s + step;
            let p1 = (a.0 + (b.0 - a.0) * s1 / len, a.1 + (b.1 - a.1) * s1 / len);
            if in_dash {
                out.push(p0);
                out.push(p1);
                out.push((f64::NAN, f64::NAN));
            }
            phase = (phase + step) % (on + off);
            s = s1;
        }
    }
    out
}

/// The diagram over the brute-force points: per branch the largest and the
/// smallest delta over the orbit, stable solid and unstable dashed.
pub(crate) fn diagram_figure(
    d: &Diagram,
    brute: &[(f64, f64)],
    label: &str,
    range: (f64, f64),
) -> Figure {
    let mut fig = Figure::new("Periodic orbits: stable solid, unstable dashed")
        .x_label(label)
        .y_label("dynamic transmission error, extremes over the orbit [um]");
    let all: Vec<(f64, f64)> = d
        .branches
        .iter()
        .flat_map(|b| {
            b.points.iter().flat_map(|p| {
                [
                    (p.parameter, p.observable_max * 1e6),
                    (p.parameter, p.observable_min * 1e6),
                ]
            })
        })
        .chain(brute.iter().copied())
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    let yr = all.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max)
        - all.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let xr = (range.1 - range.0).abs();
    let yr = if yr > 0.0 { yr } else { 1.0 };
    for (bi, b) in d.branches.iter().enumerate() {
        let color = PALETTE[bi % PALETTE.len()];
        for (which, get) in [
            (
                "max",
                (|p: &geardyn::orbits::BranchPoint| p.observable_max) as fn(&_) -> f64,
            ),
            ("min", |p| p.observable_min),
        ] {
            // Runs of equal stability (a segment is stable when both its
            // ends are), each run joined to the next so that the curve has
            // no gap where the stability changes; unstable runs dashed whole.
            let mut stable_pts = Vec::new();
            let mut unstable_pts = Vec::new();
            let mut run: Vec<(f64, f64)> = Vec::new();
            let mut run_stable = true;
            let flush =
                |run: &mut Vec<(f64, f64)>, stable: bool, sp: &mut Vec<_>, up: &mut Vec<_>| {
                    if run.len() >= 2 {
                        if stable {
                            sp.extend_from_slice(run);
                            sp.push((f64::NAN, f64::NAN));
                        } else {
                            up.extend(dashed(run, xr, yr));
                        }
                    }
                    run.clear();
                };
            for w in b.points.windows(2) {
                let stable = w[0].stable && w[1].stable;
                if stable != run_stable {
                    flush(&mut run, run_stable, &mut stable_pts, &mut unstable_pts);
                    run_stable = stable;
                }
                if run.is_empty() {
                    run.push((w[0].parameter, get(&w[0]) * 1e6));
                }
                run.push((w[1].parameter, get(&w[1]) * 1e6));
            }
            flush(&mut run, run_stable, &mut stable_pts, &mut unstable_pts);
            let name = if which == "max" {
                format!("branch {bi} (period {})", b.multiplicity)
            } else {
                String::new()
            };
            fig.push(Series::line(name, stable_pts).color(color));
            fig.push(Series::new(SeriesKind::Line, "", unstable_pts).color(color));
        }
    }
    if !brute.is_empty() {
        fig.push(
            Series::points(
                "brute-force sweep, up and down (extremes of each run)",
                brute.to_vec(),
            )
            .color((90, 90, 90))
            .size(2),
        );
    }
    for (kind, color, name) in [
        (BifurcationKind::Fold, (0, 0, 0), "fold"),
        (
            BifurcationKind::PeriodDoubling,
            (214, 39, 40),
            "period doubling",
        ),
        (
            BifurcationKind::NeimarkSacker,
            (44, 160, 44),
            "Neimark-Sacker",
        ),
    ] {
        let pts: Vec<(f64, f64)> = d
            .branches
            .iter()
            .flat_map(|b| b.bifurcations.iter())
            .filter(|x| x.kind == kind)
            .map(|x| (x.parameter, x.point.observable_max * 1e6))
            .collect();
        if !pts.is_empty() {
            fig.push(Series::points(name, pts).color(color).size(5));
        }
    }
    fig
}

/// Runs `geardyn continuation`.
pub fn run_continuation(scenario: &Scenario, args: &ContinuationArgs) -> Result<()> {
    let faults = args.faults.faults(scenario)?;
    let setup = orbit_family(
        scenario,
        &faults,
        args.field.as_deref(),
        args.speed,
        (args.from, args.to),
        args.steps_per_mesh,
    )?;
    for w in &setup.warnings {
        eprintln!("warning: {w}");
    }
    if args.switch_depth > 4 {
        bail!(crate::UsageError(format!(
            "invalid --switch-depth {}: 0 to 4 levels of period doubling",
            args.switch_depth
        )));
    }
    let opts = continuation_options(args.from, args.to, args.switch_depth);
    let start = Instant::now();
    let d = diagram(&setup.family, args.from, args.to, &opts)?;
    let elapsed = start.elapsed().as_secs_f64();
    eprintln!(
        "continuation: {} branches, {} points, {} bifurcation points in {elapsed:.2} s",
        d.branches.len(),
        d.branches.iter().map(|b| b.points.len()).sum::<usize>(),
        d.branches
            .iter()
            .map(|b| b.bifurcations.len())
            .sum::<usize>()
    );
    // The brute-force sweep under the branches.
    let (lo, hi) = (args.from.min(args.to), args.from.max(args.to));
    let step = args.sweep_step.unwrap_or((hi - lo) / 180.0);
    if !(step.is_finite() && step >= 0.0) {
        bail!(crate::UsageError(format!(
            "invalid --sweep-step {step}: a non-negative step (0 skips the sweep)"
        )));
    }
    let mut brute = Vec::new();
    if step > 0.0 {
        let values = geardyn::studies::speed_grid(lo, hi, step)?;
        let settings = StudySettings {
            no_exponent: true,
            points: Some(20),
            ..StudySettings::default()
        };
        let bar = progress_bar(values.len() * 2, "brute-force sweep");
        let on = |_: &geardyn::studies::CaseResult| bar.inc(1);
        let hooks = StudyHooks {
            on_case: Some(&on),
            cancel: Some(interrupt_flag()),
        };
        let legs = if setup.is_speed {
            speed_study(
                scenario,
                &faults,
                &values,
                SweepMode::Continuation,
                &settings,
                &hooks,
            )?
            .legs
            .into_iter()
            .map(|l| l.study)
            .collect::<Vec<_>>()
        } else {
            let path = args.field.clone().unwrap_or_default();
            let evo = geardyn_scenario::run::Evolution::new(
                scenario,
                geardyn_scenario::run::EvolveParam::Field(path),
                faults.clone(),
                &values,
                args.speed.unwrap_or(scenario.solver.speed_rpm),
            )?;
            let up = evo
                .run(&values, SweepMode::Continuation, &settings, &hooks)?
                .1;
            let rev: Vec<f64> = values.iter().rev().copied().collect();
            let down = evo.run(&rev, SweepMode::Continuation, &settings, &hooks)?.1;
            vec![up, down]
        };
        bar.finish_and_clear();
        if interrupt_flag().load(Ordering::SeqCst) {
            return Err(Interrupted("interrupted: nothing written".into()).into());
        }
        for leg in legs {
            for c in leg.cases.iter().filter(|c| c.failure.is_none()) {
                brute.push((c.parameter, c.delta_min_m * 1e6));
                brute.push((c.parameter, c.delta_max_m * 1e6));
            }
        }
    }
    write_continuation(
        &args.out,
        &d,
        &brute,
        &setup.label,
        (args.from, args.to),
        elapsed,
        &setup.warnings,
    )?;
    eprintln!("wrote {}", args.out.display());
    Ok(())
}

/// Writes a diagram into `out`: branches.csv, bifurcation_points.csv,
/// summary.json and continuation.png/.svg (the branches over the
/// brute-force points `brute`: (parameter, delta [um])).
pub(crate) fn write_continuation(
    out: &Path,
    d: &Diagram,
    brute: &[(f64, f64)],
    label: &str,
    range: (f64, f64),
    elapsed: f64,
    warnings: &[String],
) -> Result<()> {
    write_atomic(&out.join("branches.csv"), branches_csv(d).as_bytes())?;
    write_atomic(
        &out.join("bifurcation_points.csv"),
        bifurcations_csv(d).as_bytes(),
    )?;
    let summary = json!({
        "parameter": label,
        "from": range.0,
        "to": range.1,
        "elapsed_s": elapsed,
        "method": "single shooting on the stroboscopic map (RK4, backlash crossings located), pseudo-arclength continuation, Floquet multipliers",
        "branches": d.branches.iter().enumerate().map(|(i, b)| json!({
            "branch": i,
            "multiplicity": b.multiplicity,
            "parent": b.parent,
            "points": b.points.len(),
            "stop": stop_name(&b.stop),
        })).collect::<Vec<_>>(),
        "bifurcation_points": d.branches.iter().enumerate().flat_map(|(i, b)| b.bifurcations.iter().map(move |x| json!({
            "branch": i,
            "kind": x.kind.name(),
            "parameter": x.parameter,
            "uncertainty": x.uncertainty,
        }))).collect::<Vec<_>>(),
        "brute_force_points": brute.len(),
        "warnings": warnings,
    });
    write_atomic(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    diagram_figure(d, brute, label, range).save(out.join("continuation"))?;
    Ok(())
}

/// The basin map of `args` (the library call alone; also the benchmark's
/// and the report's). With `resumable` the finished rows are kept in
/// `args.out` as they complete ([`BasinStore`]), and an earlier
/// interrupted run's rows are taken with `args.resume`; the caller removes
/// the store once the map's files are written.
/// `faults` replace the ones of `args` (the caller reads those with
/// `args.faults.faults(scenario)`).
pub fn compute_basins(
    scenario: &Scenario,
    faults: &[geardyn::faults::Fault],
    args: &BasinsArgs,
    progress: bool,
    resumable: bool,
) -> Result<(BasinMap, Option<BasinStore>)> {
    let setup = orbit_family(
        scenario,
        faults,
        None,
        None,
        (args.speed, args.speed * (1.0 + 1e-9)),
        args.steps_per_mesh,
    )?;
    for w in &setup.warnings {
        eprintln!("warning: {w}");
    }
    let window = default_basin_window(&setup, args.speed)?;
    let pair =
        |v: &Option<Vec<f64>>, scale: f64, default: (f64, f64), name: &str| -> Result<(f64, f64)> {
            match v {
                None => Ok(default),
                Some(v) if v.len() == 2 && v[0].is_finite() && v[1].is_finite() && v[1] > v[0] => {
                    Ok((v[0] * scale, v[1] * scale))
                }
                Some(v) => bail!(crate::UsageError(format!(
                    "invalid --{name} {v:?}: two finite values LO,HI with LO < HI"
                ))),
            }
        };
    let opts = basin_options(
        args.grid,
        [
            pair(&args.delta_um, 1e-6, window[0], "delta-um")?,
            pair(&args.rate_m_s, 1.0, window[1], "rate-m-s")?,
        ],
        args.max_periods,
    );
    opts.validate()?;
    let bar = progress_bar(args.grid * args.grid, "basins");
    if !progress {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let on = || bar.inc(1);
    // The store of finished rows, for `--resume` (the CLI's own runs only).
    let (store, done) = if resumable {
        let key = json!({
            "scenario": toml::to_string(scenario)?,
            "faults": faults,
            "speed_rpm": args.speed,
            "steps_per_mesh": args.steps_per_mesh,
            "options": opts,
        });
        let (s, rows) = BasinStore::open(&args.out, &key, args.grid, args.resume, args.force)?;
        let n = rows.iter().flatten().count();
        if n > 0 {
            eprintln!(
                "basins: resuming {}: {n} of {} rows done",
                args.out.display(),
                args.grid
            );
            bar.inc((n * args.grid) as u64);
        }
        (Some(s), rows)
    } else {
        (None, Vec::new())
    };
    let saved = std::sync::atomic::AtomicUsize::new(0);
    let on_row = |j: usize, row: &[geardyn::orbits::StartOutcome]| {
        if let Some(s) = &store {
            s.save_row(j, row);
            let n = saved.fetch_add(1, Ordering::SeqCst) + 1;
            if args.stop_after_rows.is_some_and(|k| n >= k) {
                interrupt_flag().store(true, Ordering::SeqCst);
            }
        }
    };
    let hooks = BasinHooks {
        on_start: Some(&on),
        cancel: Some(interrupt_flag()),
        on_row: Some(&on_row),
        done_rows: store.as_ref().map(|_| done.as_slice()),
    };
    let run = || gear_basins(&setup, args.speed, &opts, hooks);
    let map = match args.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build()?
            .install(run)?,
        None => run()?,
    };
    bar.finish_and_clear();
    if let Some(s) = &store {
        s.check()?;
    }
    if !map.complete {
        return Err(Interrupted(match &store {
            Some(s) => format!(
                "interrupted: {} of {} rows kept in {}; continue with the same command and --resume",
                s.rows_done(),
                args.grid,
                args.out.display()
            ),
            None => "interrupted: nothing written".into(),
        })
        .into());
    }
    Ok((map, store))
}

/// Runs `geardyn basins`.
pub fn run_basins(scenario: &Scenario, args: &BasinsArgs) -> Result<()> {
    let start = Instant::now();
    let (map, store) = compute_basins(scenario, &args.faults.faults(scenario)?, args, true, true)?;
    let elapsed = start.elapsed().as_secs_f64();
    write_basins(&args.out, &map, args.speed, elapsed)?;
    if let Some(s) = store {
        s.finish()?;
    }
    eprintln!(
        "basins: {} attractors, {} unresolved starts of {} in {elapsed:.1} s\nwrote {}",
        map.attractors.len(),
        map.labels.iter().filter(|&&l| l < 0).count(),
        map.grid * map.grid,
        args.out.display()
    );
    Ok(())
}

/// Writes a basin map into `out`: basins.csv (one row a start: cell,
/// initial delta and rate, attractor label, periods until captured),
/// attractors.csv, summary.json and basins.png/.svg.
pub fn write_basins(out: &Path, map: &BasinMap, speed_rpm: f64, elapsed: f64) -> Result<()> {
    let g = map.grid;
    let cells = columns_csv(&[], &basin_columns(map));
    let (cols, points) = attractor_columns(map);
    let join = |k: usize, which: usize| -> String {
        points[k]
            .iter()
            .map(|p| num(p[which]))
            .collect::<Vec<_>>()
            .join(";")
    };
    // The section points (a list per attractor) as the last two cells.
    let atts: String = columns_csv(&[], &cols)
        .lines()
        .enumerate()
        .map(|(k, l)| {
            if k == 0 {
                format!("{l},section_delta_um,section_rate_m_s\n")
            } else {
                format!("{l},{},{}\n", join(k - 1, 0), join(k - 1, 1))
            }
        })
        .collect();
    let unresolved = map.labels.iter().filter(|&&l| l < 0).count();
    write_atomic(&out.join("basins.csv"), cells.as_bytes())?;
    write_atomic(&out.join("attractors.csv"), atts.as_bytes())?;
    let summary = json!({
        "speed_rpm": speed_rpm,
        "grid": g,
        "delta_um": [map.a[0] * 1e6, map.a[g - 1] * 1e6],
        "rate_m_s": [map.b[0], map.b[g - 1]],
        "attractors": map.attractors.len(),
        "unresolved": unresolved,
        "elapsed_s": elapsed,
        "threads": rayon::current_num_threads(),
    });
    write_atomic(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    basin_figure(map, speed_rpm).save(out.join("basins"))?;
    Ok(())
}

fn basin_figure(map: &BasinMap, rpm: f64) -> Figure {
    let g = map.grid;
    let mut fig = Figure::new(format!("Basins of attraction at {rpm} rpm"))
        .x_label("initial dynamic transmission error delta [um]")
        .y_label("initial delta rate [m/s]")
        .size(1000, 800)
        .x_range(map.a[0] * 1e6, map.a[g - 1] * 1e6)
        .y_range(map.b[0], map.b[g - 1]);
    let px = (700 / g.max(1)).clamp(1, 6) as u32;
    for (li, a) in map.attractors.iter().enumerate() {
        let pts: Vec<(f64, f64)> = (0..g * g)
            .filter(|&k| map.labels[k] == li as i32)
            .map(|k| (map.a[k % g] * 1e6, map.b[k / g]))
            .collect();
        fig.push(
            Series::points(
                format!(
                    "attractor {li}: period {}, delta {:.1}..{:.1} um ({} starts)",
                    a.multiplicity,
                    a.observable_range[0] * 1e6,
                    a.observable_range[1] * 1e6,
                    a.starts
                ),
                pts,
            )
            .color(PALETTE[li % PALETTE.len()])
            .size(px),
        );
    }
    let rest: Vec<(f64, f64)> = (0..g * g)
        .filter(|&k| map.labels[k] < 0)
        .map(|k| (map.a[k % g] * 1e6, map.b[k / g]))
        .collect();
    if !rest.is_empty() {
        fig.push(Series::points("unresolved", rest).color((0, 0, 0)).size(px));
    }
    let sec: Vec<(f64, f64)> = map
        .attractors
        .iter()
        .flat_map(|a| a.points_ab.iter().map(|p| (p[0] * 1e6, p[1])))
        .collect();
    fig.push(
        Series::points("attractors' section points", sec)
            .color((255, 255, 255))
            .size(6),
    );
    fig
}

/// `geardyn bench continuation` arguments.
#[derive(Args, Debug, Clone)]
pub struct BenchContinuationArgs {
    /// First speed [rpm].
    #[arg(long, default_value_t = 1000.0)]
    pub from: f64,
    /// Last speed [rpm].
    #[arg(long, default_value_t = 10000.0)]
    pub to: f64,
    /// Step of the brute-force up/down sweep timed beside it [rpm] (0 skips it).
    #[arg(long, default_value_t = 10.0)]
    pub sweep_step: f64,
}

/// `geardyn bench basins` arguments.
#[derive(Args, Debug, Clone)]
pub struct BenchBasinsArgs {
    /// Pinion speed [rpm] (4500: between the folds, two stable orbits).
    #[arg(long, default_value_t = 4500.0)]
    pub speed: f64,
    /// Cells per side.
    #[arg(long, default_value_t = 200)]
    pub grid: usize,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
}

/// CPU time of this process so far [s] (Linux `/proc/self/stat`, user + system).
fn cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = s.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// The 1-minute load average (Linux `/proc/loadavg`).
fn load_average() -> Option<f64> {
    std::fs::read_to_string("/proc/loadavg")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// Times the continuation (library call only) and the brute-force up/down
/// sweep over the same range.
pub fn bench_continuation(scenario: &Scenario, args: &BenchContinuationArgs) -> Result<()> {
    let setup = orbit_family(scenario, &[], None, None, (args.from, args.to), None)?;
    let opts = continuation_options(args.from, args.to, 1);
    let (c0, t0) = (cpu_seconds(), Instant::now());
    let d = diagram(&setup.family, args.from, args.to, &opts)?;
    let wall = t0.elapsed().as_secs_f64();
    let cpu = cpu_seconds().zip(c0).map(|(a, b)| a - b);
    let points: usize = d.branches.iter().map(|b| b.points.len()).sum();
    let mut sweep_wall = None;
    if args.sweep_step > 0.0 {
        let values = geardyn::studies::speed_grid(args.from, args.to, args.sweep_step)?;
        let settings = StudySettings {
            no_exponent: true,
            ..StudySettings::default()
        };
        let t1 = Instant::now();
        speed_study(
            scenario,
            &[],
            &values,
            SweepMode::Continuation,
            &settings,
            &StudyHooks {
                on_case: None,
                cancel: None,
            },
        )?;
        sweep_wall = Some(t1.elapsed().as_secs_f64());
    }
    let folds: Vec<f64> = d
        .branches
        .iter()
        .flat_map(|b| b.bifurcations.iter())
        .filter(|b| b.kind == BifurcationKind::Fold)
        .map(|b| b.parameter)
        .collect();
    eprintln!(
        "continuation {}..{} rpm: {} branches, {points} points, folds {folds:.2?} rpm in {wall:.2} s wall ({} s CPU; target 30 s), load average {:.1}",
        args.from,
        args.to,
        d.branches.len(),
        cpu.map_or("?".into(), |c| format!("{c:.2}")),
        load_average().unwrap_or(f64::NAN)
    );
    if let Some(s) = sweep_wall {
        eprintln!(
            "brute-force up/down sweep at {} rpm steps (600 transient mesh periods, 200 points, no exponent): {s:.1} s, {:.1} x the continuation",
            args.sweep_step,
            s / wall
        );
    }
    let out = json!({
        "bench": "continuation",
        "from_rpm": args.from,
        "to_rpm": args.to,
        "wall_s": wall,
        "cpu_s": cpu,
        "points": points,
        "branches": d.branches.len(),
        "folds_rpm": folds,
        "target_s": 30.0,
        "brute_force_sweep_s": sweep_wall,
        "brute_force_step_rpm": args.sweep_step,
        "load_average": load_average(),
        "threads": 1,
    });
    println!("{}", serde_json::to_string_pretty(&out)?);
    Ok(())
}

/// Times a basin map (the library call only).
pub fn bench_basins(scenario: &Scenario, args: &BenchBasinsArgs) -> Result<()> {
    let b = BasinsArgs {
        speed: args.speed,
        grid: args.grid,
        delta_um: None,
        rate_m_s: None,
        max_periods: 2000,
        steps_per_mesh: None,
        threads: args.threads,
        out: PathBuf::new(),
        resume: false,
        force: false,
        stop_after_rows: None,
        faults: FaultFlags::default(),
    };
    let (c0, t0) = (cpu_seconds(), Instant::now());
    let (map, _) = compute_basins(scenario, &b.faults.faults(scenario)?, &b, false, false)?;
    let wall = t0.elapsed().as_secs_f64();
    let cpu = cpu_seconds().zip(c0).map(|(a, b)| a - b);
    let threads = args.threads.unwrap_or_else(rayon::current_num_threads);
    let periods: u64 = map.periods.iter().map(|&p| p as u64).sum();
    eprintln!(
        "basins {} x {} at {} rpm: {} attractors, {:.0} mesh periods per start on average, {wall:.1} s wall ({} s CPU, {threads} threads; target 60 s), load average {:.1}",
        args.grid,
        args.grid,
        args.speed,
        map.attractors.len(),
        periods as f64 / (args.grid * args.grid) as f64,
        cpu.map_or("?".into(), |c| format!("{c:.1}")),
        load_average().unwrap_or(f64::NAN)
    );
    let out = json!({
        "bench": "basins",
        "speed_rpm": args.speed,
        "grid": args.grid,
        "wall_s": wall,
        "cpu_s": cpu,
        "threads": threads,
        "attractors": map.attractors.len(),
        "mean_periods_per_start": periods as f64 / (args.grid * args.grid) as f64,
        "target_s": 60.0,
        "load_average": load_average(),
    });
    println!("{}", serde_json::to_string_pretty(&out)?);
    Ok(())
}
