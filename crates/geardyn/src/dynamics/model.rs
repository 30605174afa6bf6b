use std::f64::consts::TAU;

use serde::Serialize;

use super::params::{DampingGap, DampingStiffness, DynamicsParams, TeProjection};
use crate::error::{Error, Result};
use crate::ode::{ForcedSystem, OdeSystem};
use crate::stiffness::{MeshStiffness, StiffnessFit, StiffnessFitKind};

/// 1.5 * 2^52: adding and subtracting it rounds a float below 2^51 in
/// magnitude to the nearest integer (ties to even), in the float unit.
pub(super) const ROUND: f64 = 6_755_399_441_055_744.0;

/// Number of generalized coordinates (y1, z1, theta1, y2, z2, theta2).
pub const DOF: usize = 6;
/// Number of first-order states (coordinates and their velocities).
pub const STATES: usize = 2 * DOF;

/// Smallest length scale \[m\], used when the half backlash is below it
/// (zero too): the dimensionless form divides displacements by b (paper,
/// sec. 2), which needs b > 0; any positive constant gives the same
/// solution, and 1 um keeps the states of order one for gear deflections
/// (tens of um) where a vanishing b would scale them past the divergence
/// limit or the range of a float (b = 1e-300 um made the mesh force
/// infinite).
pub const FALLBACK_LENGTH_SCALE: f64 = 1e-6;

/// The continuous `K(theta) / k_m` the right-hand side evaluates.
#[derive(Debug, Clone, PartialEq)]
enum Kappa {
    /// Periodic linear interpolation of the samples normalised by k_m:
    /// entry i is `[kappa_i, kappa_(i+1) - kappa_i]` (the last one's slope
    /// goes back to sample 0), so a lookup is one load of a pair and never
    /// wraps.
    Table(Vec<[f64; 2]>),
    /// Any other fit, evaluated through [`StiffnessFit::eval`] and divided by k_m.
    Fit(StiffnessFit),
}

/// The time-only part of the right-hand side of [`GearDynamics`] at one
/// dimensionless time (the forcing of its [`ForcedSystem`] implementation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshExcitation {
    /// `kappa = K(omega1 t) / k_m`.
    pub kappa: f64,
    /// Projected transmission error over the length scale, `e_p / b_s`.
    pub te: f64,
    /// Its tau-derivative.
    pub te_rate: f64,
}

/// Energy of the model split into its parts \[J\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Energy {
    /// Kinetic energy `1/2 qdot^T M qdot` (translations and rotations).
    pub kinetic: f64,
    /// Potential energy of the bearing springs `1/2 sum k_j q_j^2`.
    pub bearing: f64,
    /// Potential energy of the mesh spring with its dead zone,
    /// `1/2 K(theta) f(delta)^2` (zero inside the backlash).
    pub mesh: f64,
    /// Potential of the constant torques, `-(T1 theta1 - T2 theta2)`.
    pub load: f64,
}

impl Energy {
    /// Total energy \[J\].
    pub fn total(&self) -> f64 {
        self.kinetic + self.bearing + self.mesh + self.load
    }
}

/// Mass, stiffness and damping matrices of the linearised model in the SI
/// coordinates `q = [y1, z1, theta1, y2, z2, theta2]`, for the mean mesh
/// stiffness and contact on the drive side (no backlash):
/// `M qddot + C qdot + K q = T + v (k_m + c_m d/dt) e_p(t)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinearMatrices {
    /// `M = diag(m1, m1, I1, m2, m2, I2)`.
    pub mass: [[f64; DOF]; DOF],
    /// `K = diag(k_y1, k_z1, 0, k_y2, k_z2, 0) + k_m v v^T`.
    pub stiffness: [[f64; DOF]; DOF],
    /// `C = diag(c_y1, c_z1, 0, c_y2, c_z2, 0) + c_m v v^T`.
    pub damping: [[f64; DOF]; DOF],
    /// The projection vector `v` (SI: the rotation entries are r_b1, -r_b2 \[m\]).
    pub projection: [f64; DOF],
}

/// The nonlinear 6-DOF helical gear pair model of the seed paper (sec. 2,
/// "dynamic equations"), in the physically consistent form of NOTES.md.
///
/// # Coordinates
/// `q = [y1, z1, theta1, y2, z2, theta2]` (pinion 1, gear 2): y along the
/// transverse line of action, z axial, theta the vibratory rotation, i.e.
/// the deviation from the nominal rotation (the nominal pinion angle is
/// `omega1 t`, the nominal gear angle `omega1 t r_b1 / r_b2`).
///
/// # Mesh
/// One mesh element acts along the projection vector
/// `v = [1, s tan(beta_b), r_b1, -1, -s tan(beta_b), -r_b2]`
/// (`s` = [`AxialSign`](super::AxialSign)), so the dynamic transmission
/// error is `delta = v . q - e_p(t)` with
/// `e_p(t) = c_te (e0 + e1 cos(omega_m t + phi1))`, `c_te = cos(beta_b)`
/// (the paper's projection) or 1 ([`TeProjection`]), `omega_m = z1 omega1`.
/// The mesh force along the transverse line of action is
/// `F = K(omega1 t) f(delta) + c_m delta_dot`, with `f` the dead zone of half
/// width b (`f = delta - b` above b, 0 inside, `delta + b` below -b; paper,
/// the backlash function) and `K` the paper's transverse stiffness
/// `K = k cos^2(beta_b)` (sum of the slices' normal stiffness k times
/// cos^2 beta_b, paper sec. 3 "axial force correction"). This transverse
/// form is exactly the normal-direction element: with
/// `delta_N = delta cos(beta_b)` the normal deflection and `F_N = k delta_N`,
/// the transverse component of `F_N` is `F_N cos(beta_b) = k cos^2(beta_b) delta = K delta`,
/// and the axial component `F_N sin(beta_b) = K delta tan(beta_b)` is what
/// the `s tan(beta_b)` entries of `v` apply. The mesh damping acts across
/// the gap as well, as the paper writes `F`.
///
/// The generalized force on coordinate i is `-v_i F` on every coordinate
/// (NOTES.md: the paper's literal signs project z1 and z2 with the same sign
/// and destabilise the translations), so the element stores and dissipates
/// energy consistently ([`GearDynamics::energy`]).
///
/// # Equations of motion
/// `M qddot + C_b qdot + K_b q + v F = [0, 0, T1, 0, 0, -T2]`,
/// `M = diag(m1, m1, I1, m2, m2, I2)`, `K_b`, `C_b` the bearings (Table 3),
/// `T1 = T2 r_b1 / r_b2` so that the static mesh force `F_s = T2 / r_b2`
/// balances both torques. The mesh damping is
/// `c_m = 2 xi sqrt(k_ref m_e)`, `m_e = I1 I2 / (I1 r_b2^2 + I2 r_b1^2)`,
/// `k_ref` the mean `k_m` of `K` over the revolution (NOTES.md) or its
/// minimum ([`DampingStiffness`]); it acts at every `delta` or only in
/// contact ([`DampingGap`]).
///
/// # What is integrated
/// The paper's dimensionless form (sec. 2): time `tau = omega_n t`,
/// `omega_n = sqrt(k_m / m_e)`, displacements over the length scale
/// `b_s = max(b, FALLBACK_LENGTH_SCALE)` (b itself for any real backlash,
/// 1 um for a smaller or zero one). The rotations enter
/// as base-circle arcs: the state is
/// `x = [Y1, Z1, P1, Y2, Z2, P2, Y1', Z1', P1', Y2', Z2', P2']` with
/// `Y = y / b_s`, `P_i = r_bi theta_i / b_s` and `' = d/dtau`. With the
/// line masses `mu_j = (m1, m1, I1/r_b1^2, m2, m2, I2/r_b2^2)` and
/// `w = [1, s tan(beta_b), 1, -1, -s tan(beta_b), -1]`,
///
/// ```text
/// U_j'' = g_j - a_j U_j - d_j U_j' - (m_e / mu_j) w_j Phi,
/// Phi   = kappa(tau) f_hat(Lambda) + zeta(Lambda) Lambda',   Lambda = w . U - e_p / b_s,
/// zeta  = 2 xi sqrt(k_ref / k_m)  (0 inside the backlash with DampingGap::InContact),
/// a_j = k_j / (mu_j omega_n^2),  d_j = c_j / (mu_j omega_n),
/// g_j = (external force)_j / (mu_j b_s omega_n^2),  kappa = K / k_m,
/// ```
///
/// and `Phi = F / (k_m b_s)`. The [`OdeSystem`] implementation is this
/// dimensionless system (time `tau`); the conversion functions report in SI.
///
/// # Stiffness
/// `K` follows the nominal pinion angle `omega1 t` over a whole revolution
/// ([`MeshStiffness`]), so a fault on one tooth returns once per revolution.
/// `K` does not depend on the state; the Jacobian is piecewise constant
/// (three linear pieces of the backlash function). Time zero is the start
/// of a revolution: at `t = 0` the nominal pinion angle is 0 (sample 0 of
/// the stiffness curve) and the transmission error's phase is `phi1`.
#[derive(Debug, Clone, PartialEq)]
pub struct GearDynamics {
    params: DynamicsParams,
    speed: f64,
    k_mean: f64,
    kappa: Kappa,
    samples: usize,
    samples_f64: f64,
    omega_n: f64,
    length_scale: f64,
    mesh_damping: f64,
    line_mass: [f64; DOF],
    arc_radius: [f64; DOF],
    bearing_k: [f64; DOF],
    bearing_c: [f64; DOF],
    force_ext: [f64; DOF],
    // Dimensionless coefficients.
    w: [f64; DOF],
    wm: [f64; DOF],
    a: [f64; DOF],
    d: [f64; DOF],
    g: [f64; DOF],
    bhat: f64,
    /// Dimensionless mesh damping in contact, `c_m / (m_e omega_n)`.
    zeta_m: f64,
    /// The same inside the backlash (`zeta_m` or 0, [`DampingGap`]).
    zeta_gap: f64,
    angle_rate: f64,
    rev_rate: f64,
    mesh_angle_per_rev: f64,
    te_freq: f64,
    te0: f64,
    te1: f64,
    te_phase: f64,
}

impl GearDynamics {
    /// Builds the model at pinion speed `pinion_speed` [rad/s] from checked
    /// parameters and the mesh stiffness `K(theta)` sampled over one pinion
    /// revolution (transverse stiffness, N/m), evaluated with the fit `fit`
    /// (the paper uses linear interpolation, sec. 3).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] from [`DynamicsParams::validate`], for a speed
    /// that is not finite and positive (`pinion_speed_rad_s`), or a stiffness
    /// curve made for another tooth count; errors of the Fourier fit.
    pub fn new(
        params: DynamicsParams,
        stiffness: &MeshStiffness,
        fit: StiffnessFitKind,
        pinion_speed: f64,
    ) -> Result<Self> {
        params.validate()?;
        if stiffness.pinion_teeth != params.pinion_teeth {
            return Err(Error::invalid(
                "stiffness.pinion_teeth",
                stiffness.pinion_teeth,
                format!(
                    "must equal the pair's pinion tooth count {}",
                    params.pinion_teeth
                ),
            ));
        }
        let k_mean = stiffness.mean();
        let kappa = match fit {
            StiffnessFitKind::Linear => {
                let t: Vec<f64> = stiffness.values.iter().map(|k| k / k_mean).collect();
                let next = t.iter().cycle().skip(1);
                Kappa::Table(t.iter().zip(next).map(|(a, b)| [*a, b - a]).collect())
            }
            other => Kappa::Fit(StiffnessFit::new(stiffness, other)?),
        };
        let p = &params;
        let m_e = p.equivalent_mass();
        let omega_n = (k_mean / m_e).sqrt();
        let length_scale = p.half_backlash.max(FALLBACK_LENGTH_SCALE);
        // c_m = 2 xi sqrt(k_ref m_e); dimensionless c_m / (m_e omega_n)
        // = 2 xi sqrt(k_ref / k_m).
        let k_ref = match p.damping_stiffness {
            DampingStiffness::Mean => k_mean,
            DampingStiffness::Min => stiffness.min(),
        };
        let mesh_damping = 2.0 * p.damping_ratio * (k_ref * m_e).sqrt();
        let zeta_m = 2.0 * p.damping_ratio * (k_ref / k_mean).sqrt();
        let (r1, r2) = (p.pinion_base_radius, p.gear_base_radius);
        let line_mass = [
            p.pinion_mass,
            p.pinion_mass,
            p.pinion_inertia / (r1 * r1),
            p.gear_mass,
            p.gear_mass,
            p.gear_inertia / (r2 * r2),
        ];
        let (pb, gb) = (&p.pinion_bearing, &p.gear_bearing);
        let bearing_k = [
            pb.stiffness_y,
            pb.stiffness_z,
            0.0,
            gb.stiffness_y,
            gb.stiffness_z,
            0.0,
        ];
        let bearing_c = [
            pb.damping_y,
            pb.damping_z,
            0.0,
            gb.damping_y,
            gb.damping_z,
            0.0,
        ];
        // Torques as forces on the base-circle arcs: T1 / r_b1 and -T2 / r_b2.
        let force_ext = [
            0.0,
            0.0,
            p.pinion_torque() / r1,
            0.0,
            0.0,
            -p.load_torque / r2,
        ];
        let st = p.axial_sign.value() * p.base_helix_angle.tan();
        let w = [1.0, st, 1.0, -1.0, -st, -1.0];
        let mut wm = [0.0; DOF];
        let mut a = [0.0; DOF];
        let mut d = [0.0; DOF];
        let mut g = [0.0; DOF];
        for j in 0..DOF {
            wm[j] = w[j] * m_e / line_mass[j];
            a[j] = bearing_k[j] / (line_mass[j] * omega_n * omega_n);
            d[j] = bearing_c[j] / (line_mass[j] * omega_n);
            g[j] = force_ext[j] / (line_mass[j] * length_scale * omega_n * omega_n);
        }
        let c_te = match p.te_projection {
            TeProjection::CosBaseHelix => p.base_helix_angle.cos(),
            TeProjection::None => 1.0,
        };
        let mut model = GearDynamics {
            params,
            speed: 1.0,
            k_mean,
            kappa,
            samples: stiffness.len(),
            samples_f64: stiffness.len() as f64,
            omega_n,
            length_scale,
            mesh_damping,
            line_mass,
            arc_radius: [1.0, 1.0, r1, 1.0, 1.0, r2],
            bearing_k,
            bearing_c,
            force_ext,
            w,
            wm,
            a,
            d,
            g,
            bhat: p.half_backlash / length_scale,
            zeta_m,
            zeta_gap: match p.damping_gap {
                DampingGap::Always => zeta_m,
                DampingGap::InContact => 0.0,
            },
            angle_rate: 0.0,
            rev_rate: 0.0,
            mesh_angle_per_rev: TAU * p.pinion_teeth as f64,
            te_freq: 0.0,
            te0: c_te * p.te_mean / length_scale,
            te1: c_te * p.te_amplitude / length_scale,
            te_phase: p.te_phase,
        };
        model.set_speed(pinion_speed)?;
        Ok(model)
    }

    /// Sets the pinion speed [rad/s]; everything else is kept (for speed sweeps).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a speed that is not finite and positive.
    pub fn set_speed(&mut self, pinion_speed: f64) -> Result<()> {
        if !(pinion_speed.is_finite() && pinion_speed > 0.0) {
            return Err(Error::invalid(
                "pinion_speed_rad_s",
                pinion_speed,
                "must be finite and positive",
            ));
        }
        self.speed = pinion_speed;
        self.angle_rate = pinion_speed / self.omega_n;
        self.rev_rate = self.angle_rate / TAU;
        self.te_freq = self.params.pinion_teeth as f64 * self.angle_rate;
        Ok(())
    }

    /// The parameters.
    pub fn params(&self) -> &DynamicsParams {
        &self.params
    }

    /// Pinion speed omega1 [rad/s].
    pub fn pinion_speed(&self) -> f64 {
        self.speed
    }

    /// Pinion speed \[rpm\].
    pub fn pinion_speed_rpm(&self) -> f64 {
        self.speed * 60.0 / TAU
    }

    /// Mean mesh stiffness k_m [N/m].
    pub fn mean_stiffness(&self) -> f64 {
        self.k_mean
    }

    /// Mesh damping c_m = 2 xi sqrt(k_ref m_e) [N s/m] (in contact).
    pub fn mesh_damping(&self) -> f64 {
        self.mesh_damping
    }

    /// The paper's natural frequency omega_n = sqrt(k_m / m_e) [rad/s]
    /// (the torsional mesh mode on rigid bearings), also the time scale:
    /// `tau = omega_n t`.
    pub fn natural_frequency(&self) -> f64 {
        self.omega_n
    }

    /// Mesh frequency omega_m = z1 omega1 [rad/s].
    pub fn mesh_frequency(&self) -> f64 {
        self.params.pinion_teeth as f64 * self.speed
    }

    /// Length scale b_s of the dimensionless displacements \[m\].
    pub fn length_scale(&self) -> f64 {
        self.length_scale
    }

    /// Mesh period in dimensionless time, `2 pi omega_n / omega_m`.
    pub fn mesh_period_tau(&self) -> f64 {
        TAU / self.te_freq
    }

    /// Pinion revolution period in dimensionless time, `2 pi omega_n / omega1`:
    /// the period of the excitation when a fault sits on one tooth.
    pub fn revolution_period_tau(&self) -> f64 {
        TAU / self.angle_rate
    }

    /// Upper bound on the highest natural frequency of the model [rad/s],
    /// over all stiffness values of the curve.
    ///
    /// The squared natural frequencies are the eigenvalues of the symmetric
    /// `A = M^(-1/2) K M^(-1/2)` with `K = K_b + K_max v v^T`; by
    /// Gershgorin's theorem (Golub and Van Loan, *Matrix Computations*,
    /// Theorem 7.2.1) none exceeds `max_i sum_j |A_ij|`. With `K` at its
    /// largest value this bounds every frozen-time linearisation, so a step
    /// with `omega_bound h` well below RK4's stability limit (2.83 on the
    /// imaginary axis) keeps the fixed-step integration stable.
    pub fn frequency_bound(&self) -> f64 {
        let kappa_max = match &self.kappa {
            Kappa::Table(t) => t.iter().map(|e| e[0]).fold(0.0, f64::max),
            // A Fourier fit can overshoot the samples; bound it on a fine grid.
            Kappa::Fit(f) => {
                let n = 64 * self.samples;
                (0..n)
                    .map(|i| f.eval(TAU * i as f64 / n as f64) / self.k_mean)
                    .fold(0.0, f64::max)
                    * 1.01
            }
        };
        // In the line coordinates u_j (masses mu_j), with omega_n^2 = k_m / m_e:
        // A_jk / omega_n^2 = a_j [j = k] + kappa_max (m_e / sqrt(mu_j mu_k)) w_j w_k.
        let m_e = self.params.equivalent_mass();
        let mut bound = 0.0f64;
        for j in 0..DOF {
            let mut row = self.a[j];
            for k in 0..DOF {
                row += kappa_max * m_e / (self.line_mass[j] * self.line_mass[k]).sqrt()
                    * (self.w[j] * self.w[k]).abs();
            }
            bound = bound.max(row);
        }
        bound.sqrt() * self.omega_n
    }

    /// Upper bound on the damping rates of the model [1/s].
    ///
    /// The damping matrix in the mass-normalised line coordinates,
    /// `D = M^(-1/2) (C_b + c_m w w^T) M^(-1/2)`, is symmetric and positive
    /// semi-definite; by Gershgorin's theorem (as in
    /// [`GearDynamics::frequency_bound`]) its eigenvalues are at most
    /// `max_j (c_j / mu_j + c_m sum_k |w_j w_k| / sqrt(mu_j mu_k))`. For an
    /// eigenpair `(lambda, x)` of the frozen-time linearisation,
    /// `lambda^2 + delta lambda + alpha = 0` with `delta = x^T D x` below this
    /// bound and `alpha = x^T A x` below the square of the frequency bound,
    /// so `|lambda| <= max(damping_bound, frequency_bound)`: a heavily damped
    /// coordinate (a damping far above critical, or a light body on a damped
    /// bearing) needs a step on this rate as much as a stiff one does.
    pub fn damping_bound(&self) -> f64 {
        let mut bound = 0.0f64;
        for j in 0..DOF {
            let mut row = self.bearing_c[j] / self.line_mass[j];
            for k in 0..DOF {
                row += self.mesh_damping * (self.w[j] * self.w[k]).abs()
                    / (self.line_mass[j] * self.line_mass[k]).sqrt();
            }
            bound = bound.max(row);
        }
        bound
    }

    /// SI time \[s\] of dimensionless time `tau`.
    pub fn time_si(&self, tau: f64) -> f64 {
        tau / self.omega_n
    }

    /// Nominal pinion angle omega1 t \[rad\] (not reduced) at dimensionless time `tau`.
    pub fn pinion_angle(&self, tau: f64) -> f64 {
        self.angle_rate * tau
    }

    /// Mesh stiffness K [N/m] at dimensionless time `tau`.
    pub fn stiffness_at(&self, tau: f64) -> f64 {
        self.k_mean * self.kappa(tau)
    }

    /// Fraction of the current pinion revolution at dimensionless time `tau`, in [0, 1).
    #[inline(always)]
    fn revolution_fraction(&self, tau: f64) -> f64 {
        let r = tau * self.rev_rate;
        // floor(r) as round(r - 1/2) by the 1.5 * 2^52 addition (valid for
        // |r| < 2^51; no libm call, no saturating float-to-int conversion);
        // a tie rounded down leaves f = 1, folded back to 0.
        let f = r - ((r - 0.5 + ROUND) - ROUND);
        if f >= 1.0 {
            f - 1.0
        } else {
            f
        }
    }

    /// `K / k_m` and the projected transmission error over b_s with its
    /// tau-derivative, at dimensionless time `tau`: the forcing of the
    /// [`ForcedSystem`] implementation.
    #[inline(always)]
    pub fn excitation(&self, tau: f64) -> MeshExcitation {
        let frac = self.revolution_fraction(tau);
        let kappa = match &self.kappa {
            Kappa::Table(t) => {
                // Sample index floor(s) by the same rounding, in [0, n - 1]
                // for s in [0, n) (a tie rounded down gives w = 1).
                // The low mantissa bits of s - 1/2 + 1.5 * 2^52 hold the
                // integer; the clamp to the table's length removes the
                // bounds check.
                let s = frac * self.samples_f64;
                let i = ((s - 0.5 + ROUND).to_bits() as u32 as usize).min(t.len() - 1);
                let w = s - i as f64;
                let [k, slope] = t[i];
                k + w * slope
            }
            Kappa::Fit(f) => f.eval(TAU * frac) / self.k_mean,
        };
        // omega_m t + phi1 = 2 pi z1 (revolution fraction) + phi1 (mod 2 pi).
        let (s, c) = sin_cos(self.mesh_angle_per_rev * frac + self.te_phase);
        MeshExcitation {
            kappa,
            te: self.te0 + self.te1 * c,
            te_rate: -self.te1 * self.te_freq * s,
        }
    }

    /// `K / k_m` at dimensionless time `tau`.
    #[inline]
    fn kappa(&self, tau: f64) -> f64 {
        self.excitation(tau).kappa
    }

    /// Projected transmission error over b_s and its tau-derivative.
    #[inline]
    fn te_hat(&self, tau: f64) -> (f64, f64) {
        let e = self.excitation(tau);
        (e.te, e.te_rate)
    }

    /// Dimensionless mesh damping at `Lambda`: `zeta_m` in contact
    /// (`|Lambda| > b_hat`), `zeta_gap` inside the backlash (the same value
    /// unless [`DampingGap::InContact`]). A select, not a branch.
    #[inline(always)]
    fn damping(&self, lambda: f64) -> f64 {
        if lambda.abs() > self.bhat {
            self.zeta_m
        } else {
            self.zeta_gap
        }
    }

    /// Dead-zone function `f_hat` of the dimensionless half backlash.
    #[inline]
    fn dead_zone(&self, lambda: f64) -> f64 {
        // Branch-free: at most one of the two terms is non-zero.
        (lambda - self.bhat).max(0.0) + (lambda + self.bhat).min(0.0)
    }

    /// Dimensionless `(Lambda, Lambda')`, `Lambda = delta / b_s`.
    #[inline]
    fn lambda(&self, tau: f64, x: &[f64]) -> (f64, f64) {
        let (e, de) = self.te_hat(tau);
        let mut l = -e;
        let mut dl = -de;
        for j in 0..DOF {
            l += self.w[j] * x[j];
            dl += self.w[j] * x[DOF + j];
        }
        (l, dl)
    }

    /// Dynamic transmission error delta = v . q - e_p(t) \[m\] at dimensionless
    /// state `x`, time `tau`.
    pub fn delta(&self, tau: f64, x: &[f64]) -> f64 {
        self.lambda(tau, x).0 * self.si_scale(0)
    }

    /// Time derivative of the dynamic transmission error [m/s].
    pub fn delta_rate(&self, tau: f64, x: &[f64]) -> f64 {
        self.lambda(tau, x).1 * self.si_scale(1)
    }

    /// Mesh force F = K f(delta) + c_m delta_dot \[N\] along the transverse
    /// line of action (positive: drive-side contact pushing the teeth apart).
    pub fn mesh_force(&self, tau: f64, x: &[f64]) -> f64 {
        let (l, dl) = self.lambda(tau, x);
        self.force_to_si(self.kappa(tau) * self.dead_zone(l) + self.damping(l) * dl)
    }

    /// Elastic part of the mesh force K f(delta) \[N\]: positive in drive-side
    /// contact, zero inside the backlash, negative in back-side contact.
    pub fn elastic_mesh_force(&self, tau: f64, x: &[f64]) -> f64 {
        let (l, _) = self.lambda(tau, x);
        self.force_to_si(self.kappa(tau) * self.dead_zone(l))
    }

    /// SI mesh force \[N\] from the dimensionless `Phi = F / (k_m b_s)`.
    #[inline]
    fn force_to_si(&self, phi: f64) -> f64 {
        phi * self.k_mean * self.length_scale
    }

    /// SI value of coordinate `j` (or of its `n`-th time derivative) from
    /// its dimensionless value `u`: `u b_s omega_n^n / r_j`, with `r_j` the
    /// base radius for the rotations (`P = r_b theta / b_s`) and 1 for the
    /// translations (`Y = y / b_s`), and `d/dt = omega_n d/dtau`.
    #[inline]
    fn to_si(&self, j: usize, u: f64, scale: f64) -> f64 {
        u * scale / self.arc_radius[j]
    }

    /// Scale `b_s omega_n^n` of the `n`-th time derivative (n = 0, 1, 2).
    fn si_scale(&self, n: i32) -> f64 {
        match n {
            0 => self.length_scale,
            1 => self.length_scale * self.omega_n,
            _ => self.length_scale * self.omega_n * self.omega_n,
        }
    }

    /// Converts a dimensionless state to SI `[q, qdot]`
    /// (`[y1, z1, theta1, y2, z2, theta2]` in m and rad, then their rates).
    pub fn state_to_si(&self, x: &[f64]) -> [f64; STATES] {
        let (s0, s1) = (self.si_scale(0), self.si_scale(1));
        std::array::from_fn(|i| {
            if i < DOF {
                self.to_si(i, x[i], s0)
            } else {
                self.to_si(i - DOF, x[i], s1)
            }
        })
    }

    /// Converts an SI state `[q, qdot]` to the dimensionless state (the
    /// inverse of [`GearDynamics::state_to_si`]).
    pub fn state_from_si(&self, q: &[f64]) -> [f64; STATES] {
        let (s0, s1) = (self.si_scale(0), self.si_scale(1));
        std::array::from_fn(|i| {
            let (j, s) = if i < DOF { (i, s0) } else { (i - DOF, s1) };
            q[i] * self.arc_radius[j] / s
        })
    }

    /// Converts the dimensionless derivative `dx/dtau` to SI accelerations
    /// `[yddot1, zddot1, thetaddot1, yddot2, zddot2, thetaddot2]` (m/s^2, rad/s^2).
    pub fn accelerations_to_si(&self, dx: &[f64]) -> [f64; DOF] {
        let s2 = self.si_scale(2);
        std::array::from_fn(|j| self.to_si(j, dx[DOF + j], s2))
    }

    /// Static equilibrium under the mean stiffness, as a dimensionless state
    /// (velocities zero), with `delta(0) = delta_s`.
    ///
    /// Derivation: with `qdot = 0` and `K = k_m` the equations reduce to
    /// `K_b q + v F = T`. The rotation rows give `r_b1 F = T1` and
    /// `r_b2 F = T2`, so `F = F_s = T2 / r_b2` (consistent because
    /// `T1 = T2 r_b1 / r_b2`); the bearing rows give `q_j = -v_j F_s / k_j`;
    /// and `F_s = k_m f(delta_s)` inverts the dead zone:
    /// `delta_s = b + F_s / k_m` for `F_s > 0`, `-b + F_s / k_m` for
    /// `F_s < 0`, 0 for no load. The rotations carry the rest of
    /// `v . q = delta_s + e_p(0)`, split so that the rigid-body rotation
    /// (`theta1 r_b1 = theta2 r_b2`, which no force reaches) has zero
    /// mass-weighted component.
    pub fn static_state(&self) -> [f64; STATES] {
        let fs = self.params.static_mesh_force();
        let bs = self.length_scale;
        let lambda_s = if fs > 0.0 {
            self.bhat + fs / (self.k_mean * bs)
        } else if fs < 0.0 {
            -self.bhat + fs / (self.k_mean * bs)
        } else {
            0.0
        };
        let mut x = [0.0; STATES];
        let mut rest = lambda_s + self.te_hat(0.0).0;
        for j in [0, 1, 3, 4] {
            x[j] = -self.w[j] * fs / (self.bearing_k[j] * bs);
            rest -= self.w[j] * x[j];
        }
        let (j1, j2) = (self.line_mass[2], self.line_mass[5]);
        x[2] = rest * j2 / (j1 + j2);
        x[5] = -rest * j1 / (j1 + j2);
        x
    }

    /// Energy of the dimensionless state `x` at time `tau`, in joules.
    ///
    /// `E = 1/2 qdot^T M qdot + 1/2 sum k_j q_j^2 + 1/2 K f(delta)^2 - (T1 theta1 - T2 theta2)`.
    /// Its rate is `-qdot^T C_b qdot - c_m delta_dot^2 + 1/2 Kdot f^2 - F de_p/dt`
    /// (from the equations of motion, because every coordinate receives
    /// `-v_i F` and `delta_dot = v . qdot - de_p/dt`), so with no damping,
    /// constant stiffness and no transmission error `E` is conserved: the
    /// check that the mesh element is consistent (NOTES.md).
    pub fn energy(&self, tau: f64, x: &[f64]) -> Energy {
        let bs = self.length_scale;
        let mut e = Energy {
            kinetic: 0.0,
            bearing: 0.0,
            mesh: 0.0,
            load: 0.0,
        };
        let (s0, s1) = (self.si_scale(0), self.si_scale(1));
        for j in 0..DOF {
            // In the line coordinates u = r theta for the rotations.
            let u = x[j] * s0;
            let du = x[DOF + j] * s1;
            e.kinetic += 0.5 * self.line_mass[j] * du * du;
            e.bearing += 0.5 * self.bearing_k[j] * u * u;
            e.load -= self.force_ext[j] * u;
        }
        let (l, _) = self.lambda(tau, x);
        let f = self.dead_zone(l) * bs;
        e.mesh = 0.5 * self.stiffness_at(tau) * f * f;
        e
    }

    /// Matrices of the linearised model (see [`LinearMatrices`]).
    pub fn linear_matrices(&self) -> LinearMatrices {
        let p = &self.params;
        // v_j = w_j r_j: [1, st, r_b1, -1, -st, -r_b2].
        let v: [f64; DOF] = std::array::from_fn(|j| self.w[j] * self.arc_radius[j]);
        let mut m = [[0.0; DOF]; DOF];
        let mut k = [[0.0; DOF]; DOF];
        let mut c = [[0.0; DOF]; DOF];
        let masses = [
            p.pinion_mass,
            p.pinion_mass,
            p.pinion_inertia,
            p.gear_mass,
            p.gear_mass,
            p.gear_inertia,
        ];
        for i in 0..DOF {
            m[i][i] = masses[i];
            k[i][i] = self.bearing_k[i];
            c[i][i] = self.bearing_c[i];
            for j in 0..DOF {
                k[i][j] += self.k_mean * v[i] * v[j];
                c[i][j] += self.mesh_damping * v[i] * v[j];
            }
        }
        LinearMatrices {
            mass: m,
            stiffness: k,
            damping: c,
            projection: v,
        }
    }

    /// Dimensionless coefficients of the mesh and bearing terms, for the
    /// reduced system of [`crate::dynamics::RelativeDynamics`]:
    /// `(w, m_e / mu_j w_j, a_j, d_j)` (see [`GearDynamics`]; the damping
    /// comes from [`GearDynamics::eval_relative`]).
    pub(crate) fn coefficients(&self) -> (&[f64; DOF], &[f64; DOF], &[f64; DOF], &[f64; DOF]) {
        (&self.w, &self.wm, &self.a, &self.d)
    }

    /// Slope `kappa f_hat'(Lambda)` of the elastic mesh term at `(tau, x)`
    /// (`K / k_m` outside the backlash, 0 inside, closed ends included) and
    /// the damping coefficient in effect there.
    #[inline]
    pub(crate) fn contact_slope(&self, tau: f64, x: &[f64]) -> (f64, f64) {
        // One evaluation of the excitation (as in `eval`), not two.
        let exc = self.excitation(tau);
        let (l, _) = self.mesh_lambda(&exc, x);
        let slope = if l.abs() > self.bhat { exc.kappa } else { 0.0 };
        (slope, self.damping(l))
    }

    /// `(Lambda, Lambda')` of the right-hand side: with
    /// `w = [1, st, 1, -1, -st, -1]`,
    /// `Lambda = ((Y1 - Y2) + (P1 - P2) - e) + st (Z1 - Z2)`, summed in this
    /// order so that the product with `st` is off the longest chain of
    /// dependent operations; the same for the velocities.
    #[inline(always)]
    fn mesh_lambda(&self, exc: &MeshExcitation, x: &[f64]) -> (f64, f64) {
        let st = self.w[1];
        let l = ((x[0] - x[3]) + (x[2] - x[5]) - exc.te) + st * (x[1] - x[4]);
        let dl = ((x[6] - x[9]) + (x[8] - x[11]) - exc.te_rate) + st * (x[7] - x[10]);
        (l, dl)
    }

    /// Writes `dx/dtau` for the excitation `exc` and returns the
    /// dimensionless mesh force `Phi`.
    #[inline(always)]
    fn eval(&self, exc: &MeshExcitation, x: &[f64], dx: &mut [f64]) -> f64 {
        let (l, dl) = self.mesh_lambda(exc, x);
        let phi = exc.kappa * self.dead_zone(l) + self.damping(l) * dl;
        dx[..DOF].copy_from_slice(&x[DOF..]);
        // Translations: bearings, no external force. Rotations: torques, no bearings.
        for j in [0, 1, 3, 4] {
            dx[DOF + j] = -self.a[j] * x[j] - self.d[j] * x[DOF + j] - self.wm[j] * phi;
        }
        for j in [2, 5] {
            dx[DOF + j] = self.g[j] - self.wm[j] * phi;
        }
        phi
    }
}

/// The numbers the right-hand side of one [`GearDynamics`] is made of, for
/// the lane step of [`super::lanes`] (which must compute with exactly these).
pub(super) struct RhsCoefficients<'a> {
    pub(super) table: &'a [[f64; 2]],
    pub(super) samples_f64: f64,
    pub(super) rev_rate: f64,
    pub(super) mesh_angle_per_rev: f64,
    pub(super) te_phase: f64,
    pub(super) te0: f64,
    pub(super) te1: f64,
    pub(super) te_freq: f64,
    pub(super) bhat: f64,
    pub(super) zeta_m: f64,
    pub(super) zeta_gap: f64,
    pub(super) w: [f64; DOF],
    pub(super) wm: [f64; DOF],
    pub(super) a: [f64; DOF],
    pub(super) d: [f64; DOF],
    pub(super) g: [f64; DOF],
}

impl GearDynamics {
    /// The coefficients of the right-hand side, or `None` for a stiffness
    /// evaluated by a fit other than the linear table (the lane step covers
    /// the table only).
    pub(super) fn rhs_coefficients(&self) -> Option<RhsCoefficients<'_>> {
        let Kappa::Table(table) = &self.kappa else {
            return None;
        };
        Some(RhsCoefficients {
            table,
            samples_f64: self.samples_f64,
            rev_rate: self.rev_rate,
            mesh_angle_per_rev: self.mesh_angle_per_rev,
            te_phase: self.te_phase,
            te0: self.te0,
            te1: self.te1,
            te_freq: self.te_freq,
            bhat: self.bhat,
            zeta_m: self.zeta_m,
            zeta_gap: self.zeta_gap,
            w: self.w,
            wm: self.wm,
            a: self.a,
            d: self.d,
            g: self.g,
        })
    }
}

/// The reduced (relative-rotation) system of [`crate::dynamics::RelativeDynamics`].
impl GearDynamics {
    /// `(Lambda, Lambda')` of the reduced state
    /// `r = [Y1, Z1, Y2, Z2, D, rates]` (`D = P1 - P2`), summed in the order
    /// of [`GearDynamics::mesh_lambda`] with `P2 = 0`, so that it is the full
    /// model's value at the expanded state to the bit.
    #[inline(always)]
    fn relative_lambda(&self, exc: &MeshExcitation, r: &[f64]) -> (f64, f64) {
        let st = self.w[1];
        let l = ((r[0] - r[2]) + r[4] - exc.te) + st * (r[1] - r[3]);
        let dl = ((r[5] - r[7]) + r[9] - exc.te_rate) + st * (r[6] - r[8]);
        (l, dl)
    }

    /// Writes `dr/dtau` of the reduced state `r` for the excitation `exc`
    /// (the full model's `eval` at the expanded state, reduced: the same
    /// operations in the same order) and returns the slope
    /// `kappa f_hat'(Lambda)` of the elastic mesh term and the damping
    /// coefficient in effect (`dPhi/dLambda` and `dPhi/dLambda'`).
    #[inline(always)]
    pub(crate) fn eval_relative(
        &self,
        exc: &MeshExcitation,
        r: &[f64],
        dr: &mut [f64],
    ) -> (f64, f64) {
        let (l, dl) = self.relative_lambda(exc, r);
        let phi = exc.kappa * self.dead_zone(l) + self.damping(l) * dl;
        dr[..5].copy_from_slice(&r[5..10]);
        for (i, j) in [0, 1, 3, 4].into_iter().enumerate() {
            dr[5 + i] = -self.a[j] * r[i] - self.d[j] * r[5 + i] - self.wm[j] * phi;
        }
        dr[9] = (self.g[2] - self.wm[2] * phi) - (self.g[5] - self.wm[5] * phi);
        let slope = if l.abs() > self.bhat { exc.kappa } else { 0.0 };
        (slope, self.damping(l))
    }
}

impl OdeSystem for GearDynamics {
    fn dim(&self) -> usize {
        STATES
    }

    /// The dimensionless equations of motion (see [`GearDynamics`]).
    #[inline(always)]
    fn rhs(&self, tau: f64, x: &[f64], dx: &mut [f64]) {
        self.rhs_forced(&self.excitation(tau), x, dx);
    }

    /// Analytic Jacobian. `K` depends on time only, so
    /// `d(U_j'')/dU_k = -a_j [j = k] - (m_e / mu_j) w_j kappa f_hat'(Lambda) w_k`
    /// and `d(U_j'')/dU_k' = -d_j [j = k] - (m_e / mu_j) w_j zeta w_k`, with
    /// `f_hat' = 1` outside the backlash and 0 inside (its closed ends
    /// included): one of three constant matrices at each time.
    fn jacobian(&self, tau: f64, x: &[f64], jac: &mut [f64]) -> bool {
        let (l, _) = self.lambda(tau, x);
        let slope = if l.abs() > self.bhat {
            self.kappa(tau)
        } else {
            0.0
        };
        let zeta = self.damping(l);
        jac[..STATES * STATES].fill(0.0);
        for j in 0..DOF {
            jac[j * STATES + DOF + j] = 1.0;
            let row = (DOF + j) * STATES;
            for k in 0..DOF {
                jac[row + k] = -self.wm[j] * slope * self.w[k];
                jac[row + DOF + k] = -self.wm[j] * zeta * self.w[k];
            }
            jac[row + j] -= self.a[j];
            jac[row + DOF + j] -= self.d[j];
        }
        true
    }
}

impl ForcedSystem for GearDynamics {
    type Forcing = MeshExcitation;

    /// The excitation at `tau` ([`GearDynamics::excitation`]).
    #[inline(always)]
    fn forcing(&self, tau: f64) -> MeshExcitation {
        self.excitation(tau)
    }

    /// The dimensionless equations of motion for the excitation `exc`.
    #[inline(always)]
    fn rhs_forced(&self, exc: &MeshExcitation, x: &[f64], dx: &mut [f64]) {
        self.eval(exc, &x[..STATES], &mut dx[..STATES]);
    }
}

// The constants of `sin_cos` (see there), shared with the lane step of
// `super::lanes`.
pub(super) const PIO2_HI: f64 = 1.570_796_326_734_125_6;
pub(super) const PIO2_LO: f64 = 6.077_100_506_506_192e-11;
pub(super) const S1: f64 = -1.666_666_666_666_663_2e-1;
pub(super) const S2: f64 = 8.333_333_333_322_49e-3;
pub(super) const S3: f64 = -1.984_126_982_985_795e-4;
pub(super) const S4: f64 = 2.755_731_370_707_006_8e-6;
pub(super) const S5: f64 = -2.505_076_025_340_686_3e-8;
pub(super) const S6: f64 = 1.589_690_995_211_55e-10;
pub(super) const C1: f64 = 4.166_666_666_666_66e-2;
pub(super) const C2: f64 = -1.388_888_888_887_411e-3;
pub(super) const C3: f64 = 2.480_158_728_947_673e-5;
pub(super) const C4: f64 = -2.755_731_435_139_066_3e-7;
pub(super) const C5: f64 = 2.087_572_321_298_175e-9;
pub(super) const C6: f64 = -1.135_964_755_778_819_5e-11;

/// `(sin x, cos x)` for the transmission-error phase, `|x|` up to about
/// 1e5 rad (here below `2 pi (z1 + 1)`).
///
/// Reduction to `r = x - k pi/2`, `|r| <= pi/4`, with `pi/2` split in two
/// parts (Cody and Waite, *Software Manual for the Elementary Functions*,
/// 1980, ch. 8; the split of fdlibm's `__ieee754_rem_pio2`, exact for
/// `|k| < 2^20`), then fdlibm's minimax polynomials `__kernel_sin` and
/// `__kernel_cos` (Sun Microsystems, 1993; error below 2^-58 on
/// `[-pi/4, pi/4]`), and the quadrant of `k`. Written out because the libm
/// calls took 40 % of an RK4 step; the unit test compares it with
/// `f64::sin_cos`.
#[inline(always)]
pub(super) fn sin_cos(x: f64) -> (f64, f64) {
    let shifted = x * std::f64::consts::FRAC_2_PI + ROUND;
    let kf = shifted - ROUND;
    // Quadrant: the low bits of the rounded integer, read from the mantissa
    // (two's complement also for negative k, since 2^51 is a multiple of 4).
    let quadrant = shifted.to_bits() & 3;
    let r = (x - kf * PIO2_HI) - kf * PIO2_LO;
    let z = r * r;
    let s = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    let c = 1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    match quadrant {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn sin_cos_matches_the_standard_library() {
        let mut worst = 0.0f64;
        for i in 0..200_000 {
            let x = -20.0 + 1234.5 * i as f64 / 200_000.0;
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        }
        assert!(worst < 4e-16, "largest difference {worst:e}");
    }
}
