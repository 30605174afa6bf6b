//! Finite element verification of the mesh stiffness: model building for
//! Gmsh and CalculiX, and reading their results.
//!
//! This module only writes and reads text; running `gmsh` and `ccx` is the
//! front end's job (`geardyn fe-check`). The pipeline for one mesh position:
//!
//! 1. [`Fe2dModel::case`] writes a Gmsh `.geo` script ([`GeoScript`]) of a
//!    sector of each gear from the exact tooth profile
//!    ([`crate::profile::ToothProfile`]), placed at the mesh position
//!    ([`mesh_position`]), with size fields that refine at the contact points;
//! 2. Gmsh meshes it with quadratic triangles and exports an Abaqus `.inp`,
//!    read back by [`Mesh2d::parse`];
//! 3. [`Fe2dModel::deck`] writes the CalculiX deck ([`PlaneStrainDeck`]):
//!    plane strain, rigid hubs, frictionless contact, two static load steps;
//! 4. CalculiX solves it; [`Fe2dModel::evaluate`] reads the hub reaction
//!    torques from the `.dat` file ([`parse_dat`]) and returns the mesh
//!    stiffness along the line of action ([`FePoint`]),
//!    `k = dT_1 / (r_b1^2 dtheta_1)`.
//!
//! The 3D helical model ([`Fe3dModel`]) follows the same steps: the same
//! transverse section (five teeth per gear) extruded along the face width
//! with Gmsh's twisted extrusion (built-in kernel,
//! [`GeoScript::extrude_twisted`]), second-order wedges read by
//! [`Mesh3d::parse`] and moved onto the exact helical sweep
//! ([`Fe3dModel::sweep_exactly`]), the solid deck [`SolidDeck`] (hubs held
//! axially), and [`Fe3dModel::evaluate`] giving the stiffness along the
//! transverse line of action `k = dT_1 / (r_b1^2 dtheta_1)` with the
//! transverse base radius ([`Fe3dPoint`]).
//!
//! Probes ([`Fe2dModel::tooth_probes`]): points on the load line of
//! each pair in contact and on its teeth's root arcs, located in the mesh
//! ([`Mesh2d::locate`]); the deck
//! [`Fe2dModel::deck_with_probes`] prints the displacements of their
//! elements' nodes and [`Fe2dModel::evaluate_probes`] interpolates them with
//! the shape functions (the decomposition of the mesh compliance into the
//! parts of each tooth, `docs/validation/coupled/README.md`).
//!
//! [`Fe2dModel::reference_stiffness`] gives the matching analytical value
//! from any per-width pair stiffness `k_w(s)` (geardyn's potential-energy
//! model) for the comparison.
//!
//! # References
//! - C. Geuzaine, J.-F. Remacle, Gmsh: a 3-D finite element mesh generator
//!   with built-in pre- and post-processing facilities, Int. J. Numer. Meth.
//!   Engng 79 (2009) 1309-1331; Gmsh 4.8 reference manual.
//! - G. Dhondt, CalculiX CrunchiX User's Manual, version 2.20 (plane strain
//!   elements, `*CONTACT PAIR`, `*SURFACE BEHAVIOR`, `*NODE PRINT`,
//!   `*CONTACT PRINT`).
//! - The seed paper's FE check (five tooth pairs, 3500 N m on the driven
//!   gear; `shared/seed/NOTES.md` for its stiffness definition).

mod dat;
mod deck;
mod deck3d;
mod gear;
mod gear3d;
mod geo;
mod inp;
mod inp3d;
mod probe;

pub use self::dat::{
    find_contact_force, find_table, parse_contact_forces, parse_dat, ContactForce, DatTable,
};
pub use self::deck::{ContactPair, FaceSet, Motion, PlaneStrainDeck};
pub use self::deck3d::{moment_z, HubRotation, SolidContact, SolidDeck};
pub use self::gear::{
    mesh_position, mesh_positions, names, CornerPoint, Fe2dCase, Fe2dModel, Fe2dParams,
    FePairForce, FePoint, LoadSteps, MeshPosition, PairPosition,
};
pub use self::gear3d::{
    Fe3dCase, Fe3dModel, Fe3dParams, Fe3dPoint, HelicalMeshPosition, HelicalPairPosition,
};
pub use self::geo::GeoScript;
pub use self::inp::{Element, ElementKind, Mesh2d, PointLocation};
pub use self::inp3d::{Mesh3d, SolidElement, SolidKind};
pub use self::probe::{ProbeDisplacement, ProbeKind, ProbeResults, ToothProbe, PROBE_SET};
