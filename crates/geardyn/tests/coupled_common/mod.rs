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

/// The rows of an FE table of `docs/validation` (`name` with a `/`: relative
/// to it, else in `fe2d/`): pinion angle [deg], pairs in contact, T1 at the
/// higher load [N m], FE stiffness and the paper model's [N/m].
pub fn fe_rows(name: &str) -> Vec<(f64, u32, f64, f64, f64)> {
    let path = if name.contains('/') {
        format!(
            "{}/../../docs/validation/{name}",
            env!("CARGO_MANIFEST_DIR")
        )
    } else {
        format!(
            "{}/../../docs/validation/fe2d/{name}",
            env!("CARGO_MANIFEST_DIR")
        )
    };
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (a, p, t, k, e) = (
        col("pinion_angle_deg"),
        col("pairs_in_contact"),
        col("torque_high_nm"),
        col("fe_stiffness_n_per_m"),
        col("pe_stiffness_n_per_m"),
    );
    lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            (
                v[a].parse().unwrap(),
                v[p].parse().unwrap(),
                v[t].parse().unwrap(),
                v[k].parse().unwrap(),
                v[e].parse().unwrap(),
            )
        })
        .collect()
}
