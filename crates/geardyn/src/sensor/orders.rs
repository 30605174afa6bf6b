//! Order spectra: the bearing forces of a steady run as Fourier series in
//! the pinion angle, and the housing acceleration they give.
//!
//! A run recorded over whole pinion revolutions at `P` samples per
//! revolution (sample `i` of a revolution at angle `2 pi i / P`) is
//! periodic in the pinion angle once settled (a fault on one tooth repeats
//! once per revolution). Its revolutions are averaged and the average is
//! written as
//!
//! ```text
//! F_j(theta) = sum_{k=-P/2}^{P/2} F_jk e^{i k theta},   F_jk = (1/P) sum_i F_j(2 pi i / P) e^{-2 pi i k i / P}
//! ```
//!
//! (the DFT over one revolution; `F_j,-k = conj(F_jk)`). At a constant
//! pinion speed `Omega` order `k` is the frequency `k Omega / 2 pi`, and the
//! housing's steady response to it is `A_j(k Omega) F_jk`, so the
//! acceleration has the orders `a_k = sum_j A_j(k Omega) F_jk` (exact for
//! the periodic steady state of the linear housing).

use realfft::num_complex::Complex64;
use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};

use super::housing::{bearing_forces, HousingPath, BEARING_FORCES};
use crate::dynamics::{DynamicsParams, Trajectory};
use crate::error::{Error, Result};

/// The bearing forces of a steady run as order spectra over one pinion
/// revolution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForceOrders {
    /// Pinion speed of the run \[rpm\].
    pub speed_rpm: f64,
    /// `F_jk` for orders `k = 0..=P/2` (index `k`), each the four bearing
    /// forces (pinion y, pinion z, gear y, gear z) \[N\], stored as
    /// `[re, im]` pairs.
    pub orders: Vec<[[f64; 2]; BEARING_FORCES]>,
}

impl ForceOrders {
    /// The order spectra of the bearing forces of `traj` (a run of the model
    /// with `params`, recorded over whole revolutions), its revolutions
    /// averaged.
    ///
    /// Errors: a trajectory without a whole revolution, or an odd number of
    /// samples per revolution.
    pub fn from_trajectory(params: &DynamicsParams, traj: &Trajectory) -> Result<Self> {
        let p = traj.samples_per_revolution;
        let revs = traj.revolution_starts.len();
        if revs == 0 || traj.states.len() < revs * p {
            return Err(Error::invalid(
                "trajectory",
                format!("{} samples", traj.states.len()),
                "must hold at least one whole recorded revolution",
            ));
        }
        if p < 4 || p % 2 != 0 {
            return Err(Error::invalid(
                "samples_per_revolution",
                p,
                "must be even and at least 4",
            ));
        }
        let forces = bearing_forces(params, traj);
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(p);
        let mut orders = vec![[[0.0; 2]; BEARING_FORCES]; p / 2 + 1];
        let mut input = fft.make_input_vec();
        let mut output = fft.make_output_vec();
        for j in 0..BEARING_FORCES {
            input.iter_mut().for_each(|v| *v = 0.0);
            for &s in &traj.revolution_starts {
                for (i, v) in input.iter_mut().enumerate() {
                    *v += forces[s + i][j];
                }
            }
            let scale = 1.0 / (revs * p) as f64;
            input.iter_mut().for_each(|v| *v *= scale);
            fft.process(&mut input, &mut output)
                .map_err(|e| Error::Numerical(format!("FFT of the bearing forces: {e}")))?;
            for (o, c) in orders.iter_mut().zip(&output) {
                o[j] = [c.re, c.im];
            }
        }
        Ok(ForceOrders {
            speed_rpm: traj.summary.pinion_speed_rpm,
            orders,
        })
    }

    /// Highest order held (`P/2`).
    pub fn max_order(&self) -> usize {
        self.orders.len() - 1
    }

    /// Force `j` at order `k` \[N\].
    pub fn force(&self, k: usize, j: usize) -> Complex64 {
        let [re, im] = self.orders[k][j];
        Complex64::new(re, im)
    }

    /// The housing acceleration's orders `a_k = sum_j A_j(k f_shaft) F_jk`
    /// through `path` at the pinion speed `speed_rpm` (the run's own speed, or
    /// a nearby one: the forces are then those of the run's speed), for
    /// `k = 0..=max_order` \[m/s^2\].
    pub fn acceleration(&self, path: &HousingPath, speed_rpm: f64) -> Vec<Complex64> {
        let f_shaft = speed_rpm / 60.0;
        (0..self.orders.len())
            .map(|k| {
                let a = path.accelerance(k as f64 * f_shaft);
                (0..BEARING_FORCES).map(|j| a[j] * self.force(k, j)).sum()
            })
            .collect()
    }
}

/// One revolution of a signal with orders `a` (`a[k]`, `k = 0..K`) at `n`
/// angles `2 pi i / n`: `a_0 + 2 Re sum_{k>=1} a_k e^{i k theta}` (orders at or
/// above `n / 2` left out).
pub fn revolution_from_orders(a: &[Complex64], n: usize) -> Vec<f64> {
    let kmax = a.len().min(n.div_ceil(2));
    (0..n)
        .map(|i| {
            let th = std::f64::consts::TAU * i as f64 / n as f64;
            let mut v = a.first().map_or(0.0, |c| c.re);
            for (k, c) in a.iter().enumerate().take(kmax).skip(1) {
                let (s, co) = (k as f64 * th).sin_cos();
                v += 2.0 * (c.re * co - c.im * s);
            }
            v
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn revolution_from_orders_inverts_the_dft() {
        let n = 64;
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / n as f64;
                1.5 + (3.0 * t).cos() - 0.25 * (7.0 * t + 0.3).sin()
            })
            .collect();
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(n);
        let mut inp = x.clone();
        let mut out = fft.make_output_vec();
        fft.process(&mut inp, &mut out).unwrap();
        let a: Vec<Complex64> = out.iter().map(|c| c / n as f64).collect();
        assert!((a[3].re - 0.5).abs() < 1e-12 && (a[7].norm() - 0.125).abs() < 1e-12);
        let back = revolution_from_orders(&a[..n / 2], n);
        for (u, v) in back.iter().zip(&x) {
            assert!((u - v).abs() < 1e-12);
        }
    }
}
