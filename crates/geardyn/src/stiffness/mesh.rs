//! Mesh stiffness of a helical (or spur) pair by slices along the face width.

use std::f64::consts::TAU;

use serde::Serialize;

use super::curve::MeshStiffness;
use super::foundation::hertz_compliance;
use super::params::{SliceRule, StiffnessParams};
use super::tooth::ComplianceTable;
use crate::error::{Error, Result};
use crate::geometry::{GearPair, Which};

/// One tooth pair in contact at one pinion angle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ToothPairContact {
    /// Index of the pinion tooth (0 is the tooth whose front face enters
    /// contact at pinion angle 0; the index grows in the order of engagement).
    pub pinion_tooth: u32,
    /// Index of the gear tooth it meshes with (gear tooth 0 meets pinion
    /// tooth 0 at angle 0, in the order of engagement).
    pub gear_tooth: u32,
    /// Stiffness of this tooth pair, the sum over its loaded slices, with
    /// the axial correction when it is on [N/m].
    pub stiffness: f64,
    /// Number of its slices on the active profiles of both gears.
    pub slices_in_contact: u32,
}

/// One loaded slice of one tooth pair, as [`MeshModel::compute_with_slices`]
/// passes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliceContact {
    /// Pinion tooth index (as [`ToothPairContact::pinion_tooth`]).
    pub pinion_tooth: u32,
    /// Gear tooth index (as [`ToothPairContact::gear_tooth`]).
    pub gear_tooth: u32,
    /// Slice index `k` (0 at the front face of the common width).
    pub slice: usize,
    /// Position of the contact on the pinion's compliance table, in node
    /// units (`0` at the pinion's start of active profile, `table_intervals`
    /// at its tip): roll distance `rho_1 = rho_SAP,1 + node * step_1`.
    pub node: f64,
    /// The same contact on the gear's table: `table_intervals - node`.
    pub gear_node: f64,
}

/// Mesh stiffness over one pinion revolution with what produced it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshStiffnessResult {
    /// K at the evenly spaced pinion angles, with the number of tooth pairs in contact.
    pub curve: MeshStiffness,
    /// The settings used.
    pub params: StiffnessParams,
    /// Largest relative quadrature error estimate (n against 2n points) of
    /// the tooth compliances of both gears.
    pub quadrature_error: f64,
    contacts: Vec<ToothPairContact>,
    offsets: Vec<usize>,
}

impl MeshStiffnessResult {
    /// The tooth pairs in contact at sample `i` with their stiffness; their
    /// stiffnesses add up to `curve.values[i]`.
    pub fn contacts(&self, i: usize) -> &[ToothPairContact] {
        &self.contacts[self.offsets[i]..self.offsets[i + 1]]
    }

    /// The fraction of K carried by each tooth pair in contact at sample `i`,
    /// as `(pinion tooth, gear tooth, fraction)`; the fractions add up to 1
    /// (the pairs deflect together along the line of action, so the load
    /// divides in proportion to their stiffness).
    pub fn shares(&self, i: usize) -> impl Iterator<Item = (u32, u32, f64)> + '_ {
        let k = self.curve.values[i];
        self.contacts(i)
            .iter()
            .map(move |c| (c.pinion_tooth, c.gear_tooth, c.stiffness / k))
    }

    /// The share of pinion tooth `tooth` in K at every sample [N/m] (0
    /// where it is out of contact).
    pub fn tooth_stiffness(&self, tooth: u32) -> Vec<f64> {
        (0..self.curve.len())
            .map(|i| {
                self.contacts(i)
                    .iter()
                    .filter(|c| c.pinion_tooth == tooth)
                    .map(|c| c.stiffness)
                    .sum()
            })
            .collect()
    }

    /// Mean K over the revolution [N/m].
    pub fn mean(&self) -> f64 {
        self.curve.mean()
    }

    /// Smallest sample of K [N/m].
    pub fn min(&self) -> f64 {
        self.curve.min()
    }

    /// Largest sample of K [N/m].
    pub fn max(&self) -> f64 {
        self.curve.max()
    }
}

impl std::fmt::Display for MeshStiffnessResult {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let p = &self.curve.pairs_in_contact;
        let (lo, hi) = (
            p.iter().min().copied().unwrap_or(0),
            p.iter().max().copied().unwrap_or(0),
        );
        write!(
            f,
            "mesh stiffness over one pinion revolution ({} samples): mean {:.4e} N/m, min {:.4e} N/m, max {:.4e} N/m, {lo} to {hi} tooth pairs in contact; {} slices ({:?}), {} Gauss points, {} table intervals, axial correction {}, quadrature error estimate {:.1e}",
            self.curve.len(),
            self.mean(),
            self.min(),
            self.max(),
            self.params.slices,
            self.params.slice_rule,
            self.params.quadrature_points,
            self.params.table_intervals,
            if self.params.axial_correction { "on" } else { "off" },
            self.quadrature_error
        )
    }
}

/// The precomputed mesh of a gear pair: one compliance table per gear and
/// the slice kinematics; evaluating K at an angle then costs one table
/// lookup per loaded slice.
///
/// Model (seed paper, stiffness section; NOTES.md):
/// - the common face width `b` is cut into `N` slices of width `dz = b/N`,
///   slice `j` represented by its centre `z_j = (j + 1/2) dz`;
/// - each slice is a spur pair with the transverse profile, turned by its
///   helix phase: at pinion angle `theta` the contact point of slice `j`
///   of the tooth pair with mesh index `n` lies at the roll distance
///   `s = r_b1 theta + z_j tan(beta_b) - n p_bt` past the pinion's start of
///   active profile along the line of action (so the roll angle of the
///   slice is `theta + z_j tan(beta_b) / r_b1`); the hand of the helix only
///   shifts the origin of `theta` and is not modelled;
/// - the slice carries load while `0 <= s <= g_alpha`, the contact point
///   being then on the active profiles of both gears (pinion between its
///   SAP and tip; gear between its SAP and tip, at `g_alpha - s` past its
///   SAP); a slice that straddles an end of the active profile counts by
///   [`StiffnessParams::slice_rule`] (its centre only, as the paper, or the
///   fraction of its width inside);
/// - its stiffness is `dz / (c_1(s) + c_2(g_alpha - s) + c_h)`, the two
///   tooth compliances (bending, shear, axial, fillet foundation per unit
///   width, [`ComplianceTable`]) and the Hertzian one in series
///   ([`hertz_compliance`]);
/// - K is the sum over slices and tooth pairs (in parallel), times
///   `cos^2(beta_b)` when [`StiffnessParams::axial_correction`] is on.
///
/// Assumptions: slices independent of each other (no shear coupling
/// between neighbours, which the paper names as the reason for its slight
/// underestimate), load shared in proportion to stiffness (no transmission
/// error, no tip relief), rigid gear bodies beyond the fillet foundation,
/// no friction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshModel {
    pinion: ComplianceTable,
    gear: ComplianceTable,
    /// Pair compliance per unit width at the pinion's nodes:
    /// `c_1[i] + c_2[n - i] + c_h` (linear interpolation of this equals the
    /// sum of the interpolated parts, so the healthy fast path and
    /// [`MeshModel::compute_with`] agree).
    combined: Vec<f64>,
    hertz: f64,
    pinion_teeth: u32,
    gear_teeth: u32,
    base_radius_pinion: f64,
    base_pitch: f64,
    path: f64,
    lead: f64,
    face_width: f64,
    correction: f64,
    params: StiffnessParams,
}

impl MeshModel {
    /// Builds the tooth compliance tables of both gears of `pair`.
    pub fn new(pair: &GearPair, params: &StiffnessParams) -> Result<Self> {
        params.validate(pair.pinion.teeth)?;
        let pinion = ComplianceTable::healthy(pair, Which::Pinion, params)?;
        let gear = ComplianceTable::healthy(pair, Which::Gear, params)?;
        Self::from_tables(pair, params, pinion, gear)
    }

    /// A model from tables built elsewhere (the same `params` resolution).
    pub fn from_tables(
        pair: &GearPair,
        params: &StiffnessParams,
        pinion: ComplianceTable,
        gear: ComplianceTable,
    ) -> Result<Self> {
        params.validate(pair.pinion.teeth)?;
        if pinion.len() != params.table_intervals + 1 || gear.len() != params.table_intervals + 1 {
            return Err(Error::invalid(
                "stiffness.table_intervals",
                params.table_intervals,
                format!(
                    "must match the tables given ({} and {} nodes)",
                    pinion.len(),
                    gear.len()
                ),
            ));
        }
        let beta_b = pair.base_helix_angle;
        // The contact line dy / cos(beta_b) or dy (StiffnessParams::hertz_inclined_line).
        let line_angle = if params.hertz_inclined_line {
            beta_b
        } else {
            0.0
        };
        let hertz = hertz_compliance(&pair.spec.material, line_angle);
        let n = params.table_intervals;
        let combined = (0..=n)
            .map(|i| {
                pinion.total_at_node_coordinate(i as f64)
                    + gear.total_at_node_coordinate((n - i) as f64)
                    + hertz
            })
            .collect();
        Ok(MeshModel {
            combined,
            hertz,
            pinion_teeth: pair.pinion.teeth,
            gear_teeth: pair.gear.teeth,
            base_radius_pinion: pair.pinion.base_radius,
            base_pitch: pair.transverse_base_pitch,
            path: pair.path_of_contact,
            lead: beta_b.tan(),
            face_width: pair.common_face_width,
            correction: if params.axial_correction {
                beta_b.cos().powi(2)
            } else {
                1.0
            },
            params: *params,
            pinion,
            gear,
        })
    }

    /// The pinion's tooth compliance table.
    pub fn pinion_table(&self) -> &ComplianceTable {
        &self.pinion
    }

    /// The gear's tooth compliance table.
    pub fn gear_table(&self) -> &ComplianceTable {
        &self.gear
    }

    /// The settings.
    pub fn params(&self) -> &StiffnessParams {
        &self.params
    }

    /// Hertzian compliance per unit face width [m^2/N].
    pub fn hertz_compliance(&self) -> f64 {
        self.hertz
    }

    /// Stiffness per unit face width [N/m^2] of one spur slice pair with its
    /// contact at roll distance `s` \[m\] past the pinion SAP (in
    /// `[0, g_alpha]`), without the axial correction:
    /// `1 / (c_1 + c_2 + c_h)`.
    pub fn slice_stiffness_per_width(&self, s: f64) -> f64 {
        1.0 / lerp(
            &self.combined,
            s / self.path * self.params.table_intervals as f64,
        )
    }

    /// Length of the path of contact g_alpha \[m\].
    pub fn path_of_contact(&self) -> f64 {
        self.path
    }

    /// Calls `visit(mesh_index, stiffness, slices)` for every tooth pair in
    /// contact at pinion angle `theta`; `compliance(mesh_index, slice, u)`
    /// is the pair's total compliance per unit width (both teeth and Hertz)
    /// of that slice at the table coordinate `u` (`u = s / g_alpha *
    /// intervals`, the pinion's node coordinate).
    #[inline]
    fn for_each_pair(
        &self,
        theta: f64,
        compliance: &impl Fn(i64, usize, f64) -> f64,
        mut visit: impl FnMut(i64, f64, u32),
    ) {
        let n_sl = self.params.slices;
        let last = (n_sl - 1) as f64;
        let dz = self.face_width / n_sl as f64;
        let ds = dz * self.lead; // roll distance between neighbouring slices
        let g = self.path;
        let scale = self.params.table_intervals as f64 / g; // table nodes per metre of roll
        let x = self.base_radius_pinion * theta;
        let spread = self.face_width * self.lead;
        let first = ((x - g) / self.base_pitch).ceil() as i64;
        let last_n = ((x + spread) / self.base_pitch).floor() as i64;
        for n in first..=last_n {
            let s0 = x - n as f64 * self.base_pitch; // contact at the front face (z = 0)
            let slice_k = |k: usize, s: f64| 1.0 / compliance(n, k, s * scale);
            let mut sum = 0.0;
            let count;
            if ds <= 0.0 {
                // Spur: every slice at the same roll position.
                if !(0.0..=g).contains(&s0) {
                    continue;
                }
                for k in 0..n_sl {
                    sum += slice_k(k, s0);
                }
                count = n_sl as u32;
            } else {
                match self.params.slice_rule {
                    SliceRule::Centre => {
                        let lo = (-s0 / ds - 0.5).ceil().max(0.0);
                        let hi = ((g - s0) / ds - 0.5).floor().min(last);
                        if hi < lo {
                            continue;
                        }
                        let (lo, hi) = (lo as usize, hi as usize);
                        for k in lo..=hi {
                            sum += slice_k(k, s0 + (k as f64 + 0.5) * ds);
                        }
                        count = (hi - lo + 1) as u32;
                    }
                    SliceRule::Clipped => {
                        // Slice k covers s in [s0 + k ds, s0 + (k + 1) ds].
                        let lo = (-s0 / ds).floor().max(0.0);
                        let hi = ((g - s0) / ds).ceil() - 1.0;
                        let hi = hi.min(last);
                        if hi < lo {
                            continue;
                        }
                        let (lo, hi) = (lo as usize, hi as usize);
                        for k in lo..=hi {
                            let a = s0 + k as f64 * ds;
                            let b = a + ds;
                            if a >= 0.0 && b <= g {
                                sum += slice_k(k, a + 0.5 * ds);
                            } else {
                                let (ca, cb) = (a.max(0.0), b.min(g));
                                if cb > ca {
                                    sum += (cb - ca) / ds * slice_k(k, 0.5 * (ca + cb));
                                }
                            }
                        }
                        count = (hi - lo + 1) as u32;
                    }
                }
            }
            visit(n, sum * dz * self.correction, count);
        }
    }

    /// Calls `visit(mesh_index, slice, u, fraction)` for every loaded slice
    /// at pinion angle `theta`: the same slices, table coordinates `u` and
    /// width fractions (1 for a whole slice, less for one cut by the
    /// [`SliceRule::Clipped`] rule at an end of the path of contact) that
    /// [`MeshModel::stiffness_at`] sums, so that
    /// `K = correction sum fraction dz / c(u)` (checked by a test); the
    /// coupled model solves its load sharing over these slices.
    pub(crate) fn for_each_slice(&self, theta: f64, mut visit: impl FnMut(i64, usize, f64, f64)) {
        let n_sl = self.params.slices;
        let last = (n_sl - 1) as f64;
        let dz = self.face_width / n_sl as f64;
        let ds = dz * self.lead;
        let g = self.path;
        let scale = self.params.table_intervals as f64 / g;
        let x = self.base_radius_pinion * theta;
        let spread = self.face_width * self.lead;
        let first = ((x - g) / self.base_pitch).ceil() as i64;
        let last_n = ((x + spread) / self.base_pitch).floor() as i64;
        for n in first..=last_n {
            let s0 = x - n as f64 * self.base_pitch;
            if ds <= 0.0 {
                if !(0.0..=g).contains(&s0) {
                    continue;
                }
                for k in 0..n_sl {
                    visit(n, k, s0 * scale, 1.0);
                }
                continue;
            }
            match self.params.slice_rule {
                SliceRule::Centre => {
                    let lo = (-s0 / ds - 0.5).ceil().max(0.0);
                    let hi = ((g - s0) / ds - 0.5).floor().min(last);
                    if hi < lo {
                        continue;
                    }
                    for k in lo as usize..=hi as usize {
                        visit(n, k, (s0 + (k as f64 + 0.5) * ds) * scale, 1.0);
                    }
                }
                SliceRule::Clipped => {
                    let lo = (-s0 / ds).floor().max(0.0);
                    let hi = (((g - s0) / ds).ceil() - 1.0).min(last);
                    if hi < lo {
                        continue;
                    }
                    for k in lo as usize..=hi as usize {
                        let a = s0 + k as f64 * ds;
                        let b = a + ds;
                        if a >= 0.0 && b <= g {
                            visit(n, k, (a + 0.5 * ds) * scale, 1.0);
                        } else {
                            let (ca, cb) = (a.max(0.0), b.min(g));
                            if cb > ca {
                                visit(n, k, 0.5 * (ca + cb) * scale, (cb - ca) / ds);
                            }
                        }
                    }
                }
            }
        }
    }

    /// Base radius of the pinion r_b1 \[m\].
    pub fn pinion_base_radius(&self) -> f64 {
        self.base_radius_pinion
    }

    /// Transverse base pitch p_bt \[m\].
    pub fn base_pitch(&self) -> f64 {
        self.base_pitch
    }

    /// The axial correction factor applied to K (`cos^2(beta_b)` or 1).
    pub fn correction(&self) -> f64 {
        self.correction
    }

    /// K at pinion angle `theta` \[rad\] (any real value), the healthy pair \[N/m\].
    pub fn stiffness_at(&self, theta: f64) -> f64 {
        let mut k = 0.0;
        let c = |_: i64, _: usize, u: f64| lerp(&self.combined, u);
        self.for_each_pair(theta, &c, |_, s, _| k += s);
        k
    }

    /// K over one pinion revolution at `params.samples_per_revolution`
    /// angles, with the pairs in contact and each pair's share.
    pub fn compute(&self) -> Result<MeshStiffnessResult> {
        self.assemble(|_: i64, _: usize, u: f64| lerp(&self.combined, u))
    }

    /// As [`MeshModel::compute`], with the pinion tooth compliance of each
    /// (pinion tooth, slice) given by `pinion_table`: the hook for a damaged
    /// pinion tooth (return the healthy table, [`MeshModel::pinion_table`],
    /// for the others). The tables must have the model's resolution
    /// (`table_intervals`); a table of another length is an error.
    pub fn compute_with<'a>(
        &'a self,
        pinion_table: impl Fn(u32, usize) -> &'a ComplianceTable,
    ) -> Result<MeshStiffnessResult> {
        let n = self.params.table_intervals as f64;
        let bad = std::cell::Cell::new(None);
        let c = |m: i64, k: usize, u: f64| {
            let t = m.rem_euclid(self.pinion_teeth as i64) as u32;
            let p = pinion_table(t, k);
            if p.len() != self.pinion.len() {
                bad.set(Some((t, k, p.len())));
            }
            p.total_at_node_coordinate(u) + self.gear.total_at_node_coordinate(n - u) + self.hertz
        };
        let r = self.assemble(c)?;
        if let Some((t, k, len)) = bad.get() {
            return Err(Error::invalid(
                format!("compliance table of pinion tooth {t}, slice {k}"),
                format!("{len} nodes"),
                format!(
                    "must have the model's {} nodes (table_intervals + 1)",
                    self.pinion.len()
                ),
            ));
        }
        Ok(r)
    }

    /// As [`MeshModel::compute`], with the pair compliance per unit width
    /// [m^2/N] of every loaded slice given by `compliance(contact)`: the
    /// general hook for faults on either gear (a fault changes the tooth
    /// compliances of its slices, or removes the contact, for which
    /// `f64::INFINITY` gives the slice zero stiffness). The healthy value is
    /// [`MeshModel::healthy_pair_compliance`]`(contact.node)`.
    pub fn compute_with_slices(
        &self,
        compliance: impl Fn(&SliceContact) -> f64,
    ) -> Result<MeshStiffnessResult> {
        let n = self.params.table_intervals as f64;
        let c = |m: i64, k: usize, u: f64| {
            compliance(&SliceContact {
                pinion_tooth: m.rem_euclid(self.pinion_teeth as i64) as u32,
                gear_tooth: m.rem_euclid(self.gear_teeth as i64) as u32,
                slice: k,
                node: u,
                gear_node: n - u,
            })
        };
        self.assemble(c)
    }

    /// Healthy pair compliance per unit width [m^2/N] (both teeth and
    /// Hertz) at the pinion table coordinate `node` (see [`SliceContact`]).
    #[inline]
    pub fn healthy_pair_compliance(&self, node: f64) -> f64 {
        lerp(&self.combined, node)
    }

    /// Axial position of the centre of slice `k` from the front face of the
    /// common face width \[m\]: `(k + 1/2) b / N`.
    pub fn slice_centre(&self, k: usize) -> f64 {
        (k as f64 + 0.5) * self.face_width / self.params.slices as f64
    }

    /// `tan(beta_b)`: the roll distance the contact moves per metre along
    /// the face width (0 for a spur pair).
    pub fn lead(&self) -> f64 {
        self.lead
    }

    /// Common (contacting) face width b \[m\].
    pub fn face_width(&self) -> f64 {
        self.face_width
    }

    /// Numbers of teeth (pinion, gear).
    pub fn teeth(&self) -> (u32, u32) {
        (self.pinion_teeth, self.gear_teeth)
    }

    fn assemble(&self, compliance: impl Fn(i64, usize, f64) -> f64) -> Result<MeshStiffnessResult> {
        let n = self.params.samples_per_revolution;
        let mut values = Vec::with_capacity(n);
        let mut pairs = Vec::with_capacity(n);
        let mut contacts = Vec::with_capacity(n * 4);
        let mut offsets = Vec::with_capacity(n + 1);
        offsets.push(0);
        for i in 0..n {
            let theta = TAU * i as f64 / n as f64;
            let mut k = 0.0;
            let before = contacts.len();
            self.for_each_pair(theta, &compliance, |m, s, slices| {
                k += s;
                contacts.push(ToothPairContact {
                    pinion_tooth: m.rem_euclid(self.pinion_teeth as i64) as u32,
                    gear_tooth: m.rem_euclid(self.gear_teeth as i64) as u32,
                    stiffness: s,
                    slices_in_contact: slices,
                });
            });
            values.push(k);
            pairs.push((contacts.len() - before).min(u8::MAX as usize) as u8);
            offsets.push(contacts.len());
        }
        let curve = MeshStiffness::new(values, pairs, self.pinion_teeth)?;
        Ok(MeshStiffnessResult {
            curve,
            params: self.params,
            quadrature_error: self
                .pinion
                .quadrature_error()
                .max(self.gear.quadrature_error()),
            contacts,
            offsets,
        })
    }
}

/// Linear interpolation in a table with nodes at the integers, clamped.
#[inline(always)]
fn lerp(t: &[f64], u: f64) -> f64 {
    let last = t.len() - 1;
    let u = u.clamp(0.0, last as f64);
    let i = (u as usize).min(last - 1);
    let w = u - i as f64;
    t[i] + w * (t[i + 1] - t[i])
}

/// The healthy mesh stiffness of `pair` over one pinion revolution:
/// [`MeshModel::new`] then [`MeshModel::compute`].
pub fn mesh_stiffness(pair: &GearPair, params: &StiffnessParams) -> Result<MeshStiffnessResult> {
    MeshModel::new(pair, params)?.compute()
}
