//! Order tracking: the shaft angle of every sample from a tacho, or from a
//! nominal speed refined on the signal's mesh line.
//!
//! # Tacho
//! Pulses are the rising crossings of the mid level `(min + max) / 2` with
//! hysteresis (a crossing counts after the signal was below 40 % and before
//! it reaches 60 % of the range), each timed by linear interpolation between
//! the two samples around the mid level. Pulse `m` is at the shaft angle
//! `2 pi m / p` (`p` pulses per revolution), and between pulses the angle is
//! the cubic Hermite interpolant of `(t_m, 2 pi m / p)` with the centred
//! slopes `(theta_{m+1} - theta_{m-1}) / (t_{m+1} - t_{m-1})` (one-sided at the
//! ends): the standard computed-order-tracking resampling (Fyfe and Munck,
//! "Analysis of computed order tracking", Mech. Syst. Signal Process. 11(2),
//! 1997, 187-205, who recommend interpolation of at least second order
//! between the tacho times). The pulse intervals are checked against their
//! median: an interval over 1.5 times it is a missing pulse, one under half
//! of it an extra pulse, both errors (an angle built across them would be
//! wrong by a whole pulse spacing).

use realfft::RealFftPlanner;
use std::f64::consts::TAU;

use crate::error::{Error, Result};

/// Largest pulse interval over the median before a pulse counts as missing.
pub const MISSING_PULSE_RATIO: f64 = 1.5;

/// The shaft angle of a run of samples.
#[derive(Debug, Clone, PartialEq)]
pub struct ShaftAngle {
    /// Index of the first sample with an angle.
    pub first_sample: usize,
    /// Unwrapped shaft angle of samples `first_sample..` \[rad\], strictly
    /// increasing.
    pub angle: Vec<f64>,
    /// Mean shaft speed over the samples \[rpm\].
    pub mean_speed_rpm: f64,
    /// Lowest and highest speed between successive pulses \[rpm\] (the
    /// nominal speed twice for a speed without tacho).
    pub speed_range_rpm: (f64, f64),
}

/// Rising-edge times \[s\] of a tacho sampled at `sample_rate_hz`.
///
/// Errors: a non-finite sample (named), or a flat signal (no pulses).
pub fn pulse_times(tacho: &[f64], sample_rate_hz: f64) -> Result<Vec<f64>> {
    if let Some((i, v)) = tacho.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::invalid(
            format!("tacho[{i}]"),
            v,
            "every tacho sample must be finite",
        ));
    }
    let (lo, hi) = tacho
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    if tacho.len() < 2 || hi <= lo {
        return Err(Error::invalid(
            "tacho",
            format!("a constant signal of {} samples", tacho.len()),
            "a tacho needs pulses (a signal that rises and falls)",
        ));
    }
    let (low, mid, high) = (lo + 0.4 * (hi - lo), 0.5 * (lo + hi), lo + 0.6 * (hi - lo));
    let mut armed = tacho[0] < low;
    let mut times = Vec::new();
    let mut crossing: Option<f64> = None;
    for i in 1..tacho.len() {
        let (a, b) = (tacho[i - 1], tacho[i]);
        if b < low {
            armed = true;
            crossing = None;
        }
        if armed && a < mid && b >= mid {
            crossing = Some((i - 1) as f64 + (mid - a) / (b - a));
        }
        if armed && b >= high {
            if let Some(c) = crossing.take() {
                times.push(c / sample_rate_hz);
            }
            armed = false;
        }
    }
    Ok(times)
}

/// The shaft angle of `n` samples at `sample_rate_hz` from tacho pulse
/// times `pulses` \[s\] at `pulses_per_revolution` (module documentation).
/// Samples before the first and after the last pulse get none.
///
/// Errors: fewer than 3 pulses, a missing or extra pulse (naming its
/// position and time).
pub fn angle_from_pulses(
    pulses: &[f64],
    pulses_per_revolution: usize,
    n: usize,
    sample_rate_hz: f64,
) -> Result<ShaftAngle> {
    if pulses.len() < 3 {
        return Err(Error::invalid(
            "tacho",
            format!("{} pulse(s)", pulses.len()),
            "order tracking needs at least 3 tacho pulses",
        ));
    }
    let mut dt: Vec<f64> = pulses.windows(2).map(|w| w[1] - w[0]).collect();
    let mut sorted = dt.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    for (m, d) in dt.iter().enumerate() {
        if *d > MISSING_PULSE_RATIO * median {
            return Err(Error::invalid(
                "tacho",
                format!(
                    "an interval of {:.4} ms between pulses {m} and {} (t = {:.4} s to {:.4} s), {:.2} times the median {:.4} ms",
                    d * 1e3,
                    m + 1,
                    pulses[m],
                    pulses[m + 1],
                    d / median,
                    median * 1e3
                ),
                format!("missing tacho pulses: every interval must be at most {MISSING_PULSE_RATIO} times the median (a steady shaft); repair or cut the tacho"),
            ));
        }
        if *d < 0.5 * median {
            return Err(Error::invalid(
                "tacho",
                format!(
                    "an interval of {:.4} ms between pulses {m} and {} (t = {:.4} s), {:.2} times the median",
                    d * 1e3,
                    m + 1,
                    pulses[m],
                    d / median
                ),
                "extra tacho pulses (noise or a double edge): every interval must be at least half the median",
            ));
        }
    }
    let step = TAU / pulses_per_revolution as f64;
    let np = pulses.len();
    let slope = |m: usize| -> f64 {
        let (a, b) = (m.saturating_sub(1), (m + 1).min(np - 1));
        (b - a) as f64 * step / (pulses[b] - pulses[a])
    };
    let first = (pulses[0] * sample_rate_hz).ceil() as usize;
    let last = ((pulses[np - 1] * sample_rate_hz).floor() as usize).min(n.saturating_sub(1));
    let mut angle = Vec::with_capacity(last.saturating_sub(first) + 1);
    let mut m = 0;
    for i in first..=last {
        let t = i as f64 / sample_rate_hz;
        while m + 2 < np && t > pulses[m + 1] {
            m += 1;
        }
        let (t0, t1) = (pulses[m], pulses[m + 1]);
        let h = t1 - t0;
        let s = ((t - t0) / h).clamp(0.0, 1.0);
        let (y0, y1) = (m as f64 * step, (m + 1) as f64 * step);
        let (d0, d1) = (slope(m) * h, slope(m + 1) * h);
        let (s2, s3) = (s * s, s * s * s);
        angle.push(
            (2.0 * s3 - 3.0 * s2 + 1.0) * y0
                + (s3 - 2.0 * s2 + s) * d0
                + (-2.0 * s3 + 3.0 * s2) * y1
                + (s3 - s2) * d1,
        );
    }
    if angle.windows(2).any(|w| w[1] <= w[0]) {
        return Err(Error::invalid(
            "tacho",
            "an angle that does not increase",
            "the shaft must turn one way throughout the recording",
        ));
    }
    dt.sort_by(f64::total_cmp);
    let to_rpm = |d: f64| 60.0 / (d * pulses_per_revolution as f64);
    let revs = (np - 1) as f64 / pulses_per_revolution as f64;
    Ok(ShaftAngle {
        first_sample: first,
        angle,
        mean_speed_rpm: revs * 60.0 / (pulses[np - 1] - pulses[0]),
        speed_range_rpm: (to_rpm(dt[dt.len() - 1]), to_rpm(dt[0])),
    })
}

/// The shaft speed \[rpm\] of a signal with a mesh line of `teeth` orders,
/// found near `nominal_rpm`: the highest peak of the Hann-windowed spectrum
/// within 3 % of the nominal mesh frequency, refined by a parabola through
/// the log magnitudes of the peak bin and its neighbours (Grandke 1983,
/// IEEE Trans. Instrum. Meas. 32(2)).
///
/// Errors: no clear line there (the peak under 10 times the band's median):
/// a wrong `--speed` or sample rate.
pub fn refine_speed(
    signal: &[f64],
    sample_rate_hz: f64,
    nominal_rpm: f64,
    teeth: usize,
) -> Result<f64> {
    let n = signal.len();
    let f_mesh = teeth as f64 * nominal_rpm / 60.0;
    if f_mesh >= 0.45 * sample_rate_hz {
        return Err(Error::invalid(
            "sample_rate_hz",
            sample_rate_hz,
            format!(
                "must be above {:.0} Hz: the mesh frequency at {nominal_rpm} rpm is {f_mesh:.1} Hz",
                f_mesh / 0.45
            ),
        ));
    }
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut x: Vec<f64> = signal
        .iter()
        .enumerate()
        .map(|(i, v)| v * (0.5 - 0.5 * (TAU * i as f64 / n as f64).cos()))
        .collect();
    let mut spec = fft.make_output_vec();
    fft.process(&mut x, &mut spec)
        .map_err(|e| Error::Numerical(format!("FFT of the signal: {e}")))?;
    let df = sample_rate_hz / n as f64;
    let lo = ((f_mesh * 0.97 / df).floor() as usize).max(1);
    let hi = ((f_mesh * 1.03 / df).ceil() as usize).min(spec.len() - 2);
    let mags: Vec<f64> = spec[lo..=hi].iter().map(|c| c.norm()).collect();
    let (ip, peak) =
        mags.iter().enumerate().fold(
            (0, 0.0),
            |(bi, bv), (i, v)| if *v > bv { (i, *v) } else { (bi, bv) },
        );
    let mut sorted = mags.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    if peak <= 10.0 * median {
        return Err(Error::invalid(
            "speed_rpm",
            nominal_rpm,
            format!(
                "no mesh line within 3 % of {f_mesh:.1} Hz ({teeth} x {nominal_rpm} rpm / 60) at the sample rate {sample_rate_hz} Hz: check the speed and the sample rate, or give a tacho"
            ),
        ));
    }
    let k = lo + ip;
    let l = |j: usize| spec[j].norm().max(f64::MIN_POSITIVE).ln();
    let (a, b, c) = (l(k - 1), l(k), l(k + 1));
    let denom = a - 2.0 * b + c;
    let delta = if denom.abs() > 0.0 {
        0.5 * (a - c) / denom
    } else {
        0.0
    };
    Ok((k as f64 + delta.clamp(-0.5, 0.5)) * df * 60.0 / teeth as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tacho(fs: f64, rpm: f64, secs: f64) -> Vec<f64> {
        let f = rpm / 60.0;
        (0..(fs * secs) as usize)
            .map(|i| {
                if (i as f64 / fs * f + 0.3).rem_euclid(1.0) < 0.25 {
                    5.0
                } else {
                    0.0
                }
            })
            .collect()
    }

    #[test]
    fn a_steady_tacho_gives_the_speed_and_a_linear_angle() {
        let fs = 20_000.0;
        let p = pulse_times(&tacho(fs, 3000.0, 1.0), fs).unwrap();
        assert_eq!(p.len(), 50);
        // Edges at (m + 0.7) / 50 s, to the interpolation's resolution.
        for (m, t) in p.iter().enumerate() {
            assert!((t - (m as f64 + 0.7) / 50.0).abs() < 1.0 / fs, "{m} {t}");
        }
        let a = angle_from_pulses(&p, 1, 20_000, fs).unwrap();
        assert!(
            (a.mean_speed_rpm - 3000.0).abs() < 0.5,
            "{}",
            a.mean_speed_rpm
        );
        // A square-wave tacho times each edge to half a sample (the mid
        // level falls halfway between a 0 and a 5 V sample wherever the
        // true edge is): the angle is within that much rotation, with the
        // interpolant's overshoot of it.
        let w = TAU * 50.0;
        let t0 = 0.7 / 50.0;
        for (i, th) in a.angle.iter().enumerate().step_by(97) {
            let t = (a.first_sample + i) as f64 / fs;
            assert!((th - w * (t - t0)).abs() < 1.5 * w / fs, "{i}");
        }
    }

    #[test]
    fn a_missing_pulse_is_an_error_naming_where() {
        let fs = 20_000.0;
        let mut x = tacho(fs, 3000.0, 1.0);
        // Blank the 10th pulse.
        let p = pulse_times(&x, fs).unwrap();
        let i0 = (p[10] * fs) as usize;
        x[i0 - 5..i0 + 200].iter_mut().for_each(|v| *v = 0.0);
        let p = pulse_times(&x, fs).unwrap();
        let e = angle_from_pulses(&p, 1, x.len(), fs)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("missing tacho pulses") && e.contains("pulses 9 and 10"),
            "{e}"
        );
        x[7] = f64::NAN;
        let e = pulse_times(&x, fs).unwrap_err().to_string();
        assert!(e.contains("tacho[7]"), "{e}");
    }

    #[test]
    fn the_mesh_line_refines_a_nominal_speed() {
        let fs = 10_000.0;
        let true_rpm = 3011.0;
        let f = 29.0 * true_rpm / 60.0;
        let x: Vec<f64> = (0..50_000)
            .map(|i| (TAU * f * i as f64 / fs).sin())
            .collect();
        let r = refine_speed(&x, fs, 3000.0, 29).unwrap();
        assert!((r - true_rpm).abs() < 0.05, "{r}");
        let e = refine_speed(&x, fs, 2000.0, 29).unwrap_err().to_string();
        assert!(e.contains("no mesh line"), "{e}");
    }
}
