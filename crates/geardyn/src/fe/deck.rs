//! A writer for CalculiX (`ccx`) input decks of plane-strain contact models.

use std::fmt::Write as _;

use super::inp::Mesh2d;
use crate::error::{Error, Result};
use crate::geometry::Material;

/// A boundary: an element set (a physical surface) and a physical curve on
/// its edge; the element faces on the curve form a CalculiX surface.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceSet {
    /// Name of the physical surface (element set) the faces belong to.
    pub body: String,
    /// Name of the physical curve the faces lie on.
    pub curve: String,
}

/// A frictionless contact pair between two boundaries.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactPair {
    /// The slave (dependent) boundary.
    pub slave: FaceSet,
    /// The master (independent) boundary.
    pub master: FaceSet,
}

/// How a physical curve's nodes move in one load step.
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// Rigid rotation by `angle` \[rad\] (counter-clockwise) about `centre`,
    /// linearised: `u = angle * (-(y - y_c), x - x_c)`, exact to first
    /// order as the small-displacement analysis (NLGEOM off) requires. It
    /// makes the curve a rigid hub whose reaction moment
    /// `sum (x - x_c) RF_y - (y - y_c) RF_x` is the torque it carries.
    Rotation {
        /// Centre of rotation \[m\].
        centre: [f64; 2],
        /// Rotation angle \[rad\].
        angle: f64,
    },
    /// Prescribed displacement `(u_x, u_y)` \[m\]; `None` leaves that
    /// direction free.
    Translation {
        /// Displacement along x \[m\], or free.
        ux: Option<f64>,
        /// Displacement along y \[m\], or free.
        uy: Option<f64>,
    },
}

/// A plane-strain CalculiX model: the bodies of a Gmsh mesh, one linear
/// elastic material, contact pairs with a linear penalty, and static load
/// steps that prescribe the motion of physical curves.
///
/// The deck is a linear-elastic, small-displacement (`*STATIC` without
/// NLGEOM) analysis; the contact makes it nonlinear (the contact status is
/// iterated). Contact is CalculiX's surface-to-surface penalty contact
/// (`*CONTACT PAIR, TYPE=SURFACE TO SURFACE`) with
/// `PRESSURE-OVERCLOSURE=LINEAR`: the contact pressure is `K` times the
/// overclosure, so the penalty adds the compliance `1 / (K A)` over a
/// contact area `A`; take `K` large against `E / h` (element size `h`).
/// Plane elements are written as the plane-strain types (`CPE6`, ...);
/// CalculiX expands them into one layer of solid elements of the given
/// thickness, so forces are for that thickness.
#[derive(Debug, Clone)]
pub struct PlaneStrainDeck<'a> {
    /// The mesh.
    pub mesh: &'a Mesh2d,
    /// Physical surfaces that are elastic bodies.
    pub bodies: Vec<String>,
    /// Out-of-plane thickness \[m\] (the face width of a gear).
    pub thickness: f64,
    /// The material.
    pub material: Material,
    /// Frictionless contact pairs.
    pub contacts: Vec<ContactPair>,
    /// Penalty stiffness K of the contact [Pa/m].
    pub penalty: f64,
    /// Each step: the physical curves and how they move.
    pub steps: Vec<Vec<(String, Motion)>>,
    /// Physical curves whose nodal reaction forces are printed to the
    /// `.dat` file at the end of each step.
    pub print_reactions: Vec<String>,
    /// Node sets `(name, nodes)` whose displacements `U` are printed to the
    /// `.dat` file at the end of each step (`*NODE PRINT, NSET=name` / `U`;
    /// table `displacements` of [`super::parse_dat`]), e.g. the nodes of the
    /// elements that contain probe points ([`super::Mesh2d::locate`]).
    pub print_displacements: Vec<(String, Vec<u64>)>,
    /// Print each contact pair's total force at the end of each step
    /// (`*CONTACT PRINT, SLAVE=S<i>, MASTER=M<i>` / `CF`; read with
    /// [`super::parse_contact_forces`]). Output only: the solution is the same.
    pub print_contact_forces: bool,
}

/// Upper-case CalculiX-safe set name.
pub(super) fn set_name(s: &str) -> String {
    s.to_ascii_uppercase()
}

/// Writes `*NSET, NSET=name` with `nodes`, twelve to a line (the 2D and
/// the 3D decks).
pub(super) fn write_nset(o: &mut String, name: &str, nodes: &[u64]) {
    let _ = writeln!(o, "*NSET, NSET={name}");
    for chunk in nodes.chunks(12) {
        let s: Vec<String> = chunk.iter().map(u64::to_string).collect();
        let _ = writeln!(o, "{},", s.join(", "));
    }
}

/// Writes the linear elastic steel of the decks.
pub(super) fn write_material(o: &mut String, material: &Material) {
    let _ = writeln!(
        o,
        "*MATERIAL, NAME=STEEL\n*ELASTIC\n{:.6e}, {:.6}",
        material.youngs_modulus, material.poisson_ratio
    );
}

impl PlaneStrainDeck<'_> {
    /// Writes the input deck.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] when a body has no surface elements, a
    /// contact boundary has no faces, a curve named in a step or a print
    /// request has no nodes, a displacement print set is empty, holds a node
    /// not in the mesh or has a name CalculiX cannot take, or the thickness
    /// or penalty is not positive.
    pub fn write(&self) -> Result<String> {
        if !(self.thickness.is_finite() && self.thickness > 0.0) {
            return Err(Error::invalid(
                "fe.thickness_mm",
                self.thickness * 1e3,
                "must be positive",
            ));
        }
        let penalty_ok = self.penalty.is_finite() && self.penalty > 0.0;
        if !self.contacts.is_empty() && !penalty_ok {
            return Err(Error::invalid(
                "fe.contact_penalty_pa_per_m",
                self.penalty,
                "must be positive",
            ));
        }
        let mut o = String::new();
        o.push_str("** CalculiX deck written by geardyn (plane strain, frictionless contact)\n*NODE, NSET=NALL\n");
        for (id, [x, y]) in self.mesh.nodes() {
            let _ = writeln!(o, "{id}, {x:.12e}, {y:.12e}");
        }
        for body in &self.bodies {
            let elems = self.mesh.surface_elements(body);
            if elems.is_empty() {
                return Err(Error::invalid(
                    "fe.body",
                    body,
                    "the mesh has no surface elements in this physical surface",
                ));
            }
            // One *ELEMENT block per element type.
            let mut kinds: Vec<&str> = elems
                .iter()
                .filter_map(|e| e.kind.plane_strain_name())
                .collect();
            kinds.sort_unstable();
            kinds.dedup();
            for kind in kinds {
                let _ = writeln!(o, "*ELEMENT, TYPE={kind}, ELSET={}", set_name(body));
                for e in elems
                    .iter()
                    .filter(|e| e.kind.plane_strain_name() == Some(kind))
                {
                    let nodes: Vec<String> = e.nodes.iter().map(u64::to_string).collect();
                    let _ = writeln!(o, "{}, {}", e.id, nodes.join(", "));
                }
            }
        }
        let mut curves: Vec<&str> = self
            .steps
            .iter()
            .flat_map(|s| s.iter().map(|(c, _)| c.as_str()))
            .chain(self.print_reactions.iter().map(String::as_str))
            .collect();
        curves.sort_unstable();
        curves.dedup();
        for c in &curves {
            let nodes = self.mesh.curve_nodes(c);
            if nodes.is_empty() {
                return Err(Error::invalid(
                    "fe.curve",
                    c,
                    "the mesh has no nodes on this physical curve",
                ));
            }
            write_nset(&mut o, &format!("N{}", set_name(c)), &nodes);
        }
        for (name, nodes) in &self.print_displacements {
            let ok = name.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
                && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
            if !ok {
                return Err(Error::invalid(
                    "fe.probe_set",
                    name,
                    "a letter then letters, digits or `_`",
                ));
            }
            if nodes.is_empty() {
                return Err(Error::invalid(
                    "fe.probe_set",
                    name,
                    "needs at least one node",
                ));
            }
            if let Some(n) = nodes.iter().find(|&&n| self.mesh.node(n).is_none()) {
                return Err(Error::invalid(
                    "fe.probe_set",
                    format!("{name}: node {n}"),
                    "nodes of the mesh",
                ));
            }
            write_nset(&mut o, &set_name(name), nodes);
        }
        write_material(&mut o, &self.material);
        for body in &self.bodies {
            let _ = writeln!(
                o,
                "*SOLID SECTION, ELSET={}, MATERIAL=STEEL\n{:.12e}",
                set_name(body),
                self.thickness
            );
        }
        for (i, pair) in self.contacts.iter().enumerate() {
            for (role, fs) in [("S", &pair.slave), ("M", &pair.master)] {
                let faces = self.mesh.faces_on_curve(&fs.body, &fs.curve);
                if faces.is_empty() {
                    return Err(Error::invalid(
                        "fe.contact_surface",
                        format!("{} on {}", fs.curve, fs.body),
                        "no element faces of the body lie on this curve",
                    ));
                }
                let _ = writeln!(o, "*SURFACE, NAME={role}{i}, TYPE=ELEMENT");
                for (e, f) in faces {
                    let _ = writeln!(o, "{e}, S{f}");
                }
            }
        }
        if !self.contacts.is_empty() {
            let _ = writeln!(
                o,
                "*SURFACE INTERACTION, NAME=FRICTIONLESS\n*SURFACE BEHAVIOR, PRESSURE-OVERCLOSURE=LINEAR\n{:.6e}",
                self.penalty
            );
            for i in 0..self.contacts.len() {
                let _ = writeln!(
                    o,
                    "*CONTACT PAIR, INTERACTION=FRICTIONLESS, TYPE=SURFACE TO SURFACE\nS{i}, M{i}"
                );
            }
        }
        for step in &self.steps {
            o.push_str("*STEP, INC=200\n*STATIC\n*BOUNDARY\n");
            for (curve, motion) in step {
                match *motion {
                    Motion::Rotation { centre, angle } => {
                        for n in self.mesh.curve_nodes(curve) {
                            // Nodes come from the mesh, so the lookup cannot fail.
                            let [x, y] = self.mesh.node(n).unwrap_or([0.0, 0.0]);
                            let ux = -angle * (y - centre[1]);
                            let uy = angle * (x - centre[0]);
                            let _ = writeln!(o, "{n}, 1, 1, {ux:.12e}\n{n}, 2, 2, {uy:.12e}");
                        }
                    }
                    Motion::Translation { ux, uy } => {
                        for (dof, v) in [(1, ux), (2, uy)] {
                            if let Some(v) = v {
                                let _ = writeln!(o, "N{}, {dof}, {dof}, {v:.12e}", set_name(curve));
                            }
                        }
                    }
                }
            }
            for c in &self.print_reactions {
                let _ = writeln!(o, "*NODE PRINT, NSET=N{}\nRF", set_name(c));
            }
            for (name, _) in &self.print_displacements {
                let _ = writeln!(o, "*NODE PRINT, NSET={}\nU", set_name(name));
            }
            if self.print_contact_forces {
                for i in 0..self.contacts.len() {
                    let _ = writeln!(o, "*CONTACT PRINT, SLAVE=S{i}, MASTER=M{i}\nCF");
                }
            }
            o.push_str("*END STEP\n");
        }
        Ok(o)
    }
}
