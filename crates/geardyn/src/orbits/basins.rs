//! Basins of attraction at one parameter value.
//!
//! A grid of initial states over two basin coordinates (the gear: delta and
//! its rate, the rest at the static equilibrium; [`OrbitFamily::basin_start`])
//! is integrated with the family's RK4 steps and each start is labelled by
//! the attractor its stroboscopic points settle on.
//!
//! # Method
//! 1. Catalogue. Every `seed_stride`-th start in each direction is
//!    integrated for `seed_periods` forcing periods. The period `k` of its
//!    last section points is the least `k <= max_multiplicity` with
//!    `|x_N - x_(N-k)| < detect_tol (1 + |x_N|)`; Newton's method on `P^k`
//!    ([`super::shoot`]) refines it to a periodic orbit, kept when it is
//!    stable and none of its `k` section points is within `match_tol` of a
//!    known attractor's. The seeds run in parallel and are merged in grid
//!    order, so the catalogue does not depend on the thread count.
//! 2. Labels. Every start is integrated in parallel against the frozen
//!    catalogue: after each period its section point is compared with the
//!    attractors' points, and within `capture_tol` of one of them (absolute,
//!    in the state's units: the half backlash for the gear; relative to the
//!    state's size it would be loose, the static deflections of the bearings
//!    being tens of b)
//!    the start is labelled with it (a stable orbit's neighbourhood of that
//!    size lies in its basin when `capture_tol` is small against the
//!    distance to its unstable neighbours). A start still free after
//!    `max_periods` is refined as in step 1, in grid order; a new stable
//!    orbit joins the catalogue (its starts are labelled with it), anything
//!    else is label -1 (unresolved: chaotic, quasi-periodic or slower
//!    than `max_periods`).
//!
//! Each start is a sequential computation of its own, so the map is
//! identical whatever the number of threads.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::OnceLock;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::flow::{integrate, FlowOptions, FlowWork, Switching};
use super::shooting::{shoot, NewtonOptions};
use super::systems::OrbitFamily;
use crate::error::{Error, Result};

/// Settings of a basin computation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BasinOptions {
    /// Grid cells per side (the map is `grid x grid`).
    pub grid: usize,
    /// Range of the first basin coordinate.
    pub range_a: (f64, f64),
    /// Range of the second.
    pub range_b: (f64, f64),
    /// Most forcing periods per start.
    pub max_periods: usize,
    /// Capture radius around an attractor's section points (absolute, in the
    /// state's units). Default 1e-2 (for the gear 1 % of the half backlash).
    pub capture_tol: f64,
    /// Every `seed_stride`-th start seeds the catalogue.
    pub seed_stride: usize,
    /// Periods a seed is integrated before its period is read.
    pub seed_periods: usize,
    /// Tolerance of the period detection (relative).
    pub detect_tol: f64,
    /// Two orbits are the same attractor when their points are this close (relative).
    pub match_tol: f64,
    /// Largest period (in forcing periods) looked for.
    pub max_multiplicity: usize,
    /// Locate the backlash crossings (slower; the labels do not need it).
    pub events: bool,
}

impl Default for BasinOptions {
    fn default() -> Self {
        BasinOptions {
            grid: 200,
            range_a: (-1.0, 1.0),
            range_b: (-1.0, 1.0),
            max_periods: 2000,
            capture_tol: 1e-2,
            seed_stride: 10,
            seed_periods: 1500,
            detect_tol: 1e-6,
            match_tol: 1e-4,
            max_multiplicity: 8,
            events: false,
        }
    }
}

impl BasinOptions {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming the setting.
    pub fn validate(&self) -> Result<()> {
        if !(2..=4000).contains(&self.grid) {
            return Err(Error::invalid(
                "grid",
                self.grid,
                "2 to 4000 cells per side",
            ));
        }
        for (f, (a, b)) in [("range_a", self.range_a), ("range_b", self.range_b)] {
            if !(a.is_finite() && b.is_finite() && b > a) {
                return Err(Error::invalid(
                    f,
                    format!("{a}..{b}"),
                    "finite, lower end below upper",
                ));
            }
        }
        for (f, v) in [
            ("max_periods", self.max_periods),
            ("seed_stride", self.seed_stride),
            ("seed_periods", self.seed_periods),
            ("max_multiplicity", self.max_multiplicity),
        ] {
            if v == 0 {
                return Err(Error::invalid(f, v, "at least 1"));
            }
        }
        for (f, v) in [
            ("capture_tol", self.capture_tol),
            ("detect_tol", self.detect_tol),
            ("match_tol", self.match_tol),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(f, v, "a finite positive number"));
            }
        }
        Ok(())
    }
}

/// One attractor of a basin map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Attractor {
    /// Its label in the map.
    pub label: usize,
    /// Period in forcing periods.
    pub multiplicity: usize,
    /// Its `k` section points.
    pub points: Vec<Vec<f64>>,
    /// Its section points in the basin coordinates.
    pub points_ab: Vec<[f64; 2]>,
    /// Largest multiplier modulus.
    pub spectral_radius: f64,
    /// Smallest and largest observable over the orbit.
    pub observable_range: [f64; 2],
    /// Starts labelled with it.
    pub starts: usize,
}

/// Progress, cancellation and resumption of a basin computation.
#[derive(Clone, Copy, Default)]
pub struct BasinHooks<'a> {
    /// Called after each finished start (from worker threads).
    pub on_start: Option<&'a (dyn Fn() + Sync)>,
    /// When set, starts not yet begun are skipped (label -3) and the map
    /// comes back with `complete = false`.
    pub cancel: Option<&'a AtomicBool>,
    /// Called with each grid row `j` whose `grid` starts have all finished
    /// the labelling pass (from worker threads, in any order): what a store
    /// keeps to resume an interrupted map.
    pub on_row: Option<&'a RowHook<'a>>,
    /// Rows finished by an earlier run of the same map (`rows[j]`, `None`
    /// for a row to compute): they are taken as they are and not rerun.
    /// The catalogue is recomputed (it is deterministic), so the map equals
    /// an uninterrupted run's bit for bit.
    pub done_rows: Option<&'a [Option<Vec<StartOutcome>>]>,
}

/// The hook of a finished row: its index and its starts' outcomes.
pub type RowHook<'a> = dyn Fn(usize, &[StartOutcome]) + Sync + 'a;

/// Which attractor of a catalogue a state is captured by.
type Capture<'a> = dyn Fn(&[Attractor], &[f64]) -> Option<usize> + Sync + 'a;

/// One start's outcome of the labelling pass (step 2 of the module
/// documentation), before the grid-order refinement of the free runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StartOutcome {
    /// Attractor of the frozen catalogue it was captured by, -1 for a
    /// failed integration, -2 for a run still free after `max_periods`.
    pub label: i32,
    /// Periods integrated.
    pub periods: u32,
    /// For a free run (-2): its last `max_multiplicity + 2` section points.
    pub last: Vec<Vec<f64>>,
}

/// A basin map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BasinMap {
    /// False when the computation was cancelled (skipped starts have label -3).
    pub complete: bool,
    /// The parameter value.
    pub parameter: f64,
    /// Cells per side.
    pub grid: usize,
    /// Coordinate `a` of each column.
    pub a: Vec<f64>,
    /// Coordinate `b` of each row.
    pub b: Vec<f64>,
    /// Label per cell, row-major (`labels[j * grid + i]` at `(a[i], b[j])`);
    /// -1 unresolved, -3 skipped (cancelled).
    pub labels: Vec<i32>,
    /// Periods until captured (or `max_periods`).
    pub periods: Vec<u32>,
    /// The attractors.
    pub attractors: Vec<Attractor>,
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

fn norm(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The outcome of one start run to the end.
struct Free {
    last: Vec<Vec<f64>>,
}

fn run_free<F: OrbitFamily>(
    family: &F,
    sys: &F::System,
    period: f64,
    fo: &FlowOptions,
    y0: Vec<f64>,
    periods: usize,
    keep: usize,
) -> Option<Free> {
    let mut w = FlowWork::new(y0.len(), sys.switch_count());
    let mut y = y0;
    let mut last = Vec::with_capacity(keep);
    for p in 0..periods {
        let t0 = p as f64 * period;
        if fo.events {
            integrate(sys, t0, period, 1, fo, &mut y, None, &mut w).ok()?;
        } else {
            family
                .advance_plain(sys, t0, 1, fo.steps_per_period, &mut y)
                .ok()?;
        }
        if p + keep >= periods {
            last.push(y.clone());
        }
    }
    Some(Free { last })
}

/// Least `k` with the last point returning after `k` periods.
fn detect(last: &[Vec<f64>], kmax: usize, tol: f64) -> Option<usize> {
    let n = last.len();
    let x = &last[n - 1];
    (1..=kmax.min(n - 1)).find(|&k| dist(x, &last[n - 1 - k]) < tol * (1.0 + norm(x)))
}

/// Refines a free run into a stable periodic orbit (None if it is not one).
fn refine<F: OrbitFamily>(
    family: &F,
    sys: &F::System,
    period: f64,
    fo: &FlowOptions,
    free: &Free,
    opts: &BasinOptions,
) -> Option<Attractor> {
    let k = detect(
        &free.last,
        opts.max_multiplicity,
        opts.detect_tol.max(1e-9) * 1e3,
    )?;
    let x = free.last.last()?;
    // The run ends after a whole number of periods from t = 0.
    let orbit = shoot(sys, 0.0, period, k, fo, &NewtonOptions::default(), x).ok()?;
    if !orbit.is_stable() {
        return None;
    }
    let mut points = vec![orbit.state.clone()];
    let mut w = FlowWork::new(x.len(), sys.switch_count());
    let mut y = orbit.state.clone();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let steps = fo.steps_per_period;
    let h = period / steps as f64;
    let one = FlowOptions {
        steps_per_period: 1,
        events: fo.events,
    };
    for i in 0..k * steps {
        let v = family.observe(sys, i as f64 * h, &y);
        lo = lo.min(v);
        hi = hi.max(v);
        integrate(sys, i as f64 * h, h, 1, &one, &mut y, None, &mut w).ok()?;
        if (i + 1) % steps == 0 && (i + 1) < k * steps {
            points.push(y.clone());
        }
    }
    Some(Attractor {
        label: 0,
        multiplicity: k,
        points_ab: Vec::new(),
        points,
        spectral_radius: orbit.spectral_radius(),
        observable_range: [lo, hi],
        starts: 0,
    })
}

fn matches(cat: &[Attractor], a: &Attractor, tol: f64) -> bool {
    cat.iter().any(|c| {
        c.multiplicity == a.multiplicity
            && a.points
                .iter()
                .any(|p| c.points.iter().any(|q| dist(p, q) < tol * (1.0 + norm(q))))
    })
}

/// Step 2 for one start: integrated against the frozen catalogue until
/// captured, failed or `max_periods` (see the module documentation).
#[allow(clippy::too_many_arguments)]
fn label_start<F: OrbitFamily>(
    family: &F,
    sys: &F::System,
    period: f64,
    fo: &FlowOptions,
    opts: &BasinOptions,
    y0: Vec<f64>,
    cat: &[Attractor],
    capture: &Capture<'_>,
) -> StartOutcome {
    let keep = opts.max_multiplicity + 2;
    let mut w = FlowWork::new(crate::ode::OdeSystem::dim(sys), sys.switch_count());
    let mut y = y0;
    let mut last: Vec<Vec<f64>> = Vec::new();
    for per in 0..opts.max_periods {
        let t0 = per as f64 * period;
        let step = if fo.events {
            integrate(sys, t0, period, 1, fo, &mut y, None, &mut w)
        } else {
            family.advance_plain(sys, t0, 1, fo.steps_per_period, &mut y)
        };
        if step.is_err() {
            return StartOutcome {
                label: -1,
                periods: per as u32,
                last: Vec::new(),
            };
        }
        if let Some(l) = capture(cat, &y) {
            return StartOutcome {
                label: l as i32,
                periods: per as u32 + 1,
                last: Vec::new(),
            };
        }
        if per + keep >= opts.max_periods {
            last.push(y.clone());
        }
    }
    StartOutcome {
        label: -2,
        periods: opts.max_periods as u32,
        last,
    }
}

/// The basin map of `family` at parameter `p` (see the module documentation).
/// `basin_ab(sys, t, y)` gives the basin coordinates of a state (for the
/// attractors' points in the map's axes).
///
/// # Errors
/// Invalid settings or parameter.
pub fn basins<F, A>(
    family: &F,
    p: f64,
    opts: &BasinOptions,
    basin_ab: A,
    hooks: BasinHooks<'_>,
) -> Result<BasinMap>
where
    F: OrbitFamily,
    A: Fn(&F::System, f64, &[f64]) -> [f64; 2],
{
    opts.validate()?;
    let sys = family.system(p)?;
    let period = family.period(&sys);
    let fo = FlowOptions {
        steps_per_period: family.steps_per_period(&sys),
        events: opts.events,
    };
    let g = opts.grid;
    let coord = |(lo, hi): (f64, f64), i: usize| lo + (hi - lo) * (i as f64 + 0.5) / g as f64;
    let a: Vec<f64> = (0..g).map(|i| coord(opts.range_a, i)).collect();
    let b: Vec<f64> = (0..g).map(|j| coord(opts.range_b, j)).collect();
    let start = |cell: usize| family.basin_start(&sys, a[cell % g], b[cell / g]);
    let keep = opts.max_multiplicity + 2;

    // 1. Catalogue from the seeds, merged in grid order.
    let s = opts.seed_stride;
    let seeds: Vec<usize> = (0..g)
        .step_by(s)
        .flat_map(|j| (0..g).step_by(s).map(move |i| j * g + i))
        .collect();
    let found: Vec<Option<Attractor>> = seeds
        .par_iter()
        .map(|&c| {
            let free = run_free(family, &sys, period, &fo, start(c), opts.seed_periods, keep)?;
            refine(family, &sys, period, &fo, &free, opts)
        })
        .collect();
    let mut cat: Vec<Attractor> = Vec::new();
    for at in found.into_iter().flatten() {
        if !matches(&cat, &at, opts.match_tol) {
            cat.push(at);
        }
    }

    // 2. Every start against the frozen catalogue.
    let capture = |cat: &[Attractor], y: &[f64]| -> Option<usize> {
        cat.iter()
            .position(|c| c.points.iter().any(|q| dist(y, q) < opts.capture_tol))
    };
    let done_row = |j: usize| {
        hooks
            .done_rows
            .and_then(|r| r.get(j))
            .and_then(|r| r.as_ref())
            .filter(|r| r.len() == g)
    };
    let cells: Vec<OnceLock<StartOutcome>> = (0..g * g).map(|_| OnceLock::new()).collect();
    let row_left: Vec<AtomicUsize> = (0..g).map(|_| AtomicUsize::new(g)).collect();
    for j in 0..g {
        if let Some(row) = done_row(j) {
            for (i, o) in row.iter().enumerate() {
                let _ = cells[j * g + i].set(o.clone());
            }
            row_left[j].store(0, Ordering::Relaxed);
        }
    }
    (0..g * g).into_par_iter().for_each(|c| {
        if cells[c].get().is_some() {
            return;
        }
        if hooks.cancel.is_some_and(|f| f.load(Ordering::Relaxed)) {
            return;
        }
        let out = label_start(family, &sys, period, &fo, opts, start(c), &cat, &capture);
        if let Some(f) = hooks.on_start {
            f()
        }
        let _ = cells[c].set(out);
        let j = c / g;
        if row_left[j].fetch_sub(1, Ordering::AcqRel) == 1 {
            if let Some(f) = hooks.on_row {
                let row: Vec<StartOutcome> = (0..g)
                    .map(|i| cells[j * g + i].get().expect("a finished row").clone())
                    .collect();
                f(j, &row);
            }
        }
    });
    let runs: Vec<(i32, u32, Option<Free>)> = cells
        .into_iter()
        .map(|o| match o.into_inner() {
            None => (-3, 0, None),
            Some(o) if o.label == -2 => (-2, o.periods, Some(Free { last: o.last })),
            Some(o) => (o.label, o.periods, None),
        })
        .collect();
    let mut labels = Vec::with_capacity(g * g);
    let mut periods = Vec::with_capacity(g * g);
    for (l, per, free) in runs {
        let mut label = l;
        if l == -2 {
            label = -1;
            if let Some(free) = free {
                if let Some(at) = refine(family, &sys, period, &fo, &free, opts) {
                    let x = free.last.last().expect("kept points");
                    label = match capture(&cat, x) {
                        Some(i) => i as i32,
                        None if !matches(&cat, &at, opts.match_tol) => {
                            cat.push(at);
                            (cat.len() - 1) as i32
                        }
                        None => -1,
                    };
                }
            }
        }
        labels.push(label);
        periods.push(per);
    }
    for (i, c) in cat.iter_mut().enumerate() {
        c.label = i;
        c.starts = labels.iter().filter(|&&l| l == i as i32).count();
        let per = period;
        c.points_ab = c
            .points
            .iter()
            .enumerate()
            .map(|(j, x)| basin_ab(&sys, j as f64 * per, x))
            .collect();
    }
    Ok(BasinMap {
        complete: !labels.contains(&-3),
        parameter: p,
        grid: g,
        a,
        b,
        labels,
        periods,
        attractors: cat,
    })
}
