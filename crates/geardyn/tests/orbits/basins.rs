//! Basins of attraction of the seed pair where two motions coexist.

use geardyn::orbits::{basins, BasinOptions, GearFamily, OrbitFamily};

use super::common;

fn map(threads: usize, capture_tol: f64) -> geardyn::orbits::BasinMap {
    // 4500 rpm lies between the folds (4129 and 5004 rpm): the contact
    // orbit and the impacting orbit are both stable there.
    let fam = GearFamily::speed(common::seed_model(4500.0), 1);
    let opts = BasinOptions {
        grid: 24,
        range_a: (-20e-6, 100e-6),
        range_b: (-0.4, 0.4),
        seed_stride: 4,
        capture_tol,
        ..BasinOptions::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        basins(
            &fam,
            4500.0,
            &opts,
            |s, t, y| [fam.observe(s, t, y), 0.0],
            Default::default(),
        )
        .unwrap()
    })
}

#[test]
fn two_coexisting_orbits_share_the_plane_whatever_the_threads() {
    let m = map(2, 1e-2);
    for a in &m.attractors {
        println!(
            "attractor {} k {} delta {:?} starts {} |mu| {}",
            a.label, a.multiplicity, a.observable_range, a.starts, a.spectral_radius
        );
    }
    let unresolved = m.labels.iter().filter(|&&l| l < 0).count();
    println!("unresolved {unresolved}");
    assert_eq!(m.attractors.len(), 2);
    assert!(m
        .attractors
        .iter()
        .all(|a| a.multiplicity == 1 && a.starts > 0));
    // The contact orbit stays above the backlash (40 um), the other impacts.
    let mut mins: Vec<f64> = m.attractors.iter().map(|a| a.observable_range[0]).collect();
    mins.sort_by(f64::total_cmp);
    assert!(mins[0] < 40e-6 && mins[1] > 40e-6, "{mins:?}");
    assert_eq!(unresolved, 0);
    assert_eq!(m.labels, map(1, 1e-2).labels);
    // The capture radius is small enough: ten times smaller changes no label.
    assert_eq!(m.labels, map(2, 1e-3).labels);
}
