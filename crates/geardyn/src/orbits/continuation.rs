//! Pseudo-arclength continuation of periodic orbits in a parameter, with
//! Floquet stability, bifurcation detection and location, and branch
//! switching at period doublings.
//!
//! # Method
//! The unknowns are `u = (x, q)`, `x` the orbit's state at the section time
//! and `q = p / p_s` the parameter over its scale
//! ([`ContinuationOptions::parameter_scale`]), on the curve
//! `G(x, q) = P^k(x; q) - x = 0`. From a point `u_i` with unit tangent
//! `t_i`, the predictor is `u_i + ds t_i` and Newton's method corrects it on
//! the hyperplane `t_i . (u - u_i) = ds` (Keller's pseudo-arclength
//! condition; Keller 1977, in *Applications of Bifurcation Theory*;
//! Seydel 2010, sec. 4.5) with the bordered matrix
//!
//! ```text
//! [ M - I   G_q ] [dx]     [ G ]
//! [ t_x^T   t_q ] [dq] = - [ t.(u - u_pred) ],
//! ```
//!
//! `M = dP^k/dx` from the variational equations and `G_q` by a central
//! difference of the map in `q` (step `1e-6`, error `O(1e-12)` relative for
//! a smooth map). The corrector converges when `|G| < newton.tol`. The next
//! tangent solves the same matrix with the right-hand side `(0, 1)` (so it
//! keeps the orientation, `t_i . t_(i+1) > 0`) and is normalised.
//!
//! # Step control
//! A step is accepted when the corrector converges in at most
//! `max_corrector` iterations, the tangent turns by less than
//! `acos(min_tangent_cos)` and the parameter moves by at most
//! `max_parameter_step`; otherwise `ds` is halved and the step repeated.
//! After a step that took at most 3 iterations `ds` grows by 1.5, up to
//! `ds_max`. Below `ds_min` the branch stops ([`StopReason::StepTooSmall`]).
//!
//! # Bifurcations
//! Between two accepted points the test functions of [`super::floquet`]
//! are compared: a sign change of the parameter component of the tangent
//! is a fold, of `det(M + I)` a period doubling, of `max |mu| - 1` over the
//! non-real multipliers (with their count outside the circle changing) a
//! Neimark-Sacker point. Each is located by bisection in the arclength from
//! the earlier point, correcting at every trial, until the parameter is
//! known to `locate_tol`: for a period doubling or Neimark-Sacker point the
//! parameter bracket itself; for a fold, where `p(s)` is quadratic,
//! `c (s_b - s_a)^2` with the curvature `c` from the two tangents.
//!
//! # Branch switching
//! At a period doubling of a period-`k` orbit the period-`2k` orbits form a
//! branch of fixed points of `P^(2k)` that crosses the period-`k` branch
//! there with the tangent `(v, 0)`, `v` the eigenvector of the multiplier
//! `-1` (Kuznetsov 2004, sec. 4.5; Seydel 2010, sec. 7.6). [`diagram`]
//! starts a period-`2k` continuation at the located point with that tangent.

use serde::{Deserialize, Serialize};

use super::floquet::{eigenvector_near, multipliers, test_values, Multiplier, TestValues};
use super::flow::{integrate, FlowOptions, FlowWork};
use super::shooting::{map, shoot, solve_dense, NewtonOptions};
use super::systems::OrbitFamily;
use crate::error::{Error, Result};

/// Settings of a continuation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContinuationOptions {
    /// Newton tolerance and iteration limit (the first orbit's shooting and each corrector).
    pub newton: NewtonOptions,
    /// Locate the backlash crossings in the integration (see [`super::flow`]).
    pub events: bool,
    /// Parameter scale `p_s` [parameter units]: arclength is measured in `(x, p / p_s)`.
    pub parameter_scale: f64,
    /// First step (arclength).
    pub ds: f64,
    /// Smallest step before the branch stops.
    pub ds_min: f64,
    /// Largest step.
    pub ds_max: f64,
    /// Largest parameter change in one step [parameter units].
    pub max_parameter_step: f64,
    /// Least cosine between consecutive tangents.
    pub min_tangent_cos: f64,
    /// Most corrector iterations.
    pub max_corrector: usize,
    /// Most points per branch.
    pub max_points: usize,
    /// Accuracy of the located bifurcation points [parameter units].
    pub locate_tol: f64,
    /// Forcing periods integrated from the family's start state before the
    /// first orbit is shot.
    pub transient_periods: usize,
    /// Levels of branch switching at period doublings (0: none; 1: the
    /// period-2 branches; 2: also the period-4 ones).
    pub switch_depth: usize,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            newton: NewtonOptions::default(),
            events: true,
            parameter_scale: 1000.0,
            ds: 0.05,
            ds_min: 1e-7,
            ds_max: 0.5,
            max_parameter_step: 50.0,
            min_tangent_cos: 0.95,
            max_corrector: 8,
            max_points: 5_000,
            locate_tol: 0.01,
            transient_periods: 300,
            switch_depth: 1,
        }
    }
}

impl ContinuationOptions {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming the setting.
    pub fn validate(&self) -> Result<()> {
        let pos = [
            ("parameter_scale", self.parameter_scale),
            ("ds", self.ds),
            ("ds_min", self.ds_min),
            ("ds_max", self.ds_max),
            ("max_parameter_step", self.max_parameter_step),
            ("locate_tol", self.locate_tol),
            ("newton.tol", self.newton.tol),
        ];
        for (f, v) in pos {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(f, v, "a finite positive number"));
            }
        }
        if self.ds_min > self.ds || self.ds > self.ds_max {
            return Err(Error::invalid(
                "ds",
                self.ds,
                format!("between ds_min {} and ds_max {}", self.ds_min, self.ds_max),
            ));
        }
        if !(0.0..1.0).contains(&self.min_tangent_cos) {
            return Err(Error::invalid(
                "min_tangent_cos",
                self.min_tangent_cos,
                "in [0, 1)",
            ));
        }
        if self.max_points < 2 || self.max_corrector < 2 {
            return Err(Error::invalid(
                "max_points / max_corrector",
                format!("{} / {}", self.max_points, self.max_corrector),
                "at least 2",
            ));
        }
        Ok(())
    }
}

/// One point of a branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchPoint {
    /// Parameter value.
    pub parameter: f64,
    /// State at the section time.
    pub state: Vec<f64>,
    /// Floquet multipliers, largest modulus first.
    pub multipliers: Vec<Multiplier>,
    /// Every multiplier inside the unit circle.
    pub stable: bool,
    /// Test values.
    pub tests: TestValues,
    /// Parameter component of the unit tangent (in `(x, p / p_s)`).
    pub tangent_parameter: f64,
    /// Smallest value of the family's observable over the orbit.
    pub observable_min: f64,
    /// Largest value.
    pub observable_max: f64,
    /// Root mean square of the observable over the orbit (the orbit norm).
    pub observable_rms: f64,
    /// Final residual `|P^k(x) - x|`.
    pub residual: f64,
    /// Corrector iterations.
    pub iterations: usize,
}

/// Kind of a bifurcation point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BifurcationKind {
    /// Saddle-node of the orbit: a multiplier through +1, the branch turns back.
    Fold,
    /// A multiplier through -1.
    PeriodDoubling,
    /// A complex pair through the unit circle.
    NeimarkSacker,
}

impl BifurcationKind {
    /// Short name (`fold`, `period_doubling`, `neimark_sacker`).
    pub fn name(&self) -> &'static str {
        match self {
            BifurcationKind::Fold => "fold",
            BifurcationKind::PeriodDoubling => "period_doubling",
            BifurcationKind::NeimarkSacker => "neimark_sacker",
        }
    }
}

/// A located bifurcation point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BifurcationPoint {
    /// Kind.
    pub kind: BifurcationKind,
    /// Parameter value.
    pub parameter: f64,
    /// Bound on the parameter error of the location [parameter units].
    pub uncertainty: f64,
    /// Multiplicity `k` of the branch it lies on.
    pub multiplicity: usize,
    /// Index of the branch point before it.
    pub after_point: usize,
    /// The orbit there.
    pub point: BranchPoint,
}

/// Why a branch ended.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The parameter left the range.
    EndOfRange,
    /// `max_points` reached.
    MaxPoints,
    /// The step fell below `ds_min` (with the last corrector's error).
    StepTooSmall(String),
    /// The branch came back to its first point: a closed curve (the
    /// period-doubled orbits between two period doublings form one).
    ClosedLoop,
}

/// A branch of period-`k` orbits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Branch {
    /// Multiplicity `k`.
    pub multiplicity: usize,
    /// Index of the branch this one switched from (at a period doubling), if any.
    pub parent: Option<usize>,
    /// Points in arclength order.
    pub points: Vec<BranchPoint>,
    /// Bifurcation points, in arclength order.
    pub bifurcations: Vec<BifurcationPoint>,
    /// Why it ended.
    pub stop: StopReason,
}

/// Branches of a diagram: the primary branch first, then those switched onto.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Diagram {
    /// The branches.
    pub branches: Vec<Branch>,
}

/// Working state of one continuation.
struct Ctx<'f, F: OrbitFamily> {
    family: &'f F,
    opts: &'f ContinuationOptions,
    k: usize,
    n: usize,
    work: FlowWork,
}

/// A corrected point with its derivatives.
#[derive(Clone)]
struct Solved {
    u: Vec<f64>,
    m: Vec<f64>,
    gq: Vec<f64>,
    residual: f64,
    iterations: usize,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn normalise(v: &mut [f64]) {
    let s = dot(v, v).sqrt();
    v.iter_mut().for_each(|x| *x /= s);
}

impl<F: OrbitFamily> Ctx<'_, F> {
    fn flow(&self, sys: &F::System) -> FlowOptions {
        FlowOptions {
            steps_per_period: self.family.steps_per_period(sys),
            events: self.opts.events,
        }
    }

    /// `P^k(x; q)`.
    fn map_at(&mut self, x: &[f64], q: f64) -> Result<Vec<f64>> {
        let sys = self.family.system(q * self.opts.parameter_scale)?;
        let fo = self.flow(&sys);
        let t = self.family.period(&sys);
        map(&sys, 0.0, t, self.k, &fo, x, None, &mut self.work)
    }

    /// `G`, `M` and `G_q` at `u`.
    fn eval(&mut self, u: &[f64]) -> Result<(Vec<f64>, Vec<f64>, Vec<f64>)> {
        let n = self.n;
        let (x, q) = (&u[..n], u[n]);
        let sys = self.family.system(q * self.opts.parameter_scale)?;
        let fo = self.flow(&sys);
        let t = self.family.period(&sys);
        let mut m = vec![0.0; n * n];
        let px = map(&sys, 0.0, t, self.k, &fo, x, Some(&mut m), &mut self.work)?;
        let g: Vec<f64> = px.iter().zip(x).map(|(a, b)| a - b).collect();
        let e = 1e-6 * q.abs().max(1.0);
        let pp = self.map_at(x, q + e)?;
        let pm = self.map_at(x, q - e)?;
        let gq = pp
            .iter()
            .zip(&pm)
            .map(|(a, b)| (a - b) / (2.0 * e))
            .collect();
        Ok((g, m, gq))
    }

    /// The bordered matrix `[[M - I, G_q], [t^T]]`, row-major `(n+1)^2`.
    fn bordered(&self, m: &[f64], gq: &[f64], t: &[f64]) -> Vec<f64> {
        let n = self.n;
        let n1 = n + 1;
        let mut a = vec![0.0; n1 * n1];
        for i in 0..n {
            for j in 0..n {
                a[i * n1 + j] = m[i * n + j] - if i == j { 1.0 } else { 0.0 };
            }
            a[i * n1 + n] = gq[i];
        }
        a[n * n1..].copy_from_slice(t);
        a
    }

    /// Newton on `G = 0`, `t . (u - u_pred) = 0` from `u_pred`.
    fn correct(&mut self, u_pred: &[f64], t: &[f64]) -> Result<Solved> {
        let n = self.n;
        let mut u = u_pred.to_vec();
        let mut last = f64::INFINITY;
        for it in 0..=self.opts.max_corrector {
            let (g, m, gq) = self.eval(&u)?;
            let r = dot(&g, &g).sqrt();
            let h: f64 = t
                .iter()
                .zip(u.iter().zip(u_pred))
                .map(|(a, (b, c))| a * (b - c))
                .sum();
            if r < self.opts.newton.tol && h.abs() < 1e-9 {
                return Ok(Solved {
                    u,
                    m,
                    gq,
                    residual: r,
                    iterations: it,
                });
            }
            if !r.is_finite() || (it > 1 && r > 2.0 * last) {
                break;
            }
            last = r;
            let a = self.bordered(&m, &gq, t);
            let mut rhs: Vec<f64> = g.iter().map(|v| -v).collect();
            rhs.push(-h);
            let du = solve_dense(&a, &rhs)?;
            for i in 0..=n {
                u[i] += du[i];
            }
        }
        Err(Error::Numerical(format!(
            "corrector did not converge in {} iterations (residual {last:.3e})",
            self.opts.max_corrector
        )))
    }

    /// Unit tangent at a solved point, oriented along `t_prev`.
    fn tangent(&self, s: &Solved, t_prev: &[f64]) -> Result<Vec<f64>> {
        let n = self.n;
        let a = self.bordered(&s.m, &s.gq, t_prev);
        let mut rhs = vec![0.0; n + 1];
        rhs[n] = 1.0;
        let mut t = solve_dense(&a, &rhs)?;
        normalise(&mut t);
        Ok(t)
    }

    /// The branch point of a solved `u`.
    fn point(&mut self, s: &Solved, t: &[f64]) -> Result<BranchPoint> {
        let n = self.n;
        let mu = multipliers(&s.m, n)?;
        let tests = test_values(&mu);
        let p = s.u[n] * self.opts.parameter_scale;
        let sys = self.family.system(p)?;
        let fo = self.flow(&sys);
        let period = self.family.period(&sys);
        // Observable at every step of the orbit.
        let steps = fo.steps_per_period;
        let h = period / steps as f64;
        let mut y = s.u[..n].to_vec();
        let (mut lo, mut hi, mut sq, mut cnt) = (f64::INFINITY, f64::NEG_INFINITY, 0.0, 0usize);
        let one = FlowOptions {
            steps_per_period: 1,
            events: fo.events,
        };
        for i in 0..steps * self.k {
            let tt = i as f64 * h;
            let v = self.family.observe(&sys, tt, &y);
            lo = lo.min(v);
            hi = hi.max(v);
            sq += v * v;
            cnt += 1;
            integrate(&sys, tt, h, 1, &one, &mut y, None, &mut self.work)?;
        }
        Ok(BranchPoint {
            parameter: p,
            state: s.u[..n].to_vec(),
            stable: mu.first().is_none_or(|m| m.modulus() < 1.0),
            multipliers: mu,
            tests,
            tangent_parameter: t[n],
            observable_min: lo,
            observable_max: hi,
            observable_rms: (sq / cnt.max(1) as f64).sqrt(),
            residual: s.residual,
            iterations: s.iterations,
        })
    }
}

/// The kinds of bifurcation between two consecutive points.
fn crossed(a: &BranchPoint, b: &BranchPoint) -> Vec<BifurcationKind> {
    let mut out = Vec::new();
    if (a.tangent_parameter > 0.0) != (b.tangent_parameter > 0.0) {
        out.push(BifurcationKind::Fold);
    }
    if (a.tests.period_doubling > 0.0) != (b.tests.period_doubling > 0.0) {
        out.push(BifurcationKind::PeriodDoubling);
    }
    if a.tests.complex_unstable != b.tests.complex_unstable
        && (a.tests.neimark_sacker > 0.0) != (b.tests.neimark_sacker > 0.0)
    {
        out.push(BifurcationKind::NeimarkSacker);
    }
    out
}

fn test_of(kind: BifurcationKind, p: &BranchPoint) -> f64 {
    match kind {
        BifurcationKind::Fold => p.tangent_parameter,
        BifurcationKind::PeriodDoubling => p.tests.period_doubling,
        BifurcationKind::NeimarkSacker => p.tests.neimark_sacker,
    }
}

/// Continues the period-`k` branch through `start` (a state at parameter
/// `p0`) with the first tangent `t0` (in `(x, p / p_s)`; `None`: along
/// increasing `p` when `up`, else decreasing), until the parameter leaves
/// `[lo, hi]`.
///
/// # Errors
/// Invalid settings; a failure of the first corrector.
#[allow(clippy::too_many_arguments)]
pub fn continue_branch<F: OrbitFamily>(
    family: &F,
    start: &[f64],
    p0: f64,
    k: usize,
    t0: Option<&[f64]>,
    up: bool,
    range: (f64, f64),
    opts: &ContinuationOptions,
) -> Result<Branch> {
    opts.validate()?;
    let n = start.len();
    let sys0 = family.system(p0)?;
    let mut ctx = Ctx {
        family,
        opts,
        k,
        n,
        work: FlowWork::new(n, crate::orbits::Switching::switch_count(&sys0)),
    };
    let (lo, hi) = (range.0.min(range.1), range.0.max(range.1));
    let mut u: Vec<f64> = start.to_vec();
    u.push(p0 / opts.parameter_scale);
    let mut guide = match t0 {
        Some(t) => t.to_vec(),
        None => {
            let mut t = vec![0.0; n + 1];
            t[n] = if up { 1.0 } else { -1.0 };
            t
        }
    };
    normalise(&mut guide);
    // The first point: corrected on the hyperplane through the start.
    let first = ctx.correct(&u, &guide)?;
    let mut t = ctx.tangent(&first, &guide)?;
    if t0.is_some() && dot(&t, &guide) < 0.0 {
        t.iter_mut().for_each(|v| *v = -*v);
    }
    let mut points = vec![ctx.point(&first, &t)?];
    let (origin, t_origin) = (first.u.clone(), t.clone());
    let mut cur = first;
    let mut bifurcations = Vec::new();
    let mut ds = opts.ds;
    let mut last_err = String::new();
    let stop = loop {
        if points.len() >= opts.max_points {
            break StopReason::MaxPoints;
        }
        if ds < opts.ds_min {
            break StopReason::StepTooSmall(last_err);
        }
        let pred: Vec<f64> = cur.u.iter().zip(&t).map(|(a, b)| a + ds * b).collect();
        let solved = match ctx.correct(&pred, &t) {
            Ok(s) => s,
            Err(e) => {
                last_err = e.to_string();
                ds *= 0.5;
                continue;
            }
        };
        let tn = match ctx.tangent(&solved, &t) {
            Ok(tn) => tn,
            Err(e) => {
                last_err = e.to_string();
                ds *= 0.5;
                continue;
            }
        };
        let dp = (solved.u[n] - cur.u[n]).abs() * opts.parameter_scale;
        let turn_ok = dot(&tn, &t) >= opts.min_tangent_cos || ds <= 4.0 * opts.ds_min;
        if !turn_ok || dp > opts.max_parameter_step {
            last_err = format!(
                "tangent turned (cos {:.3}) or parameter step {dp:.3e}",
                dot(&tn, &t)
            );
            ds *= 0.5;
            continue;
        }
        let next = ctx.point(&solved, &tn)?;
        let prev = points.last().expect("a first point").clone();
        for kind in crossed(&prev, &next) {
            if let Ok(b) = locate(&mut ctx, kind, &cur, &t, ds, &prev, &next, points.len() - 1) {
                bifurcations.push(b);
            }
        }
        let iters = solved.iterations;
        points.push(next);
        cur = solved;
        t = tn;
        if iters <= 3 {
            ds = (ds * 1.5).min(opts.ds_max);
        }
        let p = cur.u[n] * opts.parameter_scale;
        if p < lo || p > hi {
            break StopReason::EndOfRange;
        }
        // Back at the first point (within the step just taken), heading the
        // same way: the branch is a closed curve and would repeat.
        let back: Vec<f64> = cur.u.iter().zip(&origin).map(|(a, b)| a - b).collect();
        if points.len() > 4 && dot(&back, &back).sqrt() < ds && dot(&t, &t_origin) > 0.0 {
            break StopReason::ClosedLoop;
        }
    };
    Ok(Branch {
        multiplicity: k,
        parent: None,
        points,
        bifurcations,
        stop,
    })
}

/// Locates a bifurcation of `kind` between `cur` (tangent `t`) and the point
/// at arclength `ds` from it, by bisection (see the module documentation).
#[allow(clippy::too_many_arguments)]
fn locate<F: OrbitFamily>(
    ctx: &mut Ctx<'_, F>,
    kind: BifurcationKind,
    cur: &Solved,
    t: &[f64],
    ds: f64,
    pa: &BranchPoint,
    pb: &BranchPoint,
    after: usize,
) -> Result<BifurcationPoint> {
    let n = ctx.n;
    let scale = ctx.opts.parameter_scale;
    let (mut a, mut b) = (0.0, ds);
    let (mut fa, mut fb) = (test_of(kind, pa), test_of(kind, pb));
    let (mut qa, mut qb) = (pa.parameter, pb.parameter);
    let mut best: Option<BranchPoint> = None;
    let mut err = f64::INFINITY;
    for _ in 0..60 {
        err = match kind {
            BifurcationKind::Fold => 0.5 * (fa - fb).abs() * (b - a) * scale,
            _ => (qa - qb).abs(),
        };
        if err < ctx.opts.locate_tol && best.is_some() {
            break;
        }
        let s = 0.5 * (a + b);
        let pred: Vec<f64> = cur.u.iter().zip(t).map(|(x, y)| x + s * y).collect();
        let solved = ctx.correct(&pred, t)?;
        let tn = ctx.tangent(&solved, t)?;
        let pt = ctx.point(&solved, &tn)?;
        let f = test_of(kind, &pt);
        if (f > 0.0) == (fa > 0.0) {
            a = s;
            fa = f;
            qa = pt.parameter;
        } else {
            b = s;
            fb = f;
            qb = pt.parameter;
        }
        best = Some(pt);
    }
    let point = best.ok_or_else(|| Error::Numerical("bifurcation not located".into()))?;
    let _ = n;
    Ok(BifurcationPoint {
        kind,
        parameter: point.parameter,
        uncertainty: err,
        multiplicity: ctx.k,
        after_point: after,
        point,
    })
}

/// The orbit at `p0` reached from the family's start state after
/// `opts.transient_periods` forcing periods, then shot with Newton.
///
/// # Errors
/// As [`shoot`].
pub fn first_orbit<F: OrbitFamily>(
    family: &F,
    p0: f64,
    k: usize,
    opts: &ContinuationOptions,
) -> Result<super::PeriodicOrbit> {
    let sys = family.system(p0)?;
    let fo = FlowOptions {
        steps_per_period: family.steps_per_period(&sys),
        events: opts.events,
    };
    let t = family.period(&sys);
    let mut y = family.start_state(&sys);
    let mut w = FlowWork::new(y.len(), crate::orbits::Switching::switch_count(&sys));
    integrate(
        &sys,
        0.0,
        t,
        opts.transient_periods,
        &fo,
        &mut y,
        None,
        &mut w,
    )?;
    shoot(&sys, 0.0, t, k, &fo, &opts.newton, &y)
}

/// The bifurcation diagram from `from` to `to`: the period-1 branch from the
/// orbit reached at `from` ([`first_orbit`]), and at each period doubling
/// the period-doubled branch (to `opts.switch_depth` levels).
///
/// # Errors
/// As [`continue_branch`] and [`first_orbit`]; a failed branch switch is
/// skipped (it has no branch), not an error.
pub fn diagram<F: OrbitFamily>(
    family: &F,
    from: f64,
    to: f64,
    opts: &ContinuationOptions,
) -> Result<Diagram> {
    let orbit = first_orbit(family, from, 1, opts)?;
    let range = (from, to);
    let main = continue_branch(family, &orbit.state, from, 1, None, to >= from, range, opts)?;
    let mut branches = vec![main];
    let mut i = 0;
    while i < branches.len() {
        let depth = branches[i].multiplicity.trailing_zeros() as usize;
        if depth < opts.switch_depth {
            let pds: Vec<BifurcationPoint> = branches[i]
                .bifurcations
                .iter()
                .filter(|b| b.kind == BifurcationKind::PeriodDoubling)
                .cloned()
                .collect();
            for pd in pds {
                // A period doubling the period-doubled branch of an earlier
                // one already passes through (a bubble's second end).
                let known = branches.iter().any(|b| {
                    b.multiplicity == 2 * pd.multiplicity
                        && b.points.iter().any(|p| {
                            (p.parameter - pd.parameter).abs() <= opts.max_parameter_step
                                && p.state
                                    .iter()
                                    .zip(&pd.point.state)
                                    .map(|(a, c)| (a - c) * (a - c))
                                    .sum::<f64>()
                                    .sqrt()
                                    < opts.ds_max
                        })
                });
                if known {
                    continue;
                }
                if let Ok(mut b) = switch_at(family, &pd, range, opts) {
                    b.parent = Some(i);
                    branches.push(b);
                }
            }
        }
        i += 1;
    }
    Ok(Diagram { branches })
}

/// The period-`2k` branch from the period doubling `pd` (see the module
/// documentation).
///
/// # Errors
/// [`Error::Numerical`] when the corrector falls back onto the period-`k`
/// orbit or does not converge.
pub fn switch_at<F: OrbitFamily>(
    family: &F,
    pd: &BifurcationPoint,
    range: (f64, f64),
    opts: &ContinuationOptions,
) -> Result<Branch> {
    let k = pd.multiplicity;
    let n = pd.point.state.len();
    let sys = family.system(pd.parameter)?;
    let fo = FlowOptions {
        steps_per_period: family.steps_per_period(&sys),
        events: opts.events,
    };
    let t = family.period(&sys);
    let mut w = FlowWork::new(n, crate::orbits::Switching::switch_count(&sys));
    let mut m = vec![0.0; n * n];
    map(&sys, 0.0, t, k, &fo, &pd.point.state, Some(&mut m), &mut w)?;
    let v = eigenvector_near(&m, n, -1.0)?;
    let mut tangent = v.clone();
    tangent.push(0.0);
    // Step off along v on the hyperplane normal to (v, 0), by a tenth of
    // the first step: the period-2k orbits grow as the square root of the
    // parameter distance, so a full step would skip much of the branch.
    let sub = ContinuationOptions {
        ds: (0.1 * opts.ds).max(opts.ds_min),
        ..opts.clone()
    };
    let opts = &sub;
    let mut start = pd.point.state.clone();
    for (s, vi) in start.iter_mut().zip(&v) {
        *s += opts.ds * vi;
    }
    let mut branch = continue_branch(
        family,
        &start,
        pd.parameter,
        2 * k,
        Some(&tangent),
        true,
        range,
        opts,
    )?;
    // A genuine period-2k orbit: P^k(x) differs from x.
    let first = branch
        .points
        .first()
        .ok_or_else(|| Error::Numerical("empty switched branch".into()))?;
    let sys1 = family.system(first.parameter)?;
    let fo1 = FlowOptions {
        steps_per_period: family.steps_per_period(&sys1),
        events: opts.events,
    };
    let t1 = family.period(&sys1);
    let pk = map(&sys1, 0.0, t1, k, &fo1, &first.state, None, &mut w)?;
    let gap = pk
        .iter()
        .zip(&first.state)
        .map(|(a, b)| (a - b) * (a - b))
        .sum::<f64>()
        .sqrt();
    if gap < 1e3 * opts.newton.tol {
        return Err(Error::Numerical(format!(
            "branch switching at {:.4} fell back onto the period-{k} orbit",
            pd.parameter
        )));
    }
    branch.parent = None;
    Ok(branch)
}
