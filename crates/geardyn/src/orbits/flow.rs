//! The stroboscopic map of a periodically forced system and its derivative
//! (the monodromy matrix), by fixed-step RK4 on the state and the
//! variational equations, with the crossings of switching surfaces located.
//!
//! # Method
//! Over one forcing period `T` the state and the fundamental matrix
//! `Phi(t)` obey `y' = f(t, y)`, `Phi' = J(t, y) Phi`, `Phi(t0) = I`
//! (Seydel, *Practical Bifurcation and Stability Analysis*, 3rd ed., 2010,
//! sec. 7.1). Both are integrated with the classic RK4 step (stage
//! Jacobians at the stage states), which is the derivative of the RK4 map
//! of the state ("internal differentiation", Hairer, Norsett and Wanner,
//! *Solving ODEs I*, sec. II.6) wherever the Jacobian is continuous over a
//! step.
//!
//! # Switching surfaces
//! The backlash makes `f` only piecewise smooth: `f` is continuous across
//! `g(t, y) = 0` (the dead zone `delta = +-b` is continuous) but `J` jumps.
//! A fixed step that straddles a crossing then loses the order of RK4 for
//! the state (its third derivative jumps) and, worse, integrates the
//! variational equation with a step-function coefficient whose switch time
//! the quadrature does not see: the monodromy is only first-order accurate
//! in `h`. With [`FlowOptions::events`] each step whose end has a switching
//! function of the other sign than its start is split at the crossing time,
//! found by the Illinois variant of regula falsi on `s -> g(RK4 step of
//! length s)` to `1e-13` of the step; the two pieces are smooth and keep the
//! order. Because `f` is continuous at the surface, the saltation matrix of
//! the crossing, `S = I + (f+ - f-) n^T / (n^T f-)` (Leine and Nijmeijer,
//! *Dynamics and Bifurcations of Non-Smooth Mechanical Systems*, 2004,
//! sec. 7.2), is the identity and the monodromy is the product of the
//! pieces' tangent maps. Grazing (two crossings inside one step) is not
//! split; its effect is of higher order in the penetration.
//!
//! The convergence study in the tests (`orbits` integration tests) measures
//! the monodromy error against a fine reference for both settings.

use crate::error::{Error, Result};
use crate::ode::OdeSystem;

/// Switching surfaces `g_i(t, y) = 0` across which a system's Jacobian jumps,
/// and the smooth field of each side.
///
/// A mode is the set of sides, bit `i` set for `g_i > 0`. With event location
/// a piece of a step between two crossings is integrated in one mode, with
/// that mode's field extended smoothly past the surfaces (the right-hand
/// side and Jacobian of [`Switching::rhs_in`] and [`Switching::jacobian_in`]),
/// so that no stage evaluation near a surface picks the other side's Jacobian.
pub trait Switching: OdeSystem {
    /// Number of switching functions (0 for a smooth system).
    fn switch_count(&self) -> usize {
        0
    }
    /// Writes `g_i(t, y)`, `i < switch_count()`.
    fn switches(&self, _t: f64, _y: &[f64], _g: &mut [f64]) {}
    /// The right-hand side of mode `mode` (default: the system's own).
    fn rhs_in(&self, t: f64, y: &[f64], _mode: u32, dy: &mut [f64]) {
        self.rhs(t, y, dy)
    }
    /// The Jacobian of mode `mode` (default: the system's own).
    fn jacobian_in(&self, t: f64, y: &[f64], _mode: u32, jac: &mut [f64]) -> bool {
        self.jacobian(t, y, jac)
    }
}

/// The mode of the switching values `g` (bit `i` for `g_i > 0`).
pub fn mode_of(g: &[f64]) -> u32 {
    g.iter()
        .enumerate()
        .fold(0, |m, (i, v)| if *v > 0.0 { m | (1 << i) } else { m })
}

/// Integration settings of the map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowOptions {
    /// RK4 steps per forcing period.
    pub steps_per_period: usize,
    /// Locate the crossings of the switching surfaces and split the steps there.
    pub events: bool,
}

/// Largest number of pieces a step is split into (crossings per step).
const MAX_SPLITS: usize = 16;

/// Buffers of one integration (allocated once; a step allocates nothing).
#[derive(Debug, Clone)]
pub struct FlowWork {
    n: usize,
    k: [Vec<f64>; 4],
    kv: [Vec<f64>; 4],
    tmp: Vec<f64>,
    tmpv: Vec<f64>,
    jac: Vec<f64>,
    y0: Vec<f64>,
    v0: Vec<f64>,
    ytrial: Vec<f64>,
    g0: Vec<f64>,
    g1: Vec<f64>,
    gt: Vec<f64>,
}

impl FlowWork {
    /// Buffers for a system of `n` states with `m` switching functions.
    pub fn new(n: usize, m: usize) -> Self {
        let z = || vec![0.0; n];
        let zz = || vec![0.0; n * n];
        FlowWork {
            n,
            k: [z(), z(), z(), z()],
            kv: [zz(), zz(), zz(), zz()],
            tmp: z(),
            tmpv: zz(),
            jac: zz(),
            y0: z(),
            v0: zz(),
            ytrial: z(),
            g0: vec![0.0; m],
            g1: vec![0.0; m],
            gt: vec![0.0; m],
        }
    }
}

/// One RK4 step of the state alone, `y <- y + h/6 (k1 + 2 k2 + 2 k3 + k4)`.
fn state_step<S: Switching + ?Sized>(
    sys: &S,
    mode: Option<u32>,
    t: f64,
    y: &mut [f64],
    h: f64,
    k: &mut [Vec<f64>; 4],
    tmp: &mut [f64],
) {
    let n = y.len();
    let [k1, k2, k3, k4] = k;
    let f = |t: f64, y: &[f64], out: &mut [f64]| match mode {
        Some(m) => sys.rhs_in(t, y, m, out),
        None => sys.rhs(t, y, out),
    };
    f(t, y, k1);
    for i in 0..n {
        tmp[i] = y[i] + 0.5 * h * k1[i];
    }
    f(t + 0.5 * h, tmp, k2);
    for i in 0..n {
        tmp[i] = y[i] + 0.5 * h * k2[i];
    }
    f(t + 0.5 * h, tmp, k3);
    for i in 0..n {
        tmp[i] = y[i] + h * k3[i];
    }
    f(t + h, tmp, k4);
    for i in 0..n {
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

/// `out = J(t, y) v` for the row-major `n x n` matrices `jac` (filled here)
/// and `v`.
fn jac_times<S: Switching + ?Sized>(
    sys: &S,
    mode: Option<u32>,
    t: f64,
    y: &[f64],
    v: &[f64],
    jac: &mut [f64],
    out: &mut [f64],
) {
    let n = y.len();
    let analytic = match mode {
        Some(m) => sys.jacobian_in(t, y, m, jac),
        None => sys.jacobian(t, y, jac),
    };
    assert!(
        analytic,
        "shooting needs a system with an analytic Jacobian"
    );
    for i in 0..n {
        for c in 0..n {
            let mut s = 0.0;
            for j in 0..n {
                s += jac[i * n + j] * v[j * n + c];
            }
            out[i * n + c] = s;
        }
    }
}

/// One RK4 step of the state and of the fundamental matrix `v` (row-major).
fn tangent_step<S: Switching + ?Sized>(
    sys: &S,
    mode: Option<u32>,
    t: f64,
    y: &mut [f64],
    v: &mut [f64],
    h: f64,
    w: &mut FlowWork,
) {
    let n = w.n;
    let nn = n * n;
    let FlowWork {
        k,
        kv,
        tmp,
        tmpv,
        jac,
        ..
    } = w;
    let stages = [(0.0, 0.0), (0.5, 0.5), (0.5, 0.5), (1.0, 1.0)];
    for s in 0..4 {
        let (c, a) = stages[s];
        if s == 0 {
            tmp.copy_from_slice(y);
            tmpv.copy_from_slice(v);
        } else {
            let (prev, prevv) = (&k[s - 1], &kv[s - 1]);
            for i in 0..n {
                tmp[i] = y[i] + a * h * prev[i];
            }
            for i in 0..nn {
                tmpv[i] = v[i] + a * h * prevv[i];
            }
        }
        match mode {
            Some(m) => sys.rhs_in(t + c * h, tmp, m, &mut k[s]),
            None => sys.rhs(t + c * h, tmp, &mut k[s]),
        }
        jac_times(sys, mode, t + c * h, tmp, tmpv, jac, &mut kv[s]);
    }
    for i in 0..n {
        y[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
    }
    for i in 0..nn {
        v[i] += h / 6.0 * (kv[0][i] + 2.0 * kv[1][i] + 2.0 * kv[2][i] + kv[3][i]);
    }
}

/// Root in `(0, h)` of `s -> g_idx(t + s, RK4 step of length s from y0)`,
/// with `g(0) = ga`, `g(h) = gb` of opposite signs (Illinois regula falsi:
/// Dowell and Jarratt, *BIT* 11 (1971) 168).
fn crossing<S: Switching + ?Sized>(
    sys: &S,
    mode: u32,
    t: f64,
    h: f64,
    idx: usize,
    (ga, gb): (f64, f64),
    w: &mut FlowWork,
) -> f64 {
    let (mut a, mut b, mut fa, mut fb) = (0.0, h, ga, gb);
    let mut side = 0i32;
    let mut s = 0.5 * h;
    for _ in 0..60 {
        s = (a * fb - b * fa) / (fb - fa);
        if !(s > a && s < b) {
            s = 0.5 * (a + b);
        }
        w.ytrial.copy_from_slice(&w.y0);
        state_step(sys, Some(mode), t, &mut w.ytrial, s, &mut w.k, &mut w.tmp);
        sys.switches(t + s, &w.ytrial, &mut w.gt);
        let fs = w.gt[idx];
        if fs == 0.0 || (b - a) < 1e-13 * h {
            break;
        }
        if (fs > 0.0) == (fa > 0.0) {
            a = s;
            fa = fs;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = s;
            fb = fs;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
    s
}

/// Integrates `y` (and the fundamental matrix `v`, row-major `n x n`, when
/// given) from `t0` over `periods` forcing periods of length `period`, with
/// `opts.steps_per_period` RK4 steps per period.
///
/// # Errors
/// [`Error::Numerical`] when the state turns non-finite.
#[allow(clippy::too_many_arguments)]
pub fn integrate<S: Switching + ?Sized>(
    sys: &S,
    t0: f64,
    period: f64,
    periods: usize,
    opts: &FlowOptions,
    y: &mut [f64],
    mut v: Option<&mut [f64]>,
    w: &mut FlowWork,
) -> Result<()> {
    let n = w.n;
    let steps = opts.steps_per_period.max(1);
    let h = period / steps as f64;
    let m = if opts.events { sys.switch_count() } else { 0 };
    // The mode is carried from piece to piece (and step to step): a state
    // just past a surface keeps the side it crossed to.
    if m > 0 {
        sys.switches(t0, y, &mut w.g0);
    }
    for p in 0..periods {
        for i in 0..steps {
            let t = t0 + p as f64 * period + i as f64 * h;
            let t_end = t0 + p as f64 * period + (i + 1) as f64 * h;
            let mut tc = t;
            for split in 0..MAX_SPLITS {
                let hs = t_end - tc;
                if hs <= 0.0 {
                    break;
                }
                w.y0.copy_from_slice(y);
                if let Some(v) = v.as_deref() {
                    w.v0.copy_from_slice(v);
                }
                let mode = (m > 0).then(|| mode_of(&w.g0));
                match v.as_deref_mut() {
                    Some(v) => tangent_step(sys, mode, tc, y, v, hs, w),
                    None => state_step(sys, mode, tc, y, hs, &mut w.k, &mut w.tmp),
                }
                if m == 0 {
                    break;
                }
                sys.switches(t_end, y, &mut w.g1);
                if split + 1 == MAX_SPLITS {
                    // Chattering: the last piece is taken whole.
                    w.g0.copy_from_slice(&w.g1);
                    break;
                }
                // The earliest surface crossed over this piece.
                let mut first: Option<(usize, f64)> = None;
                for j in 0..m {
                    let (ga, gb) = (w.g0[j], w.g1[j]);
                    if ga != 0.0 && gb != 0.0 && (ga > 0.0) != (gb > 0.0) {
                        let s = crossing(sys, mode.unwrap_or(0), tc, hs, j, (ga, gb), w);
                        if first.is_none_or(|(_, s0)| s < s0) {
                            first = Some((j, s));
                        }
                    }
                }
                let Some((j, s)) = first else {
                    w.g0.copy_from_slice(&w.g1);
                    break;
                };
                let g_far = w.g1[j];
                if s >= hs * (1.0 - 1e-12) {
                    // The crossing is at the end of the step: the next step
                    // starts on the far side.
                    w.g0.copy_from_slice(&w.g1);
                    break;
                }
                // Redo the piece up to the crossing.
                y.copy_from_slice(&w.y0);
                match v.as_deref_mut() {
                    Some(v) => {
                        v.copy_from_slice(&w.v0);
                        tangent_step(sys, mode, tc, y, v, s, w);
                    }
                    None => state_step(sys, mode, tc, y, s, &mut w.k, &mut w.tmp),
                }
                tc += s;
                // The other surfaces keep their side (none was crossed
                // earlier in the piece); the crossed one takes the far side.
                w.g0[j] = g_far;
            }
            if !y[..n].iter().all(|x| x.is_finite()) {
                return Err(Error::Numerical(format!(
                    "the state turned non-finite at t = {t_end:.6e} (periodic orbit integration)"
                )));
            }
        }
    }
    Ok(())
}
