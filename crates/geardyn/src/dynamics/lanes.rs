//! Four gear models integrated together, one trajectory per SIMD lane.
//!
//! [`GearLanes`] holds up to [`LANES`] [`GearDynamics`] models (speeds or
//! parameter values of one grid: every coefficient may differ from lane to
//! lane, and so may the stiffness table) with each coefficient as an
//! [`F64x4`], and evaluates the right-hand sides of the full model
//! ([`GearDynamics`], 12 states), the reduced model
//! ([`super::RelativeDynamics`], 10 states) and the reduced model with its
//! tangent vector (the variational equations of the Lyapunov exponent,
//! 20 states) for the four lanes in one instruction stream (layout and
//! instruction sets: [`crate::ode::lanes`]).
//!
//! # Same numbers as the scalar path
//! Every lane performs the operations of the scalar code in the same order:
//! the revolution fraction and the table index by the `1.5 * 2^52` rounding
//! of `GearDynamics::excitation`, the Cody-Waite reduction and the fdlibm
//! polynomials of its `sin_cos`, `Lambda` summed as in `mesh_lambda`, the
//! dead zone `max(L - b, 0) + min(L + b, 0)`, the mesh damping `zeta_m` in
//! contact and `zeta_gap` in the backlash, the reduced right-hand side of
//! `eval_relative` and the `J v` of `RelativeDynamics::rhs_tangent`
//! (dot products summed from 0 in index order). The branches of the scalar
//! code are selects here (a compare and a blend per lane): the contact test
//! `|Lambda| > b_hat` picks the damping and the tangent slope, and the
//! quadrant of the phase picks the signs and order of sine and cosine.
//! The stiffness lookup computes the index in the lanes and loads each
//! lane's pair `[kappa_i, kappa_(i+1) - kappa_i]` from its own table (a
//! gather: four loads), the interpolation again in the lanes. Hence each
//! lane gives the scalar step's state to the bit; `tests/dynamics/lanes.rs`
//! asserts equality over long runs in contact, impact and back-side
//! regimes, under every damping setting and both TE projections.
//!
//! # Settings covered
//! Everything the scalar right-hand side reads: [`super::DampingGap`],
//! [`super::DampingStiffness`] and [`super::TeProjection`] are folded into
//! the coefficients (`zeta_gap`, `zeta_m`, `te0`, `te1`) the lanes use. A
//! stiffness evaluated by a Fourier fit ([`crate::stiffness::StiffnessFitKind`]
//! other than `Linear`) is not covered: [`GearLanes::new`] returns `None`
//! and the callers integrate such models with the scalar step.

use super::model::{
    GearDynamics, C1, C2, C3, C4, C5, C6, DOF, PIO2_HI, PIO2_LO, ROUND, S1, S2, S3, S4, S5, S6,
    STATES,
};
use super::relative::{reduced_coefficients, RELATIVE_STATES};
use crate::ode::lanes::{
    dispatch, rk4_lanes, F64x4, LaneIsa, LaneKernel, LaneNode, LaneRhs, LANES,
};

/// States of the reduced model with its tangent vector, `z = (r, v)`.
pub const TANGENT_STATES: usize = 2 * RELATIVE_STATES;

/// The time-only part of the right-hand side in the four lanes (the lane
/// form of [`super::MeshExcitation`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaneExcitation {
    /// `K / k_m`.
    pub kappa: F64x4,
    /// `e_p / b_s`.
    pub te: F64x4,
    /// Its tau-derivative.
    pub te_rate: F64x4,
}

/// Up to four gear models in SIMD lanes (see the module documentation).
#[derive(Debug, Clone)]
pub struct GearLanes<'a> {
    lanes: usize,
    tables: [&'a [[f64; 2]]; LANES],
    samples_f64: F64x4,
    /// The last index of each lane's table, `len - 1`, as a float.
    last_index: F64x4,
    /// The constants of the excitation, held in memory (see [`LaneConsts`]).
    k: LaneConsts,
    rev_rate: F64x4,
    mesh_angle_per_rev: F64x4,
    te_phase: F64x4,
    te0: F64x4,
    te1: F64x4,
    /// `(-te1) te_freq`, as the scalar `-self.te1 * self.te_freq` rounds it.
    neg_te1_freq: F64x4,
    bhat: F64x4,
    zeta_m: F64x4,
    zeta_gap: F64x4,
    st: F64x4,
    /// Full projection `w` and the SI scales, for the samples of a record.
    w: [F64x4; DOF],
    length_scale: F64x4,
    k_mean: F64x4,
    a: [F64x4; DOF],
    d: [F64x4; DOF],
    wm: [F64x4; DOF],
    g: [F64x4; DOF],
    // Reduced coefficients (RelativeDynamics).
    rw: [F64x4; 5],
    rwm: [F64x4; 5],
    ra: [F64x4; 5],
    rd: [F64x4; 5],
}

impl<'a> GearLanes<'a> {
    /// The models `models` (1 to [`LANES`]) in lanes; a batch of fewer
    /// models fills the remaining lanes with the last one (their results
    /// are to be ignored). `None` for an empty or too long list, or when a
    /// model's stiffness is a Fourier fit (not covered: use the scalar step).
    pub fn new(models: &[&'a GearDynamics]) -> Option<Self> {
        if models.is_empty() || models.len() > LANES {
            return None;
        }
        let c: Vec<_> = (0..LANES)
            .map(|l| models[l.min(models.len() - 1)].rhs_coefficients())
            .collect::<Option<_>>()?;
        let red: Vec<[[f64; 5]; 4]> = (0..LANES)
            .map(|l| reduced_coefficients(models[l.min(models.len() - 1)]))
            .collect();
        let v = |f: &dyn Fn(usize) -> f64| F64x4::from_fn(f);
        let arr6 = |f: &dyn Fn(usize, usize) -> f64| -> [F64x4; DOF] {
            std::array::from_fn(|j| F64x4::from_fn(|l| f(l, j)))
        };
        let arr5 =
            |k: usize| -> [F64x4; 5] { std::array::from_fn(|j| F64x4::from_fn(|l| red[l][k][j])) };
        Some(GearLanes {
            lanes: models.len(),
            tables: std::array::from_fn(|l| c[l].table),
            samples_f64: v(&|l| c[l].samples_f64),
            last_index: v(&|l| (c[l].table.len() - 1) as f64),
            k: LaneConsts::new(),
            rev_rate: v(&|l| c[l].rev_rate),
            mesh_angle_per_rev: v(&|l| c[l].mesh_angle_per_rev),
            te_phase: v(&|l| c[l].te_phase),
            te0: v(&|l| c[l].te0),
            te1: v(&|l| c[l].te1),
            neg_te1_freq: v(&|l| -c[l].te1 * c[l].te_freq),
            bhat: v(&|l| c[l].bhat),
            zeta_m: v(&|l| c[l].zeta_m),
            zeta_gap: v(&|l| c[l].zeta_gap),
            st: v(&|l| c[l].w[1]),
            w: arr6(&|l, j| c[l].w[j]),
            length_scale: v(&|l| models[l.min(models.len() - 1)].length_scale()),
            k_mean: v(&|l| models[l.min(models.len() - 1)].mean_stiffness()),
            a: arr6(&|l, j| c[l].a[j]),
            d: arr6(&|l, j| c[l].d[j]),
            wm: arr6(&|l, j| c[l].wm[j]),
            g: arr6(&|l, j| c[l].g[j]),
            rw: arr5(0),
            rwm: arr5(1),
            ra: arr5(2),
            rd: arr5(3),
        })
    }

    /// Number of models given to [`GearLanes::new`] (the lanes that count).
    pub fn lanes(&self) -> usize {
        self.lanes
    }

    /// The excitation of every lane at its time `tau` (the lane form of
    /// [`GearDynamics::excitation`], the same operations per lane).
    #[inline(always)]
    pub fn excitation(&self, tau: F64x4) -> LaneExcitation {
        let (one, half, round) = (self.k.one, self.k.half, self.k.round);
        let r = tau * self.rev_rate;
        let f = r - ((r - half + round) - round);
        let frac = f.ge_select(one, f - one, f);
        let s = frac * self.samples_f64;
        let rounded = s - half + round;
        let bits = rounded.to_bits();
        // The index as a float in the lanes: `rounded - 1.5 * 2^52` is the
        // integer the low mantissa bits hold, exactly (an integer below
        // 2^52), and the clamp to the table's last index is a select, so
        // `i_f` is the scalar path's `i as f64` without four conversions.
        let whole = rounded - round;
        let i_f = whole.gt_select(self.last_index, self.last_index, whole);
        let (mut k, mut slope) = ([0.0; LANES], [0.0; LANES]);
        for l in 0..LANES {
            let t = self.tables[l];
            let i = (bits[l] as u32 as usize).min(t.len() - 1);
            [k[l], slope[l]] = t[i];
        }
        let w = s - i_f;
        let kappa = F64x4(k) + w * F64x4(slope);
        let (sn, cs) = sin_cos(self.mesh_angle_per_rev * frac + self.te_phase, &self.k);
        LaneExcitation {
            kappa,
            te: self.te0 + self.te1 * cs,
            te_rate: self.neg_te1_freq * sn,
        }
    }

    /// `Phi = kappa f_hat(L) + zeta(L) L'` and the contact slope
    /// `kappa f_hat'(L)` and damping `zeta(L)` in effect.
    #[inline(always)]
    fn mesh(&self, exc: &LaneExcitation, l: F64x4, dl: F64x4) -> (F64x4, F64x4, F64x4) {
        let zero = F64x4::splat(0.0);
        let dead = (l - self.bhat).max(zero) + (l + self.bhat).min(zero);
        let contact = l.abs();
        let zeta = contact.gt_select(self.bhat, self.zeta_m, self.zeta_gap);
        let slope = contact.gt_select(self.bhat, exc.kappa, zero);
        (exc.kappa * dead + zeta * dl, slope, zeta)
    }

    /// The dynamic transmission error delta \[m\] and the mesh force
    /// \[N\] of the reduced states `r` for the excitation `exc`, as
    /// [`super::RelativeDynamics::delta`] and
    /// [`super::RelativeDynamics::mesh_force`] compute them (Lambda summed
    /// over the expanded state `P2 = 0` from `-e` in index order, then
    /// scaled to SI): the samples of a record's extremes.
    #[inline(always)]
    pub fn sample_relative(&self, exc: &LaneExcitation, r: &[F64x4]) -> (F64x4, F64x4) {
        let zero = F64x4::splat(0.0);
        let x = [r[0], r[1], r[4], r[2], r[3], zero];
        let xd = [r[5], r[6], r[9], r[7], r[8], zero];
        let (mut l, mut dl) = (-exc.te, -exc.te_rate);
        for j in 0..DOF {
            l = l + self.w[j] * x[j];
            dl = dl + self.w[j] * xd[j];
        }
        let (phi, _, _) = self.mesh(exc, l, dl);
        (l * self.length_scale, phi * self.k_mean * self.length_scale)
    }

    /// `steps` RK4 steps of the reduced model, with its tangent vector when
    /// `z.len()` is [`TANGENT_STATES`] (else `z` is the reduced state), on
    /// `isa` (clock as [`GearLanes::advance_full`]), and before each step
    /// the sample of [`GearLanes::sample_relative`] at its start appended to
    /// `delta[l]` and `force[l]` for each lane `l < lanes()`.
    pub fn advance_sampled(
        &self,
        isa: LaneIsa,
        clock: LaneClock,
        z: &mut [F64x4],
        steps: u64,
        delta: &mut [Vec<f64>],
        force: &mut [Vec<f64>],
    ) {
        if let Ok(z) = <&mut [F64x4; TANGENT_STATES]>::try_from(&mut *z) {
            dispatch(isa, SampledTangent(self, clock, z, steps, delta, force));
        } else {
            let r: &mut [F64x4; RELATIVE_STATES] =
                z.try_into().expect("a reduced or a tangent state");
            dispatch(isa, SampledRelative(self, clock, r, steps, delta, force));
        }
    }

    /// `dx/dtau` of the full model (12 states) for the excitation `exc`.
    #[inline(always)]
    pub fn eval_full(&self, exc: &LaneExcitation, x: &[F64x4; STATES], dx: &mut [F64x4; STATES]) {
        let st = self.st;
        let l = ((x[0] - x[3]) + (x[2] - x[5]) - exc.te) + st * (x[1] - x[4]);
        let dl = ((x[6] - x[9]) + (x[8] - x[11]) - exc.te_rate) + st * (x[7] - x[10]);
        let (phi, _, _) = self.mesh(exc, l, dl);
        dx[..DOF].copy_from_slice(&x[DOF..]);
        for j in [0, 1, 3, 4] {
            dx[DOF + j] = -self.a[j] * x[j] - self.d[j] * x[DOF + j] - self.wm[j] * phi;
        }
        for j in [2, 5] {
            dx[DOF + j] = self.g[j] - self.wm[j] * phi;
        }
    }

    /// `dr/dtau` of the reduced model (10 states) for the excitation `exc`;
    /// returns the contact slope and damping (`dPhi/dL`, `dPhi/dL'`).
    #[inline(always)]
    pub fn eval_relative(
        &self,
        exc: &LaneExcitation,
        r: &[F64x4],
        dr: &mut [F64x4],
    ) -> (F64x4, F64x4) {
        let st = self.st;
        let l = ((r[0] - r[2]) + r[4] - exc.te) + st * (r[1] - r[3]);
        let dl = ((r[5] - r[7]) + r[9] - exc.te_rate) + st * (r[6] - r[8]);
        let (phi, slope, zeta) = self.mesh(exc, l, dl);
        dr[..5].copy_from_slice(&r[5..10]);
        for (i, j) in [0, 1, 3, 4].into_iter().enumerate() {
            dr[5 + i] = -self.a[j] * r[i] - self.d[j] * r[5 + i] - self.wm[j] * phi;
        }
        dr[9] = (self.g[2] - self.wm[2] * phi) - (self.g[5] - self.wm[5] * phi);
        (slope, zeta)
    }

    /// `dz/dtau` of the reduced model with its tangent vector
    /// (`z = (r, v)`, `v' = J v` as `RelativeDynamics::rhs_tangent` forms it).
    #[inline(always)]
    pub fn eval_tangent(
        &self,
        exc: &LaneExcitation,
        z: &[F64x4; TANGENT_STATES],
        dz: &mut [F64x4; TANGENT_STATES],
    ) {
        let (r, v) = z.split_at(RELATIVE_STATES);
        let (dr, jv) = dz.split_at_mut(RELATIVE_STATES);
        let (slope, zeta) = self.eval_relative(exc, r, dr);
        let (mut wq, mut wr) = (F64x4::splat(0.0), F64x4::splat(0.0));
        for k in 0..5 {
            wq = wq + self.rw[k] * v[k];
            wr = wr + self.rw[k] * v[5 + k];
        }
        let coupling = slope * wq + zeta * wr;
        jv[..5].copy_from_slice(&v[5..10]);
        for i in 0..5 {
            jv[5 + i] = -self.ra[i] * v[i] - self.rd[i] * v[5 + i] - self.rwm[i] * coupling;
        }
    }

    /// The three excitations of an RK4 step from the times `t`: at `t`,
    /// `t + h/2` and `t + h`, the times computed as the scalar step does.
    #[inline(always)]
    fn nodes(&self, t: F64x4, h: F64x4) -> [LaneExcitation; 3] {
        let half = F64x4::splat(0.5) * h;
        [
            self.excitation(t),
            self.excitation(t + half),
            self.excitation(t + h),
        ]
    }

    /// One RK4 step of the full model from the times `t` with steps `h`
    /// (per lane): the step of [`crate::ode::rk4_step`] (and of
    /// [`crate::ode::Rk4::step`]) on [`GearDynamics`], per lane. Inline it
    /// into a [`LaneKernel`] (or use [`GearLanes::advance_full`]) for the
    /// vector instruction set.
    #[inline(always)]
    pub fn step_full(&self, t: F64x4, x: &mut [F64x4; STATES], h: F64x4) {
        let e = self.nodes(t, h);
        rk4_lanes(x, h, &Full(self, &e));
    }

    /// [`GearLanes::step_full`] carrying the excitation at the end of the
    /// step to the start of the next, as [`crate::ode::rk4_step_forced`]
    /// does: `exc` holds the excitation at `t` on entry and at `t + h` on
    /// return, and `t` is advanced by `t += h`. Two excitations per step.
    #[inline(always)]
    pub fn step_full_forced(
        &self,
        t: &mut F64x4,
        x: &mut [F64x4; STATES],
        h: F64x4,
        exc: &mut LaneExcitation,
    ) {
        let half = F64x4::splat(0.5) * h;
        let e = [*exc, self.excitation(*t + half), self.excitation(*t + h)];
        rk4_lanes(x, h, &Full(self, &e));
        *exc = e[2];
        *t = *t + h;
    }

    /// One RK4 step of the reduced model ([`super::RelativeDynamics`]).
    #[inline(always)]
    pub fn step_relative(&self, t: F64x4, r: &mut [F64x4; RELATIVE_STATES], h: F64x4) {
        let e = self.nodes(t, h);
        rk4_lanes(r, h, &Relative(self, &e));
    }

    /// One RK4 step of the reduced model with its tangent vector: the step
    /// of [`crate::ode::Rk4::step`] on the variational system the tangent
    /// Lyapunov exponent integrates (`analysis::propagate::Variational` over
    /// [`super::RelativeDynamics`]), per lane.
    #[inline(always)]
    pub fn step_tangent(&self, t: F64x4, z: &mut [F64x4; TANGENT_STATES], h: F64x4) {
        let e = self.nodes(t, h);
        rk4_lanes(z, h, &Tangent(self, &e));
    }

    /// `steps` RK4 steps of the full model on the instruction set `isa`,
    /// step `k` (counted from `k0`) from the times `t0 + k h` per lane
    /// (the drift-free clock of the section and Lyapunov drivers).
    pub fn advance_full(
        &self,
        isa: LaneIsa,
        clock: LaneClock,
        x: &mut [F64x4; STATES],
        steps: u64,
    ) {
        dispatch(isa, AdvanceFull(self, clock, x, steps));
    }

    /// `steps` forced RK4 steps of the full model ([`GearLanes::step_full_forced`],
    /// `t += h`) on the instruction set `isa`.
    pub fn advance_full_forced(
        &self,
        isa: LaneIsa,
        t: &mut F64x4,
        x: &mut [F64x4; STATES],
        h: F64x4,
        exc: &mut LaneExcitation,
        steps: u64,
    ) {
        dispatch(isa, Forced(self, t, x, h, exc, steps));
    }

    /// `steps` RK4 steps of the reduced model on `isa` (clock as
    /// [`GearLanes::advance_full`]).
    pub fn advance_relative(
        &self,
        isa: LaneIsa,
        clock: LaneClock,
        r: &mut [F64x4; RELATIVE_STATES],
        steps: u64,
    ) {
        dispatch(isa, AdvanceRelative(self, clock, r, steps));
    }

    /// `steps` RK4 steps of the reduced model with its tangent vector on
    /// `isa` (clock as [`GearLanes::advance_full`]).
    pub fn advance_tangent(
        &self,
        isa: LaneIsa,
        clock: LaneClock,
        z: &mut [F64x4; TANGENT_STATES],
        steps: u64,
    ) {
        dispatch(isa, AdvanceTangent(self, clock, z, steps));
    }
}

/// The clock of a run of lane steps: step `k` starts at `t0 + k h` per lane
/// (as `t0 + k as f64 * h` in the scalar drivers), from `k = k0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaneClock {
    /// Start time of each lane.
    pub t0: F64x4,
    /// Step of each lane.
    pub h: F64x4,
    /// Index of the first step.
    pub k0: u64,
}

impl LaneClock {
    /// Time of step `k`.
    #[inline(always)]
    pub fn at(&self, k: u64) -> F64x4 {
        self.t0 + F64x4::splat(k as f64) * self.h
    }
}

/// The right-hand sides at the three nodes of one step.
struct Full<'l, 'a>(&'l GearLanes<'a>, &'l [LaneExcitation; 3]);
struct Relative<'l, 'a>(&'l GearLanes<'a>, &'l [LaneExcitation; 3]);
struct Tangent<'l, 'a>(&'l GearLanes<'a>, &'l [LaneExcitation; 3]);

impl LaneRhs<STATES> for Full<'_, '_> {
    #[inline(always)]
    fn eval(&self, n: LaneNode, y: &[F64x4; STATES], k: &mut [F64x4; STATES]) {
        self.0.eval_full(&self.1[node(n)], y, k);
    }
}

impl LaneRhs<RELATIVE_STATES> for Relative<'_, '_> {
    #[inline(always)]
    fn eval(&self, n: LaneNode, y: &[F64x4; RELATIVE_STATES], k: &mut [F64x4; RELATIVE_STATES]) {
        self.0.eval_relative(&self.1[node(n)], y, k);
    }
}

impl LaneRhs<TANGENT_STATES> for Tangent<'_, '_> {
    #[inline(always)]
    fn eval(&self, n: LaneNode, y: &[F64x4; TANGENT_STATES], k: &mut [F64x4; TANGENT_STATES]) {
        self.0.eval_tangent(&self.1[node(n)], y, k);
    }
}

/// Kernels of the `advance_*` methods: a run of clocked steps of one system.
macro_rules! advance_kernel {
    ($name:ident, $n:expr, $step:ident) => {
        struct $name<'l, 'a>(&'l GearLanes<'a>, LaneClock, &'l mut [F64x4; $n], u64);

        impl LaneKernel for $name<'_, '_> {
            type Output = ();
            #[inline(always)]
            fn run(self) {
                let $name(lanes, clock, x, steps) = self;
                // A local copy of the state, which can live in registers.
                let mut y = *x;
                for k in clock.k0..clock.k0 + steps {
                    lanes.$step(clock.at(k), &mut y, clock.h);
                }
                *x = y;
            }
        }
    };
}
advance_kernel!(AdvanceFull, STATES, step_full);
advance_kernel!(AdvanceRelative, RELATIVE_STATES, step_relative);
advance_kernel!(AdvanceTangent, TANGENT_STATES, step_tangent);

/// Kernels of [`GearLanes::advance_sampled`].
macro_rules! sampled_kernel {
    ($name:ident, $n:expr, $rhs:ident) => {
        struct $name<'l, 'a>(
            &'l GearLanes<'a>,
            LaneClock,
            &'l mut [F64x4; $n],
            u64,
            &'l mut [Vec<f64>],
            &'l mut [Vec<f64>],
        );

        impl LaneKernel for $name<'_, '_> {
            type Output = ();
            #[inline(always)]
            fn run(self) {
                let $name(lanes, clock, x, steps, delta, force) = self;
                let mut y = *x;
                for k in clock.k0..clock.k0 + steps {
                    let e = lanes.nodes(clock.at(k), clock.h);
                    let (d, f) = lanes.sample_relative(&e[0], &y);
                    for l in 0..lanes.lanes {
                        delta[l].push(d.0[l]);
                        force[l].push(f.0[l]);
                    }
                    rk4_lanes(&mut y, clock.h, &$rhs(lanes, &e));
                }
                *x = y;
            }
        }
    };
}
sampled_kernel!(SampledTangent, TANGENT_STATES, Tangent);
sampled_kernel!(SampledRelative, RELATIVE_STATES, Relative);

/// A run of forced steps (`t += h`).
struct Forced<'l, 'a>(
    &'l GearLanes<'a>,
    &'l mut F64x4,
    &'l mut [F64x4; STATES],
    F64x4,
    &'l mut LaneExcitation,
    u64,
);

impl LaneKernel for Forced<'_, '_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let Forced(lanes, t, x, h, exc, steps) = self;
        let (mut tt, mut y, mut e) = (*t, *x, *exc);
        for _ in 0..steps {
            lanes.step_full_forced(&mut tt, &mut y, h, &mut e);
        }
        (*t, *x, *exc) = (tt, y, e);
    }
}

/// Index of a node's excitation in `[start, middle, end]`.
#[inline(always)]
fn node(n: LaneNode) -> usize {
    match n {
        LaneNode::Start => 0,
        LaneNode::Middle => 1,
        LaneNode::End => 2,
    }
}

/// The constants of [`GearLanes::excitation`] and its sine and cosine,
/// each as four equal lanes held in the [`GearLanes`] (in memory, so that
/// the vector operations take them as memory operands instead of
/// broadcasting each scalar constant into a register on every use in the
/// step loop, whose registers the states fill). The values are those of
/// the scalar code (`GearDynamics::excitation`, `model::sin_cos`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct LaneConsts {
    one: F64x4,
    half: F64x4,
    round: F64x4,
    frac_2_pi: F64x4,
    pio2_hi: F64x4,
    pio2_lo: F64x4,
    sin: [F64x4; 6],
    cos: [F64x4; 6],
}

impl LaneConsts {
    fn new() -> Self {
        let c = F64x4::splat;
        LaneConsts {
            one: c(1.0),
            half: c(0.5),
            round: c(ROUND),
            frac_2_pi: c(std::f64::consts::FRAC_2_PI),
            pio2_hi: c(PIO2_HI),
            pio2_lo: c(PIO2_LO),
            sin: [S1, S2, S3, S4, S5, S6].map(c),
            cos: [C1, C2, C3, C4, C5, C6].map(c),
        }
    }
}

/// `(sin x, cos x)` per lane: the reduction and polynomials of the scalar
/// `sin_cos` of [`GearDynamics`] (Cody-Waite with fdlibm's split of pi/2,
/// fdlibm's `__kernel_sin`/`__kernel_cos`), the quadrant applied by selects.
#[inline(always)]
fn sin_cos(x: F64x4, k: &LaneConsts) -> (F64x4, F64x4) {
    let round = k.round;
    let shifted = x * k.frac_2_pi + round;
    let kf = shifted - round;
    let q = shifted.to_bits();
    let r = (x - kf * k.pio2_hi) - kf * k.pio2_lo;
    let z = r * r;
    let [s1, s2, s3, s4, s5, s6] = k.sin;
    let [c1, c2, c3, c4, c5, c6] = k.cos;
    let s = r + r * z * (s1 + z * (s2 + z * (s3 + z * (s4 + z * (s5 + z * s6)))));
    let co = k.one - k.half * z + z * z * (c1 + z * (c2 + z * (c3 + z * (c4 + z * (c5 + z * c6)))));
    // Quadrant q: (s, c), (c, -s), (-s, -c), (-c, s): swap on bit 0, the
    // sine negated on bit 1, the cosine on bit 1 of q + 1.
    // On the bit patterns, with no branch, so that the lanes stay in one
    // register: the swap is a blend by the mask of bit 0, the negation a
    // flip of the sign bit (what `-a` does), by bit 1 moved to bit 63.
    let (sb, cb) = (s.to_bits(), co.to_bits());
    let (mut so, mut cout) = ([0.0; LANES], [0.0; LANES]);
    for l in 0..LANES {
        let swap = (q[l] & 1).wrapping_neg();
        let a = (sb[l] & !swap) | (cb[l] & swap);
        let b = (cb[l] & !swap) | (sb[l] & swap);
        so[l] = f64::from_bits(a ^ ((q[l] & 2) << 62));
        cout[l] = f64::from_bits(b ^ ((q[l].wrapping_add(1) & 2) << 62));
    }
    (F64x4(so), F64x4(cout))
}
