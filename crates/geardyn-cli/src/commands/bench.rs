//! `geardyn bench bifurcation`: times the healthy speed bifurcation (the
//! library sweep alone, no files) and sets it beside the pure-Python
//! baseline `bench/python/gear6dof.py`, run on a subset of steps in the same
//! invocation.

use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand};
use geardyn::analysis::MotionLabel;
use geardyn::analysis::SweepMode;
use geardyn::dynamics::{Rk4Benchmark, Rk4LaneBenchmark};
use geardyn::ode::lanes::{lane_isa, LaneIsa, LANES};
use geardyn::studies::{speed_bifurcation_on, speed_grid, Hooks, StudyEngine};
use serde_json::json;

use super::bifurcation::{scenario_model, StudyArgs};
use crate::scenario::Scenario;

/// What to benchmark.
#[derive(Subcommand, Debug, Clone)]
pub enum BenchWhat {
    /// The speed bifurcation (default 1000..10000 rpm step 10, exponent at every speed).
    Bifurcation(BenchArgs),
    /// The sweep engine: 1 against 2 threads, overhead per point, store size per point.
    Sweep(super::bench_sweep::BenchSweepArgs),
    /// Diagnosis of a synthetic recording (default 10 s at 50 kHz): cold library against warm.
    Diagnose(super::bench_diagnose::BenchDiagnoseArgs),
    /// The held-out evaluation of the diagnosis: detection, false alarms and severity error per SNR.
    Heldout(super::bench_diagnose::HeldoutArgs),
    /// Periodic-orbit continuation (default 1000..10000 rpm, target 30 s) beside the brute-force up/down sweep.
    Continuation(super::orbits::BenchContinuationArgs),
    /// A basin map (default 200 x 200 at 4500 rpm, target 60 s).
    Basins(super::orbits::BenchBasinsArgs),
}

/// `geardyn bench bifurcation` arguments.
#[derive(Args, Debug, Clone)]
pub struct BenchArgs {
    /// First speed [rpm].
    #[arg(long, default_value_t = 1000.0)]
    pub from: f64,
    /// Last speed [rpm].
    #[arg(long, default_value_t = 10000.0)]
    pub to: f64,
    /// Speed step [rpm].
    #[arg(long, default_value_t = 10.0)]
    pub step: f64,
    /// The Python baseline script.
    #[arg(long, default_value = "bench/python/gear6dof.py")]
    pub python: PathBuf,
    /// RK4 steps of the Python baseline (0 skips it).
    #[arg(long, default_value_t = 20000)]
    pub python_steps: usize,
    /// Also run the sweep with the scalar engine (every case alone), in the
    /// same run, and check that it gives the same study.
    #[arg(long, default_value_t = true, action = clap::ArgAction::Set)]
    pub scalar_sweep: bool,
    /// Study settings.
    #[command(flatten)]
    pub study: StudyArgs,
}

/// Peak resident memory of this process [bytes] (Linux `VmHWM`).
fn peak_rss() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// ns per plain RK4 step of the full model on the Python baseline's case
/// ([`Rk4Benchmark`], the case of `examples/rk4_steps.rs`), single thread,
/// and the final dynamic transmission error [um].
fn rust_plain_step_ns(steps: usize) -> Result<(f64, f64)> {
    let mut case = Rk4Benchmark::new()?;
    let start = Instant::now();
    for _ in 0..steps {
        case.advance();
    }
    let ns = start.elapsed().as_secs_f64() * 1e9 / steps as f64;
    Ok((ns, case.delta_um()))
}

/// CPU time of the calling thread [s] (Linux `/proc/thread-self/schedstat`,
/// first field: ns on the CPU), less sensitive to a loaded machine than the
/// wall clock; `None` where the file is missing.
fn thread_cpu_s() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// Wall and thread-CPU ns per step per trajectory of `steps` steps of `f`
/// over `per_call` trajectories, best of three runs.
fn time_steps(steps: usize, per_call: usize, mut f: impl FnMut(usize)) -> (f64, Option<f64>) {
    let (mut wall, mut cpu) = (f64::INFINITY, None::<f64>);
    for _ in 0..3 {
        let (t, c) = (Instant::now(), thread_cpu_s());
        f(steps);
        let w = t.elapsed().as_secs_f64();
        wall = wall.min(w * 1e9 / (steps * per_call) as f64);
        if let (Some(c0), Some(c1)) = (c, thread_cpu_s()) {
            let v = (c1 - c0) * 1e9 / (steps * per_call) as f64;
            cpu = Some(cpu.map_or(v, |x: f64| x.min(v)));
        }
    }
    (wall, cpu)
}

/// The scalar step against the lane step per trajectory, alternately in
/// this run: `(scalar, lanes on this CPU's best set, lanes on the
/// baseline set)`, each `(wall ns, CPU ns)`; checks that lane 0 ends at the
/// scalar run's state to the bit.
#[allow(clippy::type_complexity)]
fn lane_step_ns(steps: usize) -> Result<[(f64, Option<f64>); 3]> {
    let mut scalar = Rk4Benchmark::new()?;
    let s = time_steps(steps, 1, |n| scalar.run(n));
    let mut out = [s, s, s];
    for (slot, isa) in [(1, lane_isa()), (2, LaneIsa::Baseline)] {
        let mut lanes = Rk4LaneBenchmark::new(isa)?;
        out[slot] = time_steps(steps, LANES, |n| lanes.run(n));
        if lanes.state(0) != *scalar.state() {
            bail!("the lane step ({isa}) and the scalar step disagree after the same steps");
        }
    }
    Ok(out)
}

/// Runs the benchmark and prints the report (text on stderr, JSON on stdout).
pub fn run(scenario: &Scenario, what: &BenchWhat) -> Result<()> {
    let args = match what {
        BenchWhat::Bifurcation(a) => a,
        BenchWhat::Sweep(a) => return super::bench_sweep::run(scenario, a),
        BenchWhat::Diagnose(a) => return super::bench_diagnose::run(scenario, a),
        BenchWhat::Heldout(a) => return super::bench_diagnose::heldout(scenario, a),
        BenchWhat::Continuation(a) => return super::orbits::bench_continuation(scenario, a),
        BenchWhat::Basins(a) => return super::orbits::bench_basins(scenario, a),
    };
    let speeds = speed_grid(args.from, args.to, args.step)?;
    let (model, _) = scenario_model(scenario, &[], speeds[0])?;
    let params = args.study.params(SweepMode::Independent);
    let threads = args
        .study
        .threads
        .unwrap_or_else(rayon::current_num_threads);
    let run_sweep = |engine| -> Result<(geardyn::studies::Study, f64)> {
        let start = Instant::now();
        let s = args.study.in_pool(|| {
            speed_bifurcation_on(&model, &speeds, &params, Hooks::default(), engine)
        })??;
        Ok((s, start.elapsed().as_secs_f64()))
    };
    let (s, wall) = run_sweep(StudyEngine::Lanes)?;
    let scalar_wall = if args.scalar_sweep {
        let (scalar, w) = run_sweep(StudyEngine::Scalar)?;
        if serde_json::to_string(&scalar)? != serde_json::to_string(&s)? {
            bail!("the lane sweep and the scalar sweep differ");
        }
        Some(w)
    } else {
        None
    };
    let peak = peak_rss();
    let z1 = model.params().pinion_teeth as usize;
    let per = params.mesh_periods_per_point(z1);
    let steps: u64 = s
        .cases
        .iter()
        .map(|c| {
            ((params.transient_periods(z1) + params.points) * per * c.steps_per_mesh_period) as u64
        })
        .sum();
    let mut labels = std::collections::BTreeMap::<String, usize>::new();
    for c in &s.cases {
        *labels.entry(c.label().to_string()).or_default() += 1;
    }
    let with_exponent = s.cases.iter().filter(|c| c.exponent.is_some()).count();
    let unresolved = s
        .cases
        .iter()
        .filter(|c| c.label() == MotionLabel::Unresolved)
        .count();

    let (rust_ns, rust_delta) = rust_plain_step_ns(args.python_steps.max(1_000_000))?;
    let [(s_wall, s_cpu), (l_wall, l_cpu), (b_wall, b_cpu)] = lane_step_ns(1_000_000)?;
    let python = if args.python_steps > 0 {
        let out = Command::new("python3")
            .arg(&args.python)
            .arg(args.python_steps.to_string())
            .output()
            .with_context(|| format!("running python3 {}", args.python.display()))?;
        if !out.status.success() {
            bail!(
                "the Python baseline failed: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        let text = String::from_utf8_lossy(&out.stdout).to_string();
        let ns: f64 = text
            .split_whitespace()
            .zip(text.split_whitespace().skip(1))
            .find(|(_, u)| *u == "ns/step")
            .and_then(|(v, _)| v.parse().ok())
            .with_context(|| format!("no ns/step in the Python output: {text}"))?;
        // Same model: the Python run's final delta against the Rust step's
        // after the same number of steps.
        let d_py: f64 = text
            .split("final delta ")
            .nth(1)
            .and_then(|r| r.split_whitespace().next())
            .and_then(|v| v.parse().ok())
            .with_context(|| format!("no final delta in the Python output: {text}"))?;
        let (_, d_rust) = rust_plain_step_ns(args.python_steps)?;
        let rel = (d_rust - d_py).abs() / d_py.abs();
        if rel > 1e-8 {
            bail!("the Python baseline and the Rust model disagree: final delta {d_py} vs {d_rust} um");
        }
        Some((ns, text.trim().to_string(), rel))
    } else {
        None
    };
    let sweep_steps_per_s = steps as f64 / wall;
    let report = json!({
        "speeds": speeds.len(),
        "threads": threads,
        "wall_s": wall,
        "speeds_per_s": speeds.len() as f64 / wall,
        "engine": "lanes",
        "lane_isa": lane_isa().to_string(),
        "scalar_engine_wall_s": scalar_wall,
        "sweep_speedup_lanes_vs_scalar": scalar_wall.map(|w| w / wall),
        "scalar_step_ns": s_wall,
        "scalar_step_cpu_ns": s_cpu,
        "lane_step_ns_per_trajectory": l_wall,
        "lane_step_cpu_ns_per_trajectory": l_cpu,
        "baseline_lane_step_ns_per_trajectory": b_wall,
        "baseline_lane_step_cpu_ns_per_trajectory": b_cpu,
        "ratio_scalar_vs_lane_step": s_wall / l_wall,
        "ratio_scalar_vs_lane_step_cpu": s_cpu.zip(l_cpu).map(|(a, b)| a / b),
        "peak_rss_mb": peak.map(|b| b as f64 / 1e6),
        "rk4_steps_total": steps,
        "sweep_steps_per_s": sweep_steps_per_s,
        "steps_per_mesh_period": params.steps_per_mesh_period,
        "transient_mesh_periods": params.transient_mesh_periods,
        "points": params.points,
        "exponent_at_every_speed": with_exponent == speeds.len(),
        "labels": labels,
        "unresolved": unresolved,
        "rust_plain_step_ns": rust_ns,
        "rust_plain_final_delta_um": rust_delta,
        "python_step_ns": python.as_ref().map(|p| p.0),
        "python_output": python.as_ref().map(|p| p.1.clone()),
        "python_vs_rust_final_delta_rel_diff": python.as_ref().map(|p| p.2),
        "ratio_sweep_steps_vs_python": python.as_ref().map(|p| sweep_steps_per_s * p.0 * 1e-9),
        "ratio_plain_step_vs_python": python.as_ref().map(|p| p.0 / rust_ns),
        "ratio_lane_step_per_trajectory_vs_python": python.as_ref().map(|p| p.0 / l_wall),
        "python_time_for_the_sweep_s": python.as_ref().map(|p| steps as f64 * p.0 * 1e-9),
    });
    eprintln!(
        "{} speeds in {wall:.2} s on {threads} threads: {:.1} speeds/s, {:.3e} RK4 steps/s (with tangent), peak RSS {}",
        speeds.len(),
        speeds.len() as f64 / wall,
        sweep_steps_per_s,
        peak.map_or("?".into(), |b| format!("{:.1} MB", b as f64 / 1e6))
    );
    if let Some(w) = scalar_wall {
        eprintln!(
            "the same sweep by the scalar engine: {w:.2} s ({:.2}x slower), the same study",
            w / wall
        );
    }
    eprintln!(
        "RK4 step of the full model: scalar {s_wall:.1} ns, lanes ({}) {l_wall:.1} ns per trajectory ({:.2}x), baseline lanes {b_wall:.1} ns ({:.2}x){}",
        lane_isa(),
        s_wall / l_wall,
        s_wall / b_wall,
        match (s_cpu, l_cpu) {
            (Some(a), Some(b)) => format!("; by thread CPU time {a:.1} vs {b:.1} ns ({:.2}x)", a / b),
            _ => String::new(),
        }
    );
    if let Some((p, _, _)) = &python {
        eprintln!(
            "Python baseline {p:.0} ns/step, Rust plain step {rust_ns:.1} ns: {:.0}x per step; the sweep's steps (10-state tangent included, {threads} threads) run {:.0}x the Python step rate",
            p / rust_ns,
            sweep_steps_per_s * p * 1e-9
        );
    }
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}
