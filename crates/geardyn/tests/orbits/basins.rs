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

/// A map stopped part way (the cancel flag raised once three rows are
/// done) and resumed from the rows it finished equals an uninterrupted map
/// bit for bit, free runs (still unsettled after `max_periods`, refined at
/// the end) included. The Duffing oscillator in its hysteresis band
/// (zeta 0.05, gamma 0.05, F 0.8, W 1.35: two stable orbits), one thread so
/// that the cancel lands between rows.
#[test]
fn an_interrupted_map_resumes_to_the_uninterrupted_one() {
    use geardyn::orbits::{BasinHooks, Duffing, StartOutcome};
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Mutex;
    let f = Duffing {
        zeta: 0.05,
        gamma: 0.05,
        force: 0.8,
        steps: 100,
    };
    let opts = BasinOptions {
        grid: 10,
        range_a: (-4.0, 4.0),
        range_b: (-4.0, 4.0),
        seed_stride: 3,
        max_periods: 25,
        seed_periods: 400,
        ..BasinOptions::default()
    };
    fn ab(_: &geardyn::orbits::systems::DuffingSystem, _t: f64, y: &[f64]) -> [f64; 2] {
        [y[0], y[1]]
    }
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let whole = basins(&f, 1.35, &opts, ab, BasinHooks::default()).unwrap();
    assert!(whole.complete);
    assert_eq!(whole.attractors.len(), 2, "{:?}", whole.attractors);
    let free = whole.periods.iter().filter(|&&p| p == 25).count();
    assert!(free > 0, "some runs are still free after max_periods");

    let kept: Mutex<Vec<Option<Vec<StartOutcome>>>> = Mutex::new(vec![None; opts.grid]);
    let stop = AtomicBool::new(false);
    let on_row = |j: usize, row: &[StartOutcome]| {
        let mut k = kept.lock().unwrap();
        k[j] = Some(row.to_vec());
        if k.iter().flatten().count() >= 3 {
            stop.store(true, Ordering::SeqCst);
        }
    };
    let cut = one
        .install(|| {
            basins(
                &f,
                1.35,
                &opts,
                ab,
                BasinHooks {
                    on_row: Some(&on_row),
                    cancel: Some(&stop),
                    ..BasinHooks::default()
                },
            )
        })
        .unwrap();
    assert!(!cut.complete);
    let rows = kept.into_inner().unwrap();
    let n = rows.iter().flatten().count();
    assert!((3..opts.grid).contains(&n), "{n} rows kept");
    // Resumed on two threads: the kept rows are not rerun.
    let rerun = std::sync::atomic::AtomicUsize::new(0);
    let count = || {
        rerun.fetch_add(1, Ordering::Relaxed);
    };
    let resumed = basins(
        &f,
        1.35,
        &opts,
        ab,
        BasinHooks {
            on_start: Some(&count),
            done_rows: Some(&rows),
            ..BasinHooks::default()
        },
    )
    .unwrap();
    assert_eq!(rerun.into_inner(), (opts.grid - n) * opts.grid);
    assert_eq!(resumed, whole);
}
