//! Times the scalar RK4 step of the benchmark case
//! ([`geardyn::dynamics::Rk4Benchmark`]) and the lane step of four such
//! trajectories ([`geardyn::dynamics::Rk4LaneBenchmark`], AVX2 where the CPU
//! has it, and the baseline instruction set), alternately in one run, and
//! prints ns per step per trajectory and the ratios; lane 0 must end at the
//! scalar run's state to the bit. For `perf stat` on one of them alone,
//! pass `scalar`, `lanes` or `baseline` and a step count:
//! `cargo run --release -p geardyn --example rk4_lane_steps -- [MODE] [STEPS]`.

use std::time::Instant;

use geardyn::dynamics::{Rk4Benchmark, Rk4LaneBenchmark};
use geardyn::ode::lanes::{lane_isa, LaneIsa, LANES};

fn main() -> geardyn::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map_or("compare", String::as_str);
    let steps: usize = args
        .get(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(2_000_000);
    let isa = lane_isa();
    match mode {
        "scalar" => {
            let mut c = Rk4Benchmark::new()?;
            c.run(steps);
            println!("scalar: {steps} steps, final delta {:.12} um", c.delta_um());
        }
        "lanes" | "baseline" => {
            let isa = if mode == "lanes" {
                isa
            } else {
                LaneIsa::Baseline
            };
            let mut c = Rk4LaneBenchmark::new(isa)?;
            c.run(steps);
            println!(
                "lanes ({isa}): {steps} lane steps, lane 0 final delta {:.12} um",
                c.delta_um(0)
            );
        }
        _ => {
            // Three rounds, alternating, best of each.
            let (mut best_s, mut best_l, mut best_b) =
                (f64::INFINITY, f64::INFINITY, f64::INFINITY);
            for _ in 0..3 {
                let mut s = Rk4Benchmark::new()?;
                let t = Instant::now();
                s.run(steps);
                best_s = best_s.min(t.elapsed().as_secs_f64() * 1e9 / steps as f64);
                let mut l = Rk4LaneBenchmark::new(isa)?;
                let t = Instant::now();
                l.run(steps);
                best_l = best_l.min(t.elapsed().as_secs_f64() * 1e9 / (steps * LANES) as f64);
                assert_eq!(
                    &l.state(0),
                    s.state(),
                    "lane 0 differs from the scalar step"
                );
                let mut b = Rk4LaneBenchmark::new(LaneIsa::Baseline)?;
                let t = Instant::now();
                b.run(steps);
                best_b = best_b.min(t.elapsed().as_secs_f64() * 1e9 / (steps * LANES) as f64);
                assert_eq!(
                    &b.state(0),
                    s.state(),
                    "baseline lane 0 differs from the scalar step"
                );
            }
            println!(
                "scalar {best_s:.1} ns/step; lanes ({isa}) {best_l:.1} ns/step per trajectory ({:.2}x); baseline lanes {best_b:.1} ns/step per trajectory ({:.2}x); lane 0 = scalar to the bit",
                best_s / best_l,
                best_s / best_b
            );
        }
    }
    Ok(())
}
