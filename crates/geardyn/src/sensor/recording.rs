//! A synthetic recording: the housing acceleration at a slowly varying
//! speed, measurement noise at a chosen SNR, and a once-per-revolution
//! tacho.
//!
//! # Method
//! The pinion speed follows
//!
//! ```text
//! n(t) = n0 (1 + d (t / T - 1/2) + e sin(2 pi t / T_e))
//! ```
//!
//! (a linear drift of `d` over the recording of length `T`, centred so that
//! the mean is `n0`, and a fluctuation of amplitude `e` and period `T_e`), and
//! the pinion angle is its exact integral
//! `theta(t) = theta0 + Omega0 [t + d (t^2 / 2T - t / 2) + e T_e / 2 pi (1 - cos(2 pi t / T_e))]`.
//! The bearing forces are taken as the steady run's Fourier series in the
//! pinion angle ([`ForceOrders`], quasi-static: the speed changes by a few
//! percent over many revolutions, slowly against the gear pair's transients,
//! so the forces per angle stay those of the mean speed), and each order
//! passes the housing at its instantaneous frequency `k Omega(t) / 2 pi`:
//!
//! ```text
//! a(t) = 2 Re sum_{k=1}^{K} A(k Omega(t)) . F_k e^{i k theta(t)}
//! ```
//!
//! with `A(k Omega)` held over blocks of [`BLOCK`] samples (the speed changes
//! by less than 1e-4 of itself over one block at the defaults). Orders up to
//! `K`, whose frequency stays below 0.4 `f_s` at the highest speed (the
//! pass band of a measurement chain's anti-alias filter), are kept. The
//! noise is white Gaussian of power `P_a 10^(-SNR/10)` ([`MeasurementNoise`]),
//! and the tacho is a 0/5 V pulse train whose rising edges are at
//! `theta = 2 pi m / pulses_per_revolution`, each high for a quarter of its
//! pulse spacing.

use rayon::prelude::*;
use realfft::num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

use super::housing::{HousingPath, BEARING_FORCES};
use super::orders::ForceOrders;
use crate::error::{Error, Result};
use crate::indicators::MeasurementNoise;

/// Samples over which the housing's response per order is held.
pub const BLOCK: usize = 64;

/// Tacho high level \[V\].
pub const TACHO_HIGH_V: f64 = 5.0;

/// The speed over a recording.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpeedProfile {
    /// Mean pinion speed `n0` \[rpm\].
    pub mean_rpm: f64,
    /// Linear drift `d` over the recording, a fraction of `n0` (0.02: the
    /// speed rises by 2 % from start to end).
    pub drift_fraction: f64,
    /// Amplitude `e` of the sinusoidal fluctuation, a fraction of `n0`.
    pub fluctuation_fraction: f64,
    /// Period `T_e` of the fluctuation \[s\].
    pub fluctuation_period_s: f64,
}

impl SpeedProfile {
    /// A constant speed.
    pub fn constant(rpm: f64) -> Self {
        SpeedProfile {
            mean_rpm: rpm,
            drift_fraction: 0.0,
            fluctuation_fraction: 0.0,
            fluctuation_period_s: 1.0,
        }
    }

    /// Pinion speed at `t` of a recording of `duration` \[rad/s\].
    pub fn omega(&self, t: f64, duration: f64) -> f64 {
        TAU * self.mean_rpm / 60.0
            * (1.0
                + self.drift_fraction * (t / duration - 0.5)
                + self.fluctuation_fraction * (TAU * t / self.fluctuation_period_s).sin())
    }

    /// Pinion angle at `t` from 0 at `t = 0` \[rad\] (the exact integral of
    /// [`SpeedProfile::omega`]).
    pub fn angle(&self, t: f64, duration: f64) -> f64 {
        let w0 = TAU * self.mean_rpm / 60.0;
        let p = self.fluctuation_period_s;
        w0 * (t
            + self.drift_fraction * (t * t / (2.0 * duration) - t / 2.0)
            + self.fluctuation_fraction * p / TAU * (1.0 - (TAU * t / p).cos()))
    }

    fn validate(&self) -> Result<()> {
        if !(self.mean_rpm.is_finite() && self.mean_rpm > 0.0) {
            return Err(Error::invalid(
                "speed_rpm",
                self.mean_rpm,
                "must be a positive number of rpm",
            ));
        }
        if !(0.0..=0.2).contains(&self.drift_fraction.abs()) {
            return Err(Error::invalid(
                "speed_drift_pct",
                self.drift_fraction * 100.0,
                "must be between -20 and 20 %",
            ));
        }
        if !(0.0..=0.1).contains(&self.fluctuation_fraction.abs()) {
            return Err(Error::invalid(
                "speed_fluctuation_pct",
                self.fluctuation_fraction * 100.0,
                "must be between -10 and 10 %",
            ));
        }
        if !(self.fluctuation_period_s.is_finite() && self.fluctuation_period_s > 0.0) {
            return Err(Error::invalid(
                "speed_fluctuation_period_s",
                self.fluctuation_period_s,
                "must be a positive number of seconds",
            ));
        }
        Ok(())
    }
}

/// Settings of a synthetic recording.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecordingSettings {
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// Length \[s\].
    pub duration_s: f64,
    /// The speed.
    pub speed: SpeedProfile,
    /// Measurement noise SNR \[dB\] against the acceleration's power; `None`
    /// for none.
    pub snr_db: Option<f64>,
    /// Seed of the noise.
    pub seed: u64,
    /// Tacho pulses per pinion revolution.
    pub tacho_pulses_per_revolution: usize,
    /// Pinion angle at `t = 0` \[rad\] (where the tacho's first pulse falls).
    pub start_angle_rad: f64,
}

impl Default for RecordingSettings {
    /// 10 s at 50 kHz, 3000 rpm with a fluctuation of 0.5 % over 2 s, 20 dB
    /// SNR, one tacho pulse per revolution.
    fn default() -> Self {
        RecordingSettings {
            sample_rate_hz: 50_000.0,
            duration_s: 10.0,
            speed: SpeedProfile {
                mean_rpm: 3000.0,
                drift_fraction: 0.0,
                fluctuation_fraction: 0.005,
                fluctuation_period_s: 2.0,
            },
            snr_db: Some(20.0),
            seed: 1,
            tacho_pulses_per_revolution: 1,
            start_angle_rad: 0.0,
        }
    }
}

/// A synthetic recording.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// Housing acceleration with the noise \[m/s^2\].
    pub acceleration: Vec<f64>,
    /// Tacho voltage \[V\].
    pub tacho: Vec<f64>,
    /// Pinion speed at each sample \[rpm\] (the truth, for tests).
    pub speed_rpm: Vec<f64>,
    /// Standard deviation of the added noise \[m/s^2\] (0 without noise).
    pub noise_std: f64,
    /// Highest order kept.
    pub max_order: usize,
}

/// Synthesizes a recording of the forces `forces` through `path` (module
/// documentation).
///
/// Errors: bad settings (named), or a sample rate too low to hold the
/// first mesh harmonic of a `teeth`-tooth pinion below 0.4 `f_s`.
pub fn synthesize(
    forces: &ForceOrders,
    path: &HousingPath,
    teeth: usize,
    settings: &RecordingSettings,
) -> Result<Recording> {
    path.validate()?;
    settings.speed.validate()?;
    let fs = settings.sample_rate_hz;
    if !(fs.is_finite() && fs > 0.0) {
        return Err(Error::invalid(
            "sample_rate_hz",
            fs,
            "must be a positive number of Hz",
        ));
    }
    let t_len = settings.duration_s;
    if !(t_len.is_finite() && t_len > 0.0 && t_len * fs <= 1e9) {
        return Err(Error::invalid(
            "duration_s",
            t_len,
            "must be positive, with at most 1e9 samples",
        ));
    }
    if settings.tacho_pulses_per_revolution == 0 || settings.tacho_pulses_per_revolution > 1024 {
        return Err(Error::invalid(
            "tacho_pulses_per_revolution",
            settings.tacho_pulses_per_revolution,
            "must be 1 to 1024",
        ));
    }
    let sp = settings.speed;
    let n = (t_len * fs).round() as usize;
    let f_max =
        sp.mean_rpm / 60.0 * (1.0 + sp.drift_fraction.abs() / 2.0 + sp.fluctuation_fraction.abs());
    let k_max = ((0.4 * fs / f_max).floor() as usize).min(forces.max_order().saturating_sub(1));
    if k_max < teeth {
        return Err(Error::invalid(
            "sample_rate_hz",
            fs,
            format!(
                "must be at least {:.0} Hz: the mesh frequency {:.1} Hz of the {teeth}-tooth pinion must lie below 0.4 f_s",
                teeth as f64 * f_max / 0.4,
                teeth as f64 * f_max
            ),
        ));
    }
    let dt = 1.0 / fs;
    let blocks: Vec<usize> = (0..n).step_by(BLOCK).collect();
    let signal: Vec<f64> = blocks
        .par_iter()
        .flat_map_iter(|&b0| {
            let b1 = (b0 + BLOCK).min(n);
            let tm = (b0 + b1 - 1) as f64 * 0.5 * dt;
            let f_shaft = sp.omega(tm, t_len) / TAU;
            // a_k at this block's speed.
            let a: Vec<Complex64> = (1..=k_max)
                .map(|k| {
                    let h = path.accelerance(k as f64 * f_shaft);
                    (0..BEARING_FORCES).map(|j| h[j] * forces.force(k, j)).sum()
                })
                .collect();
            (b0..b1).map(move |i| {
                let t = i as f64 * dt;
                let th = settings.start_angle_rad + sp.angle(t, t_len);
                let z = Complex64::from_polar(1.0, th);
                // Horner: sum_{k=1}^K a_k z^k = z (a_1 + z (a_2 + ...)).
                let mut acc = Complex64::new(0.0, 0.0);
                for c in a.iter().rev() {
                    acc = acc * z + c;
                }
                2.0 * (acc * z).re
            })
        })
        .collect();
    let (acceleration, noise_std) = match settings.snr_db {
        None => (signal, 0.0),
        Some(snr) => {
            let noise = MeasurementNoise::new(snr, settings.seed)?;
            let sd = noise.std_dev_for(&signal)?;
            (noise.apply(&signal)?, sd)
        }
    };
    let ppr = settings.tacho_pulses_per_revolution as f64;
    let tacho = (0..n)
        .map(|i| {
            let th = settings.start_angle_rad + sp.angle(i as f64 * dt, t_len);
            let frac = (th * ppr / TAU).rem_euclid(1.0);
            if frac < 0.25 {
                TACHO_HIGH_V
            } else {
                0.0
            }
        })
        .collect();
    let speed_rpm = (0..n)
        .map(|i| sp.omega(i as f64 * dt, t_len) * 60.0 / TAU)
        .collect();
    Ok(Recording {
        sample_rate_hz: fs,
        acceleration,
        tacho,
        speed_rpm,
        noise_std,
        max_order: k_max,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_angle_is_the_integral_of_the_speed() {
        let sp = SpeedProfile {
            mean_rpm: 3000.0,
            drift_fraction: 0.02,
            fluctuation_fraction: 0.01,
            fluctuation_period_s: 0.7,
        };
        // Trapezoid rule on a fine grid against the closed form.
        let (t_len, m) = (3.0, 300_000);
        let h = t_len / m as f64;
        let mut th = 0.0;
        for i in 0..m {
            let t = i as f64 * h;
            th += 0.5 * h * (sp.omega(t, t_len) + sp.omega(t + h, t_len));
        }
        let exact = sp.angle(t_len, t_len);
        assert!((th - exact).abs() < 1e-8 * exact, "{th} {exact}");
        // The drift is centred: the mean speed is n0 when the fluctuation
        // completes whole periods.
        let sp = SpeedProfile {
            fluctuation_period_s: 1.0,
            ..sp
        };
        let mean_rpm = sp.angle(t_len, t_len) / t_len * 60.0 / TAU;
        assert!((mean_rpm - 3000.0).abs() < 1e-9, "{mean_rpm}");
    }
}
