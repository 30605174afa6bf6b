//! `geardyn stiffness` with `stiffness.model = "coupled"`: the coupled mesh
//! stiffness (tooth pairs coupled through the gear bodies, load-dependent
//! contact, load sharing under the scenario's torque), its loaded static
//! transmission error and load shares, beside the paper model.

use std::f64::consts::TAU;
use std::path::Path;

use anyhow::Result;
use geardyn::faults::Fault;

use crate::output::write_atomic;
use crate::plot::{Figure, Series};
use crate::scenario::Scenario;

/// Writes `stiffness.csv` (the shared table: the secant K as
/// `stiffness_n_per_m`, the tangent K, loaded STE, the paper model's K,
/// pairs in contact and the largest pair share), `summary.json`
/// and the plots to `out`.
pub fn run(scenario: &Scenario, faults: &[Fault], out: &Path) -> Result<()> {
    let pair = scenario.gear_pair()?;
    let start = std::time::Instant::now();
    let shared = geardyn_scenario::run::stiffness(scenario, faults)?;
    let elapsed = start.elapsed().as_secs_f64();
    let r = shared
        .coupled
        .as_ref()
        .expect("the coupled model's run has its coupled result");
    let paper = &shared.paper;
    crate::commands::stiffness::write_table(&shared, out)?;
    let ste = &r.transmission_error;
    let ste_max = ste.iter().copied().fold(f64::MIN, f64::max);
    let ste_min = ste.iter().copied().fold(f64::MAX, f64::min);
    // The shared summary: the same keys for both models (the coupled
    // model's own figures are under `coupled`).
    write_atomic(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&shared.summary)?.as_bytes(),
    )?;
    let period = TAU / pair.pinion.teeth as f64;
    let pick = |v: &[f64]| -> Vec<(f64, f64)> {
        (0..v.len())
            .map(|i| (r.secant.angle(i), v[i] * 1e-9))
            .filter(|(x, _)| *x <= 2.0 * period)
            .collect()
    };
    Figure::new(
        "Mesh stiffness over two mesh periods: coupled model (secant, tangent) and paper model",
    )
    .x_label("pinion angle [rad]")
    .y_label("mesh stiffness [10^9 N/m]")
    .series(Series::line("coupled, secant", pick(&r.secant.values)))
    .series(Series::line("coupled, tangent", pick(&r.tangent.values)))
    .series(Series::line("paper", pick(&paper.values)))
    .save(out.join("stiffness_mesh_periods"))?;
    eprintln!(
        "K (coupled, {:.0} N along the line of action): secant mean {:.4e} N/m, tangent mean {:.4e} N/m, paper mean {:.4e} N/m; loaded STE peak-to-peak {:.3} um; {:.2} s; wrote {}",
        r.load,
        r.secant.mean(),
        r.tangent.mean(),
        paper.mean(),
        1e6 * (ste_max - ste_min),
        elapsed,
        out.display()
    );
    Ok(())
}
