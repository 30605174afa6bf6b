//! The 2D (plane-strain) finite element model of a meshing gear pair.

use std::f64::consts::PI;

use serde::Serialize;

use super::dat::{find_contact_force, find_table, parse_contact_forces, parse_dat};
use super::deck::{ContactPair, FaceSet, Motion, PlaneStrainDeck};
use super::geo::GeoScript;
use super::inp::Mesh2d;
use crate::error::{Error, Result};
use crate::geometry::{involute, GearPair, Which};
use crate::profile::ToothProfile;

/// Settings of the 2D finite element mesh-stiffness model.
///
/// Sizes scale with the normal module `m_n` in [`Fe2dParams::for_pair`];
/// [`Fe2dParams::refined`] divides every element size by a factor (the
/// mesh-convergence study).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fe2dParams {
    /// Teeth modelled on each side beyond the ones that can carry load
    /// (default 2: with a transverse contact ratio below 2 the model then
    /// has 6 teeth on each gear, and contact surfaces on the 4 pairs that
    /// can touch, the loaded ones and one on each side).
    pub extra_teeth: usize,
    /// Element size on the tooth outlines \[m\] (default m_n / 10).
    pub tooth_size: f64,
    /// Element size at the contact points \[m\] (default m_n / 70 = 0.1 mm for
    /// the seed pair, a third of its Hertzian half width, about 0.3 mm at
    /// its load; on the seed pair, refining every size by sqrt 2 from twice
    /// the defaults changed the stiffness by 0.10 %).
    pub contact_size: f64,
    /// Radius of the zone of size `contact_size` around each contact point
    /// \[m\] (default m_n / 7); the size then grows linearly to `tooth_size`
    /// over four times that distance.
    pub contact_zone: f64,
    /// Element size at the bore and the sector cuts \[m\] (default m_n).
    pub body_size: f64,
    /// Pinion torque of the higher load level [N m] (positive: the pinion
    /// drives counter-clockwise). Default: the seed paper's FE load, 3500
    /// N m on the driven gear, carried to the pinion by z1 / z2.
    pub torque: f64,
    /// The lower load level as a fraction of the higher one (default 0.5):
    /// the stiffness is the secant between the two, which removes the
    /// rigid-body rotation that closes any initial gap.
    pub low_load_fraction: f64,
    /// Penalty stiffness of the contact [Pa/m] (default 50 E / contact_size;
    /// its compliance is below 0.1 % of the mesh compliance).
    pub penalty: f64,
    /// Points on each spline of the outline (fillet, involute) (default 40).
    pub spline_points: usize,
    /// Estimate of the stiffness per unit width of one tooth pair [N/m^2]
    /// used to choose the prescribed rotation that gives about `torque`
    /// (default 1.4e10, the order of ISO 6336 c'; the actual torque is
    /// reported).
    pub stiffness_estimate: f64,
    /// Also refine at the tip corners that can touch outside the path of
    /// contact (default off): the pinion's tip corner of the pair that has
    /// just left the path and the gear's tip corner of the pair about to
    /// enter it, each with the nearest point of the mating drive flank
    /// ([`Fe2dModel::corner_points`]), get the zone of `contact_size` that
    /// the contact points on the path have. The load-extended contact
    /// happens there, away from the path points (clamped to the path's
    /// ends) by the corner's travel along its tip circle.
    pub refine_corners: bool,
}

impl Fe2dParams {
    /// Default settings for `pair` (sizes from its normal module).
    pub fn for_pair(pair: &GearPair) -> Fe2dParams {
        let mn = pair.spec.normal_module;
        let contact_size = mn / 70.0;
        let z1 = pair.pinion.teeth as f64;
        let z2 = pair.gear.teeth as f64;
        Fe2dParams {
            extra_teeth: 2,
            tooth_size: mn / 10.0,
            contact_size,
            contact_zone: mn / 7.0,
            body_size: mn,
            torque: 3500.0 * z1 / z2,
            low_load_fraction: 0.5,
            penalty: 50.0 * pair.spec.material.youngs_modulus / contact_size,
            spline_points: 40,
            stiffness_estimate: 1.4e10,
            refine_corners: false,
        }
    }

    /// The same settings with every element size divided by `factor`
    /// (the penalty scales with the contact size to keep its share).
    pub fn refined(&self, factor: f64) -> Fe2dParams {
        Fe2dParams {
            tooth_size: self.tooth_size / factor,
            contact_size: self.contact_size / factor,
            body_size: self.body_size / factor,
            penalty: self.penalty * factor,
            ..*self
        }
    }

    /// Checks the ranges.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming the field.
    pub fn validate(&self) -> Result<()> {
        check_sizes(
            &[
                ("fe.tooth_size_mm", self.tooth_size),
                ("fe.contact_size_mm", self.contact_size),
                ("fe.contact_zone_mm", self.contact_zone),
                ("fe.body_size_mm", self.body_size),
            ],
            ("contact", self.contact_size),
            self.tooth_size,
            self.body_size,
        )?;
        check_load_and_contact(
            self.torque,
            self.low_load_fraction,
            self.penalty,
            self.spline_points,
            self.stiffness_estimate,
        )?;
        if self.extra_teeth > 20 {
            return Err(Error::invalid(
                "fe.extra_teeth",
                self.extra_teeth,
                "must be at most 20",
            ));
        }
        Ok(())
    }
}

/// The element sizes of an FE model: each a positive length, and growing
/// from the finest (`finest`: its name in the message and size) to the
/// teeth (`tooth`) to the body (`body`). Shared by the 2D and 3D settings.
pub(super) fn check_sizes(
    sizes: &[(&str, f64)],
    (finest_name, finest): (&str, f64),
    tooth: f64,
    body: f64,
) -> Result<()> {
    for &(name, v) in sizes {
        if !(v > 0.0 && v.is_finite()) {
            return Err(Error::invalid(name, v * 1e3, "must be a positive length"));
        }
    }
    if finest > tooth || tooth > body {
        return Err(Error::invalid(
            "fe.tooth_size_mm",
            tooth * 1e3,
            format!(
                "sizes must grow from the {finest_name} ({} mm) to the teeth to the body ({} mm)",
                finest * 1e3,
                body * 1e3
            ),
        ));
    }
    Ok(())
}

/// The load steps and contact settings shared by the 2D and 3D models:
/// the pinion torque \[N m\], the low load step's fraction of it, the
/// contact penalty \[Pa/m\], the spline points of the outline and the
/// stiffness estimate that sets the prescribed hub angles \[N/m^2\].
pub(super) fn check_load_and_contact(
    torque: f64,
    low_load_fraction: f64,
    penalty: f64,
    spline_points: usize,
    stiffness_estimate: f64,
) -> Result<()> {
    if !(torque.is_finite() && torque > 0.0) {
        return Err(Error::invalid(
            "fe.torque_nm",
            torque,
            "must be positive (the pinion drives)",
        ));
    }
    if !(low_load_fraction > 0.0 && low_load_fraction < 1.0) {
        return Err(Error::invalid(
            "fe.low_load_fraction",
            low_load_fraction,
            "must be in (0, 1)",
        ));
    }
    if !(penalty > 0.0 && penalty.is_finite()) {
        return Err(Error::invalid(
            "fe.contact_penalty_pa_per_m",
            penalty,
            "must be positive",
        ));
    }
    if !(4..=10_000).contains(&spline_points) {
        return Err(Error::invalid(
            "fe.spline_points",
            spline_points,
            "must be between 4 and 10000",
        ));
    }
    if !(stiffness_estimate > 0.0 && stiffness_estimate.is_finite()) {
        return Err(Error::invalid(
            "fe.stiffness_estimate",
            stiffness_estimate,
            "must be positive",
        ));
    }
    Ok(())
}

/// A tooth pair at one mesh position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PairPosition {
    /// Pinion tooth index k (0 entered contact at theta = 0; k > 0 entered
    /// k base pitches earlier). It meshes with gear tooth -k.
    pub pinion_tooth: i32,
    /// Roll distance s of its contact point past the pinion's start of
    /// active profile, along the line of action \[m\]: `s = r_b1 theta + k p_bt`.
    pub roll_distance: f64,
    /// Whether the contact point is on both active profiles, `0 <= s <= g_alpha`.
    pub in_contact: bool,
    /// The theoretical contact point (on the line of action, extended past
    /// the path of contact when not in contact) \[m\], global frame.
    pub point: [f64; 2],
}

/// The kinematics of one mesh position of the 2D model.
///
/// Frame: pinion centre at the origin, gear centre at `(0, a_w)`; the
/// pinion turns counter-clockwise and drives with the flanks on the
/// counter-clockwise side of its teeth (the left flanks of
/// [`ToothProfile`], x < 0), which push the left flanks of the gear's
/// teeth. The line of action runs from the pinion's base tangent point
/// `T1 = r_b1 (sin alpha_wt, cos alpha_wt)` in the direction
/// `u = (-cos alpha_wt, sin alpha_wt)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshPosition {
    /// Pinion angle within the mesh period \[rad\], `0 <= theta < 2 pi / z1`:
    /// tooth 0 is at the pinion's start of active profile at theta = 0.
    pub theta: f64,
    /// Rotation of the pinion's tooth 0 centre line from the +y axis
    /// (counter-clockwise) \[rad\].
    pub pinion_rotation: f64,
    /// Rotation of the gear: its tooth 0 centre line points along the
    /// direction at angle `pi + gear_rotation` from +y \[rad\].
    pub gear_rotation: f64,
    /// The tooth pairs that can touch (one beyond the loaded ones on each side).
    pub pairs: Vec<PairPosition>,
}

impl MeshPosition {
    /// Number of tooth pairs in theoretical contact.
    pub fn pairs_in_contact(&self) -> usize {
        self.pairs.iter().filter(|p| p.in_contact).count()
    }
}

/// Polar angle of `(dx, dy)` measured counter-clockwise from +y.
fn polar_from_y(dx: f64, dy: f64) -> f64 {
    (-dx).atan2(dy)
}

/// Half angle of a tooth's involute at its base circle:
/// `psi_b = s_t / (2 r) + inv(alpha_t)` (ISO 21771:2007, 5.4 with R = r_b).
pub(super) fn base_half_angle(p: &ToothProfile) -> f64 {
    p.pitch_thickness / (2.0 * p.pitch_radius) + involute(p.pressure_angle)
}

/// Highest pinion tooth index that can be in contact: `floor(g_alpha / p_bt)`.
pub(super) fn last_loaded_tooth(pair: &GearPair) -> i32 {
    (pair.path_of_contact / pair.transverse_base_pitch).floor() as i32
}

/// The mesh position at pinion angle `theta` within the mesh period.
///
/// The pinion's left involute of tooth k, turned by `phi1 + 2 pi k / z1`,
/// meets the line of action at the distance
/// `rho_k = r_b1 (psi_b1 + phi1 + 2 pi k / z1 + alpha_wt)` from T1 (the
/// string unwound from the base circle; psi_b1 the base half angle), so
/// `phi1 = (rho_SAP1 + r_b1 theta) / r_b1 - psi_b1 - alpha_wt` puts tooth 0
/// at `s = r_b1 theta`. The gear is turned so that its tooth 0 passes
/// through tooth 0's contact point: the polar angle of that point about
/// the gear centre equals `pi + phi2 + psi_2(R_2)`, psi_2 the gear's
/// involute half angle at the point's radius R_2 (conjugate action then
/// keeps every pair k with gear tooth -k in contact on the line of action).
pub fn mesh_position(pair: &GearPair, theta: f64) -> MeshPosition {
    let p1 = ToothProfile::new(pair, Which::Pinion);
    let p2 = ToothProfile::new(pair, Which::Gear);
    let rb1 = p1.base_radius;
    let aw = pair.center_distance;
    let awt = pair.working_pressure_angle;
    let pbt = pair.transverse_base_pitch;
    let rho_sap1 = (pair.pinion.sap_radius.powi(2) - rb1 * rb1).max(0.0).sqrt();
    let phi1 = (rho_sap1 + rb1 * theta) / rb1 - base_half_angle(&p1) - awt;
    let t1 = [rb1 * awt.sin(), rb1 * awt.cos()];
    let u = [-awt.cos(), awt.sin()];
    let on_line = |rho: f64| [t1[0] + rho * u[0], t1[1] + rho * u[1]];
    let c0 = on_line(rho_sap1 + rb1 * theta);
    let (dx, dy) = (c0[0], c0[1] - aw);
    let r2 = dx.hypot(dy);
    let phi2 = polar_from_y(dx, dy) - PI - p2.involute_half_angle(r2);
    let k_last = last_loaded_tooth(pair);
    let pairs = (-1..=k_last + 1)
        .map(|k| {
            let s = rb1 * theta + k as f64 * pbt;
            PairPosition {
                pinion_tooth: k,
                roll_distance: s,
                in_contact: (0.0..=pair.path_of_contact).contains(&s),
                point: on_line(rho_sap1 + s),
            }
        })
        .collect();
    MeshPosition {
        theta,
        pinion_rotation: phi1,
        gear_rotation: phi2,
        pairs,
    }
}

/// `n` positions evenly spaced over one mesh period, `theta_i = i 2 pi / (n z1)`.
pub fn mesh_positions(pair: &GearPair, n: usize) -> Vec<MeshPosition> {
    let period = 2.0 * PI / pair.pinion.teeth as f64;
    (0..n)
        .map(|i| mesh_position(pair, period * i as f64 / n as f64))
        .collect()
}

/// A tip corner that can touch the mating flank outside the path of
/// contact, at one mesh position, in the model's global frame
/// ([`MeshPosition`]): the refinement points of
/// [`Fe2dParams::refine_corners`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CornerPoint {
    /// Pinion tooth index k of the pair (meshing with gear tooth -k).
    pub pinion_tooth: i32,
    /// Roll distance of the pair past the pinion's start of active profile
    /// \[m\] (above `g_alpha` for a pinion corner, below 0 for a gear corner).
    pub roll_distance: f64,
    /// Whose tip corner: the pinion's for the pair that has just left the
    /// path, the gear's for the pair about to enter it.
    pub side: Which,
    /// The tip corner: where the tip circle meets the drive flank's
    /// involute \[m\].
    pub corner: [f64; 2],
    /// The point of the mating drive flank (involute) nearest to the
    /// corner \[m\].
    pub touch: [f64; 2],
    /// Signed distance from the corner to the mating flank, positive while
    /// the corner is outside the mating tooth (open) \[m\].
    pub gap: f64,
}

/// The local left-flank involute point at `radius` of `profile`'s tooth
/// with centre-line rotation `a` about `centre`, in the global frame.
fn left_flank_point(profile: &ToothProfile, radius: f64, a: f64, centre: [f64; 2]) -> [f64; 2] {
    let (x, y) = profile.involute_point(radius);
    place(-x, y, a, centre)
}

/// The point of the left involute flank of `profile`'s tooth (rotation
/// `a` about `centre`) nearest to `q`, and the signed distance to it
/// (positive when `q` lies outside the tooth).
///
/// Method: the squared distance `|P(r) - q|^2` over the involute's radius
/// `r` in `[max(r_F, r_b), r_a]` is sampled at 400 radii and minimised by
/// golden-section search in the bracket of the best sample (the involute
/// is convex, so the distance from a point near it has one minimum). The
/// side: `q` (radius `r_q`, polar angle `psi_q` from the tooth centre
/// line on the flank's side) is inside the tooth when `r_q <= r_a` and
/// `psi_q < psi(r_q)`, the involute half angle (ISO 21771:2007, 5.4).
fn nearest_on_left_flank(
    profile: &ToothProfile,
    a: f64,
    centre: [f64; 2],
    q: [f64; 2],
) -> ([f64; 2], f64) {
    let r_lo = profile.form_radius.max(profile.base_radius * (1.0 + 1e-12));
    let r_hi = profile.tip_radius;
    let d2 = |r: f64| {
        let p = left_flank_point(profile, r, a, centre);
        (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)
    };
    let n = 400;
    let at = |i: usize| r_lo + (r_hi - r_lo) * i as f64 / n as f64;
    let best = (0..=n)
        .min_by(|&i, &j| d2(at(i)).total_cmp(&d2(at(j))))
        .unwrap_or(0);
    let (mut lo, mut hi) = (at(best.saturating_sub(1)), at((best + 1).min(n)));
    let g = (5.0_f64.sqrt() - 1.0) / 2.0;
    for _ in 0..200 {
        let (c, d) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if d2(c) < d2(d) {
            hi = d;
        } else {
            lo = c;
        }
    }
    let r = 0.5 * (lo + hi);
    let p = left_flank_point(profile, r, a, centre);
    let dist = d2(r).sqrt();
    // The corner in the tooth's local frame (inverse of `place`).
    let (s, co) = a.sin_cos();
    let (dx, dy) = (q[0] - centre[0], q[1] - centre[1]);
    let (x, y) = (dx * co + dy * s, -dx * s + dy * co);
    let rq = x.hypot(y);
    let inside = rq <= r_hi
        && rq > profile.base_radius
        && polar_from_y(x, y) < profile.involute_half_angle(rq);
    (p, if inside { -dist } else { dist })
}

/// Physical-group names of the model.
pub mod names {
    /// The pinion's elements.
    pub const PINION: &str = "PINION";
    /// The gear's elements.
    pub const GEAR: &str = "GEAR";
    /// The pinion's bore (rigid hub, driven).
    pub const PINION_BORE: &str = "PINION_BORE";
    /// The gear's bore (rigid hub, fixed).
    pub const GEAR_BORE: &str = "GEAR_BORE";
    /// The drive flank (involute and half tip arc) of pinion tooth pair `i`.
    pub fn pinion_flank(i: usize) -> String {
        format!("PFLANK{i}")
    }
    /// The drive flank of the gear tooth of pair `i`.
    pub fn gear_flank(i: usize) -> String {
        format!("GFLANK{i}")
    }
}

/// Rotates `(x, y)` counter-clockwise by `a` and shifts it by `c`.
fn place(x: f64, y: f64, a: f64, c: [f64; 2]) -> [f64; 2] {
    let (s, co) = a.sin_cos();
    [c[0] + x * co - y * s, c[1] + x * s + y * co]
}

/// Curves of one gear sector added to a script.
pub(super) struct SectorCurves {
    /// All boundary curves, in loop order.
    pub(super) outline: Vec<usize>,
    /// Bore circle (four arcs).
    pub(super) bore: Vec<usize>,
    /// Drive-flank curves (left involute + left half tip arc) of each tooth, by tooth.
    pub(super) flanks: Vec<(i32, Vec<usize>)>,
    /// The root-circle arcs of the body without teeth (the end of `outline`).
    pub(super) rest: Vec<usize>,
}

/// Adds the outline of `profile`'s gear with the teeth `k` in `teeth`
/// (tooth k centre line at angle `rot + 2 pi k / z` from +y about
/// `centre`) and the root circle elsewhere: the whole gear body (an annulus
/// from the bore to the root circle) with a sector of teeth. A sector of
/// the body alone, cut radially, bends as a cantilever from the hub and is
/// several times more compliant than the teeth for gears with a deep rim.
pub(super) fn add_sector(
    g: &mut GeoScript,
    profile: &ToothProfile,
    bore_radius: f64,
    centre: [f64; 2],
    rot: f64,
    teeth: std::ops::RangeInclusive<i32>,
    params: &Fe2dParams,
) -> SectorCurves {
    let z = profile.teeth as f64;
    let n = params.spline_points;
    let ts = params.tooth_size;
    let space = PI / z;
    let c_tag = g.point(centre[0], centre[1], params.body_size);
    let mut outline = Vec::new();
    let mut flanks = Vec::new();
    let (k_lo, k_hi) = (*teeth.start(), *teeth.end());
    // Local outline of the right half (space centre up to the tip centre),
    // as (x, y) lists per segment.
    let root_arc = profile.root_half_angle < space * (1.0 - 1e-9);
    let fillet: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let u = i as f64 / (n - 1) as f64;
            profile.fillet_point(PI / 2.0 - (PI / 2.0 - profile.pressure_angle) * u)
        })
        .collect();
    let rho_f = (profile.form_radius.powi(2) - profile.base_radius.powi(2))
        .max(0.0)
        .sqrt();
    let rho_a = (profile.tip_radius.powi(2) - profile.base_radius.powi(2)).sqrt();
    let invol: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            // Even in roll distance: denser near the form circle, where the curvature is high.
            let rho = rho_f + (rho_a - rho_f) * i as f64 / (n - 1) as f64;
            profile.involute_point(profile.base_radius.hypot(rho))
        })
        .collect();
    let tip_corner = *invol.last().unwrap_or(&(0.0, profile.tip_radius));
    let start_angle = rot + 2.0 * PI * k_lo as f64 / z - space;
    let end_angle = rot + 2.0 * PI * k_hi as f64 / z + space;
    let r_start = place(0.0, profile.root_radius, start_angle, centre);
    let first = g.point(r_start[0], r_start[1], ts);
    let mut prev = first;
    for k in teeth {
        let a = rot + 2.0 * PI * k as f64 / z;
        let pt = |g: &mut GeoScript, x: f64, y: f64| {
            let q = place(x, y, a, centre);
            g.point(q[0], q[1], ts)
        };
        // Right flank upwards: root arc, fillet, involute, tip arc to the centre line.
        if root_arc {
            let (x, y) = fillet[0];
            let e = pt(g, x, y);
            outline.push(g.arc(prev, c_tag, e));
            prev = e;
        }
        let mut tags = vec![prev];
        for &(x, y) in &fillet[1..] {
            tags.push(pt(g, x, y));
        }
        outline.push(g.spline(&tags));
        prev = *tags.last().unwrap_or(&prev);
        let mut tags = vec![prev];
        for &(x, y) in &invol[1..] {
            tags.push(pt(g, x, y));
        }
        outline.push(g.spline(&tags));
        prev = *tags.last().unwrap_or(&prev);
        let top = pt(g, 0.0, profile.tip_radius);
        outline.push(g.arc(prev, c_tag, top));
        // Left flank downwards (the mirror image): tip arc, involute, fillet, root arc.
        let lcorner = pt(g, -tip_corner.0, tip_corner.1);
        let tip_left = g.arc(top, c_tag, lcorner);
        outline.push(tip_left);
        let mut tags = vec![lcorner];
        for &(x, y) in invol.iter().rev().skip(1) {
            tags.push(pt(g, -x, y));
        }
        let inv_left = g.spline(&tags);
        outline.push(inv_left);
        flanks.push((k, vec![inv_left, tip_left]));
        prev = *tags.last().unwrap_or(&lcorner);
        let mut tags = vec![prev];
        for &(x, y) in fillet.iter().rev().skip(1) {
            tags.push(pt(g, -x, y));
        }
        outline.push(g.spline(&tags));
        prev = *tags.last().unwrap_or(&prev);
        if root_arc {
            let q = place(0.0, profile.root_radius, a + space, centre);
            let e = g.point(q[0], q[1], ts);
            outline.push(g.arc(prev, c_tag, e));
            prev = e;
        }
    }
    // The rest of the body: the root circle round to the first space
    // centre, in arcs below pi / 2 each.
    let rest = 2.0 * PI - (end_angle - start_angle);
    let pieces = (rest / (PI / 2.0)).ceil().max(1.0) as usize;
    let mut rest_arcs = Vec::new();
    for i in 1..=pieces {
        let e = if i == pieces {
            first
        } else {
            let q = place(
                0.0,
                profile.root_radius,
                end_angle + rest * i as f64 / pieces as f64,
                centre,
            );
            g.point(q[0], q[1], params.body_size)
        };
        let arc = g.arc(prev, c_tag, e);
        outline.push(arc);
        rest_arcs.push(arc);
        prev = e;
    }
    // The bore: a full circle in four arcs.
    let bp: Vec<usize> = (0..4)
        .map(|i| {
            let q = place(0.0, bore_radius, PI / 2.0 * i as f64, centre);
            g.point(q[0], q[1], params.body_size)
        })
        .collect();
    let bore: Vec<usize> = (0..4)
        .map(|i| g.arc(bp[i], c_tag, bp[(i + 1) % 4]))
        .collect();
    SectorCurves {
        outline,
        bore,
        flanks,
        rest: rest_arcs,
    }
}

/// The 2D finite element model of a gear pair: builds the Gmsh geometry
/// and the CalculiX deck of each mesh position and turns the CalculiX
/// results into the mesh stiffness.
///
/// Model: a sector of each gear with the teeth that can touch and
/// `extra_teeth` more on each side, from the exact rack-generated profile
/// ([`ToothProfile`]) down to the bore; plane strain with the common face
/// width as thickness; quadratic triangles (CPE6); each bore a rigid hub
/// (its nodes follow a rigid rotation about the gear centre: the gear's
/// fixed, the pinion's turned by a prescribed angle); frictionless
/// surface-to-surface penalty contact between the drive flanks of the
/// tooth pairs that can touch. Two static load steps (NLGEOM off) turn the
/// pinion hub by `theta_lo < theta_hi`; the reaction torques `T_lo, T_hi`
/// give the mesh stiffness along the line of action
/// `k = (T_hi - T_lo) / (r_b1^2 (theta_hi - theta_lo))`,
/// from `T_1 = F r_b1` and `delta = r_b1 theta_1 - r_b2 theta_2` with
/// `theta_2 = 0` (the seed paper's FE definition, `shared/seed/NOTES.md`);
/// the difference of two loads removes the rigid-body rotation that closes
/// initial gaps of the discretised outlines.
#[derive(Debug, Clone)]
pub struct Fe2dModel {
    pair: GearPair,
    params: Fe2dParams,
    pinion: ToothProfile,
    gear: ToothProfile,
}

/// The FE model of one mesh position: the Gmsh script and what the deck
/// and the evaluation need.
#[derive(Debug, Clone)]
pub struct Fe2dCase {
    /// The mesh position.
    pub position: MeshPosition,
    /// The Gmsh `.geo` script.
    pub geo: String,
    /// Number of tooth pairs with contact surfaces.
    pub contact_pairs: usize,
}

/// The prescribed pinion rotations of the two load steps \[rad\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoadSteps {
    /// Lower rotation theta_lo (step 1).
    pub low: f64,
    /// Higher rotation theta_hi (step 2).
    pub high: f64,
}

/// The FE mesh stiffness at one position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FePoint {
    /// Pinion angle within the mesh period \[rad\].
    pub theta: f64,
    /// Tooth pairs in theoretical contact.
    pub pairs_in_contact: usize,
    /// Prescribed pinion rotations.
    pub rotations: LoadSteps,
    /// Pinion torque at the lower load [N m].
    pub torque_low: f64,
    /// Pinion torque at the higher load [N m].
    pub torque_high: f64,
    /// Gear torque at the higher load [N m] (reaction at its fixed hub).
    pub gear_torque_high: f64,
    /// Mesh stiffness along the line of action, full face width [N/m].
    pub stiffness: f64,
    /// Force balance check `(T2 / r_b2) / (T1 / r_b1)` of the load
    /// increment: 1 for frictionless contact along the line of action.
    pub force_ratio: f64,
    /// Nodes of the mesh.
    pub nodes: usize,
    /// Plane elements of the mesh.
    pub elements: usize,
}

/// One tooth pair's contact force in the FE solution, at both load steps.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FePairForce {
    /// Pinion tooth index k of the pair ([`PairPosition::pinion_tooth`]).
    pub pinion_tooth: i32,
    /// Roll distance of its theoretical contact point \[m\]
    /// ([`PairPosition::roll_distance`]; outside `[0, g_alpha]` for a pair
    /// off the path, which can touch only at a tip corner).
    pub roll_distance: f64,
    /// Whether the theoretical contact point is on the path of contact.
    pub on_path: bool,
    /// Magnitude of the in-plane contact force on the pinion flank at the
    /// end of steps 1 and 2 \[N\] (CalculiX's `CF`: the contact pressure
    /// integrated over the slave surface).
    pub force: [f64; 2],
    /// The torque it carries about the pinion centre at steps 1 and 2
    /// \[N m\]: minus the force's moment on the pinion, so that the pairs'
    /// torques add up to the hub's `T_1`.
    pub torque: [f64; 2],
}

impl Fe2dModel {
    /// The model of `pair` with `params`.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for settings out of range.
    pub fn new(pair: &GearPair, params: Fe2dParams) -> Result<Fe2dModel> {
        params.validate()?;
        let modelled = last_loaded_tooth(pair) as usize + 1 + 2 * params.extra_teeth;
        let z_min = pair.pinion.teeth.min(pair.gear.teeth) as usize;
        if modelled + 1 > z_min {
            return Err(Error::invalid(
                "fe.extra_teeth",
                params.extra_teeth,
                format!("the model would have {modelled} teeth on a gear with {z_min}: at most {} extra teeth", (z_min.saturating_sub(2 + last_loaded_tooth(pair) as usize)) / 2),
            ));
        }
        Ok(Fe2dModel {
            pair: pair.clone(),
            params,
            pinion: ToothProfile::new(pair, Which::Pinion),
            gear: ToothProfile::new(pair, Which::Gear),
        })
    }

    /// The settings.
    pub fn params(&self) -> &Fe2dParams {
        &self.params
    }

    /// The gear pair.
    pub fn pair(&self) -> &GearPair {
        &self.pair
    }

    /// Plane-strain thickness: the common face width \[m\].
    pub fn thickness(&self) -> f64 {
        self.pair.common_face_width
    }

    /// The tip corners of `pos` that can touch outside the path of
    /// contact ([`Fe2dParams::refine_corners`]): the pinion's tip corner of
    /// the pair that has just left the path (the smallest pinion tooth
    /// index with `s > g_alpha`) against the gear's drive flank, and the
    /// gear's tip corner of the pair about to enter it (the largest with
    /// `s < 0`) against the pinion's.
    ///
    /// The corner of a tooth is its outline's vertex where the left
    /// involute ends at the tip circle, `(-x, y)` of
    /// [`ToothProfile::involute_point`] at `r_a`, turned with the tooth
    /// as in the `.geo` outline (pinion tooth k by `phi_1 + 2 pi k / z_1`
    /// about the origin, gear tooth -k by `pi + phi_2 - 2 pi k / z_2`
    /// about `(0, a_w)`); the touched point is the nearest point of the
    /// mating involute (sampled, then golden-section search on the
    /// distance over the involute radius). Assumes a sharp tip
    /// corner (no tip rounding or chamfer, as the outline has none).
    pub fn corner_points(&self, pos: &MeshPosition) -> Vec<CornerPoint> {
        let s_max = self.pair.path_of_contact;
        let z1 = self.pinion.teeth as f64;
        let z2 = self.gear.teeth as f64;
        let gear_centre = [0.0, self.pair.center_distance];
        let pin_rot = |k: i32| pos.pinion_rotation + 2.0 * PI * k as f64 / z1;
        let gear_rot = |k: i32| PI + pos.gear_rotation - 2.0 * PI * k as f64 / z2;
        let left = pos
            .pairs
            .iter()
            .filter(|pp| pp.roll_distance > s_max)
            .min_by_key(|pp| pp.pinion_tooth);
        let entering = pos
            .pairs
            .iter()
            .filter(|pp| pp.roll_distance < 0.0)
            .max_by_key(|pp| pp.pinion_tooth);
        let pinion_centre = [0.0, 0.0];
        // (pair, whose corner, its tooth, the mating tooth), each with its
        // rotation and centre.
        let sides = [
            (left, Which::Pinion, &self.pinion, &self.gear),
            (entering, Which::Gear, &self.gear, &self.pinion),
        ];
        sides
            .into_iter()
            .filter_map(|(pp, side, own, mate)| {
                let pp = pp?;
                let k = pp.pinion_tooth;
                let (own_rot, own_centre, mate_rot, mate_centre) = match side {
                    Which::Pinion => (pin_rot(k), pinion_centre, gear_rot(k), gear_centre),
                    Which::Gear => (gear_rot(k), gear_centre, pin_rot(k), pinion_centre),
                };
                let corner = left_flank_point(own, own.tip_radius, own_rot, own_centre);
                let (touch, gap) = nearest_on_left_flank(mate, mate_rot, mate_centre, corner);
                Some(CornerPoint {
                    pinion_tooth: k,
                    roll_distance: pp.roll_distance,
                    side,
                    corner,
                    touch,
                    gap,
                })
            })
            .collect()
    }

    /// The Gmsh model of the mesh position at pinion angle `theta`.
    pub fn case(&self, theta: f64) -> Fe2dCase {
        let pos = mesh_position(&self.pair, theta);
        let p = &self.params;
        let k_last = last_loaded_tooth(&self.pair);
        let extra = p.extra_teeth as i32;
        let mut g = GeoScript::new(&format!(
            "geardyn 2D FE model of a gear pair, pinion angle {:.6} deg within the mesh period\nplane strain, metres; pinion centre at the origin, gear centre at (0, a_w)",
            theta.to_degrees()
        ));
        let pin = add_sector(
            &mut g,
            &self.pinion,
            self.pair.pinion.bore_radius,
            [0.0, 0.0],
            pos.pinion_rotation,
            -extra..=k_last + extra,
            p,
        );
        // Gear tooth j = -k meshes with pinion tooth k.
        let gear_centre = [0.0, self.pair.center_distance];
        let gr = add_sector(
            &mut g,
            &self.gear,
            self.pair.gear.bore_radius,
            gear_centre,
            PI + pos.gear_rotation,
            -(k_last + extra)..=extra,
            p,
        );
        let l1 = g.curve_loop(&pin.outline);
        let h1 = g.curve_loop(&pin.bore);
        let s1 = g.plane_surface(&[l1, h1]);
        let l2 = g.curve_loop(&gr.outline);
        let h2 = g.curve_loop(&gr.bore);
        let s2 = g.plane_surface(&[l2, h2]);
        g.physical_surface(names::PINION, &[s1]);
        g.physical_surface(names::GEAR, &[s2]);
        g.physical_curve(names::PINION_BORE, &pin.bore);
        g.physical_curve(names::GEAR_BORE, &gr.bore);
        let mut flank_curves = Vec::new();
        for (i, pp) in pos.pairs.iter().enumerate() {
            let k = pp.pinion_tooth;
            let pf = pin
                .flanks
                .iter()
                .find(|(t, _)| *t == k)
                .map(|(_, c)| c.clone())
                .unwrap_or_default();
            let gf = gr
                .flanks
                .iter()
                .find(|(t, _)| *t == -k)
                .map(|(_, c)| c.clone())
                .unwrap_or_default();
            g.physical_curve(&names::pinion_flank(i), &pf);
            g.physical_curve(&names::gear_flank(i), &gf);
            flank_curves.extend(pf);
            flank_curves.extend(gf);
        }
        // Size fields: fine at the contact points (clamped to the active
        // profile so that corner contact is resolved too), the tooth size
        // on the drive flanks.
        g.comment("contact points (free points, used by the size field only)");
        let s_max = self.pair.path_of_contact;
        let mut pts: Vec<usize> = pos
            .pairs
            .iter()
            .filter(|pp| {
                pp.roll_distance > -p.contact_zone && pp.roll_distance < s_max + p.contact_zone
            })
            .map(|pp| {
                let rho_sap1 = (self.pair.pinion.sap_radius.powi(2)
                    - self.pinion.base_radius.powi(2))
                .max(0.0)
                .sqrt();
                let s = pp.roll_distance.clamp(0.0, s_max);
                let awt = self.pair.working_pressure_angle;
                let rb1 = self.pinion.base_radius;
                let rho = rho_sap1 + s;
                g.point(
                    rb1 * awt.sin() - rho * awt.cos(),
                    rb1 * awt.cos() + rho * awt.sin(),
                    p.contact_size,
                )
            })
            .collect();
        if p.refine_corners {
            g.comment(
                "tip corners outside the path and the nearest mating flank points (refine_corners)",
            );
            for c in self.corner_points(&pos) {
                pts.push(g.point(c.corner[0], c.corner[1], p.contact_size));
                pts.push(g.point(c.touch[0], c.touch[1], p.contact_size));
            }
        }
        // contact_size within contact_zone, then growing at the slope that
        // reaches tooth_size four zones further, up to body_size.
        let slope = (p.tooth_size - p.contact_size) / (4.0 * p.contact_zone);
        let d_max = p.contact_zone + (p.body_size - p.contact_size) / slope;
        let f_contact = g.threshold_field(
            &pts,
            &[],
            p.contact_size,
            p.body_size,
            p.contact_zone,
            d_max,
        );
        let f_flank = g.threshold_field(
            &[],
            &flank_curves,
            p.tooth_size,
            p.body_size,
            0.0,
            10.0 * p.tooth_size,
        );
        g.background_min(&[f_contact, f_flank]);
        g.option("Mesh.MeshSizeExtendFromBoundary", 0.0);
        g.option("Mesh.MeshSizeFromPoints", 0.0);
        g.option("Mesh.MeshSizeFromCurvature", 0.0);
        g.option("Mesh.Algorithm", 6.0);
        g.option("Mesh.ElementOrder", 2.0);
        g.option("Mesh.SecondOrderLinear", 0.0);
        g.option("Mesh.MeshSizeMax", p.body_size);
        let contact_pairs = pos.pairs.len();
        Fe2dCase {
            position: pos,
            geo: g.finish(),
            contact_pairs,
        }
    }

    /// The prescribed pinion rotations that give about `params.torque`,
    /// from the stiffness estimate and the pairs in contact.
    pub fn load_steps(&self, pos: &MeshPosition) -> LoadSteps {
        let rb1 = self.pinion.base_radius;
        let pairs = pos.pairs_in_contact().max(1) as f64;
        let k = self.params.stiffness_estimate * self.thickness() * pairs;
        let high = self.params.torque / (k * rb1 * rb1);
        LoadSteps {
            low: high * self.params.low_load_fraction,
            high,
        }
    }

    /// The CalculiX deck of `case` on its Gmsh `mesh`.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] when the mesh lacks a body, a bore or a flank.
    pub fn deck(&self, case: &Fe2dCase, mesh: &Mesh2d) -> Result<String> {
        self.deck_with_pairs(case, mesh, None)
    }

    /// The CalculiX deck of `case` with contact only between the tooth
    /// pairs whose pinion tooth index is in `only` (all when `None`): each
    /// pair alone gives its stiffness without the others' load on the
    /// bodies, and their sum against the stiffness of all together measures
    /// the structural coupling of the tooth pairs (which independent-spring
    /// models such as the potential-energy method leave out).
    ///
    /// # Errors
    /// As [`Fe2dModel::deck`].
    pub fn deck_with_pairs(
        &self,
        case: &Fe2dCase,
        mesh: &Mesh2d,
        only: Option<&[i32]>,
    ) -> Result<String> {
        self.deck_printing(case, mesh, only, Vec::new())
    }

    /// The deck of [`Fe2dModel::deck_with_pairs`] that also prints the
    /// displacements of the node sets `probes` at the end of both steps
    /// (everything else, and so the stiffness, unchanged).
    pub(super) fn deck_printing(
        &self,
        case: &Fe2dCase,
        mesh: &Mesh2d,
        only: Option<&[i32]>,
        probes: Vec<(String, Vec<u64>)>,
    ) -> Result<String> {
        let steps = self.load_steps(&case.position);
        let gear_centre = [0.0, self.pair.center_distance];
        let contacts = (0..case.contact_pairs)
            .filter(|&i| only.is_none_or(|o| o.contains(&case.position.pairs[i].pinion_tooth)))
            .map(|i| ContactPair {
                slave: FaceSet {
                    body: names::PINION.into(),
                    curve: names::pinion_flank(i),
                },
                master: FaceSet {
                    body: names::GEAR.into(),
                    curve: names::gear_flank(i),
                },
            })
            .collect();
        let step = |angle: f64| {
            vec![
                (
                    names::PINION_BORE.to_string(),
                    Motion::Rotation {
                        centre: [0.0, 0.0],
                        angle,
                    },
                ),
                (
                    names::GEAR_BORE.to_string(),
                    Motion::Rotation {
                        centre: gear_centre,
                        angle: 0.0,
                    },
                ),
            ]
        };
        PlaneStrainDeck {
            mesh,
            bodies: vec![names::PINION.into(), names::GEAR.into()],
            thickness: self.thickness(),
            material: self.pair.spec.material,
            contacts,
            penalty: self.params.penalty,
            steps: vec![step(steps.low), step(steps.high)],
            print_reactions: vec![names::PINION_BORE.into(), names::GEAR_BORE.into()],
            print_displacements: probes,
            print_contact_forces: true,
        }
        .write()
    }

    /// The mesh stiffness from the CalculiX `.dat` text of `case`.
    ///
    /// # Errors
    /// [`Error::Numerical`] when the reaction tables of both steps are
    /// missing (CalculiX did not converge) or the stiffness is not positive.
    pub fn evaluate(&self, case: &Fe2dCase, mesh: &Mesh2d, dat: &str) -> Result<FePoint> {
        let tables = parse_dat(dat)?;
        let steps = self.load_steps(&case.position);
        let gear_centre = [0.0, self.pair.center_distance];
        let torque = |set: &str, time: f64, centre: [f64; 2]| -> Result<f64> {
            let t = find_table(&tables, "forces", &format!("N{set}"), time).ok_or_else(|| {
                Error::Numerical(format!(
                    "CalculiX wrote no reaction forces for {set} at the end of step {time}: the contact iterations did not converge (see the .sta/.log files)"
                ))
            })?;
            t.moment_about(mesh, centre)
        };
        let t_lo = torque(names::PINION_BORE, 1.0, [0.0, 0.0])?;
        let t_hi = torque(names::PINION_BORE, 2.0, [0.0, 0.0])?;
        let g_lo = torque(names::GEAR_BORE, 1.0, gear_centre)?;
        let g_hi = torque(names::GEAR_BORE, 2.0, gear_centre)?;
        let rb1 = self.pinion.base_radius;
        let rb2 = self.gear.base_radius;
        let k = (t_hi - t_lo) / (rb1 * rb1 * (steps.high - steps.low));
        if !(k > 0.0 && k.is_finite()) {
            return Err(Error::Numerical(format!(
                "the FE mesh stiffness at pinion angle {:.4} deg is {k:.4e} N/m (torques {t_lo:.3} and {t_hi:.3} N m): the teeth are not in contact",
                case.position.theta.to_degrees()
            )));
        }
        Ok(FePoint {
            theta: case.position.theta,
            pairs_in_contact: case.position.pairs_in_contact(),
            rotations: steps,
            torque_low: t_lo,
            torque_high: t_hi,
            gear_torque_high: g_hi,
            stiffness: k,
            force_ratio: ((g_hi - g_lo) / rb2) / ((t_hi - t_lo) / rb1),
            nodes: mesh.node_count(),
            elements: mesh.surface_element_count(),
        })
    }

    /// Each tooth pair's contact force from the CalculiX `.dat` text of a
    /// deck of [`Fe2dModel::deck`] (every pair of `case`; the decks print
    /// `*CONTACT PRINT` / `CF` per pair). A pair's share of the load is its
    /// force over the sum; unlike the stresses of the elements along a
    /// flank, the integrated contact pressure balances the hub torque
    /// (`sum torque = T_1` to CalculiX's tolerance), also for a pair that
    /// touches at a tip corner.
    ///
    /// # Errors
    /// [`Error::Numerical`] when the `.dat` text lacks a pair's force at
    /// the end of either step (a deck without the print requests, or
    /// CalculiX did not converge).
    pub fn pair_forces(&self, case: &Fe2dCase, dat: &str) -> Result<Vec<FePairForce>> {
        let forces = parse_contact_forces(dat)?;
        (0..case.contact_pairs)
            .map(|i| {
                let pp = &case.position.pairs[i];
                let at = |time: f64| {
                    find_contact_force(&forces, i, time).ok_or_else(|| {
                        Error::Numerical(format!(
                            "CalculiX wrote no contact force for pair S{i} / M{i} (pinion tooth {}) at the end of step {time}",
                            pp.pinion_tooth
                        ))
                    })
                };
                let (lo, hi) = (at(1.0)?, at(2.0)?);
                Ok(FePairForce {
                    pinion_tooth: pp.pinion_tooth,
                    roll_distance: pp.roll_distance,
                    on_path: pp.in_contact,
                    force: [lo.force[0].hypot(lo.force[1]), hi.force[0].hypot(hi.force[1])],
                    torque: [-lo.moment[2], -hi.moment[2]],
                })
            })
            .collect()
    }

    /// The reference (potential-energy or other) mesh stiffness of the same
    /// transverse section at `pos`: `b sum_k k_w(s_k)` over the tooth pairs
    /// in contact, with `k_w(s)` the stiffness per unit face width [N/m^2]
    /// of one pair with its contact at roll distance `s` past the pinion's
    /// start of active profile (for geardyn's potential-energy model, the
    /// one-slice spur stiffness without the axial correction).
    pub fn reference_stiffness(&self, pos: &MeshPosition, per_width: impl Fn(f64) -> f64) -> f64 {
        self.thickness()
            * pos
                .pairs
                .iter()
                .filter(|p| p.in_contact)
                .map(|p| per_width(p.roll_distance))
                .sum::<f64>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every pair in contact has its contact point on both drive flanks:
    /// the pinion's left involute of tooth k and the gear's of tooth -k
    /// (conjugate action, ISO 21771 base-pitch identity).
    #[test]
    fn contact_points_lie_on_both_flanks() {
        let pair = GearPair::seed_paper();
        let p1 = ToothProfile::new(&pair, Which::Pinion);
        let p2 = ToothProfile::new(&pair, Which::Gear);
        let z1 = pair.pinion.teeth as f64;
        let z2 = pair.gear.teeth as f64;
        for pos in mesh_positions(&pair, 7) {
            assert!(pos.pairs_in_contact() >= 1);
            for pp in &pos.pairs {
                let [x, y] = pp.point;
                // Pinion: polar angle from the tooth centre line equals the involute half angle (left flank).
                let r1 = x.hypot(y);
                let a1 = polar_from_y(x, y)
                    - (pos.pinion_rotation + 2.0 * PI * pp.pinion_tooth as f64 / z1);
                let e1 = r1 * (a1 - p1.involute_half_angle(r1));
                let (dx, dy) = (x, y - pair.center_distance);
                let r2 = dx.hypot(dy);
                let mut a2 = polar_from_y(dx, dy)
                    - (PI + pos.gear_rotation - 2.0 * PI * pp.pinion_tooth as f64 / z2);
                a2 = (a2 + PI).rem_euclid(2.0 * PI) - PI;
                let e2 = r2 * (a2 - p2.involute_half_angle(r2));
                assert!(
                    e1.abs() < 1e-9 && e2.abs() < 1e-9,
                    "pair {} off the flanks by {e1:.3e}, {e2:.3e} m",
                    pp.pinion_tooth
                );
            }
        }
    }

    /// The script names every group the deck needs, one flank pair per
    /// tooth pair that can touch, and the reference sum counts the pairs
    /// in contact (eps_alpha = 1.36: two at theta = 0, one at mid-period).
    #[test]
    fn case_names_groups_and_reference_counts_pairs() {
        let pair = GearPair::seed_paper();
        let model = Fe2dModel::new(&pair, Fe2dParams::for_pair(&pair)).unwrap();
        let case = model.case(0.0);
        for name in [
            names::PINION,
            names::GEAR,
            names::PINION_BORE,
            names::GEAR_BORE,
        ] {
            assert!(case.geo.contains(&format!("\"{name}\"")), "{name}");
        }
        assert_eq!(case.contact_pairs, 4);
        assert!(case.geo.contains("\"PFLANK3\"") && !case.geo.contains("\"PFLANK4\""));
        let b = pair.common_face_width;
        assert_eq!(model.reference_stiffness(&case.position, |_| 1.0), 2.0 * b);
        let mid = mesh_position(&pair, PI / pair.pinion.teeth as f64);
        assert_eq!(model.reference_stiffness(&mid, |_| 1.0), b);
        let steps = model.load_steps(&case.position);
        assert!(steps.high > steps.low && steps.low > 0.0);
    }

    #[test]
    fn rejects_bad_settings_by_name() {
        let pair = GearPair::seed_paper();
        let mut p = Fe2dParams::for_pair(&pair);
        p.low_load_fraction = 1.5;
        let e = Fe2dModel::new(&pair, p).unwrap_err();
        assert!(e.to_string().contains("fe.low_load_fraction"), "{e}");
        let mut p = Fe2dParams::for_pair(&pair);
        p.extra_teeth = 14;
        let e = Fe2dModel::new(&pair, p).unwrap_err();
        assert!(e.to_string().contains("fe.extra_teeth"), "{e}");
    }
}
