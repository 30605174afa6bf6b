//! A brute-force up/down sweep of an orbit family (plain RK4, no event
//! location): each frequency starts from the previous one's final state.

use geardyn::orbits::{FlowOptions, FlowWork, OrbitFamily, Switching};

/// Largest observable over the last period after `periods` periods at each
/// parameter of `grid`, up the grid from the family's start state and then
/// down from the last state; `(up, down)` in grid order.
pub fn up_down<F: OrbitFamily>(f: &F, grid: &[f64], periods: usize) -> (Vec<f64>, Vec<f64>) {
    let leg = |order: Vec<usize>, mut y: Vec<f64>| {
        let mut out = vec![0.0; grid.len()];
        for i in order {
            let sys = f.system(grid[i]).unwrap();
            let steps = f.steps_per_period(&sys);
            let fo = FlowOptions {
                steps_per_period: steps,
                events: false,
            };
            let t = f.period(&sys);
            let mut w = FlowWork::new(y.len(), sys.switch_count());
            geardyn::orbits::flow::integrate(&sys, 0.0, t, periods, &fo, &mut y, None, &mut w)
                .unwrap();
            let h = t / steps as f64;
            let one = FlowOptions {
                steps_per_period: 1,
                events: false,
            };
            let mut top = f64::NEG_INFINITY;
            let mut z = y.clone();
            for k in 0..steps {
                top = top.max(f.observe(&sys, k as f64 * h, &z));
                geardyn::orbits::flow::integrate(
                    &sys,
                    k as f64 * h,
                    h,
                    1,
                    &one,
                    &mut z,
                    None,
                    &mut w,
                )
                .unwrap();
            }
            out[i] = top;
        }
        (out, y)
    };
    let sys0 = f.system(grid[0]).unwrap();
    let (up, y) = leg((0..grid.len()).collect(), f.start_state(&sys0));
    let (down, _) = leg((0..grid.len()).rev().collect(), y);
    (up, down)
}

/// The grid interval where a leg's amplitude jumps most.
pub fn jump(grid: &[f64], amp: &[f64]) -> (f64, f64) {
    let i = (0..amp.len() - 1)
        .max_by(|&a, &b| {
            (amp[a + 1] - amp[a])
                .abs()
                .total_cmp(&(amp[b + 1] - amp[b]).abs())
        })
        .unwrap();
    (grid[i], grid[i + 1])
}

pub fn grid(from: f64, to: f64, step: f64) -> Vec<f64> {
    let n = ((to - from) / step).round() as usize;
    (0..=n).map(|i| from + step * i as f64).collect()
}
