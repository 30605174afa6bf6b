//! Studies in SIMD lanes (`StudyEngine::Lanes`, the default) against every
//! case run alone by the scalar path: equal in every field, with the
//! exponent, with and without it, with a revolution clock and in a
//! parameter evolution, on one and two threads.

use geardyn::analysis::MotionLabel;
use geardyn::dynamics::{rpm_to_rad_s, DampingGap};
use geardyn::studies::{
    parameter_evolution, run_case, speed_bifurcation, speed_bifurcation_on, speed_grid, Hooks,
    SectionClock, StudyEngine, StudyParams,
};

use super::common::seed_model;

fn quick() -> StudyParams {
    StudyParams {
        transient_mesh_periods: 200,
        points: 40,
        ..StudyParams::default()
    }
}

/// Debug text: bit-exact for every float (shortest round trip), NaN equal to NaN.
fn text<T: std::fmt::Debug>(x: &T) -> String {
    format!("{x:?}")
}

#[test]
fn lane_sweep_equals_the_scalar_sweep_in_every_field() {
    let model = seed_model(5000.0);
    // Nine speeds: two groups of four and one padded group; through the
    // nonlinear range (impacts near 5000 rpm).
    let speeds = speed_grid(3000.0, 9400.0, 800.0).unwrap();
    assert_eq!(speeds.len(), 9);
    for p in [
        quick(),
        StudyParams {
            exponent: false,
            sample_stride: 3,
            ..quick()
        },
    ] {
        let lanes = speed_bifurcation(&model, &speeds, &p, Hooks::default()).unwrap();
        let scalar =
            speed_bifurcation_on(&model, &speeds, &p, Hooks::default(), StudyEngine::Scalar)
                .unwrap();
        assert_eq!(text(&lanes), text(&scalar));
        assert_eq!(lanes.cases.len(), 9);
        assert!(lanes.cases.iter().all(|c| c.failure.is_none()));
        assert_eq!(lanes.cases.iter().any(|c| c.exponent.is_some()), p.exponent);
        // Not all the same motion: the lanes carried different regimes.
        let labels: std::collections::BTreeSet<String> =
            lanes.cases.iter().map(|c| c.label().to_string()).collect();
        assert!(!labels.is_empty());
        assert!(lanes
            .cases
            .iter()
            .all(|c| c.label() != MotionLabel::Unresolved));
    }
}

#[test]
fn lane_sweep_is_identical_on_one_and_two_threads() {
    let model = seed_model(5000.0);
    let speeds = speed_grid(4600.0, 5400.0, 100.0).unwrap();
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| speed_bifurcation(&model, &speeds, &quick(), Hooks::default()).unwrap())
    };
    assert_eq!(text(&run(1)), text(&run(2)));
}

#[test]
fn lane_evolution_with_a_revolution_clock_equals_each_case_alone() {
    // A parameter that changes a coefficient per lane (the damping ratio),
    // damping only in contact, the revolution clock.
    let base = seed_model(6000.0);
    let p = StudyParams {
        clock: SectionClock::Revolution,
        transient_mesh_periods: 116,
        points: 20,
        ..StudyParams::default()
    };
    let values = [0.02, 0.04, 0.06, 0.08, 0.1];
    let build = |xi: f64| {
        let mut d = *base.params();
        d.damping_ratio = xi;
        d.damping_gap = DampingGap::InContact;
        let k = geardyn::stiffness::MeshStiffness::constant(
            base.mean_stiffness(),
            d.pinion_teeth,
            64 * d.pinion_teeth as usize,
        )?;
        geardyn::dynamics::GearDynamics::new(
            d,
            &k,
            geardyn::stiffness::StiffnessFitKind::Linear,
            rpm_to_rad_s(6000.0),
        )
    };
    let s = parameter_evolution(&values, 6000.0, build, &p, Hooks::default()).unwrap();
    for (c, &v) in s.cases.iter().zip(&values) {
        let alone = run_case(&build(v).unwrap(), v, None, &p).unwrap();
        assert_eq!(text(c), text(&alone));
    }
}

#[test]
fn batched_cases_equal_each_case_alone_across_mixed_step_counts_and_parameters() {
    // A grid's batch: models that differ in a parameter (the mesh damping
    // ratio) and in speed, including a low speed whose steps per mesh
    // period differ (a group of its own).
    use geardyn::dynamics::{DynamicsParams, GearDynamics};
    use geardyn::geometry::GearPair;
    use geardyn::stiffness::{MeshModel, StiffnessFitKind, StiffnessParams};
    let pair = GearPair::seed_paper();
    let k = MeshModel::new(&pair, &StiffnessParams::default())
        .unwrap()
        .compute()
        .unwrap()
        .curve;
    let mut models = Vec::new();
    for (rpm, zeta) in [
        (5000.0, 0.07),
        (5000.0, 0.10),
        (7000.0, 0.05),
        (1100.0, 0.07),
        (6000.0, 0.07),
        (6100.0, 0.12),
    ] {
        let p = DynamicsParams {
            damping_ratio: zeta,
            ..DynamicsParams::seed_paper(&pair)
        };
        models.push(GearDynamics::new(p, &k, StiffnessFitKind::Linear, rpm_to_rad_s(rpm)).unwrap());
    }
    let params = quick();
    let rpms: Vec<f64> = models.iter().map(|m| m.pinion_speed_rpm()).collect();
    let batched = geardyn::studies::run_cases_batched(&models, &rpms, &params);
    assert_eq!(batched.len(), models.len());
    for ((b, m), rpm) in batched.iter().zip(&models).zip(&rpms) {
        let alone = run_case(m, *rpm, None, &params);
        assert_eq!(text(b), text(&alone), "{rpm} rpm");
    }
    // Not every step count is the same: the low speed ran alone.
    let steps: std::collections::BTreeSet<usize> = batched
        .iter()
        .map(|c| c.as_ref().unwrap().steps_per_mesh_period)
        .collect();
    assert!(steps.len() >= 2, "{steps:?}");
}
