//! `geardyn simulate`: the dynamic response at one pinion speed: time series
//! (CSV and NPY), a summary, and the four standard plots (time signal, phase
//! portrait, Poincare section once per mesh period, spectrum).

use std::path::Path;

use anyhow::Result;
use geardyn::analysis::{amplitude_spectrum, Window};
use geardyn::dynamics::Trajectory;
use geardyn_scenario::run::{SimulationRun, SIMULATION_COLUMNS};

use crate::npy::npy_f64_2d;
use crate::output::{num, write_atomic, Csv};
use crate::plot::{Figure, Grid, Series};

/// Writes the files of one run: `timeseries.csv` and `.npy` (the columns
/// of [`SIMULATION_COLUMNS`]), `summary.json` and the response plots.
pub fn write(run: &SimulationRun, out: &Path) -> Result<()> {
    let traj = &run.trajectory;
    let n = traj.time.len();
    let mut csv = Csv::new(&SIMULATION_COLUMNS);
    let mut flat = Vec::with_capacity(n * SIMULATION_COLUMNS.len());
    for i in 0..n {
        let row = run.row(i);
        csv.row(&row.map(num));
        flat.extend_from_slice(&row);
    }
    csv.write(&out.join("timeseries.csv"))?;
    write_atomic(
        &out.join("timeseries.npy"),
        &npy_f64_2d(n, SIMULATION_COLUMNS.len(), &flat),
    )?;
    write_atomic(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&run.summary())?.as_bytes(),
    )?;
    figures(traj, &run.dte_rate, &run.label)?.save(out.join("response"))?;
    Ok(())
}

/// (min, max, midpoint) of one coordinate of `points`.
fn span(points: &[(f64, f64)], f: impl Fn(&(f64, f64)) -> f64) -> (f64, f64, f64) {
    let lo = points.iter().map(&f).fold(f64::INFINITY, f64::min);
    let hi = points.iter().map(&f).fold(f64::NEG_INFINITY, f64::max);
    (lo, hi, 0.5 * (lo + hi))
}

/// The four panels: time signal over four mesh periods, phase portrait,
/// Poincare section (once per mesh period) and spectrum of the gear body's
/// transverse acceleration.
pub fn figures(traj: &Trajectory, rate: &[f64], label: &str) -> Result<Grid> {
    let s = &traj.summary;
    let n = traj.time.len();
    let shown = (4 * traj.samples_per_mesh_period.max(1) + 1).min(n);
    let t0 = traj.time[0];
    let time: Vec<(f64, f64)> = (0..shown)
        .map(|i| ((traj.time[i] - t0) * 1e3, traj.delta[i] * 1e6))
        .collect();
    let phase: Vec<(f64, f64)> = (0..n).map(|i| (traj.delta[i] * 1e6, rate[i])).collect();
    let m = traj.samples_per_mesh_period.max(1);
    let section: Vec<(f64, f64)> = (0..n)
        .step_by(m)
        .map(|i| (traj.delta[i] * 1e6, rate[i]))
        .collect();
    let accel: Vec<f64> = traj.accelerations.iter().map(|a| a[3]).collect();
    let spec = amplitude_spectrum(&accel, traj.sample_rate_hz, Window::Hann)?;
    let fmax = 4.0 * s.mesh_frequency_hz;
    let spectrum: Vec<(f64, f64)> = spec
        .frequency
        .iter()
        .zip(&spec.amplitude)
        .filter(|(f, _)| **f > 0.0 && **f <= fmax)
        .map(|(f, a)| (f / s.mesh_frequency_hz, *a))
        .collect();
    Ok(Grid::new(2, 2)
        .title(format!(
            "{label}: pinion speed {:.0} rpm, f_m = {:.1} Hz",
            s.pinion_speed_rpm, s.mesh_frequency_hz
        ))
        .panel(
            Figure::new("Dynamic transmission error, four mesh periods")
                .x_label("time [ms]")
                .y_label("DTE [um]")
                .series(Series::line("", time)),
        )
        .panel(
            Figure::new("Phase portrait")
                .x_label("DTE [um]")
                .y_label("DTE rate [m/s]")
                .series(Series::line("", phase.clone())),
        )
        .panel({
            // A section of a periodic motion is a few points: keep the axes
            // at least 2 % of the trajectory's range wide, so that numerical
            // round-off does not look like scatter.
            let (xr, yr) = (span(&phase, |p| p.0), span(&phase, |p| p.1));
            let (sx, sy) = (span(&section, |p| p.0), span(&section, |p| p.1));
            Figure::new("Poincare section, once per mesh period")
                .x_label("DTE [um]")
                .y_label("DTE rate [m/s]")
                .x_range(
                    sx.0.min(sx.2 - 0.01 * (xr.1 - xr.0)),
                    sx.1.max(sx.2 + 0.01 * (xr.1 - xr.0)),
                )
                .y_range(
                    sy.0.min(sy.2 - 0.01 * (yr.1 - yr.0)),
                    sy.1.max(sy.2 + 0.01 * (yr.1 - yr.0)),
                )
                .series(Series::points("", section).size(3))
        })
        .panel(
            Figure::new("Spectrum of the gear's transverse acceleration (Hann)")
                .x_label("frequency / mesh frequency [-]")
                .y_label("amplitude [m/s^2]")
                .series(Series::line("", spectrum)),
        ))
}
