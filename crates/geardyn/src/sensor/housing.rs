//! The transfer path from the bearing forces to a housing acceleration: a
//! linear modal model of the gearbox housing.
//!
//! The housing is a linear structure excited by the four bearing forces
//! `F_j`, `j` = pinion y, pinion z, gear y, gear z (the forces the shafts
//! put on their bearing seats). In modal coordinates `eta_m` (modal
//! superposition of a proportionally damped structure; Ewins, *Modal
//! Testing*, 2nd ed., 2000, sec. 2.3):
//!
//! ```text
//! eta_m'' + 2 zeta_m w_m eta_m' + w_m^2 eta_m = sum_j g_mj F_j(t),    a(t) = sum_m eta_m''(t)
//! ```
//!
//! with `g_mj = phi_m(sensor) phi_m(seat j) / mu_m` the mode's gain from seat
//! `j` to the sensor \[1/kg\] (the mode shapes at the seat and the sensor over
//! the modal mass). The acceleration's frequency response to force `j` is the
//! accelerance (convention `e^{i w t}`)
//!
//! ```text
//! A_j(w) = sum_m g_mj (-w^2) / (w_m^2 - w^2 + 2 i zeta_m w_m w)
//! ```
//!
//! which tends to `sum_m g_mj` (the mass line, a rigid body of mass
//! `1 / sum g`) above the modes and to zero below them (a point on a stiff
//! housing barely accelerates at low frequency). Assumptions: linear,
//! proportionally damped, time-invariant housing; the bearings' own
//! dynamics are in the gear model, the housing does not feed back on the
//! shafts (it is much stiffer and heavier than the bearing springs).

use realfft::num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

use crate::dynamics::{DynamicsParams, Trajectory};
use crate::error::{Error, Result};

/// Number of bearing forces driving the housing: pinion y, pinion z, gear
/// y, gear z.
pub const BEARING_FORCES: usize = 4;

/// Names of the bearing forces, in the order of the gains.
pub const BEARING_FORCE_NAMES: [&str; BEARING_FORCES] =
    ["pinion_y", "pinion_z", "gear_y", "gear_z"];

/// One housing mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HousingMode {
    /// Natural frequency `f_m = w_m / 2 pi` \[Hz\].
    pub frequency_hz: f64,
    /// Modal damping ratio `zeta_m` \[-\].
    pub damping_ratio: f64,
    /// Gains `g_mj` from the bearing forces (pinion y, pinion z, gear y,
    /// gear z) to the sensor \[1/kg\].
    pub gains_per_kg: [f64; BEARING_FORCES],
}

/// The linear modal housing between the bearing seats and the sensor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HousingPath {
    /// The modes.
    pub modes: Vec<HousingMode>,
}

impl Default for HousingPath {
    /// A generic cast gearbox housing with three modes in the band where
    /// gearbox housings have theirs (1 to 10 kHz), 3 to 5 % damping (the
    /// range measured on bolted cast housings) and modal masses of 15 to
    /// 60 kg seen from the seats (gains 1/60 to 1/15 per kg), the pinion's
    /// seat nearer the sensor than the gear's. No particular gearbox is
    /// claimed: a measured housing's modes belong in the scenario's
    /// `[sensor]` table, and `geardyn diagnose` treats the path's gain and
    /// phase at each mesh harmonic as unknown anyway.
    fn default() -> Self {
        HousingPath {
            modes: vec![
                HousingMode {
                    frequency_hz: 1800.0,
                    damping_ratio: 0.04,
                    gains_per_kg: [1.0 / 20.0, 1.0 / 60.0, 1.0 / 40.0, 1.0 / 60.0],
                },
                HousingMode {
                    frequency_hz: 4300.0,
                    damping_ratio: 0.03,
                    gains_per_kg: [1.0 / 15.0, 1.0 / 40.0, 1.0 / 30.0, 1.0 / 50.0],
                },
                HousingMode {
                    frequency_hz: 8200.0,
                    damping_ratio: 0.05,
                    gains_per_kg: [1.0 / 25.0, 1.0 / 30.0, 1.0 / 35.0, 1.0 / 45.0],
                },
            ],
        }
    }
}

impl HousingPath {
    /// Checks the modes: at least one; each frequency finite and positive,
    /// damping ratio in (0, 1), gains finite, not all zero.
    pub fn validate(&self) -> Result<()> {
        if self.modes.is_empty() {
            return Err(Error::invalid(
                "sensor.modes",
                "[] (none)",
                "the housing needs at least one mode",
            ));
        }
        for (i, m) in self.modes.iter().enumerate() {
            if !(m.frequency_hz.is_finite() && m.frequency_hz > 0.0) {
                return Err(Error::invalid(
                    format!("sensor.modes[{i}].frequency_hz"),
                    m.frequency_hz,
                    "must be a positive number of Hz",
                ));
            }
            if !(m.damping_ratio > 0.0 && m.damping_ratio < 1.0) {
                return Err(Error::invalid(
                    format!("sensor.modes[{i}].damping_ratio"),
                    m.damping_ratio,
                    "must be above 0 and below 1 (an underdamped mode)",
                ));
            }
            for (j, g) in m.gains_per_kg.iter().enumerate() {
                if !g.is_finite() {
                    return Err(Error::invalid(
                        format!("sensor.modes[{i}].gain_{}_per_kg", BEARING_FORCE_NAMES[j]),
                        g,
                        "must be a finite number",
                    ));
                }
            }
        }
        if self
            .modes
            .iter()
            .all(|m| m.gains_per_kg.iter().all(|g| *g == 0.0))
        {
            return Err(Error::invalid(
                "sensor.modes[*].gain_*_per_kg",
                0,
                "at least one gain must be non-zero (the sensor would see nothing)",
            ));
        }
        Ok(())
    }

    /// Accelerance `A_j(f)` from each bearing force to the sensor at
    /// frequency `f_hz` \[(m/s^2)/N\] (module documentation).
    pub fn accelerance(&self, f_hz: f64) -> [Complex64; BEARING_FORCES] {
        let w = TAU * f_hz;
        let mut out = [Complex64::new(0.0, 0.0); BEARING_FORCES];
        for m in &self.modes {
            let wm = TAU * m.frequency_hz;
            let h = Complex64::new(-w * w, 0.0)
                / Complex64::new(wm * wm - w * w, 2.0 * m.damping_ratio * wm * w);
            for (o, g) in out.iter_mut().zip(&m.gains_per_kg) {
                *o += h * g;
            }
        }
        out
    }
}

/// The forces the shafts put on their bearing seats at each sample of
/// `traj` \[N\]: `F = k q + c q'` in y and z for the pinion and the gear
/// (the spring-damper bearings of the 6-DOF model; order
/// [`BEARING_FORCE_NAMES`]).
pub fn bearing_forces(params: &DynamicsParams, traj: &Trajectory) -> Vec<[f64; BEARING_FORCES]> {
    let (p, g) = (&params.pinion_bearing, &params.gear_bearing);
    traj.states
        .iter()
        .map(|s| {
            [
                p.stiffness_y * s[0] + p.damping_y * s[6],
                p.stiffness_z * s[1] + p.damping_z * s[7],
                g.stiffness_y * s[3] + g.damping_y * s[9],
                g.stiffness_z * s[4] + g.damping_z * s[10],
            ]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_mode(f: f64, zeta: f64) -> HousingPath {
        HousingPath {
            modes: vec![HousingMode {
                frequency_hz: f,
                damping_ratio: zeta,
                gains_per_kg: [0.5, 0.0, 0.0, 0.0],
            }],
        }
    }

    #[test]
    fn accelerance_of_one_mode_has_its_closed_form_limits() {
        // Single degree of freedom m x'' + c x' + k x = F with g = 1/m:
        // at resonance A = g (-w^2) / (2 i zeta w^2) = i g / (2 zeta), phase +90 deg.
        let h = one_mode(1000.0, 0.05);
        let a = h.accelerance(1000.0)[0];
        assert!((a.norm() - 0.5 / (2.0 * 0.05)).abs() < 1e-12 * a.norm());
        assert!((a.arg() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        // Far above: the mass line +g (a = F / m); far below: -g (w/wm)^2.
        let hi = h.accelerance(1e6)[0];
        assert!((hi.re - 0.5).abs() < 1e-5 && hi.im.abs() < 1e-3);
        let lo = h.accelerance(1.0)[0];
        assert!((lo.re + 0.5 * 1e-6).abs() < 1e-9);
        assert_eq!(h.accelerance(1000.0)[1], Complex64::new(0.0, 0.0));
    }

    #[test]
    fn bad_modes_are_refused_by_name() {
        assert!(HousingPath::default().validate().is_ok());
        let e = one_mode(-1.0, 0.05).validate().unwrap_err().to_string();
        assert!(e.contains("sensor.modes[0].frequency_hz"), "{e}");
        let e = one_mode(100.0, 1.5).validate().unwrap_err().to_string();
        assert!(e.contains("damping_ratio"), "{e}");
        let mut h = one_mode(100.0, 0.1);
        h.modes[0].gains_per_kg = [0.0; 4];
        assert!(h.validate().is_err());
        assert!(HousingPath { modes: vec![] }.validate().is_err());
    }
}
