//! The Duffing oscillator: folds of the continuation against first-order
//! harmonic balance and against brute-force up/down sweeps.

use geardyn::orbits::{diagram, BifurcationKind, ContinuationOptions, Duffing};

use super::brute;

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

/// Folds of the shooting continuation over `0.5 <= Omega <= 3`, increasing,
/// with the largest real multiplier at each.
fn shooting_folds(f: &Duffing) -> Vec<(f64, f64)> {
    let d = diagram(f, 0.5, 3.0, &opts()).unwrap();
    let mut folds: Vec<(f64, f64)> = d.branches[0]
        .bifurcations
        .iter()
        .filter(|x| x.kind == BifurcationKind::Fold)
        .map(|x| {
            let mu = x
                .point
                .multipliers
                .iter()
                .map(|m| m.re)
                .fold(f64::MIN, f64::max);
            (x.parameter, mu)
        })
        .collect();
    folds.sort_by(|a, b| a.0.total_cmp(&b.0));
    folds
}

/// zeta = 0.05, gamma = 0.05. First-order harmonic balance neglects the
/// third harmonic (amplitude about gamma A^3 / 32 against A), so its fold
/// frequencies carry an error that grows with the response amplitude: the
/// comparison is to 0.3 % at F = 0.4 and 0.5 % at F = 0.8 (the upper fold,
/// at the larger amplitude, is the worse), and the difference must grow
/// with the force, as a truncation error does. Below the hysteresis
/// threshold (F = 0.2) neither method finds a fold.
#[test]
fn folds_agree_with_harmonic_balance() {
    let mut errors = Vec::new();
    for (force, tol) in [(0.2, 0.0), (0.4, 3e-3), (0.8, 5e-3)] {
        let f = Duffing {
            zeta: 0.05,
            gamma: 0.05,
            force,
            steps: 200,
        };
        let hb = f.harmonic_balance_folds();
        let sh = shooting_folds(&f);
        println!("F {force}: harmonic balance {hb:?}, shooting {sh:?}");
        assert_eq!(hb.len(), sh.len());
        let mut worst = 0.0f64;
        for (h, (s, mu)) in hb.iter().zip(&sh) {
            let rel = (s - h).abs() / h;
            assert!(rel < tol, "F {force}: fold {s} vs {h} ({rel:e})");
            assert!((mu - 1.0).abs() < 2e-3, "multiplier {mu} at the fold {s}");
            worst = worst.max(rel);
        }
        errors.push(worst);
    }
    assert!(errors[2] > errors[1]);
}

/// The folds bracket the jumps of brute-force up and down sweeps (step 0.005).
#[test]
fn folds_bracket_the_brute_force_jumps() {
    let f = Duffing {
        zeta: 0.05,
        gamma: 0.05,
        force: 0.8,
        steps: 200,
    };
    let sh = shooting_folds(&f);
    let g = brute::grid(1.0, 1.7, 0.005);
    let (up, down) = brute::up_down(&f, &g, 300);
    let (ju, jd) = (brute::jump(&g, &up), brute::jump(&g, &down));
    println!("folds {sh:?}; jumps up {ju:?} down {jd:?}");
    // Hardening: the up sweep falls at the upper fold, the down sweep rises
    // at the lower one.
    assert!(ju.0 <= sh[1].0 && sh[1].0 <= ju.1);
    assert!(jd.0 <= sh[0].0 && sh[0].0 <= jd.1);
}

/// With gamma = 0 the oscillator is linear: the periodic orbit is
/// `x = F / sqrt((1 - W^2)^2 + (2 zeta W)^2) cos(W t - phi)` and the
/// multipliers are `exp((-zeta +- i sqrt(1 - zeta^2)) T)`, `T = 2 pi / W`.
#[test]
fn linear_oscillator_orbit_and_multipliers_are_exact() {
    use geardyn::orbits::{shoot, FlowOptions, NewtonOptions, OrbitFamily};
    let f = Duffing {
        zeta: 0.05,
        gamma: 0.0,
        force: 0.3,
        steps: 400,
    };
    for w in [0.5, 0.97, 2.0] {
        let sys = f.system(w).unwrap();
        let t = f.period(&sys);
        let fo = FlowOptions {
            steps_per_period: 400,
            events: true,
        };
        let o = shoot(&sys, 0.0, t, 1, &fo, &NewtonOptions::default(), &[0.0, 0.0]).unwrap();
        let den = ((1.0 - w * w).powi(2) + (2.0 * 0.05 * w).powi(2)).sqrt();
        let amp = 0.3 / den;
        let phi = (2.0 * 0.05 * w).atan2(1.0 - w * w);
        let x0 = amp * phi.cos();
        assert!(
            (o.state[0] - x0).abs() < 1e-8 * amp,
            "x(0) {} vs {x0}",
            o.state[0]
        );
        let modulus = (-0.05 * t).exp();
        let angle = (1.0f64 - 0.05 * 0.05).sqrt() * t;
        for m in &o.multipliers {
            assert!((m.modulus() - modulus).abs() < 1e-7, "{m:?} vs {modulus}");
            let a = m.im.atan2(m.re).abs();
            let expect = (angle + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            assert!((a - expect.abs()).abs() < 1e-6, "{a} vs {expect}");
        }
        // A linear map: Newton converges in one step.
        assert_eq!(o.residuals.len(), 2);
    }
}
