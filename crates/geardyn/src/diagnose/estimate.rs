//! The model-based estimate: the measured TSA's orders matched to every
//! simulated signature, with the unknowns a user cannot know as nuisance
//! parameters, and the posterior over fault type and severity.
//!
//! # Model
//! Near mesh harmonic `h` (orders `k = h Z + m`, `|m| <= w = (Z - 1) / 2`,
//! band `B_h`) the measured orders are modelled as
//!
//! ```text
//! X_k = c_h S_k e^{-i k phi} + n_k
//! ```
//!
//! with `S_k` the candidate's housing acceleration (its bearing forces through
//! the scenario's path at the measured speed), `c_h` a complex gain per
//! harmonic (the unknown transfer path's gain and phase there: the
//! sensor's position, the real housing), `phi` the unknown angle between
//! the tacho's zero and the faulty tooth, and `n_k` complex Gaussian noise of
//! variance `sigma^2` per order. The gains are eliminated by least squares
//! (`c_h = sum X_k conj(S_k) e^{i k phi} / E_h`, `E_h = sum |S_k|^2`), leaving
//!
//! ```text
//! RSS(phi) = sum |X_k|^2 - G(phi),   G(phi) = sum_h |sum_m P_hm e^{i m phi}|^2 / E_h,   P_hm = X_k conj(S_k)
//! ```
//!
//! `G` is a trigonometric polynomial of degree `2 w`:
//! `G(phi) = Re sum_d R_d e^{i d phi}`, `R_d = sum_h sum_m P_hm conj(P_h,m-d) / E_h`,
//! evaluated on a grid of `16 (2 w + 1)` angles and refined by golden
//! section. `phi` is integrated out with a uniform prior by Laplace's
//! method (`(1/2pi) int e^{G/sigma^2} dphi ~ e^{G*/sigma^2} sqrt(2 pi sigma^2 / |G''|) / 2pi`,
//! capped at the maximum's value); the healthy signature has no sidebands,
//! so `G` does not depend on `phi` and no such term arises. The noise level
//! is `sigma^2 = max(s^2, RSS_min / (K - H (p + 1) - 1))`: the scatter of the
//! records ([`MeasuredOrders`]) or the best candidate's residual per degree
//! of freedom (`K` orders, `H` gain polynomials of `p + 1` terms and `phi`) when that is larger, so a
//! model error beyond the noise (a path that varies within a band, a speed
//! error, the model's own approximations) widens the posterior instead of
//! making it overconfident (the reduced-chi-square scaling of weighted
//! least squares; Bevington and Robinson, *Data Reduction and Error
//! Analysis*, 3rd ed., 2003, sec. 8.1). A small speed error moves the
//! orders' frequencies through the path by its fraction, which the gains
//! absorb at each harmonic.
//!
//! # Gain polynomial
//! A real housing's gain varies within a band (a resonance near a mesh
//! harmonic): `c_h` is a polynomial of degree `gain_degree` in `u = m / w`,
//! `c_h(u) = sum_q c_hq u^q`, fitted by linear least squares for each `phi`
//! (`RSS(phi) = sum |X|^2 - v^H Gram^-1 v` with `Gram_qq' = sum |S_m|^2 u^(q+q')`,
//! `v_q = sum X_k conj(S_k) u^q e^{i k phi}`, still a trigonometric polynomial
//! in `phi` of degree `2 w`). The terms beyond the constant can only act on a
//! signature with sidebands, so the fault candidates pay Akaike's penalty
//! (H. Akaike, "A new look at the statistical model identification", IEEE
//! Trans. Autom. Control 19(6), 1974: one unit of log likelihood per real
//! parameter) of 2 per such complex coefficient against the healthy one.
//! (Schwarz's `ln(2 K)` per coefficient, about 6, was tried: it called
//! 20 % of the held-out 20-31 % cracks healthy, whose evidence is shrunk
//! by the noise level the path mismatch inflates.)
//!
//! # Posterior
//! The probability of a fault weighs the candidates fitted with a
//! gain polynomial of `detection_gain_degree` (default 0: one gain and
//! phase per mesh harmonic, no penalty; the higher degree's penalty hid
//! the weakest held-out cracks), its split between crack and spall the
//! candidates fitted with `gain_degree` (the fuller path model tells the
//! two apart), both at the records'
//! noise level `s^2` (what the measurement's noise allows; a model error
//! in the shape of a fault's signature is no evidence that the pair is
//! healthy: a healthy recording has no sidebands, and its best fit leaves
//! only the noise), the severity's posterior at `sigma^2` (widened by the
//! model error). The prior is 1/3 on each fault type and, within crack and spall, uniform
//! over the severity grid: the library's severities with
//! `interpolation_steps - 1` points between each two (and between healthy,
//! severity 0, and the first), the signature there the linear interpolation
//! of its neighbours' orders (the forces change smoothly with the fault's
//! size). `P(type) ~ mean over its grid of L`, and the severity's
//! posterior is `L` over the grid of the most probable fault type; its
//! estimate is the posterior median and `low`, `high` its 5 % and 95 %
//! quantiles (each grid point the centre of a cell of equal width), a 90 %
//! credible interval.

use realfft::num_complex::Complex64;
use serde::Serialize;
use std::f64::consts::TAU;

use super::library::{FaultType, SignatureLibrary};
use super::measured::MeasuredOrders;
use crate::error::{Error, Result};
use crate::sensor::HousingPath;

/// Settings of the estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EstimateSettings {
    /// Most mesh harmonics matched (fewer when the sample rate or the
    /// library's orders do not reach them).
    pub max_mesh_harmonics: usize,
    /// Grid points per library step of severity (module documentation).
    pub interpolation_steps: usize,
    /// Degree of the gain polynomial in the sideband number within each
    /// band for the severity (0: one gain and phase per mesh harmonic).
    pub gain_degree: usize,
    /// The same for the fault types' probabilities.
    pub detection_gain_degree: usize,
}

impl Default for EstimateSettings {
    /// 8 mesh harmonics, 5 grid points per library step, a quadratic gain
    /// in each band for the severity, a constant one for the types.
    fn default() -> Self {
        EstimateSettings {
            max_mesh_harmonics: 8,
            interpolation_steps: 5,
            gain_degree: 2,
            detection_gain_degree: 0,
        }
    }
}

/// A severity with its 90 % credible interval.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeverityEstimate {
    /// Posterior median.
    pub estimate: f64,
    /// 5 % quantile.
    pub low: f64,
    /// 95 % quantile.
    pub high: f64,
    /// `crack_pct`, `spall_length_mm`, or `none` for healthy.
    pub unit: String,
}

/// One candidate's fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CandidateFit {
    /// Fault type.
    pub fault: FaultType,
    /// Severity (field units).
    pub severity: f64,
    /// Log marginal likelihood (up to a constant common to all) at the
    /// noise level `sigma^2` (the records' scatter or the best fit's
    /// residual, the larger): the severity's posterior.
    pub log_likelihood: f64,
    /// The same at the records' scatter `s^2` with the gain polynomial of
    /// `detection_gain_degree`: the fault types' probabilities.
    pub log_likelihood_noise: f64,
    /// Residual sum of squares at the best angle \[(m/s^2)^2\].
    pub rss: f64,
    /// The best angle `phi` \[rad\].
    pub phase_rad: f64,
}

/// Probabilities of the fault types.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Probabilities {
    /// Healthy.
    pub healthy: f64,
    /// Crack.
    pub crack: f64,
    /// Spall.
    pub spall: f64,
}

impl Probabilities {
    /// The probability of `f`.
    pub fn of(&self, f: FaultType) -> f64 {
        match f {
            FaultType::Healthy => self.healthy,
            FaultType::Crack => self.crack,
            FaultType::Spall => self.spall,
        }
    }
}

/// The diagnosis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    /// Most probable fault type.
    pub fault_type: FaultType,
    /// Posterior probabilities.
    pub probabilities: Probabilities,
    /// Severity of `fault_type` (0 to 0 `none` for healthy).
    pub severity: SeverityEstimate,
    /// Severity were it a crack, and were it a spall.
    pub severity_if_crack: SeverityEstimate,
    /// See `severity_if_crack`.
    pub severity_if_spall: SeverityEstimate,
    /// Every candidate of the grid.
    pub fits: Vec<CandidateFit>,
    /// The best candidate's fitted orders `c_h S_k e^{-i k phi}` (zero
    /// outside the bands), `k = 0..=N/2`.
    #[serde(skip)]
    pub best_fit_orders: Vec<Complex64>,
    /// The bands `(first, last)` order of each mesh harmonic matched.
    pub bands: Vec<(usize, usize)>,
    /// Records' noise variance per order `s^2`.
    pub noise_variance_records: f64,
    /// The `sigma^2` used.
    pub noise_variance: f64,
}

/// A candidate's template and fit.
struct Fit {
    /// Residual at the best angle.
    rss: f64,
    /// `|G''|` there.
    curvature: f64,
    /// The best angle.
    phase: f64,
    /// The fitted orders.
    fitted: Vec<Complex64>,
}

/// `G(phi)` and `G''(phi)` from `R_d`, `d = -D..=D` (index `d + D`).
fn g_eval(r: &[Complex64], phi: f64) -> (f64, f64) {
    let dd = (r.len() - 1) / 2;
    let (mut g, mut g2) = (0.0, 0.0);
    for (i, c) in r.iter().enumerate() {
        let d = i as f64 - dd as f64;
        let e = Complex64::from_polar(1.0, d * phi);
        let v = (c * e).re;
        g += v;
        g2 -= d * d * v;
    }
    (g, g2)
}

/// The band's least-squares weights `W(b, a) = sum_qq' u_b^q (Gram^-1)_qq' u_a^q'`,
/// `u = m / w`, for the gain polynomial of `degree` over the band's template
/// powers `|S_m|^2` (index `m + w`); a tiny ridge keeps a template without
/// sidebands (healthy) from a singular Gram matrix.
fn band_weights(power: &[f64], w: usize, degree: usize) -> Vec<Vec<f64>> {
    let q = degree + 1;
    let u = |i: usize| (i as f64 - w as f64) / w.max(1) as f64;
    let mut g = vec![vec![0.0; q]; q];
    for (i, p) in power.iter().enumerate() {
        for (a, row) in g.iter_mut().enumerate() {
            for (b, v) in row.iter_mut().enumerate() {
                *v += p * u(i).powi((a + b) as i32);
            }
        }
    }
    let trace: f64 = (0..q).map(|i| g[i][i]).sum();
    for (i, row) in g.iter_mut().enumerate() {
        row[i] += 1e-12 * trace;
    }
    let inv = invert_spd(&g);
    let n = power.len();
    let mut wts = vec![vec![0.0; n]; n];
    for (b, row) in wts.iter_mut().enumerate() {
        for (a, v) in row.iter_mut().enumerate() {
            let mut acc = 0.0;
            for (qi, inv_row) in inv.iter().enumerate() {
                for (qj, x) in inv_row.iter().enumerate() {
                    acc += u(b).powi(qi as i32) * x * u(a).powi(qj as i32);
                }
            }
            *v = acc;
        }
    }
    wts
}

/// Inverse of a small symmetric positive definite matrix (Gauss-Jordan
/// with partial pivoting).
fn invert_spd(g: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = g.len();
    let mut a: Vec<Vec<f64>> = g.to_vec();
    let mut inv: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| f64::from(u8::from(i == j))).collect())
        .collect();
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap_or(c);
        a.swap(c, p);
        inv.swap(c, p);
        let d = a[c][c];
        if d == 0.0 {
            continue;
        }
        for j in 0..n {
            a[c][j] /= d;
            inv[c][j] /= d;
        }
        for r in 0..n {
            if r != c {
                let f = a[r][c];
                for j in 0..n {
                    a[r][j] -= f * a[c][j];
                    inv[r][j] -= f * inv[c][j];
                }
            }
        }
    }
    inv
}

fn fit_template(
    x: &[Complex64],
    s: Vec<Complex64>,
    bands: &[(usize, usize)],
    z: usize,
    degree: usize,
) -> Fit {
    let w = (z - 1) / 2;
    let dd = 2 * w;
    let mut r = vec![Complex64::new(0.0, 0.0); 2 * dd + 1];
    let mut ex = 0.0;
    let mut weights = Vec::with_capacity(bands.len());
    for &(lo, hi) in bands {
        ex += (lo..=hi).map(|k| x[k].norm_sqr()).sum::<f64>();
        let power: Vec<f64> = (lo..=hi).map(|k| s[k].norm_sqr()).collect();
        if power.iter().sum::<f64>() <= 0.0 {
            weights.push(None);
            continue;
        }
        let wts = band_weights(&power, w, degree);
        let p: Vec<Complex64> = (lo..=hi).map(|k| x[k] * s[k].conj()).collect();
        for (a, pa) in p.iter().enumerate() {
            for (b, pb) in p.iter().enumerate() {
                // d = m_a - m_b
                let d = a as isize - b as isize;
                r[(d + dd as isize) as usize] += pa * pb.conj() * wts[b][a];
            }
        }
        weights.push(Some(wts));
    }
    let grid = 16 * (dd + 1);
    let (mut best_phi, mut best_g) = (0.0, f64::NEG_INFINITY);
    for i in 0..grid {
        let phi = TAU * i as f64 / grid as f64;
        let (g, _) = g_eval(&r, phi);
        if g > best_g {
            (best_phi, best_g) = (phi, g);
        }
    }
    // Golden section on [phi - step, phi + step].
    let step = TAU / grid as f64;
    let (mut a, mut b) = (best_phi - step, best_phi + step);
    let gr = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..40 {
        let c = b - gr * (b - a);
        let d = a + gr * (b - a);
        if g_eval(&r, c).0 > g_eval(&r, d).0 {
            b = d;
        } else {
            a = c;
        }
    }
    let phi = 0.5 * (a + b);
    let (g, g2) = g_eval(&r, phi);
    let (phase, g) = if g >= best_g {
        (phi, g)
    } else {
        (best_phi, best_g)
    };
    // The fitted orders at the best angle: c = Gram^-1 v per band, applied
    // through the weights: X^_k = S_k e^{-i k phi} sum_a W(m_k, a) P_a e^{i k_a phi}.
    let mut fitted = vec![Complex64::new(0.0, 0.0); x.len()];
    for (&(lo, hi), wts) in bands.iter().zip(&weights) {
        let Some(wts) = wts else { continue };
        let v: Vec<Complex64> = (lo..=hi)
            .map(|k| x[k] * s[k].conj() * Complex64::from_polar(1.0, k as f64 * phase))
            .collect();
        for (i, k) in (lo..=hi).enumerate() {
            let gain: Complex64 = v.iter().enumerate().map(|(a, va)| va * wts[i][a]).sum();
            fitted[k] = s[k] * Complex64::from_polar(1.0, -(k as f64) * phase) * gain;
        }
    }
    Fit {
        rss: (ex - g).max(0.0),
        curvature: g2.abs(),
        phase: phase.rem_euclid(TAU),
        fitted,
    }
}

/// Matches `measured` (a TSA's orders at the mean speed `speed_rpm`) to the
/// signatures of `library` through `path`, orders up to `max_order` (the
/// sample rate's pass band), as the module documentation describes.
///
/// Errors: an invalid library or path, a library of another tooth count,
/// no whole mesh-harmonic band below `max_order`, a non-finite measurement.
pub fn estimate(
    measured: &MeasuredOrders,
    library: &SignatureLibrary,
    path: &HousingPath,
    speed_rpm: f64,
    max_order: usize,
    settings: &EstimateSettings,
) -> Result<Estimate> {
    library.validate()?;
    path.validate()?;
    let z = library.teeth;
    if z < 3 {
        return Err(Error::invalid("teeth", z, "must be at least 3"));
    }
    if settings.interpolation_steps == 0 || settings.max_mesh_harmonics == 0 {
        return Err(Error::invalid(
            "estimate settings",
            format!("{settings:?}"),
            "interpolation_steps and max_mesh_harmonics must be at least 1",
        ));
    }
    let w = (z - 1) / 2;
    let lib_max = library.signatures[0].forces.max_order();
    let k_max = max_order
        .min(lib_max.saturating_sub(1))
        .min(measured.orders.len() - 1);
    let harmonics = ((k_max.saturating_sub(w)) / z).min(settings.max_mesh_harmonics);
    if harmonics == 0 {
        return Err(Error::invalid(
            "sample_rate_hz",
            format!("orders up to {k_max}"),
            format!("the diagnosis needs at least the first mesh harmonic and its sidebands (orders up to {})", z + w),
        ));
    }
    let bands: Vec<(usize, usize)> = (1..=harmonics).map(|h| (h * z - w, h * z + w)).collect();
    let x = &measured.orders;
    if x.iter().any(|c| !(c.re.is_finite() && c.im.is_finite())) {
        return Err(Error::invalid(
            "signal",
            "non-finite orders",
            "every sample must be finite",
        ));
    }
    let accel = |f: &crate::sensor::ForceOrders| {
        let mut a = f.acceleration(path, speed_rpm);
        a.resize(x.len().max(a.len()), Complex64::new(0.0, 0.0));
        a
    };
    let healthy = library
        .healthy()
        .ok_or_else(|| Error::invalid("library", "no healthy", "needs one"))?;
    let s_h = accel(&healthy.forces);
    // Candidates: (fault, severity, template).
    let mut cands: Vec<(FaultType, f64, Vec<Complex64>)> =
        vec![(FaultType::Healthy, 0.0, s_h.clone())];
    for f in [FaultType::Crack, FaultType::Spall] {
        let mut prev = (0.0, s_h.clone());
        for sig in library.of(f) {
            let cur = (sig.severity, accel(&sig.forces));
            let n = settings.interpolation_steps;
            for i in 1..=n {
                let t = i as f64 / n as f64;
                let s: Vec<Complex64> = prev
                    .1
                    .iter()
                    .zip(&cur.1)
                    .map(|(a, b)| a * (1.0 - t) + b * t)
                    .collect();
                cands.push((f, prev.0 + t * (cur.0 - prev.0), s));
            }
            prev = cur;
        }
    }
    let (deg, deg_detect) = (settings.gain_degree, settings.detection_gain_degree);
    let (fits, detect): (Vec<(FaultType, f64, Fit)>, Vec<Fit>) = {
        use rayon::prelude::*;
        cands
            .into_par_iter()
            .map(|(f, sev, s)| {
                let d =
                    (deg_detect != deg).then(|| fit_template(x, s.clone(), &bands, z, deg_detect));
                let fit = fit_template(x, s, &bands, z, deg);
                let d = d.unwrap_or_else(|| Fit {
                    fitted: Vec::new(),
                    ..fit
                });
                ((f, sev, fit), d)
            })
            .unzip()
    };
    let k_bins = bands.len() * (2 * w + 1);
    let rss_min = fits.iter().map(|f| f.2.rss).fold(f64::INFINITY, f64::min);
    let dof = (k_bins.saturating_sub(harmonics * (settings.gain_degree + 1) + 1)).max(1) as f64;
    let sigma2 = measured
        .noise_variance
        .max(rss_min / dof)
        .max(f64::MIN_POSITIVE);
    // Akaike's penalty for the gain polynomial's terms beyond the constant,
    // which only a signature with sidebands can use: 1 per real parameter,
    // 2 per complex coefficient.
    let penalty = |degree: usize| 2.0 * (harmonics * degree) as f64;
    let sigma2_noise = measured.noise_variance.max(f64::MIN_POSITIVE);
    let log_l = |f: FaultType, fit: &Fit, s2: f64, degree: usize| -> f64 {
        let mut ll = -fit.rss / s2;
        if f != FaultType::Healthy {
            if fit.curvature > 0.0 {
                // Laplace over phi with a uniform prior, capped at the maximum.
                ll += (0.5 * (TAU * s2 / fit.curvature).ln() - TAU.ln()).min(0.0);
            }
            ll -= penalty(degree);
        }
        ll
    };
    let mut out_fits = Vec::with_capacity(fits.len());
    for ((f, sev, fit), dfit) in fits.iter().zip(&detect) {
        out_fits.push(CandidateFit {
            fault: *f,
            severity: *sev,
            log_likelihood: log_l(*f, fit, sigma2, deg),
            log_likelihood_noise: log_l(*f, dfit, sigma2_noise, deg_detect),
            rss: fit.rss,
            phase_rad: fit.phase,
        });
    }
    let max_of =
        |g: &dyn Fn(&CandidateFit) -> f64| out_fits.iter().map(g).fold(f64::NEG_INFINITY, f64::max);
    let lmax = max_of(&|c| c.log_likelihood);
    let lmax_noise = max_of(&|c| c.log_likelihood_noise);
    let mean_l = |f: FaultType| {
        let v: Vec<f64> = out_fits
            .iter()
            .filter(|c| c.fault == f)
            .map(|c| (c.log_likelihood_noise - lmax_noise).exp())
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let (ph, pc, ps) = (
        mean_l(FaultType::Healthy),
        mean_l(FaultType::Crack),
        mean_l(FaultType::Spall),
    );
    // Crack against spall from the severity's fits (the fuller path model
    // tells the two faults apart; the per-harmonic gain alone called 3 of
    // 20 held-out spalls cracks), at the records' noise.
    let split = |f: FaultType| {
        let v: Vec<f64> = fits
            .iter()
            .filter(|c| c.0 == f)
            .map(|c| log_l(f, &c.2, sigma2_noise, deg))
            .collect();
        v
    };
    let (lc, ls) = (split(FaultType::Crack), split(FaultType::Spall));
    let m = lc
        .iter()
        .chain(&ls)
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let mean_exp = |v: &[f64]| v.iter().map(|l| (l - m).exp()).sum::<f64>() / v.len() as f64;
    let (wc, ws) = (mean_exp(&lc), mean_exp(&ls));
    let tot = ph + pc + ps;
    let faulty = (pc + ps) / tot;
    let crack_share = if wc + ws > 0.0 { wc / (wc + ws) } else { 0.5 };
    let probabilities = Probabilities {
        healthy: ph / tot,
        crack: faulty * crack_share,
        spall: faulty * (1.0 - crack_share),
    };
    let fault_type = FaultType::ALL
        .into_iter()
        .max_by(|a, b| probabilities.of(*a).total_cmp(&probabilities.of(*b)))
        .unwrap_or(FaultType::Healthy);
    let severity_of = |f: FaultType| -> SeverityEstimate {
        let pts: Vec<(f64, f64)> = out_fits
            .iter()
            .filter(|c| c.fault == f)
            .map(|c| (c.severity, (c.log_likelihood - lmax).exp()))
            .collect();
        posterior_quantiles(&pts, f.unit())
    };
    let severity_if_crack = severity_of(FaultType::Crack);
    let severity_if_spall = severity_of(FaultType::Spall);
    let severity = match fault_type {
        FaultType::Healthy => SeverityEstimate {
            estimate: 0.0,
            low: 0.0,
            high: 0.0,
            unit: FaultType::Healthy.unit().into(),
        },
        FaultType::Crack => severity_if_crack.clone(),
        FaultType::Spall => severity_if_spall.clone(),
    };
    // Best candidate of the chosen type: its fitted orders.
    let (bi, _) = fits
        .iter()
        .enumerate()
        .filter(|(_, f)| f.0 == fault_type)
        .fold((0, f64::NEG_INFINITY), |acc, (i, _)| {
            let l = out_fits[i].log_likelihood;
            if l > acc.1 {
                (i, l)
            } else {
                acc
            }
        });
    let best_fit_orders = fits[bi].2.fitted.clone();
    Ok(Estimate {
        fault_type,
        probabilities,
        severity,
        severity_if_crack,
        severity_if_spall,
        fits: out_fits,
        best_fit_orders,
        bands,
        noise_variance_records: measured.noise_variance,
        noise_variance: sigma2,
    })
}

/// Median and 5 %, 95 % quantiles of a posterior given at evenly spaced
/// grid points `(severity, weight)` in increasing severity, each the centre
/// of a cell of equal width, the density constant over each cell.
fn posterior_quantiles(pts: &[(f64, f64)], unit: &str) -> SeverityEstimate {
    let n = pts.len();
    let total: f64 = pts.iter().map(|p| p.1).sum();
    let q = |p: f64| -> f64 {
        if n == 1 || total <= 0.0 {
            return pts.first().map_or(0.0, |x| x.0);
        }
        let h = (pts[n - 1].0 - pts[0].0) / (n - 1) as f64;
        let mut acc = 0.0;
        for (s, w) in pts {
            let wn = w / total;
            if acc + wn >= p {
                let frac = if wn > 0.0 { (p - acc) / wn } else { 0.5 };
                return s - 0.5 * h + frac * h;
            }
            acc += wn;
        }
        pts[n - 1].0 + 0.5 * h
    };
    SeverityEstimate {
        estimate: q(0.5),
        low: q(0.05),
        high: q(0.95),
        unit: unit.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn g_is_the_reduction_of_the_residual_at_any_angle() {
        // Direct least squares against the trigonometric polynomial.
        let z = 7;
        let w = 3;
        let n = 40;
        let s: Vec<Complex64> = (0..n)
            .map(|k| Complex64::new((k as f64 * 0.37).sin(), (k as f64 * 0.11).cos()))
            .collect();
        let x: Vec<Complex64> = (0..n)
            .map(|k| Complex64::new((k as f64 * 1.3).cos(), (k as f64 * 0.7).sin()))
            .collect();
        let bands = vec![(z - w, z + w), (2 * z - w, 2 * z + w)];
        let fit = fit_template(&x, s.clone(), &bands, z, 0);
        let rss_at = |phi: f64| -> f64 {
            let mut rss = 0.0;
            for &(lo, hi) in &bands {
                let e: f64 = (lo..=hi).map(|k| s[k].norm_sqr()).sum();
                let c: Complex64 = (lo..=hi)
                    .map(|k| x[k] * s[k].conj() * Complex64::from_polar(1.0, k as f64 * phi))
                    .sum::<Complex64>()
                    / e;
                rss += (lo..=hi)
                    .map(|k| {
                        (x[k] - c * s[k] * Complex64::from_polar(1.0, -(k as f64) * phi)).norm_sqr()
                    })
                    .sum::<f64>();
            }
            rss
        };
        assert!((rss_at(fit.phase) - fit.rss).abs() < 1e-10 * fit.rss.max(1.0));
        // The phase is the minimum over a fine scan.
        let scan = (0..20_000)
            .map(|i| rss_at(TAU * i as f64 / 20_000.0))
            .fold(f64::INFINITY, f64::min);
        assert!(fit.rss <= scan + 1e-9 * scan, "{} {scan}", fit.rss);
    }

    #[test]
    fn the_gain_polynomial_fit_satisfies_the_normal_equations() {
        // Degree 2: the residual X - X^ is orthogonal to every basis
        // function S_k u^q e^{-i k phi} of each band (the least-squares
        // optimality condition), and its energy is the RSS the
        // trigonometric polynomial gave.
        let (z, w, n) = (9, 4, 60);
        let s: Vec<Complex64> = (0..n)
            .map(|k| Complex64::new((k as f64 * 0.31).sin() + 0.2, (k as f64 * 0.17).cos()))
            .collect();
        let x: Vec<Complex64> = (0..n)
            .map(|k| Complex64::new((k as f64 * 1.1).cos(), (k as f64 * 0.5).sin()))
            .collect();
        let bands = vec![
            (z - w, z + w),
            (2 * z - w, 2 * z + w),
            (3 * z - w, 3 * z + w),
        ];
        let fit = fit_template(&x, s.clone(), &bands, z, 2);
        let mut rss = 0.0;
        for &(lo, hi) in &bands {
            for q in 0..3 {
                let dot: Complex64 = (lo..=hi)
                    .map(|k| {
                        let u = (k as f64 - (lo + w) as f64) / w as f64;
                        let b =
                            s[k] * u.powi(q) * Complex64::from_polar(1.0, -(k as f64) * fit.phase);
                        b.conj() * (x[k] - fit.fitted[k])
                    })
                    .sum();
                assert!(dot.norm() < 1e-9, "band {lo}: q = {q}: {dot}");
            }
            rss += (lo..=hi)
                .map(|k| (x[k] - fit.fitted[k]).norm_sqr())
                .sum::<f64>();
        }
        assert!((rss - fit.rss).abs() < 1e-9 * rss, "{rss} {}", fit.rss);
        // More freedom never fits worse.
        assert!(fit.rss <= fit_template(&x, s, &bands, z, 0).rss + 1e-12);
    }

    #[test]
    fn quantiles_of_a_uniform_posterior() {
        let pts: Vec<(f64, f64)> = (0..10).map(|i| (1.0 + 2.0 * i as f64, 1.0)).collect();
        // Cells [0, 20]: quantiles p -> 20 p.
        let s = posterior_quantiles(&pts, "u");
        assert!(
            (s.estimate - 10.0).abs() < 1e-12
                && (s.low - 1.0).abs() < 1e-12
                && (s.high - 19.0).abs() < 1e-12
        );
    }
}
