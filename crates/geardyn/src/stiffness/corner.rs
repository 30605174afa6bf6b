//! Load-extended contact at a tooth's tip corner: the premature contact of
//! the entering pair and the prolonged contact of the leaving pair, outside
//! the theoretical path of contact, closed by the deflection under load.
//!
//! # Frame and involute families
//!
//! The transverse plane with the pinion centre `O1` at the origin and the
//! line of action the line `y = -r_b1`, running in `+x` from its tangency
//! `T1 = (0, -r_b1)` on the pinion's base circle to `T2 = (L, -r_b1)` on the
//! gear's, `L = a_w sin(alpha_w)`; the gear centre is `O2 = (L, -r_b1 - r_b2)`.
//! The pinion turns counter-clockwise and drives, the gear turns clockwise.
//! A point on the line of action is named by its roll distance `rho` from
//! `T1`; the pair with roll distance `s` past the pinion SAP touches at
//! `rho_f = rho_A + s` (`rho_A` the SAP's), on the path for `s` in `[0, g_alpha]`.
//!
//! Every loaded pinion flank is an involute of the pinion's base circle
//! unwound counter-clockwise; the involute through a point `X` (radius `r`,
//! polar angle `psi`, `cos(alpha) = r_b1 / r`) crosses the line of action at
//!
//! `R_1(X) = r_b1 (psi + pi/2 + inv(alpha))`,
//!
//! and, about `O2`, the gear's loaded flanks likewise at
//! `R_2(X) = L - r_b2 (psi_2 - pi/2 + inv(alpha_2))`. Two involutes of one
//! base circle are a constant distance apart along every tangent of that
//! circle, the base radius times the difference of their start angles,
//! which is the difference of their `R` (the involute's normals are the
//! base tangents, so that distance is also the normal distance). Hence
//! the exact no-load gap of a tip corner `Q` against the mating flank of
//! roll `rho_f`, along the mating gear's base tangent through `Q`:
//!
//! - pinion tip corner (leaving pair, `s > g_alpha`): `gap = rho_f - R_2(Q_1)`,
//! - gear tip corner (entering pair, `s < 0`): `gap = R_1(Q_2) - rho_f`,
//!
//! positive while open. At the ends of the path `Q` lies on the line of
//! action and the gap is zero; its derivative in `s` is zero there too (the
//! base tangent through `Q` is then the line of action, whose lever arm
//! about the corner's gear is its base radius), so the gap grows as
//! `(s - s_end)^2`: a few micrometres within a degree of pinion rotation
//! for the seed pair, less than the approach under the design load.
//!
//! # Approach and load
//!
//! The force at the corner acts along the mating flank's normal, the
//! mating gear's base tangent through `Q`: arm `r_b` about the mating
//! gear's centre and a smaller arm `a_c` about the corner's (the distance
//! from that centre to the line). The model's approach `delta` is the
//! pinion's rotation times `r_b1` with the gear held (the FE check holds
//! the gear's hub and turns the pinion's; the load `F = T_1 / r_b1` is work
//! conjugate to it). The rigid rotation closes the corner gap by
//! `lambda delta`, `lambda = a_1 / r_b1` with `a_1` the arm about the
//! pinion centre (`a_c` for a pinion corner, `r_b1` for a gear corner), and
//! the corner force `F_c` adds `lambda F_c` to `F`. In the load sharing the
//! corner pair's unknown is `f = lambda F_c` and its compatibility, divided
//! by `lambda`, reads
//!
//! `sum_q C_cq f_q + d_c(F_c / b) / lambda + gap / lambda = delta`  (active),
//!
//! with the compliances of the corner pair scaled by `1 / lambda` per index
//! (its root loads `w / lambda`, its beams `/ lambda^2`), and the active
//! set `f >= 0`, `sum_q C_cq f_q + gap / lambda - delta >= 0`, `f (..) = 0`.
//! With the gear held the gear's torque is then `r_b2 (sum F_p + F_c)` and
//! not `T_1 r_b2 / r_b1` exactly (the difference, `(r_b1 - a_1) F_c`, goes
//! to the bearings).
//!
//! # Compliance of the corner pair
//!
//! The beams and bodies of both teeth at their own load points, as for a
//! pair on the path: the corner's tooth loaded at its tip corner in the
//! direction of the mating flank's normal (tilted by `beta` from its own
//! involute's normal), the mating tooth at the touched point on its
//! involute, a little above its SAP (after the path the pinion's tip moves
//! out of the gear's tooth space, before it the gear's tip has not yet
//! moved in: 0.15 mm above the gear's SAP at 4.97 deg, 0.22 mm above the
//! pinion's at 11.79 deg for the seed pair). The local contact is a corner
//! against a flank:
//! [`corner_half_width`].

use std::f64::consts::{FRAC_PI_2, PI};

use serde::Serialize;

use super::beam::LoadPoint;
use super::contact::{depth_approach, depth_approach_db};
use super::quadrature::GaussLegendre;
use super::tooth::{tooth_term, ToothTerm, SEGMENT_QUADRATURE_POINTS};
use crate::error::Result;
use crate::geometry::{involute, GearPair, Material, Which};
use crate::profile::ToothProfile;

/// Whose tip corner touches the mating flank outside the path of contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CornerSide {
    /// The pinion's tip corner on the gear's flank, near the gear's SAP:
    /// the leaving pair's prolonged contact (`s > g_alpha`).
    PinionTip,
    /// The gear's tip corner on the pinion's flank, near the pinion's SAP:
    /// the entering pair's premature contact (`s < 0`).
    GearTip,
}

/// The rigid (no-load) geometry of one tip-corner contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CornerContact {
    /// Whose tip corner.
    pub side: CornerSide,
    /// Roll distance `s` of the pair past the pinion SAP (outside `[0, g_alpha]`) \[m\].
    pub roll: f64,
    /// Gap from the corner to the mating flank along the mating flank's
    /// normal (positive: open) \[m\].
    pub gap: f64,
    /// `lambda`: closure of the gap per unit of the model's approach, the
    /// force's lever arm about the pinion centre over `r_b1`.
    pub closure: f64,
    /// Lever arms of the force line about the pinion and the gear centre \[m\].
    pub arms: [f64; 2],
    /// The corner `Q` in the frame of the module docs \[m\].
    pub corner: [f64; 2],
    /// The touched point `P` of the mating flank (the foot of the gap) \[m\].
    pub touch: [f64; 2],
    /// Radius of `P` on the mating gear \[m\].
    pub touch_radius: f64,
    /// Roll distance (radius of curvature) of the mating involute at `P` \[m\].
    pub touch_roll: f64,
    /// Radius of curvature of the corner tooth's involute at its tip \[m\].
    pub corner_roll: f64,
    /// Angle `beta` between the force and the corner tooth's own involute
    /// normal at its tip \[rad\].
    pub tilt: f64,
    /// Unit direction of the force on the corner's tooth.
    pub force: [f64; 2],
}

/// Half length `a` \[m\] of the contact of a tip corner against a flank
/// under the load `q` per unit length [N/m]: the contact runs from the
/// corner over `2 a` along the corner tooth's flank, which leaves the
/// mating flank at the angle `beta` with the relative curvature `1 / R`
/// (the gap along it `beta x + x^2 / (2 R)`).
///
/// Plane contact of two half planes (Johnson, Contact Mechanics 1985, eq.
/// 2.25b and section 5.2): on `|x| < a` (the corner at `x = -a`) the
/// pressure `p = (A + B x) / sqrt(a^2 - x^2) + E* sqrt(a^2 - x^2) / (2 R)`
/// meets the gap's slope `beta + a / R` (the tilted flat punch, `B = -E*
/// (beta + a / R) / 2`) and its curvature (Hertz); the corner's sharp edge
/// keeps the `1 / sqrt` singularity, the other end separates smoothly
/// (`A + B a = 0`), so `q = pi E* (beta a + 3 a^2 / (2 R)) / 2`, solved:
///
/// `a = 4 q / (pi E* (beta + sqrt(beta^2 + 12 q / (pi E* R))))`,
///
/// `1/E* = 2 (1 - nu^2) / E` (one material). Limits: `beta = 0` gives
/// `a = b / sqrt(3)` with `b` the Hertz half width of the same load; `R ->
/// infinity` gives the flat tilted punch with one sharp edge, `a = 2 q /
/// (pi E* beta)`. Assumptions: a sharp corner (the tooth profile has no tip
/// rounding or chamfer, [`ToothProfile`]), small `a` against the radii,
/// frictionless.
pub fn corner_half_width(q: f64, tilt: f64, radius: f64, material: &Material) -> f64 {
    let nu = material.poisson_ratio;
    let e_star = material.youngs_modulus / (2.0 * (1.0 - nu * nu));
    let q = q.max(0.0);
    let k = 12.0 * q / (PI * e_star * radius);
    4.0 * q / (PI * e_star * (tilt + (tilt * tilt + k).sqrt()))
}

/// `d q / d a` of [`corner_half_width`]: `pi E* (beta + 3 a / R) / 2` [N/m^2].
fn corner_load_slope(a: f64, tilt: f64, radius: f64, material: &Material) -> f64 {
    let nu = material.poisson_ratio;
    let e_star = material.youngs_modulus / (2.0 * (1.0 - nu * nu));
    0.5 * PI * e_star * (tilt + 3.0 * a / radius)
}

/// The local contact of a tip corner against a flank: the approach of the
/// two teeth's centre-line points along the force \[m\] and its derivative
/// in `q` [m^2/N], at the load `q` per unit length [N/m].
///
/// `delta = q sum_i f(h_i, b_c(q))` with `f` the finite-depth approach of
/// [`depth_approach`] at each tooth's depth `h_i` (the contact point to the
/// tooth's centre line along the load line) and `b_c = sqrt(3) a` in place
/// of the Hertz half width, `a` the corner contact's half length
/// ([`corner_half_width`]).
///
/// Below the contact the strain field of any pressure of resultant `q`
/// and extent of order `a` is that of a Hertzian one to `O((a / h)^2)`
/// (Saint-Venant): the approach per unit load is `2 (1 - nu^2) / (pi E)
/// (ln(2 h / b) + C)`, and only the constant (the flattening within the
/// contact, singular at the corner) depends on the pressure's shape. This
/// model does not resolve that constant; it takes the one that makes the
/// corner's contact the path pair's at the end of the path, where they are
/// the same contact (no tilt, `a = b / sqrt(3)`, so `b_c = b`), which keeps
/// K continuous where a pair leaves the path for its corner (without the
/// `sqrt(3)` K jumps by 1.1 % there for the seed pair, `tests`). Its
/// uncertainty: `ln(sqrt 3) = 0.55` of a bracket of about 5, some 10 % of
/// the corner's contact term and 3 % of the corner pair's compliance. The
/// FE check cannot resolve it either: its contact elements (`m_n / 70`)
/// are of the size of `a` and its penalty contact smears the corner's
/// singularity.
pub fn corner_approach(
    q: f64,
    tilt: f64,
    radius: f64,
    depths: [f64; 2],
    material: &Material,
) -> (f64, f64) {
    if q <= 0.0 {
        return (0.0, f64::INFINITY);
    }
    let a = corner_half_width(q, tilt, radius, material);
    let b = 3f64.sqrt() * a;
    let db = 3f64.sqrt() / corner_load_slope(a, tilt, radius, material);
    let mut d = 0.0;
    let mut dd = 0.0;
    for &h in &depths {
        let f = depth_approach(h, b, material);
        d += q * f;
        dd += f + q * depth_approach_db(h, b, material) * db;
    }
    (d, dd)
}

/// The corner pair of one mesh position as the load sharing takes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct CornerTerm {
    /// `gap / lambda` \[m\].
    pub gap: f64,
    /// `lambda`.
    pub closure: f64,
    /// Tilt `beta` \[rad\] and relative radius `R` \[m\] of the corner contact.
    pub tilt: f64,
    pub radius: f64,
    /// Depths of the contact to both teeth's centre lines \[m\].
    pub depths: [f64; 2],
    /// In the active set (carrying load).
    pub active: bool,
}

impl CornerTerm {
    /// The corner's terms in its row of the load sharing for the unknown
    /// `f = lambda F_c` on the width `width`: `d_c(q) / lambda` \[m\] and its
    /// derivative in `f`, `d_c'(q) / (lambda^2 width)` [m/N], with
    /// `q = f / (lambda width)`.
    pub fn row(&self, f: f64, width: f64, material: &Material) -> (f64, f64) {
        let l = self.closure;
        let (d, dd) = corner_approach(
            f / (l * width),
            self.tilt,
            self.radius,
            self.depths,
            material,
        );
        (d / l, dd / (l * l * width))
    }
}

/// The corner pair's parts for an unknown of the load sharing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct CornerParts {
    pub term: CornerTerm,
    /// Pinion and gear tooth.
    pub teeth: [ToothTerm; 2],
}

/// Tip-corner contacts of one gear pair (its exact profiles and the
/// line-of-action geometry of the module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CornerModel {
    base: [f64; 2],
    tip: [f64; 2],
    root: [f64; 2],
    line: f64,
    rho_start: f64,
    path: f64,
    profiles: [ToothProfile; 2],
    material: Material,
}

/// 0 for the pinion, 1 for the gear.
fn index(which: Which) -> usize {
    match which {
        Which::Pinion => 0,
        Which::Gear => 1,
    }
}

/// Angle wrapped to `(-pi, pi]`.
fn wrap(a: f64) -> f64 {
    let t = (a + PI).rem_euclid(2.0 * PI) - PI;
    if t <= -PI {
        t + 2.0 * PI
    } else {
        t
    }
}

/// A point's involute of one base circle: `(R, t, l)` with `R` the line of
/// action crossing of the involute through it \[m\], `t` the unit direction of
/// its base tangent (from the tangency point towards the point), `l` the
/// tangent's length from the base circle (the involute's radius of
/// curvature there) \[m\].
#[derive(Debug, Clone, Copy)]
struct Family {
    crossing: f64,
    tangent: [f64; 2],
    roll: f64,
}

impl CornerModel {
    /// The corner geometry of `pair`.
    pub fn new(pair: &GearPair) -> CornerModel {
        let rb1 = pair.pinion.base_radius;
        CornerModel {
            base: [rb1, pair.gear.base_radius],
            tip: [pair.pinion.tip_radius, pair.gear.tip_radius],
            root: [pair.pinion.root_radius, pair.gear.root_radius],
            line: pair.line_of_action,
            rho_start: (pair.pinion.sap_radius.powi(2) - rb1 * rb1).max(0.0).sqrt(),
            path: pair.path_of_contact,
            profiles: [
                ToothProfile::new(pair, Which::Pinion),
                ToothProfile::new(pair, Which::Gear),
            ],
            material: pair.spec.material,
        }
    }

    /// Centre of the pinion (`0`) or the gear (`1`) in the frame.
    fn centre(&self, k: usize) -> [f64; 2] {
        if k == 0 {
            [0.0, 0.0]
        } else {
            [self.line, -self.base[0] - self.base[1]]
        }
    }

    /// The involute of gear `k`'s base circle through `x` (module docs).
    fn family(&self, k: usize, x: [f64; 2]) -> Family {
        let c = self.centre(k);
        let (dx, dy) = (x[0] - c[0], x[1] - c[1]);
        let rb = self.base[k];
        let r = dx.hypot(dy).max(rb);
        let alpha = (rb / r).acos();
        let psi = dy.atan2(dx);
        let phi = psi - alpha;
        let crossing = if k == 0 {
            rb * (wrap(psi + FRAC_PI_2) + involute(alpha))
        } else {
            self.line - rb * (wrap(psi - FRAC_PI_2) + involute(alpha))
        };
        Family {
            crossing,
            tangent: [-phi.sin(), phi.cos()],
            roll: (r * r - rb * rb).max(0.0).sqrt(),
        }
    }

    /// Point of `which` gear's loaded flank at radius `r`
    /// when the flank crosses the line of action at roll distance `rho`
    /// from `T1` \[m\] (the inverse of [`CornerModel::crossing`]).
    pub fn flank_point(&self, which: Which, rho: f64, r: f64) -> [f64; 2] {
        self.flank(index(which), rho, r)
    }

    fn flank(&self, k: usize, rho: f64, r: f64) -> [f64; 2] {
        let rb = self.base[k];
        let inv = involute((rb / r).min(1.0).acos());
        let c = self.centre(k);
        let psi = if k == 0 {
            rho / rb - FRAC_PI_2 - inv
        } else {
            (self.line - rho) / rb + FRAC_PI_2 - inv
        };
        [c[0] + r * psi.cos(), c[1] + r * psi.sin()]
    }

    /// Line-of-action crossing \[m\] of the involute of `which` gear's base
    /// circle through the point `x` of the frame
    /// (`R_1`, `R_2` of the module docs).
    pub fn crossing(&self, which: Which, x: [f64; 2]) -> f64 {
        self.family(index(which), x).crossing
    }

    /// The tip-corner contact of the pair at roll distance `roll` past the
    /// pinion SAP: the pinion's corner beyond the end of the path, the
    /// gear's before its start; `None` on the path, or where the touched
    /// point lies off the mating involute (below its form radius or beyond
    /// its tip: far from the path, where the gap is of the order of a
    /// millimetre).
    pub fn contact(&self, roll: f64) -> Option<CornerContact> {
        let rho_f = self.rho_start + roll;
        let (k, side) = if roll > self.path {
            (0, CornerSide::PinionTip)
        } else if roll < 0.0 {
            (1, CornerSide::GearTip)
        } else {
            return None;
        };
        let m = 1 - k;
        let q = self.flank(k, rho_f, self.tip[k]);
        let fam = self.family(m, q);
        let gap = if k == 0 {
            rho_f - fam.crossing
        } else {
            fam.crossing - rho_f
        };
        let touch_roll = fam.roll - gap;
        let touch_radius = self.base[m].hypot(touch_roll);
        if !(touch_roll > 0.0
            && touch_radius >= self.profiles[m].form_radius
            && touch_radius <= self.tip[m])
        {
            return None;
        }
        let t = fam.tangent;
        // The force on the corner's tooth along the mating flank's normal:
        // against the pinion's motion on a pinion corner, with the gear's
        // on a gear corner; both are `t` (module docs' orientation).
        let force = t;
        let own = self.family(k, q).tangent;
        let tilt = (-(own[0] * force[0] + own[1] * force[1]))
            .clamp(-1.0, 1.0)
            .acos();
        let c = self.centre(k);
        let arm_k = ((q[0] - c[0]) * t[1] - (q[1] - c[1]) * t[0]).abs();
        let arms = if k == 0 {
            [arm_k, self.base[1]]
        } else {
            [self.base[0], arm_k]
        };
        Some(CornerContact {
            side,
            roll,
            gap,
            closure: arms[0] / self.base[0],
            arms,
            corner: q,
            touch: [q[0] - gap * t[0], q[1] - gap * t[1]],
            touch_radius,
            touch_roll,
            corner_roll: (self.tip[k] * self.tip[k] - self.base[k] * self.base[k]).sqrt(),
            tilt,
            force,
        })
    }

    /// The load point in `which` gear's tooth frame ([`LoadPoint`]) of the force
    /// of direction `force` on the loaded flank of the tooth at the flank
    /// point `x` of the frame. The flank lies on the counter-clockwise side
    /// of its tooth's centre line (both families unwind counter-clockwise),
    /// so the centre line is at the polar angle `psi - psi_h(r)`; the tooth
    /// frame has `y` along it and `x` towards the loaded flank, and the
    /// angle is that of the force to the normal of the centre line,
    /// positive when it compresses the tooth (as [`LoadPoint`]).
    pub fn load_point(&self, which: Which, x: [f64; 2], force: [f64; 2]) -> LoadPoint {
        self.load(index(which), x, force)
    }

    fn load(&self, k: usize, x: [f64; 2], force: [f64; 2]) -> LoadPoint {
        let c = self.centre(k);
        let (dx, dy) = (x[0] - c[0], x[1] - c[1]);
        let r = dx.hypot(dy);
        let half = self.profiles[k].involute_half_angle(r);
        let psi_c = dy.atan2(dx) - half;
        let (s, co) = psi_c.sin_cos();
        let fy = force[0] * co + force[1] * s;
        let fx = -force[0] * s + force[1] * co;
        LoadPoint {
            height: r * half.cos(),
            offset: r * half.sin(),
            angle: (-fy).atan2(-fx),
        }
    }

    /// Gear `k`'s tooth under the load `load` ([`tooth_term`]).
    fn tooth_term(&self, k: usize, load: &LoadPoint, rule: &GaussLegendre) -> Result<ToothTerm> {
        tooth_term(&self.profiles[k], load, self.root[k], &self.material, rule)
    }

    /// The corner pair at roll distance `roll` for the load sharing, or
    /// `None` where [`CornerModel::contact`] has none.
    pub(super) fn parts(&self, roll: f64) -> Result<Option<CornerParts>> {
        let Some(c) = self.contact(roll) else {
            return Ok(None);
        };
        let rule = GaussLegendre::new(SEGMENT_QUADRATURE_POINTS)?;
        let k = match c.side {
            CornerSide::PinionTip => 0,
            CornerSide::GearTip => 1,
        };
        let corner_load = self.load(k, c.corner, c.force);
        let touch_load = self.load(1 - k, c.touch, [-c.force[0], -c.force[1]]);
        let tk = self.tooth_term(k, &corner_load, &rule)?;
        let tm = self.tooth_term(1 - k, &touch_load, &rule)?;
        let teeth = if k == 0 { [tk, tm] } else { [tm, tk] };
        Ok(Some(CornerParts {
            term: CornerTerm {
                gap: c.gap / c.closure,
                closure: c.closure,
                tilt: c.tilt,
                radius: c.corner_roll * c.touch_roll / (c.corner_roll + c.touch_roll),
                depths: [teeth[0].depth, teeth[1].depth],
                active: false,
            },
            teeth,
        }))
    }
}
