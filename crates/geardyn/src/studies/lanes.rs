//! Cases of a study run four at a time, one per SIMD lane
//! ([`crate::dynamics::GearLanes`]).
//!
//! The independent runs of a study (a speed bifurcation, a parameter or
//! fault evolution) are grouped by list position, up to four consecutive
//! cases with the same steps per mesh period a group (at low speed the step
//! rules give nearly every speed its own count: groups of one or two
//! there), and each group integrates its four reduced models together: the
//! state-only steps of the transient, then the steps with the tangent vector
//! (the Lyapunov exponent) of the alignment and the record. Everything else
//! a case does per period stays per lane and is the scalar path's code: the
//! finiteness checks at the ends of the periods, the Benettin
//! renormalisation of the tangent vector
//! (`analysis::propagate::Propagator::renormalise`), the section point of
//! delta and its rate, the label. The samples of the record's extremes
//! (delta and the mesh force at the start of every `sample_stride`-th step)
//! are taken in the lanes from the step's own excitation, with the
//! operations of `RelativeDynamics::delta` and `mesh_force`, instead of
//! being stored and recomputed. The lane steps give each lane's state to the bit
//! (`dynamics::lanes`), the periodic work is the same code on the same
//! numbers, and so each case of a group equals the case run alone
//! ([`super::run_case`]) in every field (`tests/studies/lanes.rs`), whatever
//! the grouping and the thread count.
//!
//! Run alone (by the scalar path) instead, case by case: a group in which a
//! model cannot be built or checked (its error is then the scalar path's),
//! a model whose stiffness is a Fourier fit, a group whose cases differ in
//! steps per period or transient length, a start state that is not finite. Continuations are
//! sequential by nature (each case starts from the previous one's end) and
//! run alone.

use crate::analysis::{
    initial_direction, non_finite, point_of_run, weighted_norm, GrowthAccumulator,
    LyapunovEstimate, LyapunovMethod, Observable, Section, SectionRun, SweepCase,
};
use crate::dynamics::{
    summarize, GearDynamics, GearLanes, LaneClock, RelativeDynamics, RELATIVE_STATES,
    TANGENT_STATES,
};
use crate::error::{Error, Result};
use crate::ode::lanes::{lane, set_lane, F64x4, LaneIsa, LANES};

use super::params::StudyParams;
use super::run::{case_observable, CasePlan, CaseResult};

/// Runs the cases `parameters` (1 to [`LANES`]) of the models `models`
/// from `start` together in lanes on `isa`; `None` when the group is not
/// for lanes (see the module documentation), to be run case by case.
pub(crate) fn run_group(
    models: &[GearDynamics],
    parameters: &[f64],
    start: Option<&[f64]>,
    params: &StudyParams,
    isa: LaneIsa,
) -> Option<Vec<Result<CaseResult>>> {
    let plans: Vec<CasePlan> = models
        .iter()
        .map(|m| CasePlan::new(m, start, params))
        .collect::<Result<_>>()
        .ok()?;
    let sp0 = &plans[0].sweep.section;
    let same = plans.iter().all(|p| {
        let s = &p.sweep.section;
        s.steps_per_period == sp0.steps_per_period
            && s.transient_periods == sp0.transient_periods
            && s.validate().is_ok()
            && p.y0.iter().all(|x| x.is_finite())
    });
    if !same || sp0.exponent == Some(LyapunovMethod::TwoTrajectory) {
        return None;
    }
    let refs: Vec<&GearDynamics> = models.iter().collect();
    let lanes = GearLanes::new(&refs)?;
    let runs = sections(&lanes, &plans, isa)?;
    let observable = case_observable();
    Some(
        plans
            .into_iter()
            .zip(runs)
            .zip(models.iter().zip(parameters))
            .map(|((plan, (run, delta, force)), (model, &parameter))| {
                let sp = plan.sweep.section.clone();
                let case = SweepCase {
                    system: plan.sys.clone(),
                    period: plan.period_tau,
                };
                // The summary of the samples taken in the lanes: what
                // `case_summary` computes from the stored trajectory.
                let summary = |_: &f64, s: &RelativeDynamics, _: &SectionRun| {
                    (summarize(s.model(), &delta, &force), None)
                };
                let pt = point_of_run(
                    &parameter,
                    &case,
                    &plan.y0,
                    &sp,
                    observable.dim(),
                    run,
                    &plan.sweep,
                    &summary,
                )?;
                Ok(plan.finish(model, parameter, pt).0)
            })
            .collect(),
    )
}

/// A lane's run and its record's samples (delta, mesh force).
type LaneRun = (Result<SectionRun>, Vec<f64>, Vec<f64>);

/// Per-lane bookkeeping of a group's run.
struct LaneRecord {
    h: f64,
    t0: f64,
    period: f64,
    failure: Option<Error>,
    values: Vec<f64>,
    acc: Option<GrowthAccumulator>,
    /// The record's samples (delta \[m\], mesh force \[N\]), every
    /// `store_stride`-th step, as the scalar path's stored trajectory gives them.
    delta: Vec<f64>,
    force: Vec<f64>,
}

impl LaneRecord {
    fn clock(&self, k: u64) -> f64 {
        self.t0 + k as f64 * self.h
    }
}

/// The stroboscopic sections of the plans' reduced models in lanes: the
/// loop of `analysis::section::stroboscopic_section` with the
/// tangent-method propagator, its steps four lanes at a time. `None` when
/// the exponent options are refused (the scalar path then reports it).
fn sections(lanes: &GearLanes<'_>, plans: &[CasePlan], isa: LaneIsa) -> Option<Vec<LaneRun>> {
    const N: usize = RELATIVE_STATES;
    let nl = plans.len();
    let sp = &plans[0].sweep.section;
    let opts = &sp.exponent_options;
    let tangent = sp.exponent.is_some();
    let e = if tangent {
        Some(initial_direction(N, opts).ok()?)
    } else {
        None
    };
    let w = opts.weights.as_deref();
    let m = sp.steps_per_period as u64;
    let cap = match sp.store_stride {
        0 => 0,
        s => sp.points * sp.steps_per_period / s + 1,
    };
    let mut rec: Vec<LaneRecord> = plans
        .iter()
        .map(|p| LaneRecord {
            h: p.sweep.section.step(),
            t0: p.sweep.section.t0,
            period: p.sweep.section.period,
            failure: None,
            values: Vec::with_capacity(sp.points * 2),
            acc: tangent.then(|| GrowthAccumulator::new(p.sweep.section.period, sp.points, opts)),
            delta: Vec::with_capacity(cap),
            force: Vec::with_capacity(cap),
        })
        .collect();
    let clock = LaneClock {
        t0: F64x4::from_fn(|l| rec[l.min(nl - 1)].t0),
        h: F64x4::from_fn(|l| rec[l.min(nl - 1)].h),
        k0: 0,
    };
    // z = (r, v); before the tangent starts only r is stepped.
    let mut z = [F64x4::default(); TANGENT_STATES];
    let mut r = [F64x4::default(); N];
    for l in 0..LANES {
        set_lane(&mut r, l, &plans[l.min(nl - 1)].y0);
    }
    let check = |rec: &mut [LaneRecord], y: &[F64x4], k: u64| {
        for (l, lr) in rec.iter_mut().enumerate() {
            if lr.failure.is_none() && !y.iter().all(|v| v.0[l].is_finite()) {
                lr.failure = Some(non_finite(lr.clock(k)));
            }
        }
    };
    let align = if tangent { opts.align_intervals } else { 0 };
    let plain_periods = sp.transient_periods.saturating_sub(align);
    let align_periods = sp.transient_periods.max(align) - plain_periods;
    let mut k: u64 = 0;
    for _ in 0..plain_periods {
        lanes.advance_relative(isa, LaneClock { k0: k, ..clock }, &mut r, m);
        k += m;
        check(&mut rec, &r, k);
    }
    if let Some(e) = &e {
        z[..N].copy_from_slice(&r);
        for l in 0..LANES {
            set_lane(&mut z[N..], l, e);
        }
    }
    // Renormalises lane l's tangent vector; returns ln of its norm.
    let renormalise = |z: &mut [F64x4; TANGENT_STATES], l: usize| -> f64 {
        let mut v: [f64; N] = std::array::from_fn(|j| z[N + j].0[l]);
        let norm = weighted_norm(&v, w);
        v.iter_mut().for_each(|x| *x /= norm);
        for (j, x) in v.iter().enumerate() {
            z[N + j].0[l] = *x;
        }
        norm.ln()
    };
    for _ in 0..align_periods {
        lanes.advance_tangent(isa, LaneClock { k0: k, ..clock }, &mut z, m);
        k += m;
        for l in 0..nl {
            renormalise(&mut z, l);
        }
        check(&mut rec, &z, k);
    }
    let t_first: Vec<f64> = rec.iter().map(|lr| lr.clock(k + m)).collect();
    let stride = sp.store_stride as u64;
    let mut recorded: u64 = 0;
    let mut point = [0.0; 2];
    let observable = case_observable();
    for _ in 0..sp.points {
        let mut i = 0;
        while i < m {
            let c = LaneClock { k0: k, ..clock };
            let y: &mut [F64x4] = if tangent { &mut z } else { &mut r };
            let mut run = m - i;
            if stride > 0 && recorded % stride == 0 {
                // The sampled step (every step of a period when the stride is 1).
                let sampled = if stride == 1 { run } else { 1 };
                let (mut d, mut f): (Vec<Vec<f64>>, Vec<Vec<f64>>) = rec
                    .iter_mut()
                    .map(|lr| (std::mem::take(&mut lr.delta), std::mem::take(&mut lr.force)))
                    .unzip();
                lanes.advance_sampled(isa, c, y, sampled, &mut d, &mut f);
                for ((lr, d), f) in rec.iter_mut().zip(d).zip(f) {
                    (lr.delta, lr.force) = (d, f);
                }
                k += sampled;
                recorded += sampled;
                i += sampled;
                continue;
            }
            if stride > 0 {
                run = run.min(stride - recorded % stride);
            }
            if tangent {
                lanes.advance_tangent(isa, c, &mut z, run);
            } else {
                lanes.advance_relative(isa, c, &mut r, run);
            }
            k += run;
            recorded += run;
            i += run;
        }
        if tangent {
            check(&mut rec, &z, k);
        } else {
            check(&mut rec, &r, k);
        }
        for (l, lr) in rec.iter_mut().enumerate() {
            if lr.failure.is_some() {
                continue;
            }
            let y: [f64; N] = if tangent {
                std::array::from_fn(|j| z[j].0[l])
            } else {
                lane(&r, l)
            };
            observable.observe(&plans[l].sys, lr.clock(k), &y, &mut point);
            lr.values.extend_from_slice(&point);
            if let Some(acc) = lr.acc.as_mut() {
                let g = renormalise(&mut z, l);
                if !g.is_finite() {
                    lr.failure = Some(non_finite(lr.t0 + k as f64 * lr.h));
                    continue;
                }
                acc.push(g);
            }
        }
    }
    let state = if tangent { &z[..N] } else { &r[..] };
    if stride > 0 && recorded % stride == 0 {
        for (l, lr) in rec.iter_mut().enumerate() {
            let y: Vec<f64> = state.iter().map(|v| v.0[l]).collect();
            let t = lr.clock(k);
            lr.delta.push(plans[l].sys.delta(t, &y));
            lr.force.push(plans[l].sys.mesh_force(t, &y));
        }
    }
    Some(
        rec.into_iter()
            .enumerate()
            .map(|(l, lr)| {
                if let Some(f) = lr.failure {
                    return (Err(f), Vec::new(), Vec::new());
                }
                let final_time = lr.clock(k);
                let final_state: Vec<f64> = state.iter().map(|v| v.0[l]).collect();
                let exponent = lr.acc.map(|acc| {
                    let (exponent, std_error, history, intervals) = acc.finish();
                    LyapunovEstimate {
                        method: LyapunovMethod::Tangent,
                        exponent,
                        std_error,
                        interval: lr.period,
                        intervals,
                        history,
                        final_time,
                        final_state: final_state.clone(),
                    }
                });
                let run = SectionRun {
                    section: Section {
                        dim: 2,
                        period: lr.period,
                        t_first: t_first[l],
                        values: lr.values,
                    },
                    exponent,
                    trajectory: None,
                    final_time,
                    final_state,
                };
                (Ok(run), lr.delta, lr.force)
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{rpm_to_rad_s, DynamicsParams};
    use crate::geometry::GearPair;
    use crate::ode::lanes::lane_isa;
    use crate::stiffness::{MeshStiffness, StiffnessFitKind};
    use crate::studies::run_case;

    /// The group is run in lanes (not passed back to the scalar path), and
    /// each case equals the case alone; a Fourier fit is passed back.
    #[test]
    fn a_group_runs_in_lanes_and_equals_the_cases_alone() {
        let p = DynamicsParams::seed_paper(&GearPair::seed_paper());
        let k = crate::dynamics::Rk4Benchmark::stiffness().unwrap();
        let speeds = [4000.0, 5000.0, 6100.0];
        let models: Vec<GearDynamics> = speeds
            .iter()
            .map(|&s| GearDynamics::new(p, &k, StiffnessFitKind::Linear, rpm_to_rad_s(s)).unwrap())
            .collect();
        let params = StudyParams {
            transient_mesh_periods: 60,
            points: 30,
            ..StudyParams::default()
        };
        for isa in [lane_isa(), LaneIsa::Baseline] {
            let cases = run_group(&models, &speeds, None, &params, isa).expect("run in lanes");
            for ((c, m), &s) in cases.iter().zip(&models).zip(&speeds) {
                let alone = run_case(m, s, None, &params).unwrap();
                assert_eq!(format!("{:?}", c.as_ref().unwrap()), format!("{alone:?}"));
            }
        }
        let smooth = MeshStiffness::constant(1e9, 29, 29 * 64).unwrap();
        let fit = GearDynamics::new(
            p,
            &smooth,
            StiffnessFitKind::Fourier { mesh_harmonics: 2 },
            rpm_to_rad_s(5000.0),
        )
        .unwrap();
        assert!(run_group(&[fit], &[5000.0], None, &params, lane_isa()).is_none());
    }
}
