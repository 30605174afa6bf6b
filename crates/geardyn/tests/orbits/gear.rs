//! The built-in (seed) pair: shooting, continuation and Floquet stability
//! against the brute-force sweeps and the Lyapunov exponent.

use std::sync::OnceLock;

use geardyn::orbits::continuation::first_orbit;
use geardyn::orbits::{
    diagram, map, shoot, BifurcationKind, BifurcationPoint, ContinuationOptions, Diagram,
    FlowOptions, FlowWork, GearFamily, NewtonOptions, OrbitFamily,
};
use geardyn::studies::{run_case, speed_bifurcation_up_down, Hooks, StudyParams, UpDownStudy};

use super::common;

/// The healthy pair's diagram from 1000 to 10000 rpm (computed once).
fn full_diagram() -> &'static Diagram {
    static D: OnceLock<Diagram> = OnceLock::new();
    D.get_or_init(|| {
        let fam = GearFamily::speed(common::seed_model(1000.0), 1);
        diagram(&fam, 1000.0, 10000.0, &ContinuationOptions::default()).unwrap()
    })
}

fn bifurcations(kind: BifurcationKind) -> Vec<&'static BifurcationPoint> {
    full_diagram().branches[0]
        .bifurcations
        .iter()
        .filter(|b| b.kind == kind)
        .collect()
}

/// Up and down continuation sweeps over `speeds` (600 transient mesh periods,
/// 50 section points, no exponent).
fn sweep(speeds: &[f64]) -> UpDownStudy {
    let p = StudyParams {
        exponent: false,
        points: 50,
        ..StudyParams::default()
    };
    speed_bifurcation_up_down(&common::seed_model(speeds[0]), speeds, &p, Hooks::default()).unwrap()
}

fn grid(from: f64, to: f64, step: f64) -> Vec<f64> {
    let n = ((to - from) / step).round() as usize;
    (0..=n).map(|i| from + step * i as f64).collect()
}

/// The speed interval `[s_i, s_(i+1)]` where `delta_max` of a leg jumps most.
fn jump(speeds: &[f64], leg: &geardyn::studies::Study) -> (f64, f64) {
    let d: Vec<f64> = leg.cases.iter().map(|c| c.delta_max_m).collect();
    let i = (0..d.len() - 1)
        .max_by(|&a, &b| (d[a + 1] - d[a]).abs().total_cmp(&(d[b + 1] - d[b]).abs()))
        .unwrap();
    (speeds[i], speeds[i + 1])
}

#[test]
fn folds_bracket_the_jumps_of_the_up_and_down_sweeps() {
    let folds = bifurcations(BifurcationKind::Fold);
    assert_eq!(folds.len(), 2, "two folds expected: {folds:?}");
    let (hi, lo) = (folds[0].parameter, folds[1].parameter);
    assert!(hi > lo, "the branch turns back first at the upper fold");
    let speeds = grid(4000.0, 5100.0, 10.0);
    let ud = sweep(&speeds);
    let up = jump(&speeds, &ud.up);
    let down = jump(&speeds, &ud.down);
    println!("folds {hi:.3} {lo:.3} rpm; sweep jumps up {up:?} down {down:?}");
    assert!(
        up.0 <= hi && hi <= up.1,
        "upper fold {hi} outside the up jump {up:?}"
    );
    assert!(
        down.0 <= lo && lo <= down.1,
        "lower fold {lo} outside the down jump {down:?}"
    );
    for f in &folds {
        assert!(f.uncertainty < 0.1, "fold located to {} rpm", f.uncertainty);
    }
    // Between the folds the middle branch is unstable (a saddle).
    let b = &full_diagram().branches[0];
    let mid = &b.points[folds[0].after_point + 1..=folds[1].after_point];
    assert!(!mid.is_empty() && mid.iter().all(|p| !p.stable));
}

#[test]
fn the_lower_fold_has_a_multiplier_at_one() {
    // A smooth fold (saddle-node): a real multiplier through +1. The upper
    // fold follows a grazing of the backlash and turns without one (the
    // multipliers jump where contact is lost), so only the lower one is checked.
    let lo = bifurcations(BifurcationKind::Fold)[1];
    let mu = lo
        .point
        .multipliers
        .iter()
        .map(|m| m.re)
        .fold(0.0, f64::max);
    assert!((mu - 1.0).abs() < 2e-3, "largest real multiplier {mu}");
}

#[test]
fn period_doubling_agrees_with_the_sweep() {
    let pds = bifurcations(BifurcationKind::PeriodDoubling);
    assert_eq!(pds.len(), 1, "{pds:?}");
    let pd = pds[0];
    assert!(pd.uncertainty < 0.1);
    let mu = pd
        .point
        .multipliers
        .iter()
        .map(|m| m.re)
        .fold(0.0, f64::min);
    assert!(
        (mu + 1.0).abs() < 1e-3,
        "multiplier at the period doubling {mu}"
    );
    let step = 10.0;
    let speeds = grid(9700.0, 10000.0, step);
    let ud = sweep(&speeds);
    let two =
        |c: &geardyn::studies::CaseResult| c.label() == geardyn::analysis::MotionLabel::Periodic(2);
    // The down sweep leaves the period-2 branch where it ends.
    let last_two = ud
        .down
        .cases
        .iter()
        .filter(|c| two(c))
        .map(|c| c.parameter)
        .fold(f64::INFINITY, f64::min);
    println!(
        "period doubling {:.3} rpm; down sweep period 2 down to {last_two}",
        pd.parameter
    );
    assert!(
        (last_two - pd.parameter).abs() <= step,
        "down sweep's last period-2 speed {last_two} vs {}",
        pd.parameter
    );
    // Below it the period-1 orbit is stable, and the up sweep stays on it.
    assert!(ud
        .up
        .cases
        .iter()
        .filter(|c| c.parameter < pd.parameter - step)
        .all(|c| !two(c)));
}

#[test]
fn branch_switching_finds_the_sweeps_period_two_orbit() {
    let d = full_diagram();
    let b2 = d
        .branches
        .iter()
        .find(|b| b.multiplicity == 2)
        .expect("a period-2 branch from the period doubling");
    assert_eq!(b2.parent, Some(0));
    // The period-2 orbit at 9950 rpm, from the nearest branch point.
    let rpm = 9950.0;
    let near = b2
        .points
        .iter()
        .min_by(|a, b| {
            (a.parameter - rpm)
                .abs()
                .total_cmp(&(b.parameter - rpm).abs())
        })
        .unwrap();
    let fam = GearFamily::speed(common::seed_model(1000.0), 1);
    let sys = fam.system(rpm).unwrap();
    let t = fam.period(&sys);
    // With the crossings located (as on the branch), and without them (the
    // sweep's plain RK4 map, which must then agree to round-off).
    let delta_pair = |events: bool| {
        let fo = FlowOptions {
            steps_per_period: fam.steps_per_period(&sys),
            events,
        };
        let orbit = shoot(&sys, 0.0, t, 2, &fo, &NewtonOptions::default(), &near.state).unwrap();
        assert!(orbit.is_stable());
        let mut w = FlowWork::new(10, 2);
        let x1 = map(&sys, 0.0, t, 1, &fo, &orbit.state, None, &mut w).unwrap();
        [
            fam.observe(&sys, 0.0, &orbit.state),
            fam.observe(&sys, t, &x1),
        ]
    };
    let located = delta_pair(true);
    let plain = delta_pair(false);
    assert!(
        (located[0] - located[1]).abs() > 1e-7,
        "a genuine period-2 orbit: {located:?}"
    );
    // The brute-force run's section points at the same speed, after a
    // transient long enough (4000 mesh periods; the slowest multiplier of
    // the period-2 orbit is about 0.97 per two periods) to settle to round-off.
    let p = StudyParams {
        exponent: false,
        points: 50,
        transient_mesh_periods: 4000,
        ..StudyParams::default()
    };
    let case = run_case(&common::seed_model(rpm), rpm, None, &p).unwrap();
    let sec = &case.section;
    let gap = |ours: &[f64; 2], s: f64| {
        ours.iter()
            .map(|o| (o - s).abs())
            .fold(f64::INFINITY, f64::min)
    };
    // The plain RK4 map is itself non-smooth on a fine scale (its stages
    // switch sides of the backlash surfaces as the state moves), and its
    // attractor wanders by about 1e-10 m from period to period: the
    // brute-force points agree with the plain orbit to that.
    for s in sec.iter().rev().take(4) {
        let d = gap(&plain, s[0]);
        assert!(
            d < 1e-9,
            "section point {} m is {d:e} m from {plain:?}",
            s[0]
        );
        // The discretisation error of the sweep's unlocated crossings.
        let d = gap(&located, s[0]);
        assert!(
            d < 1e-8,
            "section point {} m is {d:e} m from {located:?}",
            s[0]
        );
    }
}

#[test]
fn largest_multiplier_gives_the_lyapunov_exponent() {
    let fam = GearFamily::speed(common::seed_model(1000.0), 1);
    for rpm in [2000.0, 7000.0] {
        let orbit = first_orbit(&fam, rpm, 1, &ContinuationOptions::default()).unwrap();
        let model = common::seed_model(rpm);
        let t_mesh = 60.0 / (model.params().pinion_teeth as f64 * rpm);
        let floquet = orbit.spectral_radius().ln() / t_mesh;
        let case = run_case(
            &model,
            rpm,
            None,
            &StudyParams {
                points: 2000,
                ..StudyParams::default()
            },
        )
        .unwrap();
        let e = case.exponent.unwrap();
        let rel = (floquet - e.per_second).abs() / floquet.abs();
        println!(
            "{rpm} rpm: Floquet {floquet:.3} 1/s, Lyapunov {:.3} +- {:.3} 1/s ({rel:.2e})",
            e.per_second, e.std_error_per_second
        );
        assert!(floquet < 0.0);
        assert!(rel < 0.02, "{rpm} rpm: relative difference {rel:e}");
    }
}

#[test]
fn newton_converges_quadratically_below_1e_10() {
    let fam = GearFamily::speed(common::seed_model(1000.0), 1);
    for rpm in [6000.0, 8000.0] {
        let sys = fam.system(rpm).unwrap();
        let fo = FlowOptions {
            steps_per_period: fam.steps_per_period(&sys),
            events: true,
        };
        let t = fam.period(&sys);
        // A poor guess: the static equilibrium after 5 periods.
        let mut y = fam.start_state(&sys);
        let mut w = FlowWork::new(10, 2);
        y = map(&sys, 0.0, t, 5, &fo, &y, None, &mut w).unwrap();
        let o = shoot(&sys, 0.0, t, 1, &fo, &NewtonOptions::default(), &y).unwrap();
        println!("{rpm} rpm residuals {:?}", o.residuals);
        assert!(o.residual() < 1e-10);
        // Quadratic: r_(k+1) <= C r_k^2 with a bounded C on the steps from
        // r_k < 1e-2 whose result is above the round-off floor (1e-12).
        // (Linear convergence would make C grow as 1 / r_k.)
        let r = &o.residuals;
        let c: Vec<f64> = r
            .windows(2)
            .filter(|w| w[0] < 1e-2 && w[1] > 1e-12)
            .map(|w| w[1] / (w[0] * w[0]))
            .collect();
        assert!(!c.is_empty(), "no step in the quadratic range: {r:?}");
        for q in c {
            assert!(q < 10.0, "r_(k+1) / r_k^2 = {q:.2} in {r:?}");
        }
    }
}

#[test]
fn event_location_makes_the_monodromy_converge() {
    // At 7000 rpm the orbit loses contact every mesh period (two crossings).
    let rpm = 7000.0;
    let model = common::seed_model(rpm);
    let multipliers = |steps: usize, events: bool| {
        let fam = GearFamily::new(
            Box::new({
                let m = model.clone();
                move |_| Ok(m.clone())
            }),
            1,
            steps,
            0,
        );
        let sys = fam.system(rpm).unwrap();
        let fo = FlowOptions {
            steps_per_period: fam.steps_per_period(&sys),
            events,
        };
        let guess = first_orbit(&fam, rpm, 1, &ContinuationOptions::default())
            .unwrap()
            .state;
        let o = shoot(
            &sys,
            0.0,
            fam.period(&sys),
            1,
            &fo,
            &NewtonOptions::default(),
            &guess,
        )
        .unwrap();
        o.monodromy
    };
    let reference = multipliers(4096, true);
    let err = |m: &[f64]| {
        m.iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let mut with = Vec::new();
    let mut without = Vec::new();
    for steps in [64, 128, 256, 512] {
        with.push(err(&multipliers(steps, true)));
        without.push(err(&multipliers(steps, false)));
    }
    println!("monodromy error with events {with:?}\n without {without:?}");
    // Located crossings: 64 -> 512 steps divides the error by more than 50
    // (order above 1.9; the kinks of the linearly interpolated stiffness
    // table, which no step is aligned with, keep it below 4).
    assert!(with[0] / with[3] > 50.0, "{with:?}");
    // Without: at least 100 times larger at every step count, and under
    // first order (a factor below 8 for 8 times the steps).
    for (a, b) in without.iter().zip(&with) {
        assert!(*a > 100.0 * b, "{without:?} vs {with:?}");
    }
    assert!(without[0] / without[3] < 8.0, "{without:?}");
}
