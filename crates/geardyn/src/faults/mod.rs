//! Tooth faults in the mesh stiffness: root cracks and spalls.
//!
//! The faults act on the per-tooth compliances of the healthy model
//! ([`crate::stiffness`]): a damaged tooth gets, per slice, a compliance
//! table of its reduced sections
//! ([`ComplianceTable::with_damaged_section`](crate::stiffness::ComplianceTable::with_damaged_section)),
//! and a spall also removes the contact where the contact line crosses it.
//! Only the bending and shear energies change (the seed paper's statement
//! for the crack: axial compression, Hertzian contact and fillet foundation
//! stay healthy; taken alike for the spall's sections).
//!
//! 1. [`Crack`]: a straight crack from the root point of the loaded flank at
//!    the angle `nu` to the centre line, depth `q(z)` along the width
//!    ([`CrackProfile`]: non-through linear, through parabolic, tabulated),
//!    the reduced sections of Tian (2004) and Chen and Shao (2011) per
//!    slice, and [`Crack::percentage`].
//! 2. [`Spall`]: a rectangular pit of length `l_s` (centred on the width),
//!    width `w_s` along the involute from the roll distance `rho_s`, depth
//!    `h_s`; the reduced section with its neutral-axis shift and the lost
//!    contact.
//! 3. [`FaultedMesh`]: any number of faults (one crack and one spall per
//!    tooth, on either gear) on a healthy [`MeshModel`](crate::stiffness::MeshModel);
//!    [`FaultedMesh::compute`] gives K over the revolution.
//! 4. [`StiffnessReduction`]: `P(theta) = (k_0 - k_c) / k_0`, its maximum
//!    and where it falls.
//! 5. The seed paper's studies ([`crack_cases_study`],
//!    [`crack_percentage_sweep`], [`spall_study`], [`spall_studies`]).
//!
//! ## Crack percentage
//! The seed paper defines it as "the ratio of the cracked area to the total
//! cross-sectional area". geardyn's reference area is the face width of the
//! cracked gear times the length of a straight crack from the start point
//! to the centre line, `B h_c / sin(nu)` ([`Crack::percentage`]). For the
//! paper's non-through cases 2 to 4 the printed percentages (13, 27, 44 %)
//! are proportional to `q0 L_c / 2` (90, 180, 300 mm^2) with a reference of
//! about 680 mm^2; `B h_c / sin(nu)` on the seed pinion is larger, so
//! geardyn's percentages come out lower than Table 2's (the reproduction
//! report gives the figures). No geometric quantity of the seed pinion is
//! fitted to the paper's numbers.
//!
//! ```
//! use geardyn::faults::{paper_crack_cases, Fault, FaultedMesh, StiffnessReduction};
//! use geardyn::geometry::GearPair;
//! use geardyn::stiffness::{MeshModel, StiffnessParams};
//!
//! let pair = GearPair::seed_paper();
//! let params = StiffnessParams { samples_per_revolution: 720, ..Default::default() };
//! let model = MeshModel::new(&pair, &params).unwrap();
//! let (_, case4) = paper_crack_cases(0).remove(3);
//! let faulty = FaultedMesh::new(&pair, &model, &[Fault::Crack(case4)]).unwrap();
//! let p = StiffnessReduction::new(&model.compute().unwrap().curve, &faulty.compute().unwrap().curve).unwrap();
//! assert!(p.max_percent > 0.0 && p.percent.iter().all(|&v| v >= -1e-9));
//! ```
//!
//! # References
//! - X. Tian, Dynamic simulation for system response of gearbox including
//!   localized gear faults, MSc thesis, University of Alberta, 2004.
//! - Z. Chen, Y. Shao, Dynamic simulation of spur gear with tooth root crack
//!   propagating along tooth width and crack depth, Eng. Fail. Anal. 18
//!   (2011) 2149-2164.

mod assembly;
mod crack;

use crate::error::{Error, Result};
use crate::geometry::{GearPair, Which};

/// Checks that `tooth` is a tooth of `gear` (errors name `{field}.tooth`).
fn check_tooth(pair: &GearPair, gear: Which, tooth: u32, field: &str) -> Result<()> {
    let teeth = pair.gear_geometry(gear).teeth;
    if tooth >= teeth {
        return Err(Error::invalid(
            format!("{field}.tooth"),
            tooth,
            format!("must be below the number of teeth of the {gear}, {teeth}"),
        ));
    }
    Ok(())
}

mod spall;
mod studies;

pub use self::assembly::{Fault, FaultedMesh, StiffnessReduction};
pub use self::crack::{Crack, CrackProfile, CrackReference};
pub use self::spall::Spall;
pub use self::studies::{
    crack_cases_study, crack_percentage_sweep, paper_crack_cases, paper_spall, spall_studies,
    spall_study, spall_study_values, FaultGrowth, FaultStudy, SpallParameter, StudyCase,
    PAPER_CRACK_ANGLE_DEG,
};
