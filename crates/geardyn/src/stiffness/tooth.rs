//! Compliance of one tooth along its active profile, tabulated once.

use serde::Serialize;

use super::beam::{DamagedSection, LoadPoint, Moments, Section, ToothCompliance};
use super::foundation::{fillet_foundation_compliance, FoundationGeometry};
use super::params::StiffnessParams;
use super::quadrature::GaussLegendre;
use crate::error::{Error, Result};
use crate::geometry::{GearPair, Material, Which};
use crate::profile::ToothProfile;

/// Least number of Gauss points per piece with which
/// [`ComplianceTable::with_damage`] integrates the change of a damaged
/// tooth (its error estimate on the seed pinion is below 1e-5 of the
/// change).
pub const DAMAGE_QUADRATURE_POINTS: usize = 8;

/// Compliances of one tooth of one gear (per unit face width, [m^2/N]) for
/// a unit load on its involute, tabulated at evenly spaced roll distances
/// `rho = sqrt(R^2 - r_b^2)` (the distance along the line of action from the
/// base-circle tangent point) over the active profile, from the start of
/// the active profile (`rho_SAP`) to the tip.
///
/// Each node is a load point on the exact involute: height `y_c` and
/// offset `h` of the contact point, load angle `alpha_1 = alpha_R - psi(R)`
/// (`alpha_R` the pressure angle at `R`, `psi` the half angle of the tooth
/// there: the normal to the involute makes the angle `alpha_R` with the
/// tangent of the circle, which is itself turned by `psi` from the normal
/// of the centre line). Bending, shear and axial compression integrate the
/// section from the root level `y_root = r_f cos(theta_f)` (`beam.rs`): the
/// fillet by the profile's exact `h(y)`, the involute by its radius, with
/// `dy/dR = cos(psi) + sin(psi) tan(alpha_R)` (from `dpsi/dR = -tan(alpha_R)/R`),
/// so no profile equation is solved inside the quadrature. The fillet
/// foundation is Sainsot et al. (`foundation.rs`).
///
/// Between nodes the compliances are interpolated linearly in `rho`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComplianceTable {
    /// Which gear the tooth belongs to.
    pub which: Which,
    rho_start: f64,
    step: f64,
    components: Vec<ToothCompliance>,
    total: Vec<f64>,
    quadrature_error: f64,
}

impl ComplianceTable {
    /// The healthy tooth of `which` gear of `pair` (section `A = 2 h`,
    /// `I = (2h)^3 / 12`).
    pub fn healthy(pair: &GearPair, which: Which, params: &StiffnessParams) -> Result<Self> {
        Self::with_section(pair, which, params, |_, h| Section::symmetric(h))
    }

    /// A tooth of `which` gear whose section at height `y` \[m\] is
    /// `section(y, h)`, `h` the healthy half-thickness there: the hook for
    /// a damaged tooth (a crack or a spall changes `A` and `I`). The axial
    /// and shear terms use the returned area, the bending term the inertia;
    /// the fillet foundation is that of the healthy gear body.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for invalid `params`; [`Error::Numerical`] if a
    /// section is not positive or a value is not finite.
    pub fn with_section(
        pair: &GearPair,
        which: Which,
        params: &StiffnessParams,
        section: impl Fn(f64, f64) -> Section,
    ) -> Result<Self> {
        Self::with_damaged_section(pair, which, params, &[], |y, h| section(y, h).into())
    }

    /// A damaged tooth of `which` gear: as [`ComplianceTable::with_section`],
    /// with a [`DamagedSection`] at height `y` \[m\] (`section(y, h)`, `h` the
    /// healthy half-thickness there), so that bending, shear and axial
    /// compression each get their own property and an unsymmetric section
    /// its neutral-axis shift. `breaks` are heights \[m\] where the section
    /// jumps or kinks (a crack's reach, a spall's edges): the quadrature is
    /// split there, on the fillet (in the height) and on the involute (in
    /// the radius, the height converted by bisection), so each smooth piece
    /// is integrated by the Gauss rule. The fillet foundation is that of the
    /// healthy gear body. With `section = DamagedSection::healthy` the table
    /// equals [`ComplianceTable::healthy`] to rounding (the extra break
    /// points only change the quadrature).
    ///
    /// # Errors
    /// As [`ComplianceTable::with_section`].
    pub fn with_damaged_section(
        pair: &GearPair,
        which: Which,
        params: &StiffnessParams,
        breaks: &[f64],
        section: impl Fn(f64, f64) -> DamagedSection,
    ) -> Result<Self> {
        params.validate(pair.pinion.teeth)?;
        let rule = GaussLegendre::new(params.quadrature_points)?;
        let fine = GaussLegendre::new(2 * params.quadrature_points)?;
        let grid = Grid::active_profile(pair, which, params.table_intervals);
        let cuts = Cuts::new(&grid.profile, breaks);
        let coarse = grid.tabulate(&rule, &section, &cuts)?;
        let reference = grid.tabulate(&fine, &section, &cuts)?;
        let quadrature_error = coarse
            .iter()
            .zip(&reference)
            .map(|(a, b)| ((a.total() - b.total()) / b.total()).abs())
            .fold(0.0, f64::max);
        Self::checked(which, &grid, coarse, quadrature_error)
    }

    /// A damaged tooth as the change from the healthy table `healthy`
    /// (built with the same `params`): `healthy + (T_d - T_h)`, where `T_d`
    /// and `T_h` tabulate the damaged and the healthy sections with the same
    /// break points and `max(n, DAMAGE_QUADRATURE_POINTS)` Gauss points per
    /// piece. The quadrature error of the healthy table then cancels from
    /// the change, so a vanishing fault gives back `healthy` (to rounding)
    /// and a larger fault never gives a smaller compliance through the
    /// quadrature (the two tabulations share their nodes). The error
    /// estimate is the larger of the healthy table's and that of the change
    /// (the same against twice the points), relative to the total.
    ///
    /// # Errors
    /// As [`ComplianceTable::with_damaged_section`]; [`Error::InvalidInput`]
    /// if `healthy` has another number of nodes.
    pub fn with_damage(
        healthy: &ComplianceTable,
        pair: &GearPair,
        params: &StiffnessParams,
        breaks: &[f64],
        section: impl Fn(f64, f64) -> DamagedSection,
    ) -> Result<Self> {
        params.validate(pair.pinion.teeth)?;
        if healthy.len() != params.table_intervals + 1 {
            return Err(Error::invalid(
                "stiffness.table_intervals",
                params.table_intervals,
                format!("must match the healthy table's {} nodes", healthy.len()),
            ));
        }
        let which = healthy.which;
        let n_pts = params.quadrature_points.max(DAMAGE_QUADRATURE_POINTS);
        let rule = GaussLegendre::new(n_pts)?;
        let fine = GaussLegendre::new(2 * n_pts)?;
        let grid = Grid::new(pair, which, healthy.rho_start, healthy.step, healthy.len());
        let cuts = Cuts::new(&grid.profile, breaks);
        let sound = |_: f64, h: f64| DamagedSection::healthy(h);
        let tab = |rule: &GaussLegendre, sec: &dyn Fn(f64, f64) -> DamagedSection| {
            grid.tabulate(rule, &sec, &cuts)
        };
        let (dc, hc) = (tab(&rule, &section)?, tab(&rule, &sound)?);
        let (df, hf) = (tab(&fine, &section)?, tab(&fine, &sound)?);
        let mut components = Vec::with_capacity(grid.radii.len());
        let mut change_error: f64 = 0.0;
        for i in 0..grid.radii.len() {
            let base = healthy.components[i];
            let c = ToothCompliance {
                bending: base.bending + (dc[i].bending - hc[i].bending),
                shear: base.shear + (dc[i].shear - hc[i].shear),
                axial: base.axial + (dc[i].axial - hc[i].axial),
                foundation: base.foundation,
            };
            let coarse = dc[i].total() - hc[i].total();
            let finer = df[i].total() - hf[i].total();
            change_error = change_error.max(((coarse - finer) / c.total()).abs());
            components.push(c);
        }
        Self::checked(
            which,
            &grid,
            components,
            healthy.quadrature_error.max(change_error),
        )
    }

    /// The table of `components` on `grid`, after checking that every total
    /// is finite and positive.
    fn checked(
        which: Which,
        grid: &Grid,
        components: Vec<ToothCompliance>,
        quadrature_error: f64,
    ) -> Result<Self> {
        let total: Vec<f64> = components.iter().map(ToothCompliance::total).collect();
        if let Some(i) = total.iter().position(|c| !(c.is_finite() && *c > 0.0)) {
            return Err(Error::Numerical(format!(
                "{which}: tooth compliance at table node {i} is {} (must be finite and positive)",
                total[i]
            )));
        }
        Ok(ComplianceTable {
            which,
            rho_start: grid.rho_start,
            step: grid.step,
            components,
            total,
            quadrature_error,
        })
    }

    /// Roll distance of the first node (start of the active profile) \[m\].
    pub fn rho_start(&self) -> f64 {
        self.rho_start
    }

    /// Roll distance between neighbouring nodes \[m\].
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Roll distance of the last node (tip) \[m\].
    pub fn rho_end(&self) -> f64 {
        self.rho_start + self.step * (self.total.len() - 1) as f64
    }

    /// Number of nodes (intervals + 1).
    pub fn len(&self) -> usize {
        self.total.len()
    }

    /// Always false.
    pub fn is_empty(&self) -> bool {
        self.total.is_empty()
    }

    /// The compliance components at the nodes.
    pub fn components(&self) -> &[ToothCompliance] {
        &self.components
    }

    /// Largest relative change of the total compliance at a node between
    /// the table's quadrature (n points a piece) and 2 n points: the
    /// quadrature error estimate.
    pub fn quadrature_error(&self) -> f64 {
        self.quadrature_error
    }

    /// Interpolation index and weight at the table coordinate `u` (nodes at
    /// integers), clamped to the table.
    #[inline]
    fn locate(&self, u: f64) -> (usize, f64) {
        let last = self.total.len() - 1;
        let u = u.clamp(0.0, last as f64);
        let i = (u as usize).min(last - 1);
        (i, u - i as f64)
    }

    /// Total compliance [m^2/N] at the node coordinate `u` in `[0, intervals]`.
    #[inline]
    pub(crate) fn total_at_node_coordinate(&self, u: f64) -> f64 {
        let (i, w) = self.locate(u);
        self.total[i] + w * (self.total[i + 1] - self.total[i])
    }

    /// Total compliance (bending + shear + axial + foundation) [m^2/N] at
    /// roll distance `rho` \[m\], linearly interpolated (clamped to the
    /// active profile).
    #[inline]
    pub fn at(&self, rho: f64) -> f64 {
        self.total_at_node_coordinate((rho - self.rho_start) / self.step)
    }

    /// The components at roll distance `rho` \[m\], linearly interpolated.
    pub fn components_at(&self, rho: f64) -> ToothCompliance {
        let (i, w) = self.locate((rho - self.rho_start) / self.step);
        let (a, b) = (self.components[i], self.components[i + 1]);
        let l = |x: f64, y: f64| x + w * (y - x);
        ToothCompliance {
            bending: l(a.bending, b.bending),
            shear: l(a.shear, b.shear),
            axial: l(a.axial, b.axial),
            foundation: l(a.foundation, b.foundation),
        }
    }
}

/// The load point on the involute at radius `radius`.
pub(crate) fn involute_load_point(profile: &ToothProfile, radius: f64) -> LoadPoint {
    let (x, y) = profile.involute_point(radius);
    let alpha_r = (profile.base_radius / radius).min(1.0).acos();
    let psi = profile.involute_half_angle(radius);
    LoadPoint {
        height: y,
        offset: x,
        angle: alpha_r - psi,
    }
}

/// Gauss-Legendre points per smooth piece of [`beam_segment`] (16 reach the
/// 32-point result to 3e-7 on the seed pair's fillet, `tests`).
pub(crate) const SEGMENT_QUADRATURE_POINTS: usize = 16;

/// The bending, shear and axial compliances per unit width of the healthy
/// tooth for the load `load`, from the height `y_from` up to the load's
/// height only: the part of the cantilever integrals of `beam.rs` over
/// `[y_from, y_c]` (same integrands, same moment arms about the load point,
/// clamped at the profile's root level; foundation left at zero), by
/// Gauss-Legendre quadrature in the height on the fillet and the involute
/// pieces (split at the form point) with `rule`
/// ([`SEGMENT_QUADRATURE_POINTS`] points by default). Empty (zero) when
/// `y_from >= y_c`.
///
/// The coupled model subtracts the part above the load line's crossing of
/// the centre line, which its finite-depth contact term already covers
/// ([`super::CoupledModel`]).
pub(crate) fn beam_segment(
    profile: &ToothProfile,
    load: &LoadPoint,
    y_from: f64,
    material: &Material,
    rule: &GaussLegendre,
) -> Result<ToothCompliance> {
    let y0 = profile.y_root();
    let (a, b) = (y_from.max(y0), load.height);
    let mut m = Moments::default();
    if a < b {
        let curve = |y: f64| {
            (
                y,
                1.0,
                DamagedSection::from(Section::symmetric(profile.half_thickness(y))),
            )
        };
        let yf = profile.y_form();
        if a < yf && yf < b {
            m.add(rule, y0, a, yf, &curve)?;
            m.add(rule, y0, yf, b, &curve)?;
        } else {
            m.add(rule, y0, a, b, &curve)?;
        }
    }
    Ok(m.compliance(y0, load, material))
}

/// Plane-strain beam compliance of `c` [m^2/N]: bending and axial
/// compression with `E / (1 - nu^2)`, shear with `G` (its foundation ignored).
pub(crate) fn plane_strain(c: &ToothCompliance, material: &Material) -> f64 {
    let nu = material.poisson_ratio;
    (c.bending + c.axial) * (1.0 - nu * nu) + c.shear
}

/// One healthy tooth under one load as the coupled model takes it: the
/// plane-strain beams from the root up to the load line's crossing of the
/// centre line [m^2/N] (above it the finite-depth contact covers the
/// tooth), the generalized root load vector (`super::body::root_load`) and the
/// contact's depth to the centre line along the load line \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ToothTerm {
    pub beam: f64,
    pub w: [f64; 3],
    pub depth: f64,
}

/// The [`ToothTerm`] of `profile`'s tooth (root circle `root_radius` \[m\])
/// under `load`, its beams by [`beam_segment`] with `rule`; no beam (0)
/// where the crossing lies below the root level.
pub(crate) fn tooth_term(
    profile: &ToothProfile,
    load: &LoadPoint,
    root_radius: f64,
    material: &Material,
    rule: &GaussLegendre,
) -> Result<ToothTerm> {
    let y_cross = load.height - load.offset * load.angle.tan();
    let whole = beam_segment(profile, load, profile.y_root(), material, rule)?;
    let above = beam_segment(profile, load, y_cross, material, rule)?;
    Ok(ToothTerm {
        beam: (plane_strain(&whole, material) - plane_strain(&above, material)).max(0.0),
        w: super::body::root_load(load.angle, y_cross - root_radius),
        depth: load.offset / load.angle.cos(),
    })
}

/// Break points of a damaged section: heights on the fillet, radii on the involute.
struct Cuts {
    fillet: Vec<f64>,
    involute: Vec<f64>,
}

impl Cuts {
    fn new(profile: &ToothProfile, breaks: &[f64]) -> Cuts {
        let (y0, yf) = (profile.y_root(), profile.y_form());
        let mut fillet: Vec<f64> = breaks
            .iter()
            .copied()
            .filter(|&y| y > y0 && y < yf)
            .collect();
        fillet.sort_by(f64::total_cmp);
        let y_top = profile.y_tip_corner();
        let mut involute: Vec<f64> = breaks
            .iter()
            .copied()
            .filter(|&y| y > yf && y < y_top)
            .map(|y| {
                // y(R) on the involute increases with R: bisection.
                let (mut lo, mut hi) = (profile.form_radius, profile.tip_radius);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if profile.involute_point(mid).1 < y {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                0.5 * (lo + hi)
            })
            .collect();
        involute.sort_by(f64::total_cmp);
        Cuts { fillet, involute }
    }
}

/// The load points of a table on one tooth, evenly spaced in roll
/// distance, and what every tabulation on them needs.
struct Grid<'a> {
    profile: ToothProfile,
    /// Radii of the nodes \[m\].
    radii: Vec<f64>,
    rho_start: f64,
    step: f64,
    found: FoundationGeometry,
    material: &'a Material,
}

impl<'a> Grid<'a> {
    /// `nodes` load points from roll distance `rho_start` by `step` \[m\].
    fn new(pair: &'a GearPair, which: Which, rho_start: f64, step: f64, nodes: usize) -> Self {
        let geo = pair.gear_geometry(which);
        let rb = geo.base_radius;
        Grid {
            profile: ToothProfile::new(pair, which),
            radii: (0..nodes)
                .map(|i| (rb * rb + (rho_start + step * i as f64).powi(2)).sqrt())
                .collect(),
            rho_start,
            step,
            found: FoundationGeometry {
                root_radius: geo.root_radius,
                bore_radius: geo.bore_radius,
                root_half_angle: geo.root_half_angle,
            },
            material: &pair.spec.material,
        }
    }

    /// The active profile, from its start (`rho_SAP`) to the tip, in
    /// `intervals` equal steps.
    fn active_profile(pair: &'a GearPair, which: Which, intervals: usize) -> Self {
        let geo = pair.gear_geometry(which);
        let rb = geo.base_radius;
        let rho_start = (geo.sap_radius.powi(2) - rb * rb).max(0.0).sqrt();
        let rho_end = (geo.tip_radius.powi(2) - rb * rb).sqrt();
        let step = (rho_end - rho_start) / intervals as f64;
        Self::new(pair, which, rho_start, step, intervals + 1)
    }

    /// The compliances at every node for the section `section(y, h)`,
    /// integrated from the root level by `rule` on every smooth piece: the
    /// fillet in the height (exact `h(y)` from the profile), the involute
    /// in the radius, each split at the `cuts` and at the nodes, so that a
    /// whole table costs one pass over the tooth.
    fn tabulate(
        &self,
        rule: &GaussLegendre,
        section: &impl Fn(f64, f64) -> DamagedSection,
        cuts: &Cuts,
    ) -> Result<Vec<ToothCompliance>> {
        let profile = &self.profile;
        let y0 = profile.y_root();
        let mut m = Moments::default();
        let fillet = |y: f64| {
            let h = profile.half_thickness(y);
            (y, 1.0, section(y, h))
        };
        let mut a = y0;
        for &b in &cuts.fillet {
            m.add(rule, y0, a, b, &fillet)?;
            a = b;
        }
        m.add(rule, y0, a, profile.y_form(), &fillet)?;
        let rb = profile.base_radius;
        let involute = |r: f64| {
            let (x, y) = profile.involute_point(r);
            let psi = profile.involute_half_angle(r);
            let tan_a = ((r * r - rb * rb).max(0.0)).sqrt() / rb;
            let dy = psi.cos() + psi.sin() * tan_a;
            (y, dy, section(y, x))
        };
        let mut lo = profile.form_radius;
        let mut out = Vec::with_capacity(self.radii.len());
        for &r in &self.radii {
            if r > lo {
                let mut a = lo;
                for &c in cuts.involute.iter().filter(|&&c| c > lo && c < r) {
                    m.add(rule, y0, a, c, &involute)?;
                    a = c;
                }
                m.add(rule, y0, a, r, &involute)?;
                lo = r;
            }
            let load = involute_load_point(profile, r);
            let mut c = m.compliance(y0, &load, self.material);
            c.foundation = fillet_foundation_compliance(&self.found, &load, self.material);
            out.push(c);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `beam_segment` from the root is the whole beam part of the table
    /// (a second quadrature: 16 Gauss points in the height on two pieces
    /// against the table's pieces split at every node, the involute in the
    /// radius; the table with 32 points a piece, as its default 2 points
    /// integrate the fillet in one piece to 0.7 % in bending at the lowest
    /// load point), and it vanishes from the load's own height; from the
    /// load line's centre-line crossing it is a positive part of the whole.
    #[test]
    fn beam_segment_against_the_table() {
        let pair = GearPair::seed_paper();
        for which in [Which::Pinion, Which::Gear] {
            let params = StiffnessParams {
                quadrature_points: 32,
                ..StiffnessParams::default()
            };
            let table = ComplianceTable::healthy(&pair, which, &params).unwrap();
            let profile = ToothProfile::new(&pair, which);
            let rb = pair.gear_geometry(which).base_radius;
            let m = &pair.spec.material;
            let mut below = 0;
            let rule = GaussLegendre::new(SEGMENT_QUADRATURE_POINTS).unwrap();
            for (i, c) in table.components().iter().enumerate() {
                let rho = table.rho_start() + table.step() * i as f64;
                let load = involute_load_point(&profile, (rb * rb + rho * rho).sqrt());
                let whole = beam_segment(&profile, &load, profile.y_root(), m, &rule).unwrap();
                for (a, b) in [
                    (whole.bending, c.bending),
                    (whole.shear, c.shear),
                    (whole.axial, c.axial),
                ] {
                    assert!(
                        (a - b).abs() < 1e-5 * b,
                        "{which:?} node {i}: {a:e} vs {b:e}"
                    );
                }
                assert_eq!(whole.foundation, 0.0);
                let none = beam_segment(&profile, &load, load.height, m, &rule).unwrap();
                assert_eq!(none.bending + none.shear + none.axial, 0.0);
                let y_cross = load.height - load.offset * load.angle.tan();
                let above = beam_segment(&profile, &load, y_cross, m, &rule).unwrap();
                let (s, w) = (
                    above.bending + above.shear + above.axial,
                    whole.bending + whole.shear + whole.axial,
                );
                // Below the root level when the load line crosses the centre
                // line inside the body (the gear's lowest contact points):
                // then all of the beam lies above the crossing.
                if y_cross > profile.y_root() {
                    assert!(s > 0.0 && s < w, "{which:?} node {i}: {s:e} of {w:e}");
                } else {
                    assert_eq!(s, w);
                    below += 1;
                }
            }
            println!("{which:?}: crossing below the root level at {below} nodes");
            assert!(below <= table.len() / 4);
        }
    }
}
