//! Pairs and settings shared by the coupled-stiffness tests.
#![allow(dead_code)]

use geardyn::geometry::{GearPair, GearPairSpec, GearSpec};
use geardyn::stiffness::StiffnessParams;

/// One slice over the face width, no axial correction: the transverse
/// section, as the 2-D FE check models it.
pub fn section_params() -> StiffnessParams {
    StiffnessParams {
        slices: 1,
        axial_correction: false,
        ..StiffnessParams::default()
    }
}

/// The second pair: 20 deg spur 24/36, m = 6 mm, b 40 mm, bores 30/50 mm,
/// root circles below the base circles
/// (`docs/validation/coupled/spur20/spur20.toml`).
pub fn spur20() -> GearPair {
    let seed = GearPairSpec::seed_paper();
    GearPair::new(GearPairSpec {
        normal_module: 6e-3,
        normal_pressure_angle: 20f64.to_radians(),
        helix_angle: 0.0,
        pinion: GearSpec {
            teeth: 24,
            face_width: 0.04,
            profile_shift: 0.0,
            bore_radius: 0.03,
        },
        gear: GearSpec {
            teeth: 36,
            face_width: 0.04,
            profile_shift: 0.0,
            bore_radius: 0.05,
        },
        ..seed
    })
    .unwrap()
}
