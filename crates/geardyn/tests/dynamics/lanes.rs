//! The lane step (`GearLanes`) against the scalar step: every lane's state
//! equal to the bit after long runs, for the full model, the reduced model
//! and the reduced model with its tangent vector, on the AVX2 path where
//! the CPU has it and on the baseline path, with the four lanes at
//! different speeds and mesh-damping and TE settings, through contact,
//! loss of contact and (at a large transmission error) back-side impacts.

use geardyn::dynamics::{
    DampingGap, DampingStiffness, DynamicsParams, GearDynamics, GearLanes, LaneClock,
    RelativeDynamics, TeProjection, RELATIVE_STATES, STATES, TANGENT_STATES,
};
use geardyn::ode::lanes::{lane, lane_isa, set_lane, F64x4, LaneIsa, LANES};
use geardyn::ode::{rk4_step, rk4_step_forced, ForcedSystem, OdeSystem, Rk4};
use geardyn::stiffness::StiffnessFitKind;

use crate::common::{contact_pattern, model, seed_params, smooth_stiffness};

/// Four models: speeds across the sweep's range, each lane with other
/// settings (mean/min damping stiffness, damping always/in contact only,
/// projected or unprojected TE), the last with a TE amplitude large enough
/// for back-side contact.
fn models() -> Vec<GearDynamics> {
    let k = contact_pattern();
    let base = seed_params();
    let mut p1 = base;
    p1.damping_stiffness = DampingStiffness::Min;
    let mut p2 = base;
    p2.damping_gap = DampingGap::InContact;
    let mut p3 = base;
    p3.te_projection = TeProjection::None;
    p3.te_amplitude *= 6.0;
    p3.damping_gap = DampingGap::InContact;
    vec![
        model(base, &k, 2150.0),
        model(p1, &k, 5000.0),
        model(p2, &k, 7330.0),
        model(p3, &k, 9010.0),
    ]
}

fn steps(m: &[GearDynamics]) -> F64x4 {
    F64x4::from_fn(|l| m[l].mesh_period_tau() / 64.0)
}

/// Regime counts of a lane's run: steps in drive contact, in the gap and
/// in back-side contact (delta against the half backlash).
fn regime(m: &GearDynamics, p: &DynamicsParams, tau: f64, x: &[f64], c: &mut [usize; 3]) {
    let d = m.delta(tau, x);
    let b = p.half_backlash;
    c[if d > b {
        0
    } else if d >= -b {
        1
    } else {
        2
    }] += 1;
}

#[test]
fn full_model_lanes_equal_the_scalar_step_to_the_bit() {
    let m = models();
    let refs: Vec<&GearDynamics> = m.iter().collect();
    let lanes = GearLanes::new(&refs).unwrap();
    let h = steps(&m);
    let n = 40_000;
    // Scalar reference: rk4_step from the static state, clock k h.
    let mut want = Vec::new();
    let mut counts = [[0usize; 3]; LANES];
    for (l, ml) in m.iter().enumerate() {
        let mut x = ml.static_state();
        for k in 0..n {
            let mut t = k as f64 * h.0[l];
            rk4_step(ml, &mut t, &mut x, h.0[l]);
            regime(ml, ml.params(), t, &x, &mut counts[l]);
        }
        want.push(x);
    }
    // Every regime is visited by some lane.
    for r in 0..3 {
        assert!(
            counts.iter().any(|c| c[r] > 100),
            "regime {r} not visited: {counts:?}"
        );
    }
    for isa in [lane_isa(), LaneIsa::Baseline] {
        let mut x = [F64x4::default(); STATES];
        for (l, ml) in m.iter().enumerate() {
            set_lane(&mut x, l, &ml.static_state());
        }
        let clock = LaneClock {
            t0: F64x4::splat(0.0),
            h,
            k0: 0,
        };
        // In two runs, as a caller with a record would do.
        lanes.advance_full(isa, clock, &mut x, 1000);
        lanes.advance_full(
            isa,
            LaneClock { k0: 1000, ..clock },
            &mut x,
            n as u64 - 1000,
        );
        for (l, w) in want.iter().enumerate() {
            assert_eq!(&lane(&x, l), w, "lane {l} on {isa}");
        }
    }
}

#[test]
fn forced_lane_step_equals_rk4_step_forced() {
    let m = models();
    let refs: Vec<&GearDynamics> = m.iter().collect();
    let lanes = GearLanes::new(&refs).unwrap();
    let h = steps(&m);
    let n = 20_000;
    let mut t = F64x4::splat(0.0);
    let mut x = [F64x4::default(); STATES];
    for (l, ml) in m.iter().enumerate() {
        set_lane(&mut x, l, &ml.static_state());
    }
    let mut exc = lanes.excitation(t);
    lanes.advance_full_forced(lane_isa(), &mut t, &mut x, h, &mut exc, n as u64);
    for (l, ml) in m.iter().enumerate() {
        let (mut tau, mut y) = (0.0, ml.static_state());
        let mut e = ml.forcing(0.0);
        for _ in 0..n {
            rk4_step_forced(ml, &mut tau, &mut y, h.0[l], &mut e);
        }
        assert_eq!(lane(&x, l), y, "lane {l}");
        assert_eq!(t.0[l], tau);
        assert_eq!(exc.kappa.0[l], e.kappa);
        assert_eq!(exc.te.0[l], e.te);
        assert_eq!(exc.te_rate.0[l], e.te_rate);
    }
}

/// The variational system of the tangent exponent as the library forms it
/// from `rhs_tangent` (analysis::propagate::Variational).
struct Tangent<'a>(&'a RelativeDynamics);
impl OdeSystem for Tangent<'_> {
    fn dim(&self) -> usize {
        TANGENT_STATES
    }
    fn rhs(&self, t: f64, z: &[f64], dz: &mut [f64]) {
        let (y, v) = z.split_at(RELATIVE_STATES);
        let (dy, dv) = dz.split_at_mut(RELATIVE_STATES);
        assert!(self.0.rhs_tangent(t, y, v, dy, dv));
    }
}

#[test]
fn reduced_and_tangent_lanes_equal_the_scalar_step_to_the_bit() {
    let m = models();
    let refs: Vec<&GearDynamics> = m.iter().collect();
    let lanes = GearLanes::new(&refs).unwrap();
    let h = steps(&m);
    let n = 30_000;
    let dir: Vec<f64> = (0..RELATIVE_STATES)
        .map(|i| ((i + 1) as f64 * 0.618_033_988_749_894_8).fract() + 0.1)
        .collect();
    for isa in [lane_isa(), LaneIsa::Baseline] {
        let mut r = [F64x4::default(); RELATIVE_STATES];
        let mut z = [F64x4::default(); TANGENT_STATES];
        for (l, ml) in m.iter().enumerate() {
            let s = RelativeDynamics::new(ml.clone()).static_state();
            set_lane(&mut r, l, &s);
            let zl: Vec<f64> = s.iter().chain(&dir).copied().collect();
            set_lane(&mut z, l, &zl);
        }
        let clock = LaneClock {
            t0: F64x4::splat(0.0),
            h,
            k0: 0,
        };
        for period in 0..n / 64 {
            let c = LaneClock {
                k0: 64 * period as u64,
                ..clock
            };
            lanes.advance_relative(isa, c, &mut r, 64);
            lanes.advance_tangent(isa, c, &mut z, 64);
            // Renormalise the tangent once per 64 steps, as Benettin's method does.
            {
                {
                    for l in 0..LANES {
                        let norm = (RELATIVE_STATES..TANGENT_STATES)
                            .map(|j| z[j].0[l] * z[j].0[l])
                            .sum::<f64>()
                            .sqrt();
                        for zj in &mut z[RELATIVE_STATES..] {
                            zj.0[l] /= norm;
                        }
                    }
                }
            }
        }
        let n = 64 * (n / 64);
        for (l, ml) in m.iter().enumerate() {
            let sys = RelativeDynamics::new(ml.clone());
            let mut rs = sys.static_state().to_vec();
            let mut zs: Vec<f64> = rs.iter().chain(&dir).copied().collect();
            let (mut rk, mut rkz) = (Rk4::new(RELATIVE_STATES), Rk4::new(TANGENT_STATES));
            let var = Tangent(&sys);
            for k in 0..n {
                let (mut t1, mut t2) = (k as f64 * h.0[l], k as f64 * h.0[l]);
                rk.step(&sys, &mut t1, &mut rs, h.0[l]);
                rkz.step(&var, &mut t2, &mut zs, h.0[l]);
                if k % 64 == 63 {
                    let v = &mut zs[RELATIVE_STATES..];
                    let norm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
                    v.iter_mut().for_each(|a| *a /= norm);
                }
            }
            assert_eq!(lane(&r, l).to_vec(), rs, "reduced, lane {l} on {isa}");
            assert_eq!(lane(&z, l).to_vec(), zs, "tangent, lane {l} on {isa}");
            // The state part of the tangent run is the reduced run.
            assert_eq!(&zs[..RELATIVE_STATES], &rs[..]);
        }
    }
}

#[test]
fn fewer_models_pad_the_lanes_and_a_fourier_fit_is_refused() {
    let m = models();
    let refs: Vec<&GearDynamics> = m.iter().take(3).collect();
    let lanes = GearLanes::new(&refs).unwrap();
    assert_eq!(lanes.lanes(), 3);
    assert!(GearLanes::new(&[]).is_none());
    let fit = GearDynamics::new(
        seed_params(),
        &smooth_stiffness(),
        StiffnessFitKind::Fourier { mesh_harmonics: 3 },
        500.0,
    )
    .unwrap();
    assert!(GearLanes::new(&[&m[0], &fit]).is_none());
    // The padded lane repeats the last model: lane 3 equals lane 2.
    let h = F64x4::from_fn(|l| m[l.min(2)].mesh_period_tau() / 64.0);
    let mut x = [F64x4::default(); STATES];
    for l in 0..LANES {
        set_lane(&mut x, l, &m[l.min(2)].static_state());
    }
    let clock = LaneClock {
        t0: F64x4::splat(0.0),
        h,
        k0: 0,
    };
    lanes.advance_full(lane_isa(), clock, &mut x, 5000);
    assert_eq!(lane(&x, 3), lane(&x, 2));
}
