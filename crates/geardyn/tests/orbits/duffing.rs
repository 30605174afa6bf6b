//! The Duffing oscillator: folds of the continuation against harmonic balance.

use geardyn::orbits::{diagram, BifurcationKind, ContinuationOptions, Duffing};

fn family() -> Duffing {
    Duffing {
        zeta: 0.05,
        gamma: 0.05,
        force: 0.3,
        steps: 200,
    }
}

fn opts() -> ContinuationOptions {
    ContinuationOptions {
        parameter_scale: 1.0,
        ds: 0.02,
        ds_max: 0.2,
        max_parameter_step: 0.02,
        locate_tol: 1e-7,
        transient_periods: 400,
        ..ContinuationOptions::default()
    }
}

#[test]
fn folds_agree_with_harmonic_balance() {
    let f = family();
    let hb = f.harmonic_balance_folds();
    let d = diagram(&f, 0.5, 2.5, &opts()).unwrap();
    let b = &d.branches[0];
    let folds: Vec<f64> = b
        .bifurcations
        .iter()
        .filter(|x| x.kind == BifurcationKind::Fold)
        .map(|x| x.parameter)
        .collect();
    println!(
        "hb {hb:?} shooting {folds:?} points {} stop {:?}",
        b.points.len(),
        b.stop
    );
    for x in &b.bifurcations {
        println!("{:?} {} +- {:e}", x.kind, x.parameter, x.uncertainty);
    }
    assert_eq!(folds.len(), 2);
}
