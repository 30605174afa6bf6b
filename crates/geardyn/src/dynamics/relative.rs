//! The 6-DOF model reduced to its relative rotation: 10 states, no
//! rigid-body mode.
//!
//! [`GearDynamics`] integrates both base-circle arcs `P1 = r_b1 theta1 / b_s`
//! and `P2 = r_b2 theta2 / b_s`. Its right-hand side depends on them only
//! through `D = P1 - P2`:
//!
//! - the dynamic transmission error is
//!   `Lambda = (Y1 - Y2) + st (Z1 - Z2) + (P1 - P2) - e_p / b_s`
//!   (`w_3 = 1`, `w_6 = -1` in the projection vector, see [`GearDynamics`]),
//!   and its rate uses `P1' - P2'` the same way;
//! - the bearings act on the translations only (`K_b` and `C_b` have zero
//!   rotation entries), and the torques are constant, so
//!   `P_i'' = g_i - (m_e / mu_i) w_i Phi(Lambda, Lambda')`.
//!
//! Hence `(Y1, Z1, Y2, Z2, D)` and their rates form a closed system,
//!
//! ```text
//! D'' = (g_3 - g_6) - (m_e / mu_3 w_3 - m_e / mu_6 w_6) Phi,
//! ```
//!
//! the translations unchanged, and the sum `mu_3 P1 + mu_6 P2` (the rigid-body
//! rotation, which no force reaches) drops out. The full model's Jacobian has
//! an exact zero eigenvalue pair along that mode, so the largest Lyapunov
//! exponent of a periodic response computed on it reads 0 (the neutral
//! direction) instead of the negative rate of the slowest decaying
//! vibration; computed on this system it is negative, as it must be for an
//! asymptotically stable orbit (Parker, Vijayakar and Imajo 2000, *J. Sound
//! Vib.* 237:435, use the same relative coordinate; Kahraman and Singh 1990,
//! *J. Sound Vib.* 142:49, write the torsional model in it from the start).
//!
//! The reduced state is `r = [Y1, Z1, Y2, Z2, D, Y1', Z1', Y2', Z2', D']`,
//! dimensionless and in the time `tau` of [`GearDynamics`]. A full state maps
//! to it by `D = P1 - P2`; the way back ([`RelativeDynamics::expand`]) puts
//! `P2 = 0`, which gives the same `delta`, mesh force and translations.

use super::model::{GearDynamics, DOF, STATES};
use crate::ode::OdeSystem;

/// Number of reduced states.
pub const RELATIVE_STATES: usize = 10;

/// Index of each reduced coordinate in the full state (`D` sits at `P1`, `P2 = 0`).
const FULL_INDEX: [usize; 5] = [0, 1, 3, 4, 2];

/// The reduced coefficients `[w_r, wm_r, a_r, d_r]` of `model` (see
/// [`RelativeDynamics`]): `w_r = [w_1, w_2, w_4, w_5, w_3]`,
/// `wm_r = [wm_1, wm_2, wm_4, wm_5, wm_3 - wm_6]`, and `a`, `d` picked the
/// same way with no bearing on the relative rotation.
pub(super) fn reduced_coefficients(model: &GearDynamics) -> [[f64; 5]; 4] {
    let (w, wm, a, d) = model.coefficients();
    let pick = |v: &[f64; DOF]| std::array::from_fn(|i| v[FULL_INDEX[i]]);
    let mut wmr: [f64; 5] = pick(wm);
    wmr[4] = wm[2] - wm[5];
    let mut ar: [f64; 5] = pick(a);
    let mut dr: [f64; 5] = pick(d);
    // No bearing on the rotations (a_3 = a_6 = d_3 = d_6 = 0 by construction).
    ar[4] = 0.0;
    dr[4] = 0.0;
    [pick(w), wmr, ar, dr]
}

/// The 6-DOF model in relative rotation (see the module documentation): an
/// [`OdeSystem`] of [`RELATIVE_STATES`] dimensionless states with an analytic
/// Jacobian.
#[derive(Debug, Clone, PartialEq)]
pub struct RelativeDynamics {
    model: GearDynamics,
    /// Reduced projection `w_r = [w_1, w_2, w_4, w_5, w_3]`.
    w: [f64; 5],
    /// Reduced mesh coupling `[wm_1, wm_2, wm_4, wm_5, wm_3 - wm_6]`.
    wm: [f64; 5],
    a: [f64; 5],
    d: [f64; 5],
}

impl RelativeDynamics {
    /// Wraps `model`.
    pub fn new(model: GearDynamics) -> Self {
        let [w, wm, a, d] = reduced_coefficients(&model);
        RelativeDynamics { w, wm, a, d, model }
    }

    /// The full model.
    pub fn model(&self) -> &GearDynamics {
        &self.model
    }

    /// Sets the pinion speed [rad/s] (see [`GearDynamics::set_speed`]).
    ///
    /// # Errors
    /// As [`GearDynamics::set_speed`].
    pub fn set_speed(&mut self, pinion_speed: f64) -> crate::Result<()> {
        self.model.set_speed(pinion_speed)
    }

    /// Reduced state of a full dimensionless state (`D = P1 - P2`).
    pub fn reduce(x: &[f64]) -> [f64; RELATIVE_STATES] {
        let mut r = [0.0; RELATIVE_STATES];
        for i in 0..4 {
            r[i] = x[FULL_INDEX[i]];
            r[5 + i] = x[DOF + FULL_INDEX[i]];
        }
        r[4] = x[2] - x[5];
        r[9] = x[DOF + 2] - x[DOF + 5];
        r
    }

    /// A full dimensionless state with the reduced state `r` and `P2 = P2' = 0`.
    pub fn expand(r: &[f64]) -> [f64; STATES] {
        let mut x = [0.0; STATES];
        for i in 0..5 {
            x[FULL_INDEX[i]] = r[i];
            x[DOF + FULL_INDEX[i]] = r[5 + i];
        }
        x
    }

    /// Static equilibrium of [`GearDynamics::static_state`], reduced.
    pub fn static_state(&self) -> [f64; RELATIVE_STATES] {
        Self::reduce(&self.model.static_state())
    }

    /// Dynamic transmission error delta \[m\] at reduced state `r`, time `tau`.
    pub fn delta(&self, tau: f64, r: &[f64]) -> f64 {
        self.model.delta(tau, &Self::expand(r))
    }

    /// Its rate [m/s].
    pub fn delta_rate(&self, tau: f64, r: &[f64]) -> f64 {
        self.model.delta_rate(tau, &Self::expand(r))
    }

    /// Mesh force F \[N\] (see [`GearDynamics::mesh_force`]).
    pub fn mesh_force(&self, tau: f64, r: &[f64]) -> f64 {
        self.model.mesh_force(tau, &Self::expand(r))
    }
}

impl OdeSystem for RelativeDynamics {
    fn dim(&self) -> usize {
        RELATIVE_STATES
    }

    /// The full model's right-hand side at the expanded state, reduced:
    /// the translation rows as they are, `D'` and `D'' = P1'' - P2''`;
    /// evaluated on the reduced state directly
    /// (`GearDynamics::eval_relative`, the same operations in the same
    /// order, so equal to the bit).
    #[inline]
    fn rhs(&self, tau: f64, r: &[f64], dr: &mut [f64]) {
        self.model.eval_relative(&self.model.excitation(tau), r, dr);
    }

    /// `f` and `J v` with one evaluation of the excitation: `J` (below) is
    /// the diagonal `-a`, `-d` plus the rank-one term `-wm (s w^T, zeta w^T)`,
    /// so `(J v)_(5+i) = -a_i v_i - d_i v_(5+i) - wm_i (s (w . v_q) + zeta (w . v_q'))`
    /// in `O(n)`.
    #[inline]
    fn rhs_tangent(&self, tau: f64, r: &[f64], v: &[f64], dr: &mut [f64], jv: &mut [f64]) -> bool {
        let (slope, zeta) = self.model.eval_relative(&self.model.excitation(tau), r, dr);
        let (mut wq, mut wr) = (0.0, 0.0);
        for k in 0..5 {
            wq += self.w[k] * v[k];
            wr += self.w[k] * v[5 + k];
        }
        let coupling = slope * wq + zeta * wr;
        jv[..5].copy_from_slice(&v[5..10]);
        for i in 0..5 {
            jv[5 + i] = -self.a[i] * v[i] - self.d[i] * v[5 + i] - self.wm[i] * coupling;
        }
        true
    }

    /// Analytic Jacobian: with `s = kappa f_hat'(Lambda)` (piecewise
    /// constant, [`GearDynamics`]), `d(U_i'')/dU_k = -a_i [i = k] - wm_i s w_k`
    /// and `d(U_i'')/dU_k' = -d_i [i = k] - wm_i zeta w_k`, in the reduced
    /// coefficients (`wm_D = wm_3 - wm_6`, `w_D = w_3 = 1`).
    fn jacobian(&self, tau: f64, r: &[f64], jac: &mut [f64]) -> bool {
        const N: usize = RELATIVE_STATES;
        let (slope, zeta) = self.model.contact_slope(tau, &Self::expand(r));
        jac[..N * N].fill(0.0);
        for i in 0..5 {
            jac[i * N + 5 + i] = 1.0;
            let row = (5 + i) * N;
            for k in 0..5 {
                jac[row + k] = -self.wm[i] * slope * self.w[k];
                jac[row + 5 + k] = -self.wm[i] * zeta * self.w[k];
            }
            jac[row + i] -= self.a[i];
            jac[row + 5 + i] -= self.d[i];
        }
        true
    }
}
