//! Neimark-Sacker points: detection and location by the test function
//! against closed forms.
//!
//! The forced oscillator `x'' + 2 zeta x' + x + gamma x^3 = F cos(W t)` is
//! continued in its damping ratio `zeta` across 0 at a fixed forcing
//! frequency `W`. The trace of its Jacobian is `-2 zeta` everywhere, so by
//! Liouville's formula the monodromy over `T = 2 pi / W` has
//! `det M = exp(-2 zeta T)` whatever `gamma` (Hale, *Ordinary Differential
//! Equations*, 1969, sec. III.7): where the two multipliers are a complex
//! pair, `|mu| = exp(-zeta T)`, and the pair crosses the unit circle at
//! `zeta = 0` exactly. For `gamma = 0` the multipliers are also known in
//! full, `exp((-zeta +- i sqrt(1 - zeta^2)) T)`: their angle at the crossing
//! is `T` (mod 2 pi). The forcing frequencies are chosen away from the
//! strong resonances (angle 0, pi, 2 pi / 3, pi / 2), where the crossing is
//! not a generic Neimark-Sacker point.
//!
//! RK4 shifts the crossing: on the imaginary axis its amplification is
//! `|R(i y)|^2 = 1 - y^6 / 72 + y^8 / 576`, `y = h` for the unit natural
//! frequency, a numerical damping of `y^5 / 144` in `zeta`: 1e-11 at 400
//! steps per period, below the location tolerance. Its phase error over a
//! period, `N arg R(i h) - T`, is -5.4e-9 at `W = 0.9` (-2.2e-10 at 1.7,
//! -3.3e-11 at 2.5), inside the angle tolerance 2e-8.

use std::f64::consts::{PI, TAU};

use geardyn::orbits::systems::DuffingSystem;
use geardyn::orbits::{
    diagram, BifurcationKind, BifurcationPoint, ContinuationOptions, Duffing, OrbitFamily,
};

/// The oscillator at a fixed forcing frequency, in its damping ratio.
struct InDamping {
    omega: f64,
    gamma: f64,
    force: f64,
    steps: usize,
}

impl OrbitFamily for InDamping {
    type System = DuffingSystem;
    fn system(&self, zeta: f64) -> geardyn::Result<DuffingSystem> {
        Ok(DuffingSystem {
            c: Duffing {
                zeta,
                gamma: self.gamma,
                force: self.force,
                steps: self.steps,
            },
            omega: self.omega,
        })
    }
    fn period(&self, _: &DuffingSystem) -> f64 {
        TAU / self.omega
    }
    fn steps_per_period(&self, _: &DuffingSystem) -> usize {
        self.steps
    }
    fn observe(&self, _: &DuffingSystem, _t: f64, y: &[f64]) -> f64 {
        y[0]
    }
    fn start_state(&self, _: &DuffingSystem) -> Vec<f64> {
        vec![0.0, 0.0]
    }
    fn basin_start(&self, _: &DuffingSystem, a: f64, b: f64) -> Vec<f64> {
        vec![a, b]
    }
}

/// Location tolerance in zeta.
const TOL: f64 = 1e-8;

fn opts() -> ContinuationOptions {
    ContinuationOptions {
        parameter_scale: 0.01,
        ds: 0.05,
        ds_max: 0.5,
        max_parameter_step: 0.005,
        locate_tol: TOL,
        transient_periods: 400,
        ..ContinuationOptions::default()
    }
}

/// The diagram from zeta = 0.05 (stable) down to -0.05, and its
/// Neimark-Sacker points.
fn ns_points(f: &InDamping) -> (geardyn::orbits::Diagram, Vec<BifurcationPoint>) {
    let d = diagram(f, 0.05, -0.05, &opts()).unwrap();
    let ns = d.branches[0]
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::NeimarkSacker)
        .cloned()
        .collect();
    (d, ns)
}

/// The angle `a` wrapped into `(-pi, pi]`, as a magnitude.
fn wrapped(a: f64) -> f64 {
    ((a + PI).rem_euclid(TAU) - PI).abs()
}

#[test]
fn linear_oscillator_neimark_sacker_at_zero_damping() {
    for omega in [0.9, 1.7, 2.5] {
        let f = InDamping {
            omega,
            gamma: 0.0,
            force: 0.3,
            steps: 400,
        };
        let (d, ns) = ns_points(&f);
        let b = &d.branches[0];
        assert_eq!(ns.len(), 1, "W {omega}: {ns:?}");
        // No other bifurcation on the way.
        assert_eq!(b.bifurcations.len(), 1, "W {omega}: {:?}", b.bifurcations);
        let p = &ns[0];
        let t = TAU / omega;
        println!(
            "W {omega}: NS at zeta {:.3e} (+- {:.1e}), multipliers {:?}",
            p.parameter, p.uncertainty, p.point.multipliers
        );
        assert!(p.uncertainty <= TOL, "located to {}", p.uncertainty);
        // The crossing lies within the stated bracket of the point (plus
        // the RK4 shift, 1e-11).
        assert!(
            p.parameter.abs() <= p.uncertainty + 1e-10,
            "W {omega}: NS at zeta {} +- {} (exact 0)",
            p.parameter,
            p.uncertainty
        );
        // The pair at the point: modulus exp(-zeta T), angle sqrt(1 - zeta^2) T.
        let z = p.parameter;
        let angle = wrapped((1.0 - z * z).sqrt() * t);
        assert_eq!(p.point.multipliers.len(), 2);
        for m in &p.point.multipliers {
            assert!(m.is_complex(), "{m:?}");
            assert!(
                (m.modulus() - (-z * t).exp()).abs() < 1e-9,
                "W {omega}: |mu| {} vs {}",
                m.modulus(),
                (-z * t).exp()
            );
            let a = m.im.atan2(m.re).abs();
            assert!(
                (a - angle).abs() < 2e-8,
                "W {omega}: angle {a} vs closed form {angle}"
            );
        }
        // Stability changes there and only there.
        for q in &b.points {
            assert_eq!(q.stable, q.parameter > p.parameter, "zeta {}", q.parameter);
        }
    }
}

#[test]
fn nonlinear_oscillator_neimark_sacker_at_zero_damping() {
    // gamma = 0.05: the pair's angle moves with the amplitude, its modulus
    // stays exp(-zeta T) (Liouville).
    let f = InDamping {
        omega: 0.9,
        gamma: 0.05,
        force: 0.3,
        steps: 400,
    };
    let (d, ns) = ns_points(&f);
    assert_eq!(ns.len(), 1, "{ns:?}");
    let p = &ns[0];
    let t = TAU / f.omega;
    println!(
        "nonlinear: NS at zeta {:.3e} (+- {:.1e}), multipliers {:?}",
        p.parameter, p.uncertainty, p.point.multipliers
    );
    assert!(p.uncertainty <= TOL);
    assert!(
        p.parameter.abs() <= p.uncertainty + 1e-10,
        "NS at zeta {} +- {}",
        p.parameter,
        p.uncertainty
    );
    // Along the whole branch the complex pair has |mu| = exp(-zeta T).
    let mut complex = 0;
    for q in &d.branches[0].points {
        for m in q.multipliers.iter().filter(|m| m.is_complex()) {
            complex += 1;
            let expect = (-q.parameter * t).exp();
            assert!(
                (m.modulus() - expect).abs() < 1e-8 * expect,
                "zeta {}: |mu| {} vs {expect}",
                q.parameter,
                m.modulus()
            );
        }
    }
    assert!(complex > 10);
    // The angle at the point differs from the linear one (the amplitude
    // detunes the free oscillation): the test is not the linear case again.
    let a = p.point.multipliers[0]
        .im
        .atan2(p.point.multipliers[0].re)
        .abs();
    assert!((a - wrapped(t)).abs() > 1e-3, "angle {a}");
}
