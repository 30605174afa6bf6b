//! Periodic orbits of a scenario's gear pair: the rules the front ends share
//! for `continuation` and `basins` (the parameter, its scaling, the default
//! basin window).

use anyhow::Result;
use geardyn::faults::Fault;
use geardyn::orbits::{ContinuationOptions, GearFamily, OrbitFamily};

use crate::run::{scenario_model, speed_warnings, Evolution, EvolveParam};
use crate::scenario::{Scenario, ScenarioError};

/// Steps per mesh period of the orbit integrations unless given (the
/// studies' default, with at least 16 per period of the highest natural
/// frequency).
pub const DEFAULT_STEPS_PER_MESH_PERIOD: usize = 64;

/// A scenario's gear pair as an orbit family, with the parameter's axis label.
pub struct OrbitSetup<'a> {
    /// The family (speed in rpm, or a field at a fixed speed).
    pub family: GearFamily<'a>,
    /// Axis label of the parameter, with its unit.
    pub label: String,
    /// True for the pinion speed, false for a scenario field.
    pub is_speed: bool,
    /// Physical-limit warnings.
    pub warnings: Vec<String>,
}

/// The family of `scenario` with `faults`: in the pinion speed [rpm] when
/// `field` is `None`, else in the numeric scenario field `field` (a dotted
/// path) at `speed_rpm` (default the scenario's `solver.speed_rpm`). The
/// forcing period is the mesh period for a healthy pair and the pinion
/// revolution with a fault. `range` is checked here (both ends build a model).
///
/// # Errors
/// An unknown field or a value the scenario refuses, a non-positive speed.
pub fn orbit_family<'a>(
    scenario: &'a Scenario,
    faults: &[Fault],
    field: Option<&str>,
    speed_rpm: Option<f64>,
    range: (f64, f64),
    steps_per_mesh_period: Option<usize>,
) -> Result<OrbitSetup<'a>> {
    let (from, to) = range;
    if !(from.is_finite() && to.is_finite() && from != to) {
        return Err(ScenarioError(format!(
            "invalid range --from {from} --to {to}: two different finite values"
        ))
        .into());
    }
    let steps = steps_per_mesh_period.unwrap_or(DEFAULT_STEPS_PER_MESH_PERIOD);
    if !(4..=4096).contains(&steps) {
        return Err(ScenarioError(format!(
            "invalid steps_per_mesh_period = {steps}: 4 to 4096 RK4 steps per mesh period"
        ))
        .into());
    }
    let per = |z1: u32| if faults.is_empty() { 1 } else { z1 as usize };
    match field {
        None => {
            if from <= 0.0 || to <= 0.0 {
                return Err(ScenarioError(format!(
                    "invalid speed range {from}..{to} rpm: both ends must be positive"
                ))
                .into());
            }
            let warnings = speed_warnings(scenario, &[from, to])?;
            let (model, _) = scenario_model(scenario, faults, from)?;
            let z1 = model.params().pinion_teeth;
            let mut family = GearFamily::speed(model, per(z1));
            family.steps_per_mesh_period = steps;
            family.system(to)?;
            Ok(OrbitSetup {
                family,
                label: "pinion speed [rpm]".into(),
                is_speed: true,
                warnings,
            })
        }
        Some(path) => {
            let speed = speed_rpm.unwrap_or(scenario.solver.speed_rpm);
            let evo = Evolution::new(
                scenario,
                EvolveParam::Field(path.to_string()),
                faults.to_vec(),
                &[from, to],
                speed,
            )?;
            let warnings = evo.warnings.clone();
            let z1 = evo.model_at(from)?.params().pinion_teeth;
            evo.model_at(to)?;
            let family = GearFamily::new(Box::new(move |v| evo.model_at(v)), per(z1), steps, 16);
            Ok(OrbitSetup {
                family,
                label: format!("{path} (at {speed} rpm)"),
                is_speed: false,
                warnings,
            })
        }
    }
}

/// Continuation settings scaled to the range `from..to` (width `w`): the
/// arclength's parameter scale `w / 9` (1000 rpm over 1000..10000 rpm), at
/// most `w / 180` per step (50 rpm there) and the bifurcation points located
/// to `1e-6 w` (0.009 rpm there); Newton to 1e-10; branch switching at
/// period doublings to `switch_depth` levels.
pub fn continuation_options(from: f64, to: f64, switch_depth: usize) -> ContinuationOptions {
    let w = (to - from).abs();
    ContinuationOptions {
        parameter_scale: w / 9.0,
        max_parameter_step: w / 180.0,
        locate_tol: 1e-6 * w,
        switch_depth,
        ..ContinuationOptions::default()
    }
}

/// The default basin window at the model's static state: delta from `-b`
/// to `2 delta_s + b` \[m\] (both contact sides and the gap, centred on the
/// static deflection `delta_s`), its rate within `+-b omega_m` \[m/s\] (the
/// half backlash at the mesh frequency; `b` is the length scale when the
/// backlash is zero).
pub fn default_basin_window(setup: &OrbitSetup<'_>, parameter: f64) -> Result<[(f64, f64); 2]> {
    let sys = setup.family.system(parameter)?;
    let model = sys.sys.model();
    let b = model.length_scale();
    let ds = model.delta(0.0, &model.static_state());
    let rate = b * model.mesh_frequency();
    Ok([(-b, 2.0 * ds + b), (-rate, rate)])
}

/// The basin settings of a `grid x grid` map over the window `window`
/// (`[delta range [m], rate range [m/s]]`) with at most `max_periods`
/// forcing periods per start: 20 x 20 seeds of the catalogue whatever the
/// grid (every `grid / 20`-th start in each direction, every start below
/// 40 cells), the library's defaults otherwise
/// ([`geardyn::orbits::BasinOptions`]). The one rule of the CLI, the report
/// and the Python bindings.
pub fn basin_options(
    grid: usize,
    window: [(f64, f64); 2],
    max_periods: usize,
) -> geardyn::orbits::BasinOptions {
    geardyn::orbits::BasinOptions {
        grid,
        range_a: window[0],
        range_b: window[1],
        max_periods,
        seed_stride: (grid / 20).max(1),
        ..geardyn::orbits::BasinOptions::default()
    }
}

/// Which leg of an up/down sweep jumps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Leg {
    /// The sweep up in the parameter.
    Up,
    /// The sweep down.
    Down,
}

/// A jump of a brute-force up/down sweep: the leg leaves the orbit it
/// followed between two consecutive grid values.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SweepJump {
    /// The leg that jumps.
    pub leg: Leg,
    /// The grid value before the jump (the lower of the two).
    pub from: f64,
    /// The grid value after it (the higher).
    pub to: f64,
}

/// Relative difference of the two legs' amplitudes above which they are on
/// different motions (of the largest amplitude of either leg).
pub const HYSTERESIS_TOL: f64 = 1e-2;

/// The jumps of an up/down sweep over the increasing `grid`, from each leg's
/// largest dynamic transmission error per grid value (`up[i]`, `down[i]` at
/// `grid[i]`; NaN for a failed case).
///
/// Rule: the legs are on different motions at `grid[i]` when
/// `|up[i] - down[i]| > HYSTERESIS_TOL * max |amplitude|`. Each maximal run
/// `grid[a..=b]` of such values is a hysteresis band; the motions it holds
/// coexist there and each leg leaves the band by a jump: across
/// `(grid[b], grid[b + 1])` and across `(grid[a - 1], grid[a])`, assigned
/// to the leg whose amplitude changes more across that interval (the up
/// leg at the upper end of a hardening band). A band that reaches the end
/// of the grid has no jump on that side. Sorted by `from`.
pub fn sweep_jumps(grid: &[f64], up: &[f64], down: &[f64]) -> Vec<SweepJump> {
    let n = grid.len().min(up.len()).min(down.len());
    let scale = up[..n]
        .iter()
        .chain(&down[..n])
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let differ: Vec<bool> = (0..n)
        .map(|i| (up[i] - down[i]).abs() > HYSTERESIS_TOL * scale)
        .collect();
    let leg_at = |i: usize| {
        let du = (up[i + 1] - up[i]).abs();
        let dd = (down[i + 1] - down[i]).abs();
        if du.is_nan() || dd > du {
            Leg::Down
        } else {
            Leg::Up
        }
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i < n {
        if !differ[i] {
            i += 1;
            continue;
        }
        let a = i;
        while i + 1 < n && differ[i + 1] {
            i += 1;
        }
        let b = i;
        if a > 0 {
            out.push(SweepJump {
                leg: leg_at(a - 1),
                from: grid[a - 1],
                to: grid[a],
            });
        }
        if b + 1 < n {
            out.push(SweepJump {
                leg: leg_at(b),
                from: grid[b],
                to: grid[b + 1],
            });
        }
        i += 1;
    }
    out
}

/// The jump of `jumps` whose interval holds `p` (ends included), if any.
pub fn jump_holding(jumps: &[SweepJump], p: f64) -> Option<SweepJump> {
    jumps.iter().copied().find(|j| j.from <= p && p <= j.to)
}

/// Multipliers written per branch point (the reduced gear model has 10
/// states; NaN past a smaller system's last).
pub const MULTIPLIER_COLUMNS: usize = 10;

/// Columns of a table that hold whole numbers (written without a fraction).
pub const INTEGER_COLUMNS: &[&str] = &[
    "branch",
    "multiplicity",
    "parent",
    "point",
    "unstable_multipliers",
    "corrector_iterations",
    "after_point",
    "i",
    "j",
    "attractor",
    "periods",
    "period_mesh_periods",
    "starts",
];

/// A table as named columns of numbers, in row order (whole numbers and
/// flags exactly as `f64`; a flag is 0 or 1).
pub type Columns = Vec<(String, Vec<f64>)>;

/// The multiplier that crosses the unit circle at a bifurcation of `kind`:
/// nearest +1 (fold), nearest -1 (period doubling), the non-real one
/// nearest the circle (Neimark-Sacker).
pub fn critical_multiplier(
    kind: geardyn::orbits::BifurcationKind,
    mu: &[geardyn::orbits::Multiplier],
) -> geardyn::orbits::Multiplier {
    use geardyn::orbits::BifurcationKind as K;
    let target = |m: &geardyn::orbits::Multiplier| match kind {
        K::Fold => (m.re - 1.0).hypot(m.im),
        K::PeriodDoubling => (m.re + 1.0).hypot(m.im),
        K::NeimarkSacker => {
            if m.is_complex() {
                (m.modulus() - 1.0).abs()
            } else {
                f64::INFINITY
            }
        }
    };
    *mu.iter()
        .min_by(|a, b| target(a).total_cmp(&target(b)))
        .unwrap_or(&geardyn::orbits::Multiplier {
            re: f64::NAN,
            im: f64::NAN,
        })
}

/// The branch points of `d`, one row each (`branches.csv` and the Python
/// `continuation(...).branches`): `branch`, `multiplicity`, `parent` (-1:
/// the primary branch), `point`, `parameter`, the orbit's `delta_min_um`,
/// `delta_max_um`, `delta_rms_um`, `stable` (flag), `unstable_multipliers`,
/// `max_abs_multiplier`, `residual`, `corrector_iterations`, then
/// `mu1_re, mu1_im, ..., mu10_im` (largest modulus first).
pub fn branch_columns(d: &geardyn::orbits::Diagram) -> Columns {
    let mut names: Vec<String> = [
        "branch",
        "multiplicity",
        "parent",
        "point",
        "parameter",
        "delta_min_um",
        "delta_max_um",
        "delta_rms_um",
        "stable",
        "unstable_multipliers",
        "max_abs_multiplier",
        "residual",
        "corrector_iterations",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for i in 1..=MULTIPLIER_COLUMNS {
        names.push(format!("mu{i}_re"));
        names.push(format!("mu{i}_im"));
    }
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for (bi, b) in d.branches.iter().enumerate() {
        for (pi, p) in b.points.iter().enumerate() {
            let mut row = vec![
                bi as f64,
                b.multiplicity as f64,
                b.parent.map_or(-1.0, |x| x as f64),
                pi as f64,
                p.parameter,
                p.observable_min * 1e6,
                p.observable_max * 1e6,
                p.observable_rms * 1e6,
                f64::from(u8::from(p.stable)),
                p.tests.unstable as f64,
                p.multipliers.first().map_or(f64::NAN, |m| m.modulus()),
                p.residual,
                p.iterations as f64,
            ];
            for i in 0..MULTIPLIER_COLUMNS {
                let m = p.multipliers.get(i);
                row.push(m.map_or(f64::NAN, |m| m.re));
                row.push(m.map_or(f64::NAN, |m| m.im));
            }
            for (c, v) in cols.iter_mut().zip(row) {
                c.push(v);
            }
        }
    }
    names.into_iter().zip(cols).collect()
}

/// The bifurcation points of `d`, one row each (`bifurcation_points.csv`):
/// their kinds (`fold`, `period_doubling`, `neimark_sacker`) and the
/// columns `branch`, `multiplicity`, `parameter`, `uncertainty`,
/// `delta_min_um`, `delta_max_um`, `critical_mu_re`, `critical_mu_im`
/// ([`critical_multiplier`]), `after_point`.
pub fn bifurcation_columns(d: &geardyn::orbits::Diagram) -> (Vec<&'static str>, Columns) {
    let names = [
        "branch",
        "multiplicity",
        "parameter",
        "uncertainty",
        "delta_min_um",
        "delta_max_um",
        "critical_mu_re",
        "critical_mu_im",
        "after_point",
    ];
    let mut kinds = Vec::new();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for (bi, b) in d.branches.iter().enumerate() {
        for x in &b.bifurcations {
            let c = critical_multiplier(x.kind, &x.point.multipliers);
            kinds.push(x.kind.name());
            let row = [
                bi as f64,
                x.multiplicity as f64,
                x.parameter,
                x.uncertainty,
                x.point.observable_min * 1e6,
                x.point.observable_max * 1e6,
                c.re,
                c.im,
                x.after_point as f64,
            ];
            for (col, v) in cols.iter_mut().zip(row) {
                col.push(v);
            }
        }
    }
    (
        kinds,
        names.iter().map(|s| s.to_string()).zip(cols).collect(),
    )
}

/// The cells of a basin map, one row each in row-major order (`basins.csv`):
/// `i`, `j` (column and row), `delta_um`, `rate_m_s` (the start), `attractor`
/// (-1: unresolved), `periods` (forcing periods until captured).
pub fn basin_columns(map: &geardyn::orbits::BasinMap) -> Columns {
    let g = map.grid;
    let mut cols: Vec<Vec<f64>> = (0..6).map(|_| Vec::with_capacity(g * g)).collect();
    for j in 0..g {
        for i in 0..g {
            let k = j * g + i;
            let row = [
                i as f64,
                j as f64,
                map.a[i] * 1e6,
                map.b[j],
                f64::from(map.labels[k]),
                f64::from(map.periods[k]),
            ];
            for (c, v) in cols.iter_mut().zip(row) {
                c.push(v);
            }
        }
    }
    ["i", "j", "delta_um", "rate_m_s", "attractor", "periods"]
        .iter()
        .map(|s| s.to_string())
        .zip(cols)
        .collect()
}

/// The attractors of a basin map, one row each (`attractors.csv`):
/// `attractor`, `period_mesh_periods` (forcing periods), `starts`,
/// `fraction` (of the grid), `max_abs_multiplier`, `delta_min_um`,
/// `delta_max_um` over the orbit; and per attractor its section points
/// (delta [um], rate [m/s]).
pub fn attractor_columns(map: &geardyn::orbits::BasinMap) -> (Columns, Vec<Vec<[f64; 2]>>) {
    let n = (map.grid * map.grid) as f64;
    let names = [
        "attractor",
        "period_mesh_periods",
        "starts",
        "fraction",
        "max_abs_multiplier",
        "delta_min_um",
        "delta_max_um",
    ];
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let mut points = Vec::new();
    for a in &map.attractors {
        let row = [
            a.label as f64,
            a.multiplicity as f64,
            a.starts as f64,
            a.starts as f64 / n,
            a.spectral_radius,
            a.observable_range[0] * 1e6,
            a.observable_range[1] * 1e6,
        ];
        for (c, v) in cols.iter_mut().zip(row) {
            c.push(v);
        }
        points.push(a.points_ab.iter().map(|p| [p[0] * 1e6, p[1]]).collect());
    }
    (
        names.iter().map(|s| s.to_string()).zip(cols).collect(),
        points,
    )
}

/// The basin map of `setup`'s gear pair at `parameter` over (delta [m], its
/// rate [m/s]), the attractors' section points in those coordinates: the
/// call of `geardyn basins` and the Python `geardyn.basins`.
///
/// # Errors
/// As [`geardyn::orbits::basins`].
pub fn gear_basins(
    setup: &OrbitSetup<'_>,
    parameter: f64,
    opts: &geardyn::orbits::BasinOptions,
    hooks: geardyn::orbits::BasinHooks<'_>,
) -> geardyn::Result<geardyn::orbits::BasinMap> {
    geardyn::orbits::basins(
        &setup.family,
        parameter,
        opts,
        |s, t, y| [s.sys.delta(t, y), s.sys.delta_rate(t, y)],
        hooks,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hardening band: the up leg stays high to 5 and falls, the down leg
    /// stays low down to 3 and rises.
    #[test]
    fn a_hysteresis_band_gives_one_jump_per_leg() {
        let grid: Vec<f64> = (0..8).map(f64::from).collect();
        let up = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 1.0, 0.9];
        let down = [1.0, 2.0, 3.0, 1.5, 1.3, 1.2, 1.0, 0.9];
        let j = sweep_jumps(&grid, &up, &down);
        assert_eq!(
            j,
            vec![
                SweepJump {
                    leg: Leg::Down,
                    from: 2.0,
                    to: 3.0
                },
                SweepJump {
                    leg: Leg::Up,
                    from: 5.0,
                    to: 6.0
                }
            ]
        );
        assert_eq!(jump_holding(&j, 5.5).map(|x| x.leg), Some(Leg::Up));
        assert_eq!(jump_holding(&j, 4.0), None);
        // No hysteresis: no jump, however steep the response.
        assert!(sweep_jumps(&grid, &up, &up).is_empty());
    }
}
