//! The report's periodic-orbit section for the healthy pair: the
//! continuation diagram over the brute-force up and down sweeps, the folds
//! against the sweeps' jumps, and a basin map at a speed between the folds.
//!
//! Written under `data/orbits_healthy/` (figures moved to
//! `figures/orbits_healthy/`): `branches.csv`, `bifurcation_points.csv`,
//! `summary.json` and `continuation.png` as `geardyn continuation` writes
//! them; `sweep.csv` (one row per leg and speed: the extremes of the
//! dynamic transmission error and the motion label); `folds.json` (each
//! fold with the sweep jump that holds it, by the rule of
//! [`geardyn_scenario::orbits::sweep_jumps`]); `basins/` as `geardyn basins`
//! writes it.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use geardyn::analysis::{MotionLabel, SweepMode};
use geardyn::orbits::{diagram, Attractor, BifurcationKind};
use geardyn::studies::{speed_grid, Study};
use geardyn_scenario::orbits::{
    continuation_options, jump_holding, orbit_family, sweep_jumps, SweepJump,
};
use geardyn_scenario::run::{speed_study, StudyHooks, StudySettings};
use serde_json::json;

use super::super::orbits::{compute_basins, write_basins, write_continuation, BasinsArgs};
use super::super::study_out::interrupt_flag;
use super::Resolution;
use crate::faults::FaultFlags;
use crate::output::{num, write_atomic, Csv};
use crate::scenario::Scenario;

/// Folder of the section under `data/` and `figures/`.
pub const DIR: &str = "orbits_healthy";
/// Sub-folder of the basin map.
pub const BASINS_DIR: &str = "basins";
/// Speed range of the continuation and the sweeps [rpm] (the report's).
pub const RANGE_RPM: (f64, f64) = (1000.0, 10000.0);
/// Section points per speed of the brute-force sweeps (their extremes are
/// drawn; no exponent): enough for the classifier to tell period 2.
pub const SWEEP_POINTS: usize = 50;

/// A fold of the primary branch beside the sweep's jumps.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Fold {
    /// Located speed [rpm].
    pub rpm: f64,
    /// Bound on its location error [rpm].
    pub uncertainty_rpm: f64,
    /// The sweep jump whose interval holds it.
    pub in_jump: Option<SweepJump>,
}

/// What the section shows, for the page.
#[derive(Debug, Clone)]
pub struct OrbitsSection {
    /// Branches of the diagram.
    pub branches: usize,
    /// Their points.
    pub points: usize,
    /// Wall time of the continuation [s].
    pub continuation_s: f64,
    /// Folds of the primary (period-1) branch.
    pub folds: Vec<Fold>,
    /// Period doublings of the primary branch: speed and uncertainty [rpm].
    pub period_doublings: Vec<(f64, f64)>,
    /// Neimark-Sacker points on any branch [rpm].
    pub neimark_sacker: Vec<f64>,
    /// Speed step of the sweeps [rpm].
    pub sweep_step_rpm: f64,
    /// Transient of each sweep speed [mesh periods].
    pub sweep_transient: usize,
    /// The sweeps' jumps.
    pub jumps: Vec<SweepJump>,
    /// The down sweep's period-2 run that reaches highest: lowest and
    /// highest speed [rpm].
    pub period2_down: Option<(f64, f64)>,
    /// Speed of the basin map [rpm].
    pub basin_rpm: f64,
    /// Why that speed.
    pub basin_why: String,
    /// Cells per side.
    pub basin_grid: usize,
    /// Window: delta [um] and its rate [m/s].
    pub basin_window: [(f64, f64); 2],
    /// The attractors.
    pub attractors: Vec<Attractor>,
    /// Starts settling on none.
    pub unresolved: usize,
    /// Wall time of the basin map [s].
    pub basins_s: f64,
}

/// Each leg's largest delta [um] at each grid speed (NaN for a failed or
/// missing case).
fn amplitudes(grid: &[f64], leg: &Study) -> Vec<f64> {
    grid.iter()
        .map(|&s| {
            leg.cases
                .iter()
                .find(|c| (c.parameter - s).abs() < 1e-9 && c.failure.is_none())
                .map_or(f64::NAN, |c| c.delta_max_m * 1e6)
        })
        .collect()
}

/// The contiguous run of period-2 cases of `leg` that reaches the highest speed.
fn period2_run(grid: &[f64], leg: &Study) -> Option<(f64, f64)> {
    let two: Vec<bool> = grid
        .iter()
        .map(|&s| {
            leg.cases.iter().any(|c| {
                (c.parameter - s).abs() < 1e-9
                    && c.failure.is_none()
                    && c.label() == MotionLabel::Periodic(2)
            })
        })
        .collect();
    let hi = two.iter().rposition(|&t| t)?;
    let lo = (0..=hi).rev().take_while(|&i| two[i]).last()?;
    Some((grid[lo], grid[hi]))
}

/// Runs the section into `data/DIR` (see the module documentation).
pub fn run(
    scenario: &Scenario,
    res: &Resolution,
    stage: &Path,
    data: &Path,
) -> Result<OrbitsSection> {
    let dir = data.join(DIR);
    let (from, to) = RANGE_RPM;
    // 1. The diagram (the CLI's settings: `geardyn continuation`).
    let setup = orbit_family(scenario, &[], None, None, (from, to), None)?;
    let opts = continuation_options(from, to, 1);
    let t0 = Instant::now();
    let d = diagram(&setup.family, from, to, &opts)?;
    let continuation_s = t0.elapsed().as_secs_f64();
    super::check_interrupt(stage)?;

    // 2. The brute-force up and down sweeps, each speed from the previous one's state.
    let grid = speed_grid(from, to, res.orbit_sweep_step_rpm)?;
    let settings = StudySettings {
        no_exponent: true,
        points: Some(SWEEP_POINTS),
        ..StudySettings::default()
    };
    let hooks = StudyHooks {
        on_case: None,
        cancel: Some(interrupt_flag()),
    };
    let ud = speed_study(
        scenario,
        &[],
        &grid,
        SweepMode::Continuation,
        &settings,
        &hooks,
    )?;
    super::check_interrupt(stage)?;
    let leg = |name: &str| {
        ud.legs
            .iter()
            .find(|l| l.name == name)
            .map(|l| &l.study)
            .ok_or_else(|| anyhow::anyhow!("the up/down sweep has no {name} leg"))
    };
    let (up, down) = (leg("up")?, leg("down")?);
    let mut csv = Csv::new(&["leg", "speed_rpm", "delta_min_um", "delta_max_um", "label"]);
    let mut brute = Vec::new();
    for (name, l) in [("up", up), ("down", down)] {
        for c in l.cases.iter().filter(|c| c.failure.is_none()) {
            csv.row(&[
                name.to_string(),
                num(c.parameter),
                num(c.delta_min_m * 1e6),
                num(c.delta_max_m * 1e6),
                c.label().to_string(),
            ]);
            brute.push((c.parameter, c.delta_min_m * 1e6));
            brute.push((c.parameter, c.delta_max_m * 1e6));
        }
    }
    csv.write(&dir.join("sweep.csv"))?;
    write_continuation(
        &dir,
        &d,
        &brute,
        &setup.label,
        (from, to),
        continuation_s,
        &setup.warnings,
    )?;

    // 3. The folds against the sweeps' jumps.
    let jumps = sweep_jumps(&grid, &amplitudes(&grid, up), &amplitudes(&grid, down));
    let primary = &d.branches[0];
    let of = |k: BifurcationKind| primary.bifurcations.iter().filter(move |b| b.kind == k);
    let folds: Vec<Fold> = of(BifurcationKind::Fold)
        .map(|b| Fold {
            rpm: b.parameter,
            uncertainty_rpm: b.uncertainty,
            in_jump: jump_holding(&jumps, b.parameter),
        })
        .collect();
    let period_doublings: Vec<(f64, f64)> = of(BifurcationKind::PeriodDoubling)
        .map(|b| (b.parameter, b.uncertainty))
        .collect();
    let neimark_sacker: Vec<f64> = d
        .branches
        .iter()
        .flat_map(|b| b.bifurcations.iter())
        .filter(|b| b.kind == BifurcationKind::NeimarkSacker)
        .map(|b| b.parameter)
        .collect();
    let period2_down = period2_run(&grid, down);
    write_atomic(
        &dir.join("folds.json"),
        serde_json::to_string_pretty(&json!({
            "rule": "a hysteresis band is a run of sweep speeds where the up and down legs' largest delta differ by more than HYSTERESIS_TOL of the largest amplitude; each leg leaves a band by a jump across the grid interval at its end (geardyn_scenario::orbits::sweep_jumps)",
            "hysteresis_tol": geardyn_scenario::orbits::HYSTERESIS_TOL,
            "sweep_step_rpm": res.orbit_sweep_step_rpm,
            "jumps": jumps,
            "folds": folds,
            "period_doublings_rpm": period_doublings.iter().map(|p| p.0).collect::<Vec<_>>(),
            "down_sweep_period2_rpm": period2_down.map(|(a, b)| vec![a, b]).unwrap_or_default(),
        }))?
        .as_bytes(),
    )?;
    super::check_interrupt(stage)?;

    // 4. A basin map between the folds, where two stable orbits coexist.
    let (basin_rpm, basin_why) = if folds.len() >= 2 {
        let lo = folds.iter().map(|f| f.rpm).fold(f64::INFINITY, f64::min);
        let hi = folds
            .iter()
            .map(|f| f.rpm)
            .fold(f64::NEG_INFINITY, f64::max);
        (
            (0.5 * (lo + hi) / 10.0).round() * 10.0,
            format!("midway between the folds at {lo:.2} and {hi:.2} rpm, rounded to 10 rpm"),
        )
    } else {
        (
            scenario.solver.speed_rpm,
            "the scenario's solver.speed_rpm (the continuation found no pair of folds)".into(),
        )
    };
    let args = BasinsArgs {
        speed: basin_rpm,
        grid: res.basin_grid,
        delta_um: None,
        rate_m_s: None,
        max_periods: 2000,
        steps_per_mesh: None,
        threads: None,
        out: dir.join(BASINS_DIR),
        resume: false,
        force: false,
        stop_after_rows: None,
        faults: FaultFlags::default(),
    };
    let t1 = Instant::now();
    let (map, _) = compute_basins(scenario, &[], &args, false, false)?;
    let basins_s = t1.elapsed().as_secs_f64();
    write_basins(&args.out, &map, basin_rpm, basins_s)?;
    let g = map.grid;
    Ok(OrbitsSection {
        branches: d.branches.len(),
        points: d.branches.iter().map(|b| b.points.len()).sum(),
        continuation_s,
        folds,
        period_doublings,
        neimark_sacker,
        sweep_step_rpm: res.orbit_sweep_step_rpm,
        sweep_transient: ud.params.transient_mesh_periods,
        jumps,
        period2_down,
        basin_rpm,
        basin_why,
        basin_grid: g,
        basin_window: [
            (map.a[0] * 1e6, map.a[g - 1] * 1e6),
            (map.b[0], map.b[g - 1]),
        ],
        unresolved: map.labels.iter().filter(|&&l| l < 0).count(),
        attractors: map.attractors,
        basins_s,
    })
}

/// The section's introduction: the numbers of the diagram, the folds
/// against the jumps, and the attractors of the basin map.
pub fn intro(o: &OrbitsSection) -> String {
    let esc = super::html::esc;
    let mut s = format!(
        "<p>Periodic orbits of the healthy pair followed through their stable and unstable stretches: single shooting on the stroboscopic map (mesh period, RK4 with the backlash crossings located, monodromy from the variational equations), pseudo-arclength continuation in the speed from {} to {} rpm, Floquet multipliers at every point, bifurcation points located by their test functions, branch switching at each period doubling (<code>geardyn continuation</code>, docs/orbits.md). {} branches, {} points, in {:.1} s.</p>\n",
        RANGE_RPM.0, RANGE_RPM.1, o.branches, o.points, o.continuation_s
    );
    let jumps: Vec<String> = o
        .jumps
        .iter()
        .map(|j| format!("{:?} sweep in ({}, {}) rpm", j.leg, j.from, j.to).to_lowercase())
        .collect();
    s.push_str(&format!(
        "<p>The brute-force sweeps (up and down, {} rpm steps, each speed continuing from the previous one's state after {} transient mesh periods) jump {}.</p>\n<ul>\n",
        o.sweep_step_rpm,
        o.sweep_transient,
        if jumps.is_empty() {
            "nowhere (no hysteresis band at this step)".to_string()
        } else {
            format!("at: {}", jumps.join("; "))
        }
    ));
    for f in &o.folds {
        s.push_str(&match f.in_jump {
            Some(j) => format!(
                "<li>Fold at {:.2} rpm (located to {:.3} rpm): inside the {} sweep's jump ({}, {}) rpm.</li>\n",
                f.rpm,
                f.uncertainty_rpm,
                format!("{:?}", j.leg).to_lowercase(),
                j.from,
                j.to
            ),
            None => format!(
                "<li>Fold at {:.2} rpm (located to {:.3} rpm): <b>in no jump interval of the sweeps</b>.</li>\n",
                f.rpm, f.uncertainty_rpm
            ),
        });
    }
    if o.folds.is_empty() {
        s.push_str("<li>No fold on the period-1 branch.</li>\n");
    }
    for (p, u) in &o.period_doublings {
        s.push_str(&format!(
            "<li>Period doubling at {p:.2} rpm (located to {u:.3} rpm); {}.</li>\n",
            match o.period2_down {
                Some((lo, hi)) => format!("the down sweep is period 2 from {hi} down to {lo} rpm"),
                None => "the down sweep shows no period-2 motion".into(),
            }
        ));
    }
    if !o.neimark_sacker.is_empty() {
        s.push_str(&format!(
            "<li>Neimark-Sacker points at {} rpm.</li>\n",
            o.neimark_sacker
                .iter()
                .map(|p| format!("{p:.2}"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let folds_in = o.folds.iter().filter(|f| f.in_jump.is_some()).count();
    s.push_str(&format!(
        "</ul>\n<p>{} of {} folds lie inside a jump interval of the sweeps: {}.</p>\n",
        folds_in,
        o.folds.len(),
        if !o.folds.is_empty() && folds_in == o.folds.len() {
            "the folds bracket the sweeps' jumps to within the sweep step"
        } else {
            "the folds do <b>not</b> all bracket the sweeps' jumps at this resolution"
        }
    ));
    s.push_str(&format!(
        "<p>Basins of attraction at {} rpm ({}): a {g} x {g} grid of initial states, delta {:.1} to {:.1} um and its rate {:.3} to {:.3} m/s, the other states at the static equilibrium, {:.1} s. {} attractor(s), {} start(s) unresolved:</p>\n<table><tr><th>attractor</th><th>period [mesh periods]</th><th>starts</th><th>share of the window</th><th>delta over the orbit [um]</th><th>largest |multiplier|</th></tr>\n",
        o.basin_rpm,
        esc(&o.basin_why),
        o.basin_window[0].0,
        o.basin_window[0].1,
        o.basin_window[1].0,
        o.basin_window[1].1,
        o.basins_s,
        o.attractors.len(),
        o.unresolved,
        g = o.basin_grid,
    ));
    let n = (o.basin_grid * o.basin_grid) as f64;
    for a in &o.attractors {
        s.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.1} %</td><td>{:.2} .. {:.2}</td><td>{:.4}</td></tr>\n",
            a.label,
            a.multiplicity,
            a.starts,
            100.0 * a.starts as f64 / n,
            a.observable_range[0] * 1e6,
            a.observable_range[1] * 1e6,
            a.spectral_radius
        ));
    }
    s.push_str("</table>\n");
    s
}

/// Captions of the section's figures (`stem`: the figure's file stem).
pub fn caption(stem: &str, r: &super::Results) -> Option<String> {
    let o = r.orbits.as_ref()?;
    Some(match stem {
        "continuation" => format!(
            "Healthy pair: periodic orbits by shooting and pseudo-arclength continuation, {} to {} rpm: the largest and smallest delta over each orbit, stable solid, unstable dashed, one colour per branch (branch 0 period 1; the others switched onto at a period doubling); black points: folds, red: period doublings. Grey: the brute-force up and down sweeps ({} rpm steps, {} transient mesh periods, each speed from the previous one's state; extremes of each run). Data: data/{DIR}/branches.csv, bifurcation_points.csv, sweep.csv, folds.json.",
            RANGE_RPM.0, RANGE_RPM.1, o.sweep_step_rpm, o.sweep_transient
        ),
        "basins" => format!(
            "Healthy pair: basins of attraction at {} rpm, {g} x {g} grid of initial states over delta and its rate (the other states at the static equilibrium); each cell coloured by the attractor its run settles on (stable periodic orbits found by shooting from seed runs, labelled by period and section points), black: unresolved; white: the attractors' section points. Data: data/{DIR}/{BASINS_DIR}/basins.csv, attractors.csv.",
            o.basin_rpm,
            g = o.basin_grid
        ),
        _ => return None,
    })
}
