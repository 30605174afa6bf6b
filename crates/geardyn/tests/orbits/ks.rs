//! The single-degree-of-freedom spur pair with backlash of Kahraman and
//! Singh (1990): folds of the continuation against brute-force sweeps.

use geardyn::orbits::{diagram, BifurcationKind, ContinuationOptions, KahramanSingh};

use super::brute;

fn opts() -> ContinuationOptions {
    ContinuationOptions {
        parameter_scale: 1.0,
        ds: 0.02,
        ds_max: 0.1,
        max_parameter_step: 0.01,
        locate_tol: 1e-6,
        transient_periods: 400,
        ..ContinuationOptions::default()
    }
}

/// The softening (backlash) resonance: the up sweep jumps down at the upper
/// fold, the down sweep jumps up at the lower one; each fold lies in the
/// sweep interval of its jump (step 0.005), and has a multiplier at +1.
#[test]
fn folds_bracket_the_brute_force_jumps() {
    // Mean force 0.1, alternating 0.02 and 0.05 (both over k b), zeta 0.05.
    for fa in [0.02, 0.05] {
        let f = KahramanSingh {
            zeta: 0.05,
            mean_force: 0.1,
            alternating_force: fa,
            steps: 256,
        };
        let d = diagram(&f, 0.3, 2.0, &opts()).unwrap();
        let folds: Vec<_> = d.branches[0]
            .bifurcations
            .iter()
            .filter(|b| b.kind == BifurcationKind::Fold)
            .collect();
        assert_eq!(folds.len(), 2, "F_a = {fa}: {folds:?}");
        let g = brute::grid(0.3, 2.0, 0.005);
        let (up, down) = brute::up_down(&f, &g, 300);
        let (ju, jd) = (brute::jump(&g, &up), brute::jump(&g, &down));
        let (hi, lo) = (folds[0].parameter, folds[1].parameter);
        println!("F_a {fa}: folds {hi:.6} {lo:.6}; jumps up {ju:?} down {jd:?}");
        assert!(
            ju.0 <= hi && hi <= ju.1,
            "upper fold {hi} vs up jump {ju:?}"
        );
        assert!(
            jd.0 <= lo && lo <= jd.1,
            "lower fold {lo} vs down jump {jd:?}"
        );
        for b in folds {
            let mu = b
                .point
                .multipliers
                .iter()
                .map(|m| m.re)
                .fold(f64::MIN, f64::max);
            // The multiplier leaves 1 linearly in the arclength, the
            // parameter quadratically: 1e-6 in Omega is about 5e-3 in mu.
            assert!(
                (mu - 1.0).abs() < 1e-2,
                "multiplier {mu} at the fold {}",
                b.parameter
            );
        }
    }
}

/// With a larger alternating force the period-1 branch doubles its period
/// twice near Omega = 0.34 (the period-2 orbits form a bubble between the two
/// period doublings): branch switching follows the bubble and stops where it
/// closes, and both its ends are the two period doublings.
#[test]
fn branch_switching_follows_the_period_two_bubble() {
    let f = KahramanSingh {
        zeta: 0.05,
        mean_force: 0.1,
        alternating_force: 0.1,
        steps: 256,
    };
    let d = diagram(&f, 0.3, 2.0, &opts()).unwrap();
    let pds: Vec<f64> = d.branches[0]
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::PeriodDoubling)
        .map(|b| b.parameter)
        .collect();
    assert_eq!(pds.len(), 2, "{pds:?}");
    let two: Vec<_> = d.branches.iter().filter(|b| b.multiplicity == 2).collect();
    // One bubble, reached from the first period doubling; the second lies on it.
    assert_eq!(two.len(), 1);
    for b in two {
        assert_eq!(b.stop, geardyn::orbits::StopReason::ClosedLoop);
        let (lo, hi) = b.points.iter().fold((f64::MAX, f64::MIN), |(l, h), p| {
            (l.min(p.parameter), h.max(p.parameter))
        });
        println!("bubble {lo:.6}..{hi:.6}, period doublings {pds:?}");
        assert!((lo - pds[0]).abs() < 1e-3 && (hi - pds[1]).abs() < 1e-3);
    }
    // A brute-force run inside the bubble settles on period 2.
    use geardyn::orbits::{FlowOptions, FlowWork, OrbitFamily};
    let omega = 0.5 * (pds[0] + pds[1]);
    let sys = f.system(omega).unwrap();
    let fo = FlowOptions {
        steps_per_period: 256,
        events: false,
    };
    let t = f.period(&sys);
    let mut w = FlowWork::new(2, 2);
    let mut y = f.start_state(&sys);
    let mut pts = Vec::new();
    for _ in 0..1000 {
        geardyn::orbits::flow::integrate(&sys, 0.0, t, 1, &fo, &mut y, None, &mut w).unwrap();
        pts.push(y[0]);
    }
    let n = pts.len();
    assert!(
        (pts[n - 1] - pts[n - 2]).abs() > 1e-3,
        "{:?}",
        &pts[n - 3..]
    );
    assert!(
        (pts[n - 1] - pts[n - 3]).abs() < 1e-8,
        "{:?}",
        &pts[n - 3..]
    );
}
