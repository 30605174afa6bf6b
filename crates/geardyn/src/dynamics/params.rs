use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::geometry::{GearPair, Hand};

/// Sign `s` of the axial component of the mesh projection vector.
///
/// The line of action of a helical pair is inclined by the base helix angle
/// beta_b to the transverse plane; whether the mesh force pushes the pinion
/// toward +z or -z depends on the hand of the helix and the sense of
/// rotation. The projection vector carries `s tan(beta_b)` in its pinion-axial
/// entry and `-s tan(beta_b)` in the gear's. Neither the response of the
/// mesh coordinate nor any energy depends on the sign (the two axial
/// coordinates flip together), only the sign of z1 and z2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AxialSign {
    /// `s = +1`.
    Positive,
    /// `s = -1`.
    Negative,
}

impl AxialSign {
    /// The sign as a number.
    pub fn value(self) -> f64 {
        match self {
            AxialSign::Positive => 1.0,
            AxialSign::Negative => -1.0,
        }
    }

    /// The convention of this crate: a right-handed pinion driven in the
    /// positive sense gives `s = +1`, a left-handed one `s = -1`.
    pub fn from_hand(hand: Hand) -> Self {
        match hand {
            Hand::Right => AxialSign::Positive,
            Hand::Left => AxialSign::Negative,
        }
    }
}

/// How the transmission error enters the dynamic transmission error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TeProjection {
    /// `delta = v . q - e(t) cos(beta_b)`, as the seed paper writes it
    /// (sec. 2, the equation for delta(t)): `e` is read as a normal-plane
    /// error and projected onto the transverse line of action.
    CosBaseHelix,
    /// `delta = v . q - e(t)`: `e` is already a transverse error.
    None,
}

/// Which mesh stiffness the mesh damping `c_m = 2 xi sqrt(k_ref m_e)` takes
/// as `k_ref`. The seed paper writes the formula with "k" and no subscript
/// (NOTES.md, "Dynamics"); the mean is the usual choice (Kahraman and Singh
/// 1990 take the mean mesh stiffness), the minimum a lower bound some
/// authors use.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DampingStiffness {
    /// `k_ref = k_m`, the mean over a pinion revolution (the default).
    #[default]
    Mean,
    /// `k_ref = min K(theta)`.
    Min,
}

/// Where the mesh damping force acts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DampingGap {
    /// `F = K f(delta) + c_m delta_dot` at every `delta`, across the gap
    /// too, as the seed paper writes F (the default; the vector field is
    /// continuous).
    #[default]
    Always,
    /// `F = K f(delta) + c_m delta_dot [|delta| > b]`: no damping while the
    /// teeth are apart, as some backlash models do (e.g. Theodossiades and
    /// Natsiavas 2000). The vector field then jumps by `c_m delta_dot` at
    /// `|delta| = b`; the tangent (Lyapunov) propagation takes the
    /// piecewise Jacobian and omits the saltation term of that jump.
    InContact,
}

/// Stiffness and damping of one bearing, in y and z.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BearingParams {
    /// Stiffness in y, k_y [N/m].
    pub stiffness_y: f64,
    /// Stiffness in z, k_z [N/m].
    pub stiffness_z: f64,
    /// Viscous damping in y, c_y [N s/m].
    pub damping_y: f64,
    /// Viscous damping in z, c_z [N s/m].
    pub damping_z: f64,
}

impl BearingParams {
    /// The seed paper's Table 3 bearing: k = 2.5e7 N/m, c = 1e4 N s/m in y and z.
    pub fn seed_paper() -> Self {
        BearingParams {
            stiffness_y: 2.5e7,
            stiffness_z: 2.5e7,
            damping_y: 1e4,
            damping_z: 1e4,
        }
    }
}

/// Physical parameters of the 6-DOF helical gear model, in SI units.
///
/// What the pair geometry gives (base radii, base helix angle) is copied in
/// by [`DynamicsParams::from_pair`]; the rest is the seed paper's Table 3 or
/// a documented choice (see `shared/seed/NOTES.md`, "Dynamics"). The pinion
/// is gear 1 (driving), the gear is gear 2 (driven).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DynamicsParams {
    /// Pinion mass m1 \[kg\] (Table 3: 9.65 kg).
    pub pinion_mass: f64,
    /// Gear mass m2 \[kg\] (Table 3: 56.92 kg).
    pub gear_mass: f64,
    /// Pinion polar moment of inertia I1 [kg m^2]. The paper gives none; the
    /// default is [`hollow_cylinder_inertia`] between the bore and pitch radii.
    pub pinion_inertia: f64,
    /// Gear polar moment of inertia I2 [kg m^2] (same rule as the pinion).
    pub gear_inertia: f64,
    /// Pinion base radius r_b1 \[m\].
    pub pinion_base_radius: f64,
    /// Gear base radius r_b2 \[m\].
    pub gear_base_radius: f64,
    /// Base helix angle beta_b \[rad\], in [0, pi/2).
    pub base_helix_angle: f64,
    /// Sign of the axial entries of the projection vector.
    pub axial_sign: AxialSign,
    /// Number of pinion teeth z1 (mesh periods per pinion revolution).
    pub pinion_teeth: u32,
    /// Pinion bearing.
    pub pinion_bearing: BearingParams,
    /// Gear bearing.
    pub gear_bearing: BearingParams,
    /// Half backlash b \[m\] (Table 3: 40 um; the text calls b "half of the
    /// backlash", NOTES.md). Zero removes the dead zone.
    pub half_backlash: f64,
    /// Mesh damping ratio xi [-] (Table 3: 0.03); `c_m = 2 xi sqrt(k_ref m_e)`.
    pub damping_ratio: f64,
    /// The stiffness `k_ref` of the mesh damping (default: the mean).
    pub damping_stiffness: DampingStiffness,
    /// Where the mesh damping acts (default: always, across the gap too).
    pub damping_gap: DampingGap,
    /// Mean transmission error e0 \[m\] (not in the paper: 0).
    pub te_mean: f64,
    /// First-harmonic transmission error amplitude e1 \[m\] (Table 3: 10 um).
    pub te_amplitude: f64,
    /// Phase of the transmission error phi1 \[rad\] (not in the paper: 0).
    pub te_phase: f64,
    /// How the transmission error is projected (paper: `CosBaseHelix`).
    pub te_projection: TeProjection,
    /// Load torque T2 on the driven gear [N m]. Default 3500 N m: Table 1
    /// lists 3500 N m on both gears, which cannot be in equilibrium with a
    /// 69/29 ratio, and the paper's FE section applies 3500 N m to the
    /// driven gear (NOTES.md, "Load"). The pinion torque follows from
    /// equilibrium, see [`DynamicsParams::pinion_torque`].
    pub load_torque: f64,
}

/// Polar moment of inertia of a hollow cylinder of mass `mass` \[kg\] between
/// the radii `inner` and `outer` \[m\]: `I = m (r_o^2 + r_i^2) / 2` (any
/// dynamics text, e.g. Meriam and Kraige, *Engineering Mechanics: Dynamics*,
/// Appendix B). For a gear the default takes the bore radius r_int and the
/// pitch radius r: the teeth are replaced by a solid ring up to the pitch
/// circle, a stated assumption since the seed paper gives masses only
/// (NOTES.md, "Inertias are not given").
pub fn hollow_cylinder_inertia(mass: f64, outer: f64, inner: f64) -> f64 {
    0.5 * mass * (outer * outer + inner * inner)
}

impl DynamicsParams {
    /// Parameters for `pair` with the given masses and bearings and the
    /// seed paper's mesh data otherwise: inertias from
    /// [`hollow_cylinder_inertia`] (bore to pitch radius), base radii and
    /// base helix angle from the geometry, axial sign from the pinion's hand,
    /// b = 40 um, xi = 0.03, e0 = 0, e1 = 10 um, phi1 = 0, TE projected with
    /// cos(beta_b), T2 = 3500 N m.
    pub fn from_pair(
        pair: &GearPair,
        pinion_mass: f64,
        gear_mass: f64,
        pinion_bearing: BearingParams,
        gear_bearing: BearingParams,
    ) -> Self {
        let p = &pair.pinion;
        let g = &pair.gear;
        DynamicsParams {
            pinion_mass,
            gear_mass,
            pinion_inertia: hollow_cylinder_inertia(pinion_mass, p.pitch_radius, p.bore_radius),
            gear_inertia: hollow_cylinder_inertia(gear_mass, g.pitch_radius, g.bore_radius),
            pinion_base_radius: p.base_radius,
            gear_base_radius: g.base_radius,
            base_helix_angle: pair.base_helix_angle,
            axial_sign: AxialSign::from_hand(pair.spec.hand),
            pinion_teeth: p.teeth,
            pinion_bearing,
            gear_bearing,
            half_backlash: 40e-6,
            damping_ratio: 0.03,
            damping_stiffness: DampingStiffness::Mean,
            damping_gap: DampingGap::Always,
            te_mean: 0.0,
            te_amplitude: 10e-6,
            te_phase: 0.0,
            te_projection: TeProjection::CosBaseHelix,
            load_torque: 3500.0,
        }
    }

    /// The seed paper's Table 3 for `pair`: m1 = 9.65 kg, m2 = 56.92 kg,
    /// bearings 2.5e7 N/m and 1e4 N s/m, and the defaults of
    /// [`DynamicsParams::from_pair`].
    pub fn seed_paper(pair: &GearPair) -> Self {
        Self::from_pair(
            pair,
            9.65,
            56.92,
            BearingParams::seed_paper(),
            BearingParams::seed_paper(),
        )
    }

    /// Pinion (input) torque T1 = T2 r_b1 / r_b2 [N m]: the torque that
    /// balances the load through a mesh force T2 / r_b2 along the line of
    /// action, so the pair runs at constant nominal speed and the rigid-body
    /// rotation is not accelerated.
    pub fn pinion_torque(&self) -> f64 {
        self.load_torque * self.pinion_base_radius / self.gear_base_radius
    }

    /// Static mesh force along the transverse line of action, F_s = T2 / r_b2 \[N\].
    pub fn static_mesh_force(&self) -> f64 {
        self.load_torque / self.gear_base_radius
    }

    /// Equivalent mass of the torsional mesh mode,
    /// `m_e = I1 I2 / (I1 r_b2^2 + I2 r_b1^2)` \[kg\] (NOTES.md: the paper's
    /// damping formula, corrected to be dimensionally a mass).
    pub fn equivalent_mass(&self) -> f64 {
        let (i1, i2) = (self.pinion_inertia, self.gear_inertia);
        let (r1, r2) = (self.pinion_base_radius, self.gear_base_radius);
        i1 * i2 / (i1 * r2 * r2 + i2 * r1 * r1)
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming the field: masses, inertias, base radii,
    /// bearing stiffnesses must be finite and positive; bearing damping, half
    /// backlash, damping ratio and TE amplitude finite and non-negative; the
    /// base helix angle in [0, pi/2); TE mean, phase and load torque finite;
    /// at least one pinion tooth.
    pub fn validate(&self) -> Result<()> {
        let positive = [
            ("pinion_mass_kg", self.pinion_mass),
            ("gear_mass_kg", self.gear_mass),
            ("pinion_inertia_kg_m2", self.pinion_inertia),
            ("gear_inertia_kg_m2", self.gear_inertia),
            ("pinion_base_radius_m", self.pinion_base_radius),
            ("gear_base_radius_m", self.gear_base_radius),
            (
                "pinion_bearing.stiffness_y_n_per_m",
                self.pinion_bearing.stiffness_y,
            ),
            (
                "pinion_bearing.stiffness_z_n_per_m",
                self.pinion_bearing.stiffness_z,
            ),
            (
                "gear_bearing.stiffness_y_n_per_m",
                self.gear_bearing.stiffness_y,
            ),
            (
                "gear_bearing.stiffness_z_n_per_m",
                self.gear_bearing.stiffness_z,
            ),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(name, v, "must be finite and positive"));
            }
        }
        let non_negative = [
            (
                "pinion_bearing.damping_y_n_s_per_m",
                self.pinion_bearing.damping_y,
            ),
            (
                "pinion_bearing.damping_z_n_s_per_m",
                self.pinion_bearing.damping_z,
            ),
            (
                "gear_bearing.damping_y_n_s_per_m",
                self.gear_bearing.damping_y,
            ),
            (
                "gear_bearing.damping_z_n_s_per_m",
                self.gear_bearing.damping_z,
            ),
            ("half_backlash_m", self.half_backlash),
            ("damping_ratio", self.damping_ratio),
            ("te_amplitude_m", self.te_amplitude),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::invalid(name, v, "must be finite and non-negative"));
            }
        }
        for (name, v) in [
            ("te_mean_m", self.te_mean),
            ("te_phase_rad", self.te_phase),
            ("load_torque_n_m", self.load_torque),
        ] {
            if !v.is_finite() {
                return Err(Error::invalid(name, v, "must be finite"));
            }
        }
        let bb = self.base_helix_angle;
        if !(bb.is_finite() && (0.0..std::f64::consts::FRAC_PI_2).contains(&bb)) {
            return Err(Error::invalid(
                "base_helix_angle_rad",
                bb,
                "must be in [0, pi/2)",
            ));
        }
        if self.pinion_teeth == 0 {
            return Err(Error::invalid(
                "pinion_teeth",
                self.pinion_teeth,
                "must be at least 1",
            ));
        }
        Ok(())
    }
}
