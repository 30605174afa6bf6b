//! The measured signal's orders: the time-synchronous average's Fourier
//! coefficients and the noise left on them.
//!
//! With `M` revolution records `x_r` of `N` angles each, order `k` of record
//! `r` is `X_rk = (1/N) sum_i x_r(2 pi i / N) e^{-2 pi i k i / N}` (the
//! convention of [`ForceOrders`](crate::sensor::ForceOrders)) and the TSA's
//! is their mean `X_k`. Whatever is not synchronous with the pinion (the
//! measurement noise, the other shaft's orders, the speed-dependent part of
//! the path) scatters between records; the variance of the TSA's order `k`
//! is estimated by the scatter over the records,
//! `s_k^2 = sum_r |X_rk - X_k|^2 / (M (M - 1))`, and averaged over the orders
//! the diagnosis uses (the noise is white there, to the estimate's
//! accuracy).

use realfft::num_complex::Complex64;
use realfft::RealFftPlanner;

use crate::error::{Error, Result};
use crate::indicators::RevolutionRecords;

/// Fewest revolutions the averaging needs: with fewer the TSA keeps more
/// than 1/sqrt(20) of the noise's RMS (13 dB of rejection), and the
/// scatter estimate of the noise variance is off by more than
/// sqrt(2 / (2 M)) = 22 % (chi-square of 2 M degrees of freedom).
pub const MIN_REVOLUTIONS: usize = 20;

/// The TSA's orders and their noise.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredOrders {
    /// `X_k`, `k = 0..=N/2`.
    pub orders: Vec<Complex64>,
    /// Mean of `s_k^2` over the orders `lo..=hi` given (module documentation).
    pub noise_variance: f64,
    /// Records averaged `M`.
    pub revolutions: usize,
    /// Points per revolution `N`.
    pub points_per_revolution: usize,
}

impl MeasuredOrders {
    /// The orders of `records`, the noise variance averaged over orders
    /// `band.0..=band.1`.
    ///
    /// Errors: fewer than [`MIN_REVOLUTIONS`] records, a band past `N/2`.
    pub fn from_records(records: &RevolutionRecords, band: (usize, usize)) -> Result<Self> {
        let m = records.records.len();
        if m < MIN_REVOLUTIONS {
            return Err(Error::invalid(
                "revolutions",
                m,
                format!("the averaging needs at least {MIN_REVOLUTIONS} whole pinion revolutions in the recording (a longer recording, or a higher speed)"),
            ));
        }
        let n = records.config.points_per_revolution;
        if band.0 > band.1 || band.1 > n / 2 {
            return Err(Error::invalid(
                "orders",
                format!("{}..={}", band.0, band.1),
                format!("must lie within 0..={}", n / 2),
            ));
        }
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(n);
        let mut spectra = Vec::with_capacity(m);
        let mut out = fft.make_output_vec();
        for r in &records.records {
            let mut x = r.clone();
            fft.process(&mut x, &mut out)
                .map_err(|e| Error::Numerical(format!("FFT of a revolution record: {e}")))?;
            spectra.push(out.iter().map(|c| c / n as f64).collect::<Vec<_>>());
        }
        let mut mean = vec![Complex64::new(0.0, 0.0); n / 2 + 1];
        for s in &spectra {
            mean.iter_mut().zip(s).for_each(|(a, b)| *a += b);
        }
        mean.iter_mut().for_each(|a| *a /= m as f64);
        let mut var = 0.0;
        for k in band.0..=band.1 {
            var += spectra
                .iter()
                .map(|s| (s[k] - mean[k]).norm_sqr())
                .sum::<f64>();
        }
        let noise_variance = var / ((m * (m - 1)) as f64 * (band.1 - band.0 + 1) as f64);
        Ok(MeasuredOrders {
            orders: mean,
            noise_variance,
            revolutions: m,
            points_per_revolution: n,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::indicators::{gaussian_noise, ShaftPosition, TsaConfig};

    #[test]
    fn the_scatter_estimates_the_noise_variance_of_the_average() {
        // White noise of variance s^2 over N points: each record's order has
        // E|X_rk|^2 = s^2 / N, the average's s^2 / (N M).
        let (n, m, sd) = (256, 200, 0.3);
        let x = gaussian_noise(n * m, sd, 7).unwrap();
        let cfg = TsaConfig {
            points_per_revolution: n,
            ..TsaConfig::default()
        };
        let pos = ShaftPosition::Uniform {
            sample_rate_hz: n as f64,
            revolution_period_s: 1.0,
        };
        let rec = RevolutionRecords::from_signal(&x, pos, cfg).unwrap();
        let mo = MeasuredOrders::from_records(&rec, (10, 100)).unwrap();
        let expect = sd * sd / (n * mo.revolutions) as f64;
        // 91 orders x ~199 records: the estimate's relative error ~ 1/sqrt(91 * 199) = 0.7 %.
        assert!(
            (mo.noise_variance / expect - 1.0).abs() < 0.05,
            "{} {expect}",
            mo.noise_variance
        );
        let short = RevolutionRecords::from_signal(&x[..n * 10], pos, cfg).unwrap();
        let e = MeasuredOrders::from_records(&short, (10, 100))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("revolutions") && e.contains("at least 20"),
            "{e}"
        );
    }
}
