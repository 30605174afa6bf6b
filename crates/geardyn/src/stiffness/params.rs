use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::stiffness::quadrature::MAX_POINTS;

/// How a slice that is only partly on the active profile counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SliceRule {
    /// A slice is loaded, with its whole width, while the contact point of
    /// its centre line is on the active profiles of both gears (the seed
    /// paper's rule). K then steps by one slice's stiffness whenever a
    /// slice enters or leaves, so the curve converges pointwise only as
    /// `1/N`.
    Centre,
    /// A slice counts with the fraction of its width whose contact line is
    /// on the active profiles, evaluated at the middle of that part: the
    /// midpoint rule for the integral of the stiffness per unit width along
    /// the contact line, with its ends cut exactly at the start and end of
    /// the active profile. Same limit as `Centre` for thin slices, but K
    /// is continuous in the pinion angle (as the contact line of a helical
    /// pair grows and shrinks continuously) and converges as `1/N^2`.
    Clipped,
}

/// Resolution settings of the potential-energy mesh stiffness.
///
/// The defaults are the cheapest settings (in powers of two) at which
/// doubling the slices, the quadrature points and the table resolution,
/// each alone and all together, changes the mean and every sample of K of
/// the seed pair by less than 0.1 % (the convergence test
/// `tests/stiffness_mesh.rs` checks both halves of that statement).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StiffnessParams {
    /// Number of slices N across the common face width (1 for a spur pair
    /// is exact; a helical pair needs enough that the step when one slice
    /// enters or leaves contact is small). Each slice is `b / N` wide and
    /// is represented by its centre line.
    pub slices: usize,
    /// Gauss-Legendre points n on each smooth piece of the tooth (fillet,
    /// and the involute between consecutive table nodes). The quadrature
    /// error is estimated by comparing with 2 n points.
    pub quadrature_points: usize,
    /// Number of intervals of the per-tooth compliance table along the
    /// active profile (evenly spaced in roll distance); the compliance
    /// between nodes is interpolated linearly.
    pub table_intervals: usize,
    /// Number of samples of K per pinion revolution (3600: 0.1 deg).
    pub samples_per_revolution: usize,
    /// How slices at the ends of the contact line count (see [`SliceRule`]).
    pub slice_rule: SliceRule,
    /// Multiply the summed slice stiffness by cos^2(beta_b): the seed
    /// paper's correction for the axial component of the normal force
    /// ("K = k cos^2 beta_b"). Set false for the stiffness along the normal
    /// to the tooth (or to compare with models without it). The coupled
    /// model with the bodies' bending (`CoupledParams::body_bending`, which
    /// models the axial force) ignores it.
    pub axial_correction: bool,
    /// Take a slice's contact line as `dy / cos(beta_b)` long in the Hertz
    /// term, `k_h = pi E dy / (4 (1 - nu^2) cos(beta_b))`, as the seed
    /// paper writes it (true, the default); false takes it as `dy`, the
    /// other reading of that formula (NOTES.md, "Mesh stiffness"). See
    /// [`super::foundation::hertz_compliance`].
    pub hertz_inclined_line: bool,
}

impl Default for StiffnessParams {
    /// 8 slices (clipped rule), 2 Gauss points per piece, 32 table
    /// intervals, 3600 samples, axial correction on.
    ///
    /// On the seed pair, doubling each from these values changes the mean
    /// and every sample of K by at most 8.1e-4 (slices), 1.5e-4 (quadrature
    /// points), 2.5e-4 (table) and 4.3e-4 (all three at once), while halving
    /// any one of them gives a change above 1e-3 on doubling back (3.1e-3,
    /// 1.4e-3, 1.2e-3). With [`SliceRule::Centre`] the same pointwise
    /// criterion needs 768 slices (512 give 1.1e-3: the steps of single
    /// slices), about 100 times the assembly cost; both rules converge to
    /// the same mean (1.341e9 N/m on the seed pair).
    fn default() -> Self {
        StiffnessParams {
            slices: 8,
            quadrature_points: 2,
            table_intervals: 32,
            samples_per_revolution: 3600,
            slice_rule: SliceRule::Clipped,
            axial_correction: true,
            hertz_inclined_line: true,
        }
    }
}

impl StiffnessParams {
    /// Checks the ranges; `pinion_teeth` sets the least number of samples
    /// (two per mesh period).
    pub fn validate(&self, pinion_teeth: u32) -> Result<()> {
        if !(1..=1_000_000).contains(&self.slices) {
            return Err(Error::invalid(
                "stiffness.slices",
                self.slices,
                "must be between 1 and 1000000",
            ));
        }
        if self.quadrature_points == 0 || 2 * self.quadrature_points > MAX_POINTS {
            return Err(Error::invalid(
                "stiffness.quadrature_points",
                self.quadrature_points,
                format!("must be between 1 and {}", MAX_POINTS / 2),
            ));
        }
        if !(2..=100_000).contains(&self.table_intervals) {
            return Err(Error::invalid(
                "stiffness.table_intervals",
                self.table_intervals,
                "must be between 2 and 100000",
            ));
        }
        let least = 2 * pinion_teeth as usize;
        if self.samples_per_revolution < least || self.samples_per_revolution > 100_000_000 {
            return Err(Error::invalid(
                "stiffness.samples_per_revolution",
                self.samples_per_revolution,
                format!("must be at least {least} (two per mesh period) and at most 100000000"),
            ));
        }
        Ok(())
    }
}
