//! Straight root crack with a depth that varies along the face width.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::geometry::{GearPair, Which};
use crate::profile::ToothProfile;

/// How the crack depth `q(z)` varies along the face width of the cracked
/// tooth (`z` \[m\] from its front face, `0 <= z <= B`, `B` the face width of
/// the cracked gear).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum CrackProfile {
    /// Non-through crack (seed paper, crack model): `q(z) = q0 (1 - z / L_c)`
    /// for `z <= L_c`, zero beyond.
    NonThrough {
        /// Depth at the front face q0 \[m\].
        q0: f64,
        /// Crack length along the width L_c \[m\] (`0 <= L_c <= B`).
        length: f64,
    },
    /// Through crack, parabolic with its vertex at the front face:
    /// `q(z) = q0 + (qe - q0) (z / B)^2`, so that `q(0) = q0` and
    /// `q(B) = qe`. The seed paper prints `q0 + 2 (qe - q0) z^2 / L^2`,
    /// which does not meet `q(L) = qe` (NOTES.md); dropping the factor 2 is
    /// the smallest change that does, and keeps the paper's vertex at the
    /// front face (zero slope there).
    Through {
        /// Depth at the front face q0 \[m\].
        q0: f64,
        /// Depth at the back face qe \[m\].
        qe: f64,
    },
    /// Depth tabulated by the user at increasing positions, interpolated
    /// linearly; the crack ends at the first and last positions (zero
    /// depth outside them).
    Tabulated {
        /// Positions z \[m\], strictly increasing, within `[0, B]`.
        z: Vec<f64>,
        /// Depths q \[m\] at those positions, non-negative.
        q: Vec<f64>,
    },
}

impl CrackProfile {
    /// Depth q(z) \[m\] at `z` \[m\] from the front face, on a tooth of face
    /// width `face_width` \[m\].
    pub fn depth(&self, z: f64, face_width: f64) -> f64 {
        match self {
            CrackProfile::NonThrough { q0, length } => {
                if z < 0.0 || z > *length || *length <= 0.0 {
                    0.0
                } else {
                    q0 * (1.0 - z / length)
                }
            }
            CrackProfile::Through { q0, qe } => {
                if !(0.0..=face_width).contains(&z) {
                    0.0
                } else {
                    let t = z / face_width;
                    q0 + (qe - q0) * t * t
                }
            }
            CrackProfile::Tabulated { z: zs, q } => {
                if zs.is_empty() || z < zs[0] || z > zs[zs.len() - 1] {
                    return 0.0;
                }
                let i = zs.partition_point(|&x| x <= z).clamp(1, zs.len() - 1);
                let (z0, z1) = (zs[i - 1], zs[i]);
                let w = if z1 > z0 { (z - z0) / (z1 - z0) } else { 0.0 };
                q[i - 1] + w * (q[i] - q[i - 1])
            }
        }
    }

    /// Cracked area `int_0^B q(z) dz` \[m^2\]: `q0 L_c / 2` (non-through),
    /// `B (2 q0 + qe) / 3` (through, the parabola above), the trapezoid
    /// rule on the table (exact for its linear interpolation).
    pub fn cracked_area(&self, face_width: f64) -> f64 {
        match self {
            CrackProfile::NonThrough { q0, length } => 0.5 * q0 * length,
            CrackProfile::Through { q0, qe } => face_width * (2.0 * q0 + qe) / 3.0,
            CrackProfile::Tabulated { z, q } => z
                .windows(2)
                .zip(q.windows(2))
                .map(|(z, q)| 0.5 * (q[0] + q[1]) * (z[1] - z[0]))
                .sum(),
        }
    }

    /// The same shape with every depth multiplied by `factor` (lengths
    /// along the face width unchanged). The cracked area, and so the crack
    /// percentage, is linear in `factor`.
    pub fn scaled(&self, factor: f64) -> CrackProfile {
        match self {
            CrackProfile::NonThrough { q0, length } => CrackProfile::NonThrough {
                q0: q0 * factor,
                length: *length,
            },
            CrackProfile::Through { q0, qe } => CrackProfile::Through {
                q0: q0 * factor,
                qe: qe * factor,
            },
            CrackProfile::Tabulated { z, q } => CrackProfile::Tabulated {
                z: z.clone(),
                q: q.iter().map(|v| v * factor).collect(),
            },
        }
    }

    /// Largest depth over the width \[m\].
    pub fn max_depth(&self) -> f64 {
        match self {
            CrackProfile::NonThrough { q0, .. } => *q0,
            CrackProfile::Through { q0, qe } => q0.max(*qe),
            CrackProfile::Tabulated { q, .. } => q.iter().copied().fold(0.0, f64::max),
        }
    }

    fn validate(&self, field: &str, face_width: f64) -> Result<()> {
        let mm = |v: f64| v * 1e3;
        let depth_ok = |name: &str, v: f64| -> Result<()> {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::invalid(
                    format!("{field}.{name}_mm"),
                    mm(v),
                    "must be finite and non-negative",
                ));
            }
            Ok(())
        };
        match self {
            CrackProfile::NonThrough { q0, length } => {
                depth_ok("q0", *q0)?;
                if !(length.is_finite() && *length >= 0.0 && *length <= face_width * (1.0 + 1e-12))
                {
                    return Err(Error::invalid(
                        format!("{field}.lc_mm"),
                        mm(*length),
                        format!(
                            "must be between 0 and the face width of the cracked gear, {:.3} mm",
                            mm(face_width)
                        ),
                    ));
                }
            }
            CrackProfile::Through { q0, qe } => {
                depth_ok("q0", *q0)?;
                depth_ok("qe", *qe)?;
            }
            CrackProfile::Tabulated { z, q } => {
                if z.len() != q.len() || z.len() < 2 {
                    return Err(Error::invalid(
                        format!("{field}.z_mm"),
                        format!("{} positions and {} depths", z.len(), q.len()),
                        "needs at least two positions, as many as depths",
                    ));
                }
                for (i, w) in z.windows(2).enumerate() {
                    if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
                        return Err(Error::invalid(
                            format!("{field}.z_mm[{}]", i + 1),
                            mm(w[1]),
                            format!("must be above the previous position {:.6} mm", mm(w[0])),
                        ));
                    }
                }
                if !(z[0] >= 0.0 && z[z.len() - 1] <= face_width * (1.0 + 1e-12)) {
                    return Err(Error::invalid(
                        format!("{field}.z_mm"),
                        format!("{:.6}..{:.6}", mm(z[0]), mm(z[z.len() - 1])),
                        format!("must lie within the face width 0..{:.3} mm", mm(face_width)),
                    ));
                }
                for (i, &v) in q.iter().enumerate() {
                    depth_ok(&format!("q[{i}]"), v)?;
                }
            }
        }
        Ok(())
    }
}

/// The area a crack percentage is referred to ([`Crack::percentage`]). The
/// seed paper defines the percentage as "the ratio of the cracked area to
/// the total cross-sectional area" and names no section (NOTES.md,
/// "Faults"); with `B` the face width of the cracked gear, `h_c` the
/// half-thickness at the crack start and `nu` the crack angle:
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CrackReference {
    /// `B h_c / sin(nu)`: the face width times a straight crack from the
    /// start point to the tooth centre line (100 % reaches the centre line
    /// all across the width; the default).
    #[default]
    CentreLine,
    /// `B h_c`: the half-section on the loaded side of the centre line at
    /// the crack start, perpendicular to it (100 % would be a crack of
    /// area `B h_c`).
    HalfSection,
    /// `2 B h_c`: the tooth's whole cross-section at the crack start, the
    /// root chord times the face width (the literal "total cross-sectional
    /// area"; 100 % would cut the tooth off at the angle 90 deg).
    RootSection,
}

/// A straight root crack on one tooth (seed paper, crack model; Tian 2004;
/// Chen and Shao 2011).
///
/// The crack starts at the root point of the loaded flank (where the fillet
/// meets the root circle, height `y_0 = r_f cos(theta_f)` on the centre line,
/// the level where the tooth cantilever is clamped, half-thickness
/// `h_c = h(y_0)`), and runs into the tooth at the angle `nu` to the centre
/// line: its tip is at `h_q = h_c - q sin(nu)` from the centre line and
/// `q cos(nu)` above `y_0`. The reduced sections of a slice follow Tian
/// (2004) and Chen and Shao (2011): the loaded side is cut at `h_q` where
/// the healthy half-thickness exceeds it, or, for a crack past the centre
/// line, up to the tooth's top.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Crack {
    /// The cracked gear.
    pub gear: Which,
    /// Index of the cracked tooth (as `ToothPairContact::pinion_tooth` or
    /// `gear_tooth`: tooth 0 of both gears meet at pinion angle 0).
    pub tooth: u32,
    /// Crack angle nu to the tooth centre line \[rad\], in `(0, pi/2)`.
    pub angle: f64,
    /// Depth along the face width.
    pub profile: CrackProfile,
    /// What [`Crack::percentage`] is referred to (default: the centre line).
    #[serde(default)]
    pub reference: CrackReference,
}

/// The crack geometry of one slice, ready to give sections.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CrackSlice {
    /// h_q \[m\] (negative past the centre line).
    pub h_q: f64,
    /// Height of the crack tip \[m\].
    pub y_tip: f64,
    /// Height where the reduced zone ends \[m\]: first case, where
    /// `h(y) = h_q`; second case, the tooth tip.
    pub y_end: f64,
    /// The tooth's top on the centre line \[m\].
    pub y_top: f64,
}

impl CrackSlice {
    /// Position of the limit of the effective section on the loaded side
    /// at height `y` \[m\] (the section is `[-h, e]`), or `None` where the
    /// section is healthy.
    #[inline]
    pub fn edge(&self, y: f64, h: f64) -> Option<f64> {
        if self.h_q >= 0.0 {
            (y < self.y_end && h > self.h_q).then_some(self.h_q)
        } else if y <= self.y_tip {
            Some(self.h_q)
        } else {
            Some(self.h_q * (self.y_top - y) / (self.y_top - self.y_tip))
        }
    }

    /// Heights where the section kinks.
    pub fn breaks(&self) -> [f64; 2] {
        [self.y_end, self.y_tip]
    }
}

impl Crack {
    /// Half-thickness `h_c` \[m\] at the crack start (the root point of the
    /// loaded flank) and its height `y_0` \[m\].
    pub fn start(profile: &ToothProfile) -> (f64, f64) {
        let y0 = profile.y_root();
        (profile.half_thickness(y0), y0)
    }

    /// Crack percentage: cracked area `int q(z) dz` over the reference area
    /// of [`Crack::reference`], by default `B h_c / sin(nu)`, the face width
    /// of the cracked gear times the length of a straight crack from the
    /// start point to the tooth centre line (100 % = a crack reaching the
    /// centre line all across the width). The seed paper defines the percentage as "the ratio of the
    /// cracked area to the total cross-sectional area" without saying which
    /// section; see the module docs for how this reference compares with
    /// its Table 2.
    pub fn percentage(&self, pair: &GearPair) -> f64 {
        let (area, reference) = self.areas(pair);
        100.0 * area / reference
    }

    /// This crack with its depths scaled ([`CrackProfile::scaled`]) so that
    /// its [`Crack::percentage`] equals `percentage` [%]: the way a crack of
    /// a given shape grows with one severity number. The result is checked
    /// with [`Crack::validate`] (the deepest tip must stay inside the tooth).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] on `field` for a negative or non-finite
    /// percentage, for a crack of zero area (no shape to scale), or when
    /// the scaled crack leaves the tooth.
    pub fn with_percentage(&self, pair: &GearPair, percentage: f64, field: &str) -> Result<Crack> {
        if !(percentage.is_finite() && percentage >= 0.0) {
            return Err(Error::invalid(
                field,
                percentage,
                "a crack percentage must be finite and non-negative",
            ));
        }
        let p0 = self.percentage(pair);
        if p0.is_nan() || p0 <= 0.0 {
            return Err(Error::invalid(
                field,
                percentage,
                "the crack to scale has zero area; give it a shape with a depth",
            ));
        }
        let c = Crack {
            profile: self.profile.scaled(percentage / p0),
            ..self.clone()
        };
        c.validate(pair, field)?;
        Ok(c)
    }

    /// The largest crack percentage this crack's shape can take
    /// ([`Crack::with_percentage`]) with its deepest tip inside the tooth:
    /// the percentage is linear in the depth scale, so it is
    /// `p q_max / q`, with `q` the shape's deepest depth and `q_max` the
    /// depth at which a tip at the angle `nu` leaves the tooth (the limit
    /// [`Crack::validate`] applies). Infinite for a crack of zero depth
    /// (no shape to scale). Percentages strictly below it are valid.
    pub fn max_percentage(&self, pair: &GearPair) -> f64 {
        let q = self.profile.max_depth();
        if q <= 0.0 {
            return f64::INFINITY;
        }
        let profile = ToothProfile::new(pair, self.gear);
        self.percentage(pair) * max_depth(&profile, self.angle) / q
    }

    /// (cracked area, reference area) \[m^2\] of [`Crack::percentage`].
    pub fn areas(&self, pair: &GearPair) -> (f64, f64) {
        let b = pair.gear_geometry(self.gear).face_width;
        let profile = ToothProfile::new(pair, self.gear);
        let (h_c, _) = Crack::start(&profile);
        let reference = match self.reference {
            CrackReference::CentreLine => b * h_c / self.angle.sin(),
            CrackReference::HalfSection => b * h_c,
            CrackReference::RootSection => 2.0 * b * h_c,
        };
        (self.profile.cracked_area(b), reference)
    }

    /// This crack with its percentage referred to `reference` (the same
    /// geometry).
    pub fn with_reference(self, reference: CrackReference) -> Crack {
        Crack { reference, ..self }
    }

    /// Checks the crack against the pair: tooth index, angle, profile, and
    /// that the deepest crack tip stays inside the tooth.
    pub fn validate(&self, pair: &GearPair, field: &str) -> Result<()> {
        let geo = pair.gear_geometry(self.gear);
        super::check_tooth(pair, self.gear, self.tooth, field)?;
        if !(self.angle > 0.0 && self.angle < std::f64::consts::FRAC_PI_2) {
            return Err(Error::invalid(
                format!("{field}.angle_deg"),
                self.angle.to_degrees(),
                "must be between 0 and 90 deg (exclusive)",
            ));
        }
        self.profile.validate(field, geo.face_width)?;
        let profile = ToothProfile::new(pair, self.gear);
        let q = self.profile.max_depth();
        let s = self.slice(&profile, q);
        let h_tip = profile.half_thickness(s.y_tip);
        if s.h_q <= -h_tip || s.y_tip >= profile.y_tip_corner() {
            let q_max = max_depth(&profile, self.angle);
            return Err(Error::invalid(
                format!("{field}.q_mm"),
                q * 1e3,
                format!(
                    "the crack tip must stay inside the tooth: at most {:.3} mm at {:.1} deg",
                    q_max * 1e3,
                    self.angle.to_degrees()
                ),
            ));
        }
        Ok(())
    }

    /// The crack geometry of a slice where the depth is `q` \[m\].
    pub(crate) fn slice(&self, profile: &ToothProfile, q: f64) -> CrackSlice {
        let (h_c, y0) = Crack::start(profile);
        let (s, c) = self.angle.sin_cos();
        let h_q = h_c - q * s;
        let y_tip = y0 + q * c;
        let y_top = profile.y_tip();
        let y_end = if h_q >= 0.0 {
            height_of_half_thickness(profile, h_q)
        } else {
            y_top
        };
        CrackSlice {
            h_q,
            y_tip,
            y_end,
            y_top,
        }
    }
}

/// The height where the half-thickness falls to `target` \[m\] (`h` decreases
/// from the root to the top), by bisection.
fn height_of_half_thickness(profile: &ToothProfile, target: f64) -> f64 {
    let (mut lo, mut hi) = (profile.y_root(), profile.y_tip());
    if profile.half_thickness(lo) <= target {
        return lo;
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if profile.half_thickness(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The deepest crack at angle `nu` whose tip stays inside the tooth \[m\]
/// (bisection on `h_c - q sin(nu) > -h(y_0 + q cos(nu))`).
fn max_depth(profile: &ToothProfile, nu: f64) -> f64 {
    let (h_c, y0) = Crack::start(profile);
    let (s, c) = nu.sin_cos();
    let inside = |q: f64| {
        let y = y0 + q * c;
        y < profile.y_tip_corner() && h_c - q * s > -profile.half_thickness(y)
    };
    let (mut lo, mut hi) = (0.0, 4.0 * h_c / s);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if inside(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}
