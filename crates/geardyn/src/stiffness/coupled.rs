//! Coupled mesh stiffness: tooth pairs coupled through the gear bodies,
//! load-dependent line contact, load sharing solved under the load.

use std::f64::consts::TAU;

use serde::{Deserialize, Serialize};

use super::beam::LoadPoint;
use super::body::{body_compliance, root_load, GearBody, Influence};
use super::contact::LineContact;
use super::corner::{CornerModel, CornerTerm};
use super::curve::MeshStiffness;
use super::mesh::{MeshModel, SliceContact};
use super::params::StiffnessParams;
use super::plate::{plate_harmonics, BodyPlate, PlateTheory};
use super::quadrature::GaussLegendre;
use super::tooth::{
    beam_segment, involute_load_point, plane_strain, tooth_term, ToothTerm,
    SEGMENT_QUADRATURE_POINTS,
};
use super::tooth_plate::{PlatePoint, ToothPlate};
use crate::error::{Error, Result};
use crate::geometry::{GearGeometry, GearPair, Material, Which};
use crate::profile::ToothProfile;

/// Which mesh stiffness model produces K.
///
/// The default is [`StiffnessModel::Coupled`], the model checked against
/// geardyn's finite elements (issue 10's targets: 2-D within 2 % mean and
/// 4 % max over the mesh cycle, load shares within 0.02, 3-D helical within
/// 3 % mean; `docs/validation/coupled`). [`StiffnessModel::Paper`] stays
/// the named option that reproduces the seed paper's figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StiffnessModel {
    /// The seed paper's potential-energy model ([`MeshModel`]): independent
    /// tooth pairs in parallel, Sainsot's foundation per tooth, constant
    /// Hertz contact; load independent.
    Paper,
    /// [`CoupledModel`]: the tooth pairs coupled through the gear bodies,
    /// load-dependent contact, load sharing solved under the torque (the
    /// default).
    #[default]
    Coupled,
}

impl StiffnessModel {
    /// `"paper"` or `"coupled"`.
    pub fn name(self) -> &'static str {
        match self {
            StiffnessModel::Paper => "paper",
            StiffnessModel::Coupled => "coupled",
        }
    }
}

impl std::fmt::Display for StiffnessModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Settings of the coupled model. A field left out when deserialising
/// takes its value from [`CoupledParams::default`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CoupledParams {
    /// Fourier harmonics of the gear-body solution ([`GearBody`]).
    pub body_harmonics: usize,
    /// Newton tolerance on the load balance and the compatibility,
    /// relative to the total load and the approach.
    pub tolerance: f64,
    /// Most Newton iterations per mesh position.
    pub max_iterations: usize,
    /// The section in which the tooth beams and the local contact of a
    /// helical slice are taken ([`ToothSection`]); no effect on a spur pair
    /// or on [`CoupledModel::solve_section`].
    pub tooth_section: ToothSection,
    /// Load-extended contact of the transverse section: the tip corners of
    /// the pairs just outside the path of contact join the load sharing
    /// where the deflection closes their gap ([`CornerModel`]). On by
    /// default (without it the model is 16-24 % below the 2-D FE at the
    /// ends of the seed pair's single-contact zone, with it within 2.3 %,
    /// `docs/validation/coupled`); off, only the path carries load.
    pub extended_contact: bool,
    /// Out-of-plane bending of the gear bodies under the axial components
    /// of the helical mesh forces ([`BodyPlate`]): every loaded slice of a
    /// helical pair is coupled with every other through the bending of
    /// both bodies. No effect on a spur pair or on
    /// [`CoupledModel::solve_section`]. With it the model ignores
    /// [`StiffnessParams::axial_correction`] (the paper's `cos^2(beta_b)`
    /// on K, its stand-in for the axial force, which the bending models):
    /// K is the stiffness along the transverse line of action, as the 3-D
    /// FE measures it.
    pub body_bending: bool,
    /// The plate theory of the bending bodies: [`PlateTheory::Mindlin`]
    /// (shear-deformable, the default: gear bodies are thick plates) or
    /// [`PlateTheory::Kirchhoff`] (thin plates, for comparison).
    pub plate_theory: PlateTheory,
    /// The teeth as cantilever plates along the face width
    /// ([`ToothPlate`]): a slice's load also bends the slices of the same
    /// tooth beside it. Couples the slices of each tooth pair; a helical
    /// pair needs [`ToothSection::Transverse`] teeth. On by default (it brings the
    /// model 0.6-1.2 % nearer the 3-D FE at 20 and 30 deg,
    /// `docs/validation/coupled`). A spur pair's slices loaded alike it
    /// leaves almost unchanged (the free ends' anticlastic bending only);
    /// it matters where their loads differ along the face (a helical
    /// pair's inclined lines, a fault, a partial contact). No effect on
    /// [`CoupledModel::solve_section`].
    pub tooth_plate: bool,
}

/// The section in which the coupled model takes the tooth beams (bending,
/// shear, axial compression) and the local contact of a helical slice.
///
/// - `Transverse`: each slice is the transverse section, a spur tooth of
///   the transverse profile in plane strain, loaded along the transverse
///   line of action (the slicing method of the helical potential-energy
///   literature, and of the seed paper).
/// - `Normal`: the tooth of a slice is the virtual spur tooth of the normal
///   section (ISO 6336-1:2019 clause 9 and ISO 6336-3, which take the
///   flexibility and the root stress of a helical tooth from the virtual
///   spur gear of `z_n = z / (cos^2(beta_b) cos(beta))` teeth, the normal
///   module and the normal pressure angle), in plane strain along the helix,
///   under the normal flank force. Derivation of the conversion: a slice of
///   axial width `dz` carries the transverse force `q_t dz`, the normal force
///   `q_t dz / cos(beta_b)`, on `dz / cos(beta)` of helix, so the normal
///   load per unit length of helix is `p = q_t cos(beta) / cos(beta_b)`; the
///   virtual tooth deflects `w = lambda_n p` along the flank normal, and the
///   rigid approach `delta` along the transverse line of action moves the
///   flank by `delta cos(beta_b)` along its normal, so the slice adds
///   `delta = lambda_n q_t cos(beta) / cos^2(beta_b)` per unit transverse load
///   and width. Why it differs from `Transverse`: the transverse slice keeps
///   the tooth in plane strain across the face (no axial displacement) and
///   drops the work of the axial force `F_t tan(beta_b)`; the frictionless
///   flank force is normal to the flank, so the tooth bends as a plate of
///   its normal thickness `s_n = s_t cos(beta)`: for a straight ridge of
///   uniform height both models give the bending deflection in the ratio
///   `1 / cos^4(beta)` and the shear in `1 / cos^2(beta)` (the pressure
///   angles cancel through `cos(alpha_n) cos(beta) = cos(alpha_t) cos(beta_b)`).
///   The same holds for the foundation of the tooth (the root rotation
///   and shear of Sainsot's or the annulus' self term go with the root
///   thickness, `s_f,n = s_f,t cos(beta)`), so the self term of the body
///   under the loaded tooth is the virtual gear's body's (an annulus from its
///   root to its bore, [`GearBody`]), converted alike. The contact is that of
///   the normal section too: the normal radius of curvature
///   `rho / cos(beta_b)` and the virtual tooth's depth to its centre line,
///   under the normal load per unit length of the contact line, which is
///   `q_t`. The cross terms of the bodies (one tooth's load deflecting the
///   body under another) stay those of the real, transverse bodies: the
///   teeth lie around the transverse circle.
///
/// Assumptions of `Normal`: the virtual body's self term includes its
/// global part (the annulus twisting between root and bore), which belongs
/// to the real body, so that part is taken at the virtual gear's
/// proportions; the virtual tooth count is rounded to a whole number
/// (34.08 -> 34 and 81.1 -> 81 for the seed pair); a contact point
/// maps to the point of the virtual involute at the same height above the
/// reference circle (the two sections share their radial direction, and
/// addendum and dedendum are the same multiples of `m_n`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ToothSection {
    /// The transverse section ([`CoupledModel`]'s slices as spur sections):
    /// the default. With the gear bodies' bending
    /// ([`CoupledParams::body_bending`]) it is the nearer the 3-D FE at the
    /// helix angles checked, and FE runs with stiff gear bodies find the
    /// teeth and the contact of the helical solid as compliant as the
    /// transverse slices' (within 6 %), not as the normal section's (16 %
    /// more compliant); `docs/validation/coupled`.
    #[default]
    Transverse,
    /// The normal section (the virtual spur gear of ISO 6336): the default
    /// before the bodies' bending was modelled, when it stood in for part of
    /// the compliance the bending has.
    Normal,
}

impl Default for CoupledParams {
    /// 4096 harmonics (doubling them changes the body compliances of the
    /// seed pair by less than 2e-4, `tests`), tolerance 1e-10, 50 iterations,
    /// the transverse section for helical teeth, extended contact on, the
    /// bodies bending as Mindlin plates, the teeth's plates on.
    fn default() -> Self {
        CoupledParams {
            body_harmonics: 4096,
            tolerance: 1e-10,
            max_iterations: 50,
            tooth_section: ToothSection::Transverse,
            extended_contact: true,
            body_bending: true,
            plate_theory: PlateTheory::Mindlin,
            tooth_plate: true,
        }
    }
}

/// Per-node geometry of one gear's tooth for the coupled model.
#[derive(Debug, Clone, PartialEq, Serialize)]
struct NodeTable {
    /// Sainsot's foundation compliance (what the paper model adds) [m^2/N].
    sainsot: Vec<f64>,
    /// Bending + axial compliance of the healthy tooth [m^2/N] (their
    /// plane-strain value is `1 - nu^2` times it).
    bending_axial: Vec<f64>,
    /// Plane-strain beam compliance (bending, shear, axial) of the healthy
    /// tooth between the load line's crossing of the centre line and the
    /// contact point [m^2/N]: the part of the paper's beam integrals that
    /// the finite-depth contact term (which runs from the contact point to
    /// that crossing) covers already, subtracted (see [`CoupledModel`]).
    beam_above: Vec<f64>,
    /// Load angle alpha_1 \[rad\].
    alpha: Vec<f64>,
    /// Height of the load line's crossing of the centre line above the root circle \[m\].
    uf: Vec<f64>,
    /// Distance from the contact point to the centre line along the load line \[m\].
    depth: Vec<f64>,
    /// Radius of curvature of the involute (roll distance) \[m\].
    rho: Vec<f64>,
    /// [`ToothSection::Normal`]: the virtual normal-section tooth's own
    /// compliance (plane-strain beams below its crossing and the self term
    /// of its body) converted to the transverse slice (`cos(beta) /
    /// cos^2(beta_b)` times it), less the transverse tooth's [m^2/N]; zero
    /// for a spur pair or [`ToothSection::Transverse`].
    section_change: Vec<f64>,
    /// The contact point's distance to the centre line of a helical slice's
    /// tooth along its load line \[m\]: the virtual tooth's with
    /// [`ToothSection::Normal`], else (and for a spur pair) `depth`.
    section_depth: Vec<f64>,
}

/// Values of a [`NodeTable`] at a table coordinate.
#[derive(Debug, Clone, Copy)]
struct NodeValues {
    /// Load angle alpha_1 \[rad\] and the height of the load line's
    /// crossing of the centre line above the root circle \[m\].
    alpha: f64,
    uf: f64,
    sainsot: f64,
    bending_axial: f64,
    beam_above: f64,
    w: [f64; 3],
    depth: f64,
    rho: f64,
    section_change: f64,
    section_depth: f64,
}

impl NodeTable {
    fn new(
        pair: &GearPair,
        model: &MeshModel,
        which: Which,
        normal: Option<(&GearPair, &GearBody, &GearBody)>,
    ) -> Result<NodeTable> {
        let table = match which {
            Which::Pinion => model.pinion_table(),
            Which::Gear => model.gear_table(),
        };
        let profile = ToothProfile::new(pair, which);
        let geo = pair.gear_geometry(which);
        let rb = geo.base_radius;
        let n = table.len();
        let mut t = NodeTable {
            sainsot: Vec::with_capacity(n),
            bending_axial: Vec::with_capacity(n),
            beam_above: Vec::with_capacity(n),
            alpha: Vec::with_capacity(n),
            uf: Vec::with_capacity(n),
            depth: Vec::with_capacity(n),
            rho: Vec::with_capacity(n),
            section_change: Vec::with_capacity(n),
            section_depth: Vec::with_capacity(n),
        };
        let rule = GaussLegendre::new(SEGMENT_QUADRATURE_POINTS)?;
        let material = &pair.spec.material;
        let virtual_tooth = normal.map(|(v, vbody, body)| VirtualTooth {
            profile: ToothProfile::new(v, which),
            geometry: *v.gear_geometry(which),
            shift: v.gear_geometry(which).pitch_radius - geo.pitch_radius,
            factor: pair.spec.helix_angle.cos() / pair.base_helix_angle.cos().powi(2),
            body: vbody.self_influence(),
            real_body: body.self_influence(),
        });
        for (i, c) in table.components().iter().enumerate() {
            let rho = table.rho_start() + table.step() * i as f64;
            let r = (rb * rb + rho * rho).sqrt();
            let load = involute_load_point(&profile, r);
            let y_cross = load.height - load.offset * load.angle.tan();
            let above = beam_segment(&profile, &load, y_cross, material, &rule)?;
            t.sainsot.push(c.foundation);
            t.bending_axial.push(c.bending + c.axial);
            t.beam_above.push(plane_strain(&above, material));
            t.alpha.push(load.angle);
            t.uf.push(y_cross - geo.root_radius);
            let depth = load.offset / load.angle.cos();
            t.depth.push(depth);
            t.rho.push(rho);
            match &virtual_tooth {
                None => {
                    t.section_change.push(0.0);
                    t.section_depth.push(depth);
                }
                Some(v) => {
                    let (change, depth) = v.change(&profile, &load, geo, r, material, &rule)?;
                    t.section_change.push(change);
                    t.section_depth.push(depth);
                }
            }
        }
        Ok(t)
    }

    #[inline]
    fn at(&self, u: f64) -> NodeValues {
        let last = self.rho.len() - 1;
        let u = u.clamp(0.0, last as f64);
        let i = (u as usize).min(last - 1);
        let w = u - i as f64;
        let l = |v: &[f64]| v[i] + w * (v[i + 1] - v[i]);
        let (alpha, uf) = (l(&self.alpha), l(&self.uf));
        NodeValues {
            alpha,
            uf,
            sainsot: l(&self.sainsot),
            bending_axial: l(&self.bending_axial),
            beam_above: l(&self.beam_above),
            w: root_load(alpha, uf),
            depth: l(&self.depth),
            rho: l(&self.rho),
            section_change: l(&self.section_change),
            section_depth: l(&self.section_depth),
        }
    }
}

/// One gear's virtual normal-section tooth ([`ToothSection::Normal`]).
struct VirtualTooth {
    profile: ToothProfile,
    geometry: GearGeometry,
    /// Radius shift from the real to the virtual tooth at equal height over
    /// the reference circle \[m\].
    shift: f64,
    /// `cos(beta) / cos^2(beta_b)`: the virtual tooth's compliance per unit
    /// helix length to the transverse slice's.
    factor: f64,
    /// Self influence of the virtual body and of the real body.
    body: Influence,
    real_body: Influence,
}

impl VirtualTooth {
    /// The change `factor (beams_n + self_n) - (beams_t + self_t)` of the
    /// tooth's own compliance [m^2/N] (plane-strain beams below the load
    /// line's crossing of the centre line, and the body's self term) for the
    /// real contact `load` at radius `r`, and the virtual tooth's depth from
    /// the contact point to its centre line \[m\].
    fn change(
        &self,
        profile: &ToothProfile,
        load: &LoadPoint,
        geo: &GearGeometry,
        r: f64,
        material: &Material,
        rule: &GaussLegendre,
    ) -> Result<(f64, f64)> {
        let rv = r + self.shift;
        let form = self.geometry.form_radius;
        if rv < form {
            return Err(Error::Geometry(format!(
                "{}: the contact at radius {r} m maps below the form circle ({form} m) of the \
                 virtual normal-section tooth",
                geo.which
            )));
        }
        let real = tooth_term(profile, load, geo.root_radius, material, rule)?;
        let vload = involute_load_point(&self.profile, rv);
        let virt = tooth_term(
            &self.profile,
            &vload,
            self.geometry.root_radius,
            material,
            rule,
        )?;
        let own = |t: &ToothTerm, g: &Influence| t.beam + body_compliance(&t.w, g, &t.w);
        Ok((
            self.factor * own(&virt, &self.body) - own(&real, &self.real_body),
            virt.depth,
        ))
    }
}

/// The virtual spur pair of the normal section of `pair` (ISO 6336-1:2019
/// clause 9: `z_n = z / (cos^2(beta_b) cos(beta))`, rounded to whole teeth;
/// the normal module, pressure angle, rack, profile shifts and face widths;
/// the bores scaled with the reference radii): the teeth of
/// [`ToothSection::Normal`].
///
/// # Errors
/// As [`GearPair::new`] (a virtual pair that is not a valid spur pair).
pub fn virtual_spur_pair(pair: &GearPair) -> Result<GearPair> {
    let mut spec = pair.spec;
    let module = spec.normal_module;
    let scale = 1.0 / (pair.base_helix_angle.cos().powi(2) * spec.helix_angle.cos());
    for (g, geo) in [
        (&mut spec.pinion, &pair.pinion),
        (&mut spec.gear, &pair.gear),
    ] {
        let zn = (geo.teeth as f64 * scale).round() as u32;
        // The virtual reference radius m_n z_n / 2 over the real one.
        g.bore_radius *= 0.5 * module * zn as f64 / geo.pitch_radius;
        g.teeth = zn;
    }
    spec.helix_angle = 0.0;
    GearPair::new(spec)
}

/// One tooth pair's load at one mesh position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PairLoad {
    /// Pinion tooth index (as [`super::ToothPairContact::pinion_tooth`]).
    pub pinion_tooth: u32,
    /// Gear tooth index.
    pub gear_tooth: u32,
    /// Load of the pair along the transverse line of action, summed over
    /// its slices \[N\].
    pub load: f64,
    /// Its fraction of the total load.
    pub share: f64,
    /// Its loaded slices.
    pub slices: u32,
    /// Load-extended contact: a tip corner outside the path of contact
    /// ([`CornerModel`]); `load` is then the corner force's share of the
    /// load along the line of action (`lambda F_c`).
    pub extended: bool,
}

/// The solved load sharing at one mesh position.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadedMesh {
    /// Total load along the transverse line of action \[N\].
    pub load: f64,
    /// Approach of the gears along the line of action, the loaded static
    /// transmission error of perfect involutes \[m\] (with the axial
    /// correction: `load / secant`).
    pub approach: f64,
    /// Secant mesh stiffness `load / approach` [N/m].
    pub secant: f64,
    /// Tangent mesh stiffness `d load / d approach` [N/m].
    pub tangent: f64,
    /// Loads of the pairs in contact.
    pub pairs: Vec<PairLoad>,
    /// Newton iterations used.
    pub iterations: usize,
}

/// The coupled mesh over one revolution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoupledResult {
    /// Secant stiffness K_s = F / delta at the load.
    pub secant: MeshStiffness,
    /// Tangent stiffness K_t = dF / d delta at the load.
    pub tangent: MeshStiffness,
    /// Loaded static transmission error along the line of action \[m\].
    pub transmission_error: Vec<f64>,
    /// Total load along the transverse line of action \[N\].
    pub load: f64,
    /// Most Newton iterations at any position.
    pub max_iterations: usize,
    pairs: Vec<PairLoad>,
    offsets: Vec<usize>,
}

impl CoupledResult {
    /// Pair loads at sample `i`.
    pub fn pairs(&self, i: usize) -> &[PairLoad] {
        &self.pairs[self.offsets[i]..self.offsets[i + 1]]
    }

    /// Load share of pinion tooth `tooth` at every sample (0 out of contact).
    pub fn tooth_share(&self, tooth: u32) -> Vec<f64> {
        (0..self.secant.len())
            .map(|i| {
                self.pairs(i)
                    .iter()
                    .filter(|p| p.pinion_tooth == tooth)
                    .map(|p| p.share)
                    .sum()
            })
            .collect()
    }
}

/// One loaded slice of one pair in the system.
#[derive(Debug, Clone, Copy)]
struct Unknown {
    mesh_index: i64,
    slice: usize,
    /// Axial width carried \[m\].
    width: f64,
    /// Beam compliances of both teeth per unit width [m^2/N].
    beam: f64,
    w1: [f64; 3],
    w2: [f64; 3],
    contact: LineContact,
    /// Each gear's contact point for the plate ([`BodyPlate`]): its polar
    /// angle from the gear's point of tangency of the line of action
    /// \[rad\] and its height above the root circle \[m\].
    plate: [(f64, f64); 2],
    /// Each gear's load on its tooth plate ([`ToothPlate`]): the load
    /// line's crossing of the centre line and `cos(alpha_1)`, the share of
    /// a unit load normal to the centre line (zero without the plates).
    tooth: [(PlatePoint, f64); 2],
}

/// The coupled mesh stiffness model.
///
/// At each mesh position the loaded slices of the tooth pairs in contact
/// (the slices and table nodes of [`MeshModel`]) carry unknown loads `F_p`
/// and the gears approach by `delta` along the line of action; compatibility
/// of every loaded slice and the balance of the load,
///
/// `sum_q C_pq F_q + d_c,p(F_p / w_p) / cos(beta_b) = delta`,  `sum_p F_p = F`,
///
/// are solved by Newton's method (Schur complement on `delta`). `C_pq` is the
/// compliance matrix per slice: the beam compliances (bending, shear, axial,
/// as in the paper model) of both teeth of `p` on the diagonal, plus the
/// body compliance of each gear between the teeth of `p` and `q` when they
/// lie in the same transverse slice ([`GearBody`]: self and cross terms of
/// one annulus solution, `w_p^T G(m) w_q` with `m` the number of pitches
/// between the teeth; on the diagonal over the pair's loaded width, off it
/// under the slice's mean line load, so `C` stays symmetric). `d_c` is the load-dependent line contact of
/// finite depth ([`LineContact`]) at the load per unit length `F_p / w_p`.
///
/// Along the face width (a helical pair, [`CoupledParams::body_bending`]):
/// every pair of loaded slices, of any tooth pair, adds the out-of-plane
/// bending of both gear bodies under the axial force `F_q tan(beta_b)` that
/// comes with the transverse load `F_q`: `tan^2(beta_b) sum_gears G(delta_pq,
/// h_p, h_q)` ([`BodyPlate`], a Mindlin plate clamped at the bore, loaded
/// at the root circle under the tooth by the axial force and its moment
/// about the root, `h` the contact's height above the root circle,
/// `delta_pq` the angle between the contact points around the gear). The
/// kinematics: the frictionless contact force of a slice is normal to its
/// contact line in the plane of action, `F_q (e_t + tan(beta_b) e_z)` with
/// `e_t` along the transverse line of action, so the transverse approach
/// work-conjugate to `F_q` is `(u_1 - u_2) . (e_t + tan(beta_b) e_z)`: the
/// axial displacement of a contact point changes it by `tan(beta_b) u_z`.
/// This couples all slices, so the loads of a helical mesh position are
/// solved as one system (the slices are independent groups without it).
/// Only the axial force loads the plates: the in-plane forces of the slices
/// stay with their plane-strain sections.
///
/// The teeth along the face width ([`CoupledParams::tooth_plate`]): the
/// slices of one tooth pair add, for each gear, the coupling of the tooth
/// as a cantilever plate ([`ToothPlate::coupling`]: the plate's compliance
/// less that of independent strips) between their loads' components
/// normal to the centre line, `cos(alpha_p) cos(alpha_q) P(s_p, x_p; s_q,
/// x_q)` at the heights `x` of the load lines' crossings of the centre
/// line. This too couples the slices (of any pair, spur or helical), so
/// they are solved as one system.
///
/// The contact of a helical slice, `1 / cos(beta_b)`: `F_p` is the load along
/// the transverse line of action and `delta` the approach along it (the
/// quantities of the slices' beams and bodies, which are transverse
/// sections). The contact force is along the flank normal, which lies in
/// the plane of action at `beta_b` to the transverse plane: `F_n = F_p /
/// cos(beta_b)` on a contact line of length `w_p / cos(beta_b)`, so the load
/// per unit length of line is `F_p / w_p` (as in a spur slice); the local
/// approach `d_c` is along the normal, and a rigid rotation of the pinion
/// approaches the flanks along the normal by `delta cos(beta_b)`, so the
/// contact adds `d_c / cos(beta_b)` to `delta`. (The paper's Hertz term takes
/// `k_h = pi E L / (4 (1 - nu^2))` with `L = b / cos(beta_b)`, a normal
/// stiffness, and converts the whole of K by its axial correction
/// `cos^2(beta_b)`; the coupled model converts the contact alone, where the
/// conversion belongs, and keeps that correction as the named setting.)
///
/// Secant `F / delta`, tangent `dF / d delta = sum(A^{-1} 1)` (`A` the
/// Jacobian), both times the axial correction when it is on and the bodies'
/// bending off (as the paper model; with the bending, which models the
/// axial force, never), and each pair's share of `F`.
///
/// Load-extended contact (the transverse section, [`CoupledModel::solve_section`],
/// with [`CoupledParams::extended_contact`]): the pair that has just left
/// the path and the one about to enter it touch at a tip corner, outside
/// the path, once the deflection closes the corner's exact no-load gap
/// ([`CornerModel`]); each is an unknown of the load sharing with its gap
/// and an active set (`f >= 0`, the remaining gap `>= 0`, one of them zero),
/// its compliance from the beams and bodies of both teeth at their own load
/// points and a corner contact.
///
/// The teeth of a helical slice (beams, the body's self term, the contact's
/// curvature and depth) are those of the section [`CoupledParams::tooth_section`]
/// names: by default the transverse section, else the normal section's
/// virtual spur tooth ([`ToothSection::Normal`], with its derivation).
///
/// Assumptions: perfect involutes (no profile errors or relief), sharp tip
/// corners (no tip rounding), no friction, rigid hubs at the bores; along
/// the face width the slices are coupled through the bodies' out-of-plane
/// bending and the teeth's plates only (the bodies' and the contact's
/// in-plane deformation stays that of plane-strain sections: no spreading
/// of a slice's load to its neighbours there); solid
/// gear bodies (no webs or rims); the helical slices ([`CoupledModel::compute`],
/// [`CoupledModel::solve_at`]) carry load on the path only.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoupledModel {
    mesh: MeshModel,
    nodes: [NodeTable; 2],
    bodies: [GearBody; 2],
    material: Material,
    cos_beta_b: f64,
    /// Factor on a helical slice's equivalent radius of curvature:
    /// `1 / cos(beta_b)` (the normal section's) with [`ToothSection::Normal`]
    /// teeth, else 1.
    slice_radius_factor: f64,
    teeth: (u32, u32),
    params: CoupledParams,
    corners: CornerModel,
    /// The bodies' plates (pinion, gear) and `tan^2(beta_b)`, the axial
    /// force's work per unit transverse load squared, for a helical pair
    /// with [`CoupledParams::body_bending`].
    plates: Option<([BodyPlate; 2], f64)>,
    /// The teeth's plates (pinion, gear) and the heights of the root
    /// circles above the plates' clamped roots \[m\], with
    /// [`CoupledParams::tooth_plate`].
    tooth_plates: Option<([ToothPlate; 2], [f64; 2])>,
    /// Base radii (pinion, gear) \[m\]; the root radii are the bodies'.
    base_radii: [f64; 2],
}

impl CoupledModel {
    /// Builds the paper model's tables and the two gear bodies.
    ///
    /// # Errors
    /// As [`MeshModel::new`] and [`GearBody::new`].
    pub fn new(
        pair: &GearPair,
        stiffness: &StiffnessParams,
        params: &CoupledParams,
    ) -> Result<Self> {
        let mesh = MeshModel::new(pair, stiffness)?;
        Self::from_model(pair, mesh, params)
    }

    /// The coupled model on an existing paper model of `pair`.
    pub fn from_model(pair: &GearPair, mesh: MeshModel, params: &CoupledParams) -> Result<Self> {
        if !(params.tolerance > 0.0 && params.tolerance < 1e-2) {
            return Err(Error::invalid(
                "stiffness.tolerance",
                params.tolerance,
                "must be in (0, 0.01)",
            ));
        }
        if params.max_iterations == 0 {
            return Err(Error::invalid(
                "stiffness.max_iterations",
                params.max_iterations,
                "must be at least 1",
            ));
        }
        let neighbours = (pair.path_of_contact / pair.transverse_base_pitch).ceil() as usize + 1;
        let body = |p: &GearPair, which: Which, neighbours: usize| {
            let g = p.gear_geometry(which);
            GearBody::new(
                g.root_radius,
                g.bore_radius,
                g.root_half_angle,
                g.teeth,
                &pair.spec.material,
                neighbours,
                params.body_harmonics,
            )
        };
        let bodies = [
            body(pair, Which::Pinion, neighbours)?,
            body(pair, Which::Gear, neighbours)?,
        ];
        let normal = match params.tooth_section {
            ToothSection::Normal if pair.spec.helix_angle != 0.0 => {
                let v = virtual_spur_pair(pair)?;
                // The self term alone: no neighbours.
                let vb = [body(&v, Which::Pinion, 0)?, body(&v, Which::Gear, 0)?];
                Some((v, vb))
            }
            _ => None,
        };
        let with = |k: usize| normal.as_ref().map(|(v, vb)| (v, &vb[k], &bodies[k]));
        let plates = if params.body_bending && pair.spec.helix_angle != 0.0 {
            let plate = |which: Which| {
                let g = pair.gear_geometry(which);
                BodyPlate::new(
                    g.root_radius,
                    g.bore_radius,
                    mesh.face_width(),
                    g.root_half_angle,
                    &pair.spec.material,
                    plate_harmonics(g.root_half_angle),
                    params.plate_theory,
                )
            };
            let t = pair.base_helix_angle.tan();
            Some(([plate(Which::Pinion)?, plate(Which::Gear)?], t * t))
        } else {
            None
        };

        let tooth_plates = if params.tooth_plate {
            if params.tooth_section != ToothSection::Transverse && pair.spec.helix_angle != 0.0 {
                return Err(Error::invalid(
                    "stiffness.tooth_plate",
                    true,
                    "needs stiffness.tooth_section = \"transverse\" (or tooth_plate = false)",
                ));
            }
            let plate = |which: Which| {
                let profile = ToothProfile::new(pair, which);
                let root = pair.gear_geometry(which).root_radius - profile.y_root();
                Ok::<_, Error>((
                    ToothPlate::for_tooth(
                        &profile,
                        &pair.spec.material,
                        mesh.face_width(),
                        mesh.params().slices,
                    )?,
                    root,
                ))
            };
            let (p, rp) = plate(Which::Pinion)?;
            let (g, rg) = plate(Which::Gear)?;
            Some(([p, g], [rp, rg]))
        } else {
            None
        };
        let nodes = [
            NodeTable::new(pair, &mesh, Which::Pinion, with(0))?,
            NodeTable::new(pair, &mesh, Which::Gear, with(1))?,
        ];
        Ok(CoupledModel {
            nodes,
            bodies,
            material: pair.spec.material,
            cos_beta_b: pair.base_helix_angle.cos(),
            slice_radius_factor: match params.tooth_section {
                ToothSection::Normal => 1.0 / pair.base_helix_angle.cos(),
                ToothSection::Transverse => 1.0,
            },
            teeth: (pair.pinion.teeth, pair.gear.teeth),
            params: *params,
            corners: CornerModel::new(pair),
            plates,
            tooth_plates,
            base_radii: [pair.pinion.base_radius, pair.gear.base_radius],
            mesh,
        })
    }

    /// The paper model it is built on.
    pub fn mesh(&self) -> &MeshModel {
        &self.mesh
    }

    /// The gear bodies (pinion, gear).
    pub fn bodies(&self) -> &[GearBody; 2] {
        &self.bodies
    }

    /// The settings.
    pub fn params(&self) -> &CoupledParams {
        &self.params
    }

    /// The tip-corner contacts outside the path of contact.
    pub fn corners(&self) -> &CornerModel {
        &self.corners
    }

    /// Body compliance per unit width [m^2/N] of `which` gear at tooth `i`
    /// (contact at its table coordinate `ui`) per unit load on tooth `j`
    /// (at `uj`), `m = n_i - n_j` the difference of their mesh indices
    /// (order of engagement); `None` beyond the neighbours solved.
    pub fn body_compliance(&self, which: Which, ui: f64, uj: f64, m: i64) -> Option<f64> {
        let (k, sign) = match which {
            Which::Pinion => (0, 1),
            Which::Gear => (1, -1),
        };
        let g = self.bodies[k].influence(sign * m)?;
        Some(body_compliance(
            &self.nodes[k].at(ui).w,
            &g,
            &self.nodes[k].at(uj).w,
        ))
    }

    /// The unknowns at pinion angle `theta`, with the paper's pair
    /// compliance per unit width of each slice given by `paper(contact)`
    /// (`INFINITY`: no contact on that slice).
    fn unknowns(&self, theta: f64, paper: &impl Fn(&SliceContact) -> f64, out: &mut Vec<Unknown>) {
        out.clear();
        let n = self.mesh.params().table_intervals as f64;
        let dz = self.mesh.face_width() / self.mesh.params().slices as f64;
        let hertz = self.mesh.hertz_compliance();
        self.mesh.for_each_slice(theta, |m, k, u, frac| {
            let c = SliceContact {
                pinion_tooth: m.rem_euclid(self.teeth.0 as i64) as u32,
                gear_tooth: m.rem_euclid(self.teeth.1 as i64) as u32,
                slice: k,
                node: u,
                gear_node: n - u,
            };
            let total = paper(&c);
            if !total.is_finite() {
                return;
            }
            let p = self.nodes[0].at(u);
            let g = self.nodes[1].at(n - u);
            // The tables hold the slice's section (zero change and the
            // transverse depth unless the teeth are in the normal section).
            let beam = self.beam_part(total, &p, &g, hertz) + p.section_change + g.section_change;
            let contact = LineContact {
                radius: self.slice_radius_factor * p.rho * g.rho / (p.rho + g.rho),
                depths: [p.section_depth, g.section_depth],
            };
            out.push(Unknown {
                mesh_index: m,
                slice: k,
                width: frac * dz,
                beam,
                w1: p.w,
                w2: g.w,
                contact,
                plate: self.plate_points(p.rho, g.rho),
                tooth: self.tooth_points(&p, &g),
            });
        });
    }

    /// The plate points ([`Unknown::plate`]) of a contact at the roll
    /// distances `l1`, `l2` \[m\] of the two gears (from their points of
    /// tangency): polar angle `atan(l / r_b)`, height
    /// `sqrt(r_b^2 + l^2) - r_f`.
    fn plate_points(&self, l1: f64, l2: f64) -> [(f64, f64); 2] {
        let point = |k: usize, l: f64| {
            let rb = self.base_radii[k];
            ((l / rb).atan(), rb.hypot(l) - self.bodies[k].root_radius)
        };
        [point(0, l1), point(1, l2)]
    }

    /// The bodies' out-of-plane compliance between unknowns `p` and `q`
    /// \[m/N\]: the transverse load `F_q` comes with the axial force
    /// `F_q tan(beta_b)` on both gears (opposite), whose bending of each body
    /// moves the contact point of `p` axially by `u_z`; the flank normal's
    /// axial component turns that into the transverse approach
    /// `u_z tan(beta_b)` (see [`CoupledParams::body_bending`]), so
    /// `C_pq = tan^2(beta_b) sum_gears G(delta_pq, h_p, h_q)`
    /// ([`BodyPlate::axial_compliance`]; the signs of the hand cancel in the
    /// square).
    #[inline]
    fn bending(&self, p: &Unknown, q: &Unknown) -> f64 {
        match &self.plates {
            Some((plates, t2)) => {
                let mut c = 0.0;
                for (k, plate) in plates.iter().enumerate() {
                    let ((ap, hp), (aq, hq)) = (p.plate[k], q.plate[k]);
                    c += plate.axial_compliance(ap - aq, hp, hq);
                }
                t2 * c
            }
            None => 0.0,
        }
    }

    /// The teeth's plate coupling between unknowns `p` and `q` of the same
    /// tooth pair \[m/N\]: for each gear, [`ToothPlate::coupling`] between
    /// their slices at the heights of their load lines' crossings of the
    /// centre line, times the cosines of both load angles (the load normal
    /// to the centre line there, and the displacement along the line of
    /// action it gives); zero for different tooth pairs (their teeth are
    /// coupled through the bodies).
    #[inline]
    fn tooth_coupling(&self, p: &Unknown, q: &Unknown) -> f64 {
        match &self.tooth_plates {
            Some((plates, _)) if p.mesh_index == q.mesh_index => {
                let mut c = 0.0;
                for ((plate, (xp, cp)), (xq, cq)) in plates.iter().zip(&p.tooth).zip(&q.tooth) {
                    c += cp * cq * plate.coupling_at(p.slice, xp, q.slice, xq);
                }
                c
            }
            _ => 0.0,
        }
    }

    /// Both gears' tooth-plate points ([`Unknown::tooth`]) of a contact
    /// with the node values `p` (pinion) and `g` (gear): the crossing's
    /// height on each plate, whose root lies below the root circle by
    /// `r_f - y_root`.
    fn tooth_points(&self, p: &NodeValues, g: &NodeValues) -> [(PlatePoint, f64); 2] {
        match &self.tooth_plates {
            Some((plates, roots)) => [
                (plates[0].point(p.uf + roots[0]), p.alpha.cos()),
                (plates[1].point(g.uf + roots[1]), g.alpha.cos()),
            ],
            None => Default::default(),
        }
    }

    /// The beam part of the paper's pair compliance `total` (per unit
    /// width): `total` less both Sainsot foundations and the Hertz term
    /// (which the bodies and the line contact replace), with bending and
    /// axial compression of both teeth in plane strain (`E / (1 - nu^2)`
    /// for them, as the bodies and the contact, in the transverse section
    /// of a wide face; shear keeps `G`): `- nu^2 (c_b + c_a)` of the healthy
    /// teeth; and less the beams of both (healthy) teeth between the load
    /// line's crossing of the centre line and the contact point, which the
    /// finite-depth contact (from the contact point down to that crossing)
    /// already covers. A fault's change of its tooth's beam terms passes
    /// through unchanged (in the paper model's plane stress; a root crack
    /// lies below the crossing). Where the crossing lies below the root
    /// level (the load line meets the centre line inside the body: the
    /// gear's two lowest table nodes of the seed pair), no beam is left and
    /// the contact's depth reaches into the body, which the body term also
    /// covers; left as is (within 1 % of FE at those positions).
    #[inline]
    fn beam_part(&self, total: f64, p: &NodeValues, g: &NodeValues, hertz: f64) -> f64 {
        let nu = self.material.poisson_ratio;
        total
            - p.sainsot
            - g.sainsot
            - hertz
            - nu * nu * (p.bending_axial + g.bending_axial)
            - p.beam_above
            - g.beam_above
    }

    /// Compliance `C_pq` [m/N] between unknowns `p` and `q` (same slice of
    /// width `dz`): on the diagonal the beams and the bodies' self terms
    /// over the pair's loaded width `w_p` (a slice cut by an end of the path
    /// carries its load on `w_p < dz`, as in the paper model); off the
    /// diagonal the bodies' cross terms under the slice's mean line load
    /// `F_q / dz` (a short load on one tooth deflects the body under its
    /// neighbours by its resultant over the slice, not by its local
    /// intensity), which keeps `C` symmetric.
    fn compliance(&self, p: &Unknown, q: &Unknown, infl: &[Option<Influence>; 2], dz: f64) -> f64 {
        let mut c = 0.0;
        if let Some(g) = &infl[0] {
            c += body_compliance(&p.w1, g, &q.w1);
        }
        if let Some(g) = &infl[1] {
            c += body_compliance(&p.w2, g, &q.w2);
        }
        if p.mesh_index == q.mesh_index {
            (c + p.beam) / p.width
        } else {
            c / dz
        }
    }

    /// Solves the load sharing at pinion angle `theta` under the load `load`
    /// \[N\] along the transverse line of action (`T_1 / r_b1`).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a load that is not positive and finite;
    /// [`Error::Numerical`] if Newton's method does not converge.
    pub fn solve_at(&self, theta: f64, load: f64) -> Result<LoadedMesh> {
        let c = |s: &SliceContact| self.mesh.healthy_pair_compliance(s.node);
        self.solve_at_with_slices(theta, load, c)
    }

    /// [`CoupledModel::solve_at`] with the paper's pair compliance per unit
    /// width of each slice given by `paper` (as
    /// [`CoupledModel::compute_with_slices`]: a fault's, or `INFINITY` for
    /// a slice out of contact).
    ///
    /// # Errors
    /// As [`CoupledModel::solve_at`].
    pub fn solve_at_with_slices(
        &self,
        theta: f64,
        load: f64,
        paper: impl Fn(&SliceContact) -> f64,
    ) -> Result<LoadedMesh> {
        let mut ws = self.workspace(false);
        self.unknowns(theta, &paper, &mut ws.unknowns);
        self.solve_load(load, theta, &mut ws)
    }

    /// As [`CoupledModel::solve_at`] with the approach `delta` \[m\] given
    /// (displacement control; `delta` as [`LoadedMesh::approach`]): the load
    /// follows.
    pub fn solve_at_approach(&self, theta: f64, delta: f64) -> Result<LoadedMesh> {
        let c = |s: &SliceContact| self.mesh.healthy_pair_compliance(s.node);
        self.solve_at_approach_with_slices(theta, delta, c)
    }

    /// [`CoupledModel::solve_at_approach`] with the slices' compliances
    /// given by `paper` (as [`CoupledModel::solve_at_with_slices`]).
    ///
    /// # Errors
    /// As [`CoupledModel::solve_at_approach`].
    pub fn solve_at_approach_with_slices(
        &self,
        theta: f64,
        delta: f64,
        paper: impl Fn(&SliceContact) -> f64,
    ) -> Result<LoadedMesh> {
        let mut ws = self.workspace(false);
        self.unknowns(theta, &paper, &mut ws.unknowns);
        self.solve_approach(delta, theta, &mut ws)
    }

    /// The transverse section alone (a spur pair of the transverse profile,
    /// as the 2-D FE check models it): the pairs with mesh indices and roll
    /// distances `rolls` (`s` in `[0, g_alpha]` past the pinion SAP), each
    /// over the whole face width, plane contact (no `cos(beta_b)`), no
    /// axial correction; the healthy teeth. Under the load `load` \[N\], or
    /// with the approach `approach` \[m\] when `load` is `None`.
    ///
    /// # Errors
    /// As [`CoupledModel::solve_at`]; an empty `rolls` or a roll distance
    /// off the path of contact is [`Error::InvalidInput`].
    pub fn solve_section(
        &self,
        rolls: &[(i64, f64)],
        load: Option<f64>,
        approach: f64,
    ) -> Result<LoadedMesh> {
        let g = self.mesh.path_of_contact();
        if rolls.is_empty() || rolls.iter().any(|&(_, s)| !(0.0..=g).contains(&s)) {
            return Err(Error::invalid(
                "rolls",
                format!("{rolls:?}"),
                format!("one or more roll distances in [0, {g}] m"),
            ));
        }
        let mut ws = self.workspace(true);
        let n = self.mesh.params().table_intervals as f64;
        let hertz = self.mesh.hertz_compliance();
        for &(m, s) in rolls {
            let u = s / g * n;
            let p = self.nodes[0].at(u);
            let q = self.nodes[1].at(n - u);
            ws.unknowns.push(Unknown {
                mesh_index: m,
                slice: 0,
                width: self.mesh.face_width(),
                beam: self.beam_part(self.mesh.healthy_pair_compliance(u), &p, &q, hertz),
                w1: p.w,
                w2: q.w,
                contact: LineContact {
                    radius: p.rho * q.rho / (p.rho + q.rho),
                    depths: [p.depth, q.depth],
                },
                // One slice over the face: neither the bodies' bending nor
                // the teeth's plates couple anything (`ws.bending` is off).
                plate: [(0.0, 0.0); 2],
                tooth: Default::default(),
            });
        }
        self.push_corners(rolls, &mut ws)?;
        match load {
            Some(f) => self.solve_load(f, 0.0, &mut ws),
            None => self.solve_approach(approach, 0.0, &mut ws),
        }
    }

    /// The pairs of the transverse section at pinion angle `theta`, as
    /// [`CoupledModel::solve_section`] takes them: `(mesh index, roll
    /// distance s)` of every pair whose contact point lies on the path of
    /// contact, `s = r_b1 theta + k p_bt` (`k` whole), the pair at the
    /// smaller `s` having entered later (the larger mesh index).
    pub fn section_rolls(&self, theta: f64) -> Vec<(i64, f64)> {
        let g = self.mesh.path_of_contact();
        let p = self.mesh.base_pitch();
        let x = (self.mesh.pinion_base_radius() * theta).rem_euclid(p);
        let reach = (g / p).ceil() as i64 + 1;
        (0..=reach)
            .map(|k| (-k, x + k as f64 * p))
            .filter(|&(_, s)| s <= g)
            .collect()
    }

    /// The mesh stiffness as a two-step static FE analysis measures it
    /// (`geardyn fe-check`, `docs/validation/fe2d`): the load `load` \[N\]
    /// (along the transverse line of action) gives the approach `delta_hi`,
    /// the approach `delta_hi / 2` gives the load `F_lo`, and
    /// `k = (load - F_lo) / (delta_hi / 2)` \[N/m\]. The difference of the
    /// two steps is what removes the rigid-body rotation that closes any
    /// initial gap in the FE model; for a load-dependent contact it lies
    /// between the secant and the tangent stiffness at `load`. Of the whole
    /// face width with its slices at pinion angle `theta` (the 3-D check),
    /// or of the transverse section alone with `section` (the 2-D check:
    /// [`CoupledModel::section_rolls`], [`CoupledModel::solve_section`]).
    ///
    /// # Errors
    /// As [`CoupledModel::solve_at`] and [`CoupledModel::solve_section`].
    pub fn two_step_stiffness(&self, theta: f64, load: f64, section: bool) -> Result<f64> {
        let (hi, lo) = if section {
            let rolls = self.section_rolls(theta);
            let hi = self.solve_section(&rolls, Some(load), 0.0)?;
            let lo = self.solve_section(&rolls, None, 0.5 * hi.approach)?;
            (hi, lo)
        } else {
            let hi = self.solve_at(theta, load)?;
            let lo = self.solve_at_approach(theta, 0.5 * hi.approach)?;
            (hi, lo)
        };
        Ok((load - lo.load) / (0.5 * hi.approach))
    }

    fn workspace(&self, section: bool) -> Workspace {
        // A transverse section: one slice over the face width, plane
        // contact, no axial correction.
        let (contact_factor, correction, slices) = if section {
            (1.0, 1.0, 1)
        } else {
            let m = &self.mesh;
            // The paper's axial correction stands in for the axial force's
            // effect, which the bodies' bending models: not both.
            let correction = if self.plates.is_some() {
                1.0
            } else {
                m.correction()
            };
            (1.0 / self.cos_beta_b, correction, m.params().slices)
        };
        Workspace {
            contact_factor,
            correction,
            slices,
            bending: !section && (self.plates.is_some() || self.tooth_plates.is_some()),
            slice_width: self.mesh.face_width() / slices as f64,
            ..Workspace::default()
        }
    }

    fn solve_approach(&self, delta: f64, theta: f64, ws: &mut Workspace) -> Result<LoadedMesh> {
        ws.base.clear();
        if !(delta.is_finite() && delta > 0.0) {
            return Err(Error::invalid(
                "approach",
                delta,
                "must be positive and finite",
            ));
        }
        let n = ws.unknowns.len();
        if n == 0 {
            return Err(Error::Numerical(format!(
                "no tooth pair in contact at pinion angle {theta}"
            )));
        }
        // Under displacement control the raw approach is delta * correction.
        let d_raw = delta * ws.correction;
        // Start from a nominal stiffness of 1e10 N/m per metre of width.
        let width: f64 = ws.unknowns.iter().map(|u| u.width).sum();
        ws.f.clear();
        ws.f.extend(
            ws.unknowns
                .iter()
                .map(|u| 1e10 * u.width * d_raw * u.width / width),
        );
        start_corners(ws, None);
        let mut iterations = 0;
        let mut converged = false;
        for it in 0..self.params.max_iterations {
            iterations = it + 1;
            self.linearise(ws, d_raw);
            let mut worst: f64 = 0.0;
            let total: f64 = ws.f.iter().sum();
            for i in 0..n {
                let step = -ws.y[i];
                let next = ws.f[i] + step;
                ws.f[i] = if next > 0.0 { next } else { 0.5 * ws.f[i] };
                worst = worst.max(step.abs());
            }
            release_corners(ws, total);
            let total: f64 = ws.f.iter().sum();
            if worst <= self.params.tolerance * total {
                if self.close_corners(ws, d_raw) {
                    continue;
                }
                converged = true;
                break;
            }
        }
        if !converged {
            return Err(Error::Numerical(format!(
                "coupled load sharing (approach given) did not converge in {} iterations at pinion angle {theta}",
                self.params.max_iterations
            )));
        }
        let total: f64 = ws.f.iter().sum();
        self.linearise(ws, d_raw);
        let sx: f64 = ws.x.iter().sum();
        Ok(self.finish(ws, total, d_raw, sx, iterations))
    }

    /// Fills `ws.base` with the load-independent part of `A` for the
    /// current unknowns (`n x n`, row-major): the compliances `C_pq` of the
    /// pairs solved together (one slice, or all slices with the bodies'
    /// bending), zero elsewhere. Once per mesh position: Newton's iterations
    /// change only the contact terms.
    fn fill_base(&self, ws: &mut Workspace) {
        let n = ws.unknowns.len();
        ws.base.clear();
        ws.base.resize(n * n, 0.0);
        let (dz, bending) = (ws.slice_width, ws.bending);
        for (i, p) in ws.unknowns.iter().enumerate() {
            for (j, q) in ws.unknowns.iter().enumerate() {
                let mut c = 0.0;
                if p.slice == q.slice {
                    // Tooth of p seen from the loaded tooth of q: pinion tooth n + 1
                    // lies one pitch along the load's tangential direction
                    // from tooth n, the gear's one pitch against it.
                    let dm = p.mesh_index - q.mesh_index;
                    let infl = [self.bodies[0].influence(dm), self.bodies[1].influence(-dm)];
                    c += self.compliance(p, q, &infl, dz);
                }
                if bending {
                    c += self.bending(p, q) + self.tooth_coupling(p, q);
                }
                ws.base[i * n + j] = c;
            }
        }
    }

    /// Fills `ws.x = A^{-1} 1` and `ws.y = A^{-1} r` for the current loads,
    /// group by group (slices; all unknowns together with the bodies'
    /// bending), with `r` the compatibility residual at `delta`.
    fn linearise(&self, ws: &mut Workspace, delta: f64) {
        let n = ws.unknowns.len();
        if ws.base.len() != n * n {
            self.fill_base(ws);
        }
        ws.x.clear();
        ws.x.resize(n, 0.0);
        ws.y.clear();
        ws.y.resize(n, 0.0);
        let bending = ws.bending;
        let groups = if bending { 1 } else { ws.slices };
        let first_corner = n - ws.corners.len();
        for k in 0..groups {
            ws.group.clear();
            ws.group
                .extend((0..n).filter(|&i| bending || ws.unknowns[i].slice == k));
            let m = ws.group.len();
            if m == 0 {
                continue;
            }
            ws.a.clear();
            ws.a.resize(m * m, 0.0);
            ws.rhs.clear();
            ws.rhs.resize(2 * m, 0.0);
            for (r, &i) in ws.group.iter().enumerate() {
                let p = &ws.unknowns[i];
                let mut res = -delta;
                for (cidx, &j) in ws.group.iter().enumerate() {
                    let c = ws.base[i * n + j];
                    ws.a[r * m + cidx] = c;
                    res += c * ws.f[j];
                }
                if i >= first_corner {
                    // A tip corner: its gap, and its contact while active;
                    // inactive, its row is `f = 0` and its remaining gap kept.
                    let t = &ws.corners[i - first_corner];
                    res += t.gap;
                    if t.active {
                        let (d, dd) = t.row(ws.f[i], p.width, &self.material);
                        res += ws.contact_factor * d;
                        ws.a[r * m + r] += ws.contact_factor * dd;
                        ws.rhs[r] = 1.0;
                        ws.rhs[m + r] = res;
                    } else {
                        ws.separation[i - first_corner] = res;
                        ws.a[r * m..(r + 1) * m].fill(0.0);
                        ws.a[r * m + r] = 1.0;
                        ws.rhs[r] = 0.0;
                        ws.rhs[m + r] = 0.0;
                    }
                    continue;
                }
                let qload = ws.f[i] / p.width;
                let (d, dd) = p.contact.approach(qload, &self.material);
                res += ws.contact_factor * d;
                ws.a[r * m + r] += ws.contact_factor * dd / p.width;
                ws.rhs[r] = 1.0;
                ws.rhs[m + r] = res;
            }
            dense_solve(&mut ws.a, &mut ws.rhs, m);
            for (r, &i) in ws.group.iter().enumerate() {
                ws.x[i] = ws.rhs[r];
                ws.y[i] = ws.rhs[m + r];
            }
        }
    }

    fn solve_load(&self, load: f64, theta: f64, ws: &mut Workspace) -> Result<LoadedMesh> {
        ws.base.clear();
        if !(load.is_finite() && load > 0.0) {
            return Err(Error::invalid("load", load, "must be positive and finite"));
        }
        let n = ws.unknowns.len();
        if n == 0 {
            return Err(Error::Numerical(format!(
                "no tooth pair in contact at pinion angle {theta}"
            )));
        }
        let width: f64 = ws.unknowns.iter().map(|u| u.width).sum();
        ws.f.clear();
        ws.f.extend(ws.unknowns.iter().map(|u| load * u.width / width));
        start_corners(ws, Some(load));
        let mut delta = 0.0;
        let mut iterations = 0;
        let mut converged = false;
        for it in 0..self.params.max_iterations {
            iterations = it + 1;
            self.linearise(ws, delta);
            let sx: f64 = ws.x.iter().sum();
            let sy: f64 = ws.y.iter().sum();
            let sf: f64 = ws.f.iter().sum();
            let dd = (load - sf + sy) / sx;
            let mut worst: f64 = 0.0;
            for i in 0..n {
                let step = -ws.y[i] + ws.x[i] * dd;
                let next = ws.f[i] + step;
                ws.f[i] = if next > 0.0 { next } else { 0.5 * ws.f[i] };
                worst = worst.max(step.abs());
            }
            release_corners(ws, load);
            delta += dd;
            if worst <= self.params.tolerance * load
                && dd.abs() <= self.params.tolerance * delta.abs()
            {
                if self.close_corners(ws, delta) {
                    continue;
                }
                converged = true;
                break;
            }
        }
        if !converged {
            return Err(Error::Numerical(format!(
                "coupled load sharing did not converge in {} iterations at pinion angle {theta}",
                self.params.max_iterations
            )));
        }
        self.linearise(ws, delta);
        let sx: f64 = ws.x.iter().sum();
        Ok(self.finish(ws, load, delta, sx, iterations))
    }

    fn finish(
        &self,
        ws: &Workspace,
        load: f64,
        delta: f64,
        sx: f64,
        iterations: usize,
    ) -> LoadedMesh {
        let corr = ws.correction;
        let mut pairs: Vec<PairLoad> = Vec::new();
        let first_corner = ws.unknowns.len() - ws.corners.len();
        for (i, (u, &f)) in ws.unknowns.iter().zip(&ws.f).enumerate() {
            let extended = i >= first_corner;
            if extended && f <= 0.0 {
                continue;
            }
            let pt = u.mesh_index.rem_euclid(self.teeth.0 as i64) as u32;
            let gt = u.mesh_index.rem_euclid(self.teeth.1 as i64) as u32;
            match pairs
                .iter_mut()
                .find(|p| p.pinion_tooth == pt && p.gear_tooth == gt)
            {
                Some(p) => {
                    p.load += f;
                    p.slices += 1;
                }
                None => pairs.push(PairLoad {
                    pinion_tooth: pt,
                    gear_tooth: gt,
                    load: f,
                    share: 0.0,
                    slices: 1,
                    extended,
                }),
            }
        }
        for p in &mut pairs {
            p.share = p.load / load;
        }
        let secant = corr * load / delta;
        LoadedMesh {
            load,
            approach: load / secant,
            secant,
            tangent: corr * sx,
            pairs,
            iterations,
        }
    }

    /// Secant and tangent K, loaded STE and load shares over one pinion
    /// revolution at the paper model's samples, under the pinion torque
    /// `pinion_torque` [N m] (load `T_1 / r_b1`).
    ///
    /// # Errors
    /// As [`CoupledModel::solve_at`].
    pub fn compute(&self, pinion_torque: f64) -> Result<CoupledResult> {
        self.compute_with_slices(pinion_torque, |s| self.mesh.healthy_pair_compliance(s.node))
    }

    /// As [`CoupledModel::compute`] with the paper model's pair compliance
    /// per unit width of each loaded slice given by `paper(contact)`, as
    /// [`MeshModel::compute_with_slices`] takes it (the faults hook: a
    /// damaged tooth changes its beam compliances, `INFINITY` removes the
    /// slice's contact). The beam part is what remains of it after the
    /// healthy Sainsot foundations and the Hertz term, which the coupled
    /// model replaces by its bodies and contact.
    pub fn compute_with_slices(
        &self,
        pinion_torque: f64,
        paper: impl Fn(&SliceContact) -> f64,
    ) -> Result<CoupledResult> {
        if !(pinion_torque.is_finite() && pinion_torque > 0.0) {
            return Err(Error::invalid(
                "load.pinion_torque_nm",
                pinion_torque,
                "must be positive and finite",
            ));
        }
        let load = pinion_torque / self.mesh.pinion_base_radius();
        let n = self.mesh.params().samples_per_revolution;
        let mut ws = self.workspace(false);
        let (mut ks, mut kt, mut ste, mut np) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        let mut pairs = Vec::with_capacity(3 * n);
        let mut offsets = Vec::with_capacity(n + 1);
        offsets.push(0);
        let mut max_it = 0;
        for i in 0..n {
            let theta = TAU * i as f64 / n as f64;
            self.unknowns(theta, &paper, &mut ws.unknowns);
            let r = self.solve_load(load, theta, &mut ws)?;
            ks.push(r.secant);
            kt.push(r.tangent);
            ste.push(r.approach);
            np.push(r.pairs.len().min(u8::MAX as usize) as u8);
            max_it = max_it.max(r.iterations);
            pairs.extend_from_slice(&r.pairs);
            offsets.push(pairs.len());
        }
        Ok(CoupledResult {
            secant: MeshStiffness::new(ks, np.clone(), self.teeth.0)?,
            tangent: MeshStiffness::new(kt, np, self.teeth.0)?,
            transmission_error: ste,
            load,
            max_iterations: max_it,
            pairs,
            offsets,
        })
    }
}

/// Load-extended contact ([`super::corner`]) in the load sharing: the tip
/// corners of the pairs just outside the path, each an unknown with its gap.
impl CoupledModel {
    /// Adds the tip-corner pairs next to `rolls` to `ws`: the pair entering
    /// after the one at the smallest roll distance (mesh index one more,
    /// `s - p_bt < 0`: the gear's corner) and the pair that left before the
    /// one at the largest (one less, `s + p_bt > g_alpha`: the pinion's),
    /// where their corner touches an involute ([`CornerModel::contact`]).
    /// Their compliances are in the unknown `f = lambda F_c`: root loads
    /// `w / lambda`, beams `/ lambda^2` (module docs of `corner`).
    fn push_corners(&self, rolls: &[(i64, f64)], ws: &mut Workspace) -> Result<()> {
        if !self.params.extended_contact {
            return Ok(());
        }
        let (g, p) = (self.mesh.path_of_contact(), self.mesh.base_pitch());
        let by_roll = |a: &&(i64, f64), b: &&(i64, f64)| a.1.total_cmp(&b.1);
        let (Some(lo), Some(hi)) = (rolls.iter().min_by(by_roll), rolls.iter().max_by(by_roll))
        else {
            return Ok(());
        };
        let candidates = [(lo.0 + 1, lo.1 - p), (hi.0 - 1, hi.1 + p)];
        for (m, s) in candidates {
            if (0.0..=g).contains(&s) || rolls.iter().any(|r| r.0 == m) {
                continue;
            }
            let Some(c) = self.corners.parts(s)? else {
                continue;
            };
            let l = c.term.closure;
            let scale = |w: [f64; 3]| w.map(|x| x / l);
            ws.unknowns.push(Unknown {
                mesh_index: m,
                slice: 0,
                width: self.mesh.face_width(),
                beam: (c.teeth[0].beam + c.teeth[1].beam) / (l * l),
                w1: scale(c.teeth[0].w),
                w2: scale(c.teeth[1].w),
                contact: LineContact {
                    radius: c.term.radius,
                    depths: c.term.depths,
                },
                // Corners join the transverse section only, which has no
                // body bending and no tooth plates.
                plate: [(0.0, 0.0); 2],
                tooth: Default::default(),
            });
            ws.corners.push(c.term);
            ws.separation.push(f64::INFINITY);
        }
        Ok(())
    }

    /// The active set's closing step, once Newton has converged on the
    /// current set: every inactive corner whose remaining gap (at the loads
    /// and the approach `delta` of the last linearisation) is negative
    /// beyond the tolerance joins, with the load that closes it through its
    /// beams and bodies alone (an upper bound; its contact then lowers it).
    /// True if any joined (Newton goes on).
    fn close_corners(&self, ws: &mut Workspace, delta: f64) -> bool {
        let first = ws.unknowns.len() - ws.corners.len();
        let tol = self.params.tolerance * delta.abs();
        let mut joined = false;
        for c in 0..ws.corners.len() {
            if ws.corners[c].active || ws.separation[c] >= -tol {
                continue;
            }
            let u = &ws.unknowns[first + c];
            let infl = [self.bodies[0].influence(0), self.bodies[1].influence(0)];
            let own = self.compliance(u, u, &infl, ws.slice_width);
            ws.corners[c].active = true;
            ws.f[first + c] = -ws.separation[c] / own;
            joined = true;
        }
        joined
    }
}

/// Starts the corners of `ws` inactive and unloaded; under load control
/// (`load`) the pairs' starting loads are scaled back to the load.
fn start_corners(ws: &mut Workspace, load: Option<f64>) {
    if ws.corners.is_empty() {
        return;
    }
    let first = ws.unknowns.len() - ws.corners.len();
    for c in ws.corners.iter_mut() {
        c.active = false;
    }
    ws.f[first..].fill(0.0);
    if let Some(load) = load {
        let sum: f64 = ws.f[..first].iter().sum();
        if sum > 0.0 {
            ws.f[..first].iter_mut().for_each(|f| *f *= load / sum);
        }
    }
}

/// Leaves the active set: a corner whose Newton steps (halved while they
/// would make its load negative) have brought its load below `1e-12` of
/// `scale` [N] carries none.
fn release_corners(ws: &mut Workspace, scale: f64) {
    let first = ws.unknowns.len() - ws.corners.len();
    for (c, t) in ws.corners.iter_mut().enumerate() {
        if t.active && ws.f[first + c] < 1e-12 * scale {
            t.active = false;
            ws.f[first + c] = 0.0;
        }
    }
}

/// Buffers reused across mesh positions.
#[derive(Debug, Default)]
struct Workspace {
    /// Factor on the contact approach: `1 / cos(beta_b)` for slices of the
    /// helical pair (see [`CoupledModel`]), 1 for a transverse section.
    contact_factor: f64,
    /// Axial correction on K: the model's, or 1 for a transverse section.
    correction: f64,
    /// Number of slices (groups of unknowns solved together) and their
    /// width `dz` \[m\]: the model's slices, or one slice over the whole
    /// face width for a transverse section.
    slices: usize,
    slice_width: f64,
    /// The bodies' bending or the teeth's plates couple all slices: one
    /// group of all unknowns.
    bending: bool,
    unknowns: Vec<Unknown>,
    /// The tip-corner unknowns' terms: the last `corners.len()` of
    /// `unknowns` are corner pairs ([`super::corner`]), in order.
    corners: Vec<CornerTerm>,
    /// Remaining gap of each inactive corner at the current loads \[m\].
    separation: Vec<f64>,
    f: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    group: Vec<usize>,
    /// The load-independent compliances of the current position
    /// ([`CoupledModel::fill_base`]); cleared when a solve starts.
    base: Vec<f64>,
    a: Vec<f64>,
    rhs: Vec<f64>,
}

/// Solves `a X = rhs` in place for the two right-hand sides stored as
/// `rhs[0..m]` and `rhs[m..2m]` (Gaussian elimination, partial pivoting).
fn dense_solve(a: &mut [f64], rhs: &mut [f64], m: usize) {
    for col in 0..m {
        let mut p = col;
        for r in col + 1..m {
            if a[r * m + col].abs() > a[p * m + col].abs() {
                p = r;
            }
        }
        if p != col {
            for c in 0..m {
                a.swap(col * m + c, p * m + c);
            }
            rhs.swap(col, p);
            rhs.swap(m + col, m + p);
        }
        let d = a[col * m + col];
        for r in col + 1..m {
            let f = a[r * m + col] / d;
            if f != 0.0 {
                for c in col..m {
                    a[r * m + c] -= f * a[col * m + c];
                }
                rhs[r] -= f * rhs[col];
                rhs[m + r] -= f * rhs[m + col];
            }
        }
    }
    for r in (0..m).rev() {
        let d = a[r * m + r];
        for h in [0, m] {
            let mut acc = rhs[h + r];
            for c in r + 1..m {
                acc -= a[r * m + c] * rhs[h + c];
            }
            rhs[h + r] = acc / d;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cholesky factorisation succeeds (the matrix is positive definite).
    fn positive_definite(a: &[f64], n: usize) -> bool {
        let mut l = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..=i {
                let s: f64 = (0..j).map(|k| l[i * n + k] * l[j * n + k]).sum();
                if i == j {
                    let d = a[i * n + i] - s;
                    if d <= 0.0 {
                        return false;
                    }
                    l[i * n + i] = d.sqrt();
                } else {
                    l[i * n + j] = (a[i * n + j] - s) / l[j * n + j];
                }
            }
        }
        true
    }

    /// The helical system with the bodies' bending, over a mesh period of
    /// the seed pair: the whole compliance matrix of all slices and pairs is
    /// symmetric (Maxwell-Betti), positive definite, and so is its bending
    /// part alone; the bending couples slices that the plane-strain bodies
    /// leave independent.
    /// Left-out fields take the defaults (one source: `Default`), given
    /// ones are kept.
    #[test]
    fn params_deserialise_with_defaults() {
        let d: CoupledParams = serde_json::from_str("{}").unwrap();
        assert_eq!(d, CoupledParams::default());
        let p: CoupledParams = serde_json::from_str(r#"{"tooth_plate": false}"#).unwrap();
        assert_eq!(
            p,
            CoupledParams {
                tooth_plate: false,
                ..CoupledParams::default()
            }
        );
    }

    #[test]
    fn helical_compliance_matrix_with_bending_and_tooth_plates_is_symmetric_and_positive() {
        let pair = GearPair::seed_paper();
        let params = StiffnessParams::default();
        let d = CoupledParams::default();
        assert!(d.body_bending && d.tooth_plate);
        let model = CoupledModel::new(&pair, &params, &d).unwrap();
        let bodies = CoupledParams {
            tooth_plate: false,
            ..d
        };
        let bodies = CoupledModel::new(&pair, &params, &bodies).unwrap();
        let flat = CoupledParams {
            body_bending: false,
            tooth_plate: false,
            ..d
        };
        let flat = CoupledModel::new(&pair, &params, &flat).unwrap();
        let paper = |s: &SliceContact| model.mesh.healthy_pair_compliance(s.node);
        let pitch = TAU / pair.pinion.teeth as f64;
        for i in 0..12 {
            let theta = pitch * i as f64 / 12.0;
            let mut ws = model.workspace(false);
            let mut wb = bodies.workspace(false);
            let mut wf = flat.workspace(false);
            assert!(ws.bending && wb.bending && !wf.bending);
            for (m, w) in [(&model, &mut ws), (&bodies, &mut wb), (&flat, &mut wf)] {
                m.unknowns(theta, &paper, &mut w.unknowns);
                m.fill_base(w);
            }
            let n = ws.unknowns.len();
            assert!(n >= 8, "{theta}: {n} unknowns");
            let bend: Vec<f64> = (0..n * n).map(|k| wb.base[k] - wf.base[k]).collect();
            let teeth: Vec<f64> = (0..n * n).map(|k| ws.base[k] - wb.base[k]).collect();
            let mut coupled_slices = 0;
            for r in 0..n {
                for c in 0..n {
                    let (a, b) = (ws.base[r * n + c], ws.base[c * n + r]);
                    assert!((a - b).abs() <= 1e-12 * a.abs().max(b.abs()), "{a:e} {b:e}");
                    let (p, q) = (&ws.unknowns[r], &ws.unknowns[c]);
                    if p.slice != q.slice {
                        assert_eq!(wf.base[r * n + c], 0.0);
                        assert!(bend[r * n + c] > 0.0);
                        coupled_slices += 1;
                    }
                    // The teeth's plates couple the slices of one tooth pair only.
                    if p.mesh_index != q.mesh_index {
                        assert_eq!(teeth[r * n + c], 0.0);
                    } else if p.slice.abs_diff(q.slice) == 1 {
                        assert!(teeth[r * n + c] > 0.0, "{r} {c}");
                    }
                }
            }
            assert!(coupled_slices > 0);
            assert!(positive_definite(&ws.base, n), "{theta}");
            assert!(
                positive_definite(&wb.base, n),
                "{theta}: without the teeth's plates"
            );
            assert!(positive_definite(&bend, n), "{theta}: bending part");
        }
    }
}
