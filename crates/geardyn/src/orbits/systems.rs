//! The families of periodically forced systems the orbit tools work on.
//!
//! An [`OrbitFamily`] maps a parameter value to a system, its forcing
//! period, its RK4 step count and a scalar observable (for the extremes and
//! the norm of an orbit). Three are here:
//!
//! - [`GearFamily`]: the gear pair ([`RelativeDynamics`], no rigid-body
//!   mode) at each value of its parameter (the speed in rpm, or any value a
//!   caller's closure turns into a model), observed through the dynamic
//!   transmission error;
//! - [`Duffing`]: `x'' + 2 zeta x' + x + gamma x^3 = F cos(Omega t)` in the
//!   forcing frequency `Omega`, whose harmonic-balance frequency response
//!   ([`Duffing::harmonic_balance_folds`]) validates the fold detection;
//! - [`KahramanSingh`]: the single-degree-of-freedom spur pair with backlash
//!   of Kahraman and Singh (*J. Sound Vib.* 142 (1990) 49), in their
//!   dimensionless form with time-invariant mesh stiffness,
//!   `x'' + 2 zeta x' + f(x) = F_m + F_a cos(Omega t)`, `f` the dead zone of
//!   half width 1 (`x - 1` above 1, 0 inside, `x + 1` below -1): the
//!   piecewise-linear test case of the event location.

use std::f64::consts::TAU;

use super::flow::Switching;
use crate::dynamics::{
    rk4_points_per_mesh_period, GearDynamics, MeshExcitation, RelativeDynamics, RELATIVE_STATES,
};
use crate::error::{Error, Result};
use crate::ode::{rk4_step_forced, ForcedSystem, OdeSystem};

/// A one-parameter family of periodically forced systems.
pub trait OrbitFamily: Sync {
    /// The system at one parameter value.
    type System: OdeSystem + Switching + Sync;
    /// The system at `p`.
    ///
    /// # Errors
    /// A parameter value the family refuses.
    fn system(&self, p: f64) -> Result<Self::System>;
    /// The forcing period (system time); the section time is 0.
    fn period(&self, sys: &Self::System) -> f64;
    /// RK4 steps per forcing period.
    fn steps_per_period(&self, sys: &Self::System) -> usize;
    /// The scalar observable of the state (its extremes and RMS are reported).
    fn observe(&self, sys: &Self::System, t: f64, y: &[f64]) -> f64;
    /// A state to start the transient from (static equilibrium, rest).
    fn start_state(&self, sys: &Self::System) -> Vec<f64>;
    /// The start state of a basin grid cell with the basin coordinates
    /// `(a, b)` (the gear: delta \[m\] and its rate \[m/s\]; an oscillator:
    /// `x`, `x'`), the rest at the start state.
    fn basin_start(&self, sys: &Self::System, a: f64, b: f64) -> Vec<f64>;

    /// Advances `y` from `t0` by `periods` forcing periods with plain RK4
    /// (no event location, no tangent) at `steps` steps per period: the
    /// integration of the basin starts. The default is
    /// [`super::flow::integrate`]; a family may give a faster path with the
    /// same RK4 arithmetic.
    ///
    /// # Errors
    /// [`Error::Numerical`] for a non-finite state.
    fn advance_plain(
        &self,
        sys: &Self::System,
        t0: f64,
        periods: usize,
        steps: usize,
        y: &mut [f64],
    ) -> Result<()> {
        let fo = super::flow::FlowOptions {
            steps_per_period: steps,
            events: false,
        };
        let mut w = super::flow::FlowWork::new(y.len(), 0);
        super::flow::integrate(sys, t0, self.period(sys), periods, &fo, y, None, &mut w)
    }
}

/// The Duffing oscillator `x'' + 2 zeta x' + x + gamma x^3 = F cos(Omega t)`,
/// state `(x, x')`, in the parameter `Omega`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Duffing {
    /// Damping ratio.
    pub zeta: f64,
    /// Cubic stiffness.
    pub gamma: f64,
    /// Forcing amplitude.
    pub force: f64,
    /// RK4 steps per forcing period.
    pub steps: usize,
}

/// The Duffing oscillator at one forcing frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DuffingSystem {
    /// The family's coefficients.
    pub c: Duffing,
    /// Forcing frequency.
    pub omega: f64,
}

impl OdeSystem for DuffingSystem {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let c = &self.c;
        dy[0] = y[1];
        dy[1] = c.force * (self.omega * t).cos()
            - 2.0 * c.zeta * y[1]
            - y[0]
            - c.gamma * y[0] * y[0] * y[0];
    }
    fn jacobian(&self, _t: f64, y: &[f64], j: &mut [f64]) -> bool {
        j[0] = 0.0;
        j[1] = 1.0;
        j[2] = -1.0 - 3.0 * self.c.gamma * y[0] * y[0];
        j[3] = -2.0 * self.c.zeta;
        true
    }
}

impl Switching for DuffingSystem {}

impl Duffing {
    /// First-order harmonic balance: `x = A cos(Omega t - phi)` gives
    /// `A^2 [(1 - Omega^2 + 3/4 gamma A^2)^2 + (2 zeta Omega)^2] = F^2`
    /// (Nayfeh and Mook, *Nonlinear Oscillations*, 1979, sec. 4.1.1). For
    /// each amplitude `A` the two frequencies are
    /// `Omega^2 = 1 + 3/4 gamma A^2 - 2 zeta^2 +- sqrt((2 zeta^2 - 1 - 3/4 gamma A^2)^2 - (1 + 3/4 gamma A^2)^2 + F^2 / A^2)`;
    /// the folds are the turning points of `Omega(A)`, found here on a fine
    /// amplitude grid refined by golden-section search. Returns the fold
    /// frequencies in increasing order (two for a hardening response with
    /// hysteresis, none without).
    pub fn harmonic_balance_folds(&self) -> Vec<f64> {
        let (z, g, f) = (self.zeta, self.gamma, self.force);
        // Omega^2 on the upper (+) or lower (-) sheet for amplitude a.
        let omega = |a: f64, sheet: f64| -> Option<f64> {
            let k = 1.0 + 0.75 * g * a * a;
            let b = 2.0 * z * z - k;
            let disc = b * b - k * k + f * f / (a * a);
            if disc < 0.0 {
                return None;
            }
            let w2 = -b + sheet * disc.sqrt();
            (w2 > 0.0).then(|| w2.sqrt())
        };
        let mut folds = Vec::new();
        // On each sheet Omega(A) has interior extrema at the folds.
        for sheet in [1.0, -1.0] {
            let n = 20000;
            let a_max = 20.0 * f / (2.0 * z).max(1e-12);
            let grid: Vec<(f64, Option<f64>)> = (1..n)
                .map(|i| {
                    let a = a_max * i as f64 / n as f64;
                    (a, omega(a, sheet))
                })
                .collect();
            for w in grid.windows(3) {
                if let [(a0, Some(o0)), (_, Some(o1)), (a2, Some(o2))] = w {
                    let is_max = o1 > o0 && o1 >= o2;
                    let is_min = o1 < o0 && o1 <= o2;
                    if is_max || is_min {
                        let s = if is_max { -1.0 } else { 1.0 };
                        let (mut lo, mut hi) = (*a0, *a2);
                        let r = 0.5 * (5f64.sqrt() - 1.0);
                        for _ in 0..100 {
                            let m1 = hi - r * (hi - lo);
                            let m2 = lo + r * (hi - lo);
                            let f1 = omega(m1, sheet).map_or(f64::INFINITY, |o| s * o);
                            let f2 = omega(m2, sheet).map_or(f64::INFINITY, |o| s * o);
                            if f1 < f2 {
                                hi = m2;
                            } else {
                                lo = m1;
                            }
                        }
                        if let Some(o) = omega(0.5 * (lo + hi), sheet) {
                            folds.push(o);
                        }
                    }
                }
            }
        }
        folds.sort_by(f64::total_cmp);
        folds
    }
}

impl OrbitFamily for Duffing {
    type System = DuffingSystem;
    fn system(&self, p: f64) -> Result<DuffingSystem> {
        if !(p.is_finite() && p > 0.0) {
            return Err(Error::invalid("omega", p, "a positive forcing frequency"));
        }
        Ok(DuffingSystem { c: *self, omega: p })
    }
    fn period(&self, sys: &DuffingSystem) -> f64 {
        TAU / sys.omega
    }
    fn steps_per_period(&self, _: &DuffingSystem) -> usize {
        self.steps
    }
    fn observe(&self, _: &DuffingSystem, _t: f64, y: &[f64]) -> f64 {
        y[0]
    }
    fn start_state(&self, _: &DuffingSystem) -> Vec<f64> {
        vec![0.0, 0.0]
    }
    fn basin_start(&self, _: &Self::System, a: f64, b: f64) -> Vec<f64> {
        vec![a, b]
    }
}

/// The Kahraman-Singh single-degree-of-freedom spur pair with backlash (see
/// the module documentation), in the parameter `Omega` (excitation over
/// natural frequency).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KahramanSingh {
    /// Damping ratio.
    pub zeta: f64,
    /// Mean (static) force over `k b`.
    pub mean_force: f64,
    /// Alternating force amplitude over `k b`.
    pub alternating_force: f64,
    /// RK4 steps per forcing period.
    pub steps: usize,
}

/// The Kahraman-Singh oscillator at one frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KahramanSinghSystem {
    /// The family's coefficients.
    pub c: KahramanSingh,
    /// Forcing frequency.
    pub omega: f64,
}

impl KahramanSinghSystem {
    fn dead_zone(x: f64) -> (f64, f64) {
        if x > 1.0 {
            (x - 1.0, 1.0)
        } else if x < -1.0 {
            (x + 1.0, 1.0)
        } else {
            (0.0, 0.0)
        }
    }
}

impl OdeSystem for KahramanSinghSystem {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let c = &self.c;
        dy[0] = y[1];
        dy[1] = c.mean_force + c.alternating_force * (self.omega * t).cos()
            - 2.0 * c.zeta * y[1]
            - Self::dead_zone(y[0]).0;
    }
    fn jacobian(&self, _t: f64, y: &[f64], j: &mut [f64]) -> bool {
        j[0] = 0.0;
        j[1] = 1.0;
        j[2] = -Self::dead_zone(y[0]).1;
        j[3] = -2.0 * self.c.zeta;
        true
    }
}

/// The dead zone of half width `b` in the mode `mode` of the surfaces
/// `(x - b, x + b)`: `(f, f')` of drive contact (bit 0), back contact (bit 1
/// clear) or the gap, each extended linearly past its surfaces.
fn dead_zone_in(x: f64, b: f64, mode: u32) -> (f64, f64) {
    if mode & 1 != 0 {
        (x - b, 1.0)
    } else if mode & 2 == 0 {
        (x + b, 1.0)
    } else {
        (0.0, 0.0)
    }
}

impl Switching for KahramanSinghSystem {
    fn switch_count(&self) -> usize {
        2
    }
    fn switches(&self, _t: f64, y: &[f64], g: &mut [f64]) {
        g[0] = y[0] - 1.0;
        g[1] = y[0] + 1.0;
    }
    fn rhs_in(&self, t: f64, y: &[f64], mode: u32, dy: &mut [f64]) {
        let c = &self.c;
        dy[0] = y[1];
        dy[1] = c.mean_force + c.alternating_force * (self.omega * t).cos()
            - 2.0 * c.zeta * y[1]
            - dead_zone_in(y[0], 1.0, mode).0;
    }
    fn jacobian_in(&self, _t: f64, y: &[f64], mode: u32, j: &mut [f64]) -> bool {
        j[0] = 0.0;
        j[1] = 1.0;
        j[2] = -dead_zone_in(y[0], 1.0, mode).1;
        j[3] = -2.0 * self.c.zeta;
        true
    }
}

impl OrbitFamily for KahramanSingh {
    type System = KahramanSinghSystem;
    fn system(&self, p: f64) -> Result<KahramanSinghSystem> {
        if !(p.is_finite() && p > 0.0) {
            return Err(Error::invalid("omega", p, "a positive forcing frequency"));
        }
        Ok(KahramanSinghSystem { c: *self, omega: p })
    }
    fn period(&self, sys: &KahramanSinghSystem) -> f64 {
        TAU / sys.omega
    }
    fn steps_per_period(&self, _: &KahramanSinghSystem) -> usize {
        self.steps
    }
    fn observe(&self, _: &KahramanSinghSystem, _t: f64, y: &[f64]) -> f64 {
        y[0]
    }
    fn start_state(&self, _: &KahramanSinghSystem) -> Vec<f64> {
        vec![1.0 + self.mean_force, 0.0]
    }
    fn basin_start(&self, _: &Self::System, a: f64, b: f64) -> Vec<f64> {
        vec![a, b]
    }
}

/// The gear pair in relative rotation ([`RelativeDynamics`]) with the two
/// backlash surfaces `Lambda = +-b_hat` as switching functions.
#[derive(Debug, Clone, PartialEq)]
pub struct GearOrbitSystem {
    /// The reduced model.
    pub sys: RelativeDynamics,
    bhat: f64,
    st: f64,
    /// Reduced projection `[w_1, w_2, w_4, w_5, w_3]` and mesh coupling
    /// `[wm_1, wm_2, wm_4, wm_5, wm_3 - wm_6]` (see [`RelativeDynamics`]).
    wr: [f64; 5],
    wmr: [f64; 5],
}

impl GearOrbitSystem {
    /// Wraps `model`.
    pub fn new(model: GearDynamics) -> Self {
        let bhat = model.params().half_backlash / model.length_scale();
        let (w, wm, ..) = model.coefficients();
        let st = w[1];
        let wr = [w[0], w[1], w[3], w[4], w[2]];
        let wmr = [wm[0], wm[1], wm[3], wm[4], wm[2] - wm[5]];
        GearOrbitSystem {
            sys: RelativeDynamics::new(model),
            bhat,
            st,
            wr,
            wmr,
        }
    }

    /// `Lambda = delta / b_s` of the reduced state `r` at `tau`.
    pub fn lambda(&self, tau: f64, r: &[f64]) -> f64 {
        let te = self.sys.model().excitation(tau).te;
        ((r[0] - r[2]) + r[4] - te) + self.st * (r[1] - r[3])
    }
}

impl OdeSystem for GearOrbitSystem {
    fn dim(&self) -> usize {
        self.sys.dim()
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.sys.rhs(t, y, dy)
    }
    fn jacobian(&self, t: f64, y: &[f64], j: &mut [f64]) -> bool {
        self.sys.jacobian(t, y, j)
    }
    fn rhs_tangent(&self, t: f64, y: &[f64], v: &[f64], dy: &mut [f64], jv: &mut [f64]) -> bool {
        self.sys.rhs_tangent(t, y, v, dy, jv)
    }
}

impl ForcedSystem for GearOrbitSystem {
    type Forcing = MeshExcitation;
    #[inline(always)]
    fn forcing(&self, t: f64) -> MeshExcitation {
        self.sys.model().excitation(t)
    }
    #[inline(always)]
    fn rhs_forced(&self, p: &MeshExcitation, y: &[f64], dy: &mut [f64]) {
        self.sys.model().eval_relative(p, y, dy);
    }
}

impl Switching for GearOrbitSystem {
    fn switch_count(&self) -> usize {
        if self.bhat > 0.0 {
            2
        } else {
            0
        }
    }
    fn switches(&self, t: f64, y: &[f64], g: &mut [f64]) {
        let l = self.lambda(t, y);
        g[0] = l - self.bhat;
        g[1] = l + self.bhat;
    }
    /// The system's right-hand side with the mesh force of mode `mode`:
    /// the rows `5..10` receive `-wm_i kappa (f_mode(Lambda) - f(Lambda))`.
    fn rhs_in(&self, t: f64, y: &[f64], mode: u32, dy: &mut [f64]) {
        self.sys.rhs(t, y, dy);
        let kappa = self.sys.model().excitation(t).kappa;
        let l = self.lambda(t, y);
        let (fm, _) = dead_zone_in(l, self.bhat, mode);
        let fa = (l - self.bhat).max(0.0) + (l + self.bhat).min(0.0);
        let dphi = kappa * (fm - fa);
        if dphi != 0.0 {
            for i in 0..5 {
                dy[5 + i] -= self.wmr[i] * dphi;
            }
        }
    }
    /// The Jacobian with the contact slope of mode `mode`.
    fn jacobian_in(&self, t: f64, y: &[f64], mode: u32, jac: &mut [f64]) -> bool {
        self.sys.jacobian(t, y, jac);
        let kappa = self.sys.model().excitation(t).kappa;
        let l = self.lambda(t, y);
        let sa = if l.abs() > self.bhat { kappa } else { 0.0 };
        let sm = kappa * dead_zone_in(l, self.bhat, mode).1;
        if sm != sa {
            for i in 0..5 {
                for k in 0..5 {
                    jac[(5 + i) * 10 + k] -= self.wmr[i] * (sm - sa) * self.wr[k];
                }
            }
        }
        true
    }
}

/// Type of the closure that builds the gear model at a parameter value.
pub type GearBuilder<'a> = Box<dyn Fn(f64) -> Result<GearDynamics> + Sync + 'a>;

/// The gear pair as an [`OrbitFamily`]: a closure builds the model at each
/// parameter value; the forcing period is `mesh_periods` mesh periods (1 for
/// a healthy pair, `z1` for a fault on one tooth: one pinion revolution);
/// RK4 takes `steps_per_mesh_period` steps per mesh period, raised to
/// `min_points_per_natural_period` per period of the highest natural
/// frequency as in the studies ([`rk4_points_per_mesh_period`]). The
/// observable is the dynamic transmission error delta \[m\]; basins vary
/// the relative rotation `D` and its rate (delta and its rate with the
/// translations at their static values).
pub struct GearFamily<'a> {
    build: GearBuilder<'a>,
    /// Mesh periods per forcing period.
    pub mesh_periods: usize,
    /// RK4 steps per mesh period.
    pub steps_per_mesh_period: usize,
    /// Least RK4 steps per period of the highest natural frequency.
    pub min_points_per_natural_period: usize,
}

impl<'a> GearFamily<'a> {
    /// The family of `build` (see the type documentation).
    pub fn new(
        build: GearBuilder<'a>,
        mesh_periods: usize,
        steps_per_mesh_period: usize,
        min_points_per_natural_period: usize,
    ) -> Self {
        GearFamily {
            build,
            mesh_periods: mesh_periods.max(1),
            steps_per_mesh_period,
            min_points_per_natural_period,
        }
    }

    /// `model` in its pinion speed [rpm], with the studies' default steps
    /// (64 per mesh period, at least 16 per natural period).
    pub fn speed(model: GearDynamics, mesh_periods: usize) -> Self {
        Self::new(
            Box::new(move |rpm| {
                let mut m = model.clone();
                m.set_speed(crate::dynamics::rpm_to_rad_s(rpm))?;
                Ok(m)
            }),
            mesh_periods,
            64,
            16,
        )
    }
}

impl OrbitFamily for GearFamily<'_> {
    type System = GearOrbitSystem;
    fn system(&self, p: f64) -> Result<GearOrbitSystem> {
        Ok(GearOrbitSystem::new((self.build)(p)?))
    }
    fn period(&self, sys: &GearOrbitSystem) -> f64 {
        sys.sys.model().mesh_period_tau() * self.mesh_periods as f64
    }
    fn steps_per_period(&self, sys: &GearOrbitSystem) -> usize {
        rk4_points_per_mesh_period(
            sys.sys.model(),
            self.steps_per_mesh_period,
            self.min_points_per_natural_period,
            1,
        ) * self.mesh_periods
    }
    fn observe(&self, sys: &GearOrbitSystem, t: f64, y: &[f64]) -> f64 {
        sys.lambda(t, y) * sys.sys.model().length_scale()
    }
    fn start_state(&self, sys: &GearOrbitSystem) -> Vec<f64> {
        sys.sys.static_state().to_vec()
    }
    /// RK4 on stack arrays with the excitation evaluated twice per step
    /// ([`rk4_step_forced`]; the same stages as [`super::flow::integrate`]
    /// without events, up to the rounding of the step times).
    fn advance_plain(
        &self,
        sys: &GearOrbitSystem,
        t0: f64,
        periods: usize,
        steps: usize,
        y: &mut [f64],
    ) -> Result<()> {
        let period = self.period(sys);
        let h = period / steps as f64;
        let mut state: [f64; RELATIVE_STATES] = y
            .try_into()
            .map_err(|_| Error::invalid("state length", y.len(), "10 reduced states"))?;
        for p in 0..periods {
            let mut t = t0 + p as f64 * period;
            let mut f = sys.forcing(t);
            for _ in 0..steps {
                rk4_step_forced(sys, &mut t, &mut state, h, &mut f);
            }
            if !state.iter().all(|v| v.is_finite()) {
                return Err(Error::Numerical(format!(
                    "the state turned non-finite at t = {t:.6e} (basin integration)"
                )));
            }
        }
        y.copy_from_slice(&state);
        Ok(())
    }
    /// The static equilibrium with the relative rotation `D` and its rate
    /// set so that delta and its rate at `t = 0` are `a` \[m\] and `b` \[m/s\].
    fn basin_start(&self, sys: &GearOrbitSystem, a: f64, b: f64) -> Vec<f64> {
        let m = sys.sys.model();
        let mut r = sys.sys.static_state().to_vec();
        let bs = m.length_scale();
        let l_now = sys.lambda(0.0, &r);
        r[4] += a / bs - l_now;
        let exc = m.excitation(0.0);
        // Translation rates are zero at rest: Lambda' = D' - e'.
        r[9] = b / (bs * m.natural_frequency()) + exc.te_rate;
        r
    }
}
