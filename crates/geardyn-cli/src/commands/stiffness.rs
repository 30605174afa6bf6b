//! `geardyn stiffness`: time-varying mesh stiffness over a pinion revolution
//! by the potential energy method, beside ISO 6336-1 Method B, with the
//! errors of the linear and Fourier fits (the run and its summary are
//! [`geardyn_scenario::run::stiffness`]'s).

use std::f64::consts::TAU;
use std::path::Path;

use anyhow::Result;
use geardyn::stiffness::MeshStiffness;

use crate::output::{num, write_atomic, Csv};
use crate::plot::{Figure, Series};
use crate::scenario::Scenario;

/// Contact zones over `[a, b]`: runs of equal pairs-in-contact, as
/// `(start, end, pairs)` in pinion angle [rad].
pub fn contact_zones(c: &MeshStiffness, a: f64, b: f64) -> Vec<(f64, f64, u8)> {
    let n = c.len();
    let step = TAU / n as f64;
    let mut zones: Vec<(f64, f64, u8)> = Vec::new();
    let i0 = (a / step).floor() as i64;
    let i1 = (b / step).ceil() as i64;
    for i in i0..=i1 {
        let p = c.pairs_in_contact[i.rem_euclid(n as i64) as usize];
        let x0 = (i as f64 - 0.5) * step;
        let x1 = x0 + step;
        match zones.last_mut() {
            Some(z) if z.2 == p => z.1 = x1.min(b),
            _ => zones.push((x0.max(a), x1.min(b), p)),
        }
    }
    zones
}

fn zone_color(pairs: u8) -> (u8, u8, u8) {
    match pairs {
        0 | 1 => (255, 170, 170),
        2 => (170, 200, 255),
        3 => (170, 235, 170),
        _ => (220, 200, 255),
    }
}

fn zone_label(pairs: u8) -> String {
    match pairs {
        1 => "single".into(),
        2 => "double".into(),
        3 => "triple".into(),
        n => format!("{n} pairs"),
    }
}

/// A plot of K over `[a, b]` [rad] with the contact zones shaded.
pub fn stiffness_figure(c: &MeshStiffness, a: f64, b: f64, title: &str) -> Figure {
    let n = c.len();
    let step = TAU / n as f64;
    let pts: Vec<(f64, f64)> = ((a / step).floor() as i64..=(b / step).ceil() as i64)
        .map(|i| {
            (
                i as f64 * step,
                c.values[i.rem_euclid(n as i64) as usize] * 1e-9,
            )
        })
        .filter(|(x, _)| *x >= a && *x <= b)
        .collect();
    let mut fig = Figure::new(title)
        .x_label("pinion angle [rad]")
        .y_label("mesh stiffness K [10^9 N/m]")
        .series(Series::line("K (potential energy)", pts))
        .x_range(a, b);
    let mut labelled = std::collections::HashSet::new();
    for (x0, x1, p) in contact_zones(c, a, b) {
        let label = labelled.insert(p).then(|| zone_label(p));
        fig = fig.shade_colored(x0, x1, label.as_deref(), zone_color(p));
    }
    fig
}

/// Writes `stiffness.csv`: the columns of
/// [`geardyn_scenario::run::STIFFNESS_COLUMNS`], the same for both models,
/// with and without faults.
pub fn write_table(run: &geardyn_scenario::run::StiffnessRun, out: &Path) -> Result<()> {
    let mut csv = Csv::new(&geardyn_scenario::run::STIFFNESS_COLUMNS);
    for i in 0..run.curve.len() {
        let row = run.row(i);
        let mut cells: Vec<String> = row.iter().map(|v| num(*v)).collect();
        cells[7] = run.curve.pairs_in_contact[i].to_string();
        csv.row(&cells);
    }
    csv.write(&out.join("stiffness.csv"))
}

/// Runs the command: writes `stiffness.csv`, `summary.json` (the keys of
/// [`geardyn_scenario::run::stiffness`], the same for both models) and the
/// plots to `out`.
pub fn run(scenario: &Scenario, out: &Path) -> Result<()> {
    if scenario.stiffness.model == geardyn::stiffness::StiffnessModel::Coupled {
        return crate::commands::stiffness_coupled::run(scenario, &[], out);
    }
    let pair = scenario.gear_pair()?;
    let run = geardyn_scenario::run::stiffness(scenario, &[])?;
    let c = &run.curve;
    write_table(&run, out)?;
    write_atomic(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&run.summary)?.as_bytes(),
    )?;

    let mesh = TAU / pair.pinion.teeth as f64;
    stiffness_figure(c, 0.0, 2.0 * mesh, "Mesh stiffness over two mesh periods")
        .save(out.join("stiffness_mesh_periods"))?;
    stiffness_figure(c, 0.0, TAU, "Mesh stiffness over one pinion revolution")
        .save(out.join("stiffness_revolution"))?;
    let iso = run.summary["iso6336"]["c_gamma_alpha_n_per_m"]
        .as_f64()
        .unwrap_or(f64::NAN);
    eprintln!(
        "K: mean {:.4e}, min {:.4e}, max {:.4e} N/m; ISO 6336 c_gamma_alpha {:.4e} N/m (ratio {:.3}); wrote {}",
        c.mean(),
        c.min(),
        c.max(),
        iso,
        c.mean() / iso,
        out.display()
    );
    Ok(())
}
