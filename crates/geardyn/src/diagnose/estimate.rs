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
//! so `G` does not depend on `phi` and no such term arises. The
//! probabilities of the fault types take the noise as the records' scatter
//! `s^2` ([`MeasuredOrders`]); the severity's posterior adds the model
//! discrepancy below. A small speed error moves the orders' frequencies
//! through the path by its fraction, which the gains absorb at each
//! harmonic.
//!
//! # Model discrepancy
//! The likelihood above leaves out what the model cannot follow: the
//! unknown housing's gain across a band beyond the gain polynomial, the
//! model's own approximations. The severity's likelihood states it as
//! extra noise per band,
//!
//! ```text
//! sigma_h^2 = s^2 + kappa d_h^2,   d_h^2 = max(0, RSS*_h / nu_h - s^2),
//! log L = -sum_h RSS_h / sigma_h^2 + ln( sqrt(2 pi / |sum_h G_h'' / sigma_h^2|) / 2 pi )
//! ```
//!
//! with `RSS*_h` the best candidate's (the smallest `RSS`) residual in band
//! `h` and `nu_h = 2 w + 1 - (p + 1) - 1 / H` its degrees of freedom (the
//! band's orders less its gain coefficients and its share of `phi`): `d_h^2`
//! is the residual's variance per order beyond the noise, the reduced
//! chi-square of weighted least squares per band (Bevington and Robinson,
//! *Data Reduction and Error Analysis*, 3rd ed., 2003, sec. 8.1). With
//! `kappa = 1` the discrepancy counts as independent noise of that power;
//! but it is one structured error (smooth across the band), which moves the
//! severity more than independent noise of its power would, so the factor
//! `kappa >= 1` (one per fault family, [`EstimateSettings::discrepancy_factor_crack`]) is calibrated on
//! the library's own signatures through perturbed housings
//! ([`calibrate_discrepancy`](super::calibrate_discrepancy); the
//! diagnosis of `geardyn_scenario` uses it). Assumptions: the discrepancy is
//! independent between bands and the same at every candidate (the best
//! fit's stands for all); the angle `phi` is the one of the unweighted fit.
//! Where the noise dominates (`RSS*_h / nu_h ~ s^2`) the likelihood is the
//! noise's alone.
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
//! only the noise), the severity's posterior at `sigma_h^2` (widened by the
//! model discrepancy). The prior is 1/3 on each fault type and, within crack and spall, uniform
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
use crate::sensor::{ForceOrders, HousingPath};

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
    /// `kappa` of the cracks, the model discrepancy's factor (module
    /// documentation): 1 takes the best fit's residual beyond the noise as
    /// independent noise; the diagnosis uses the library's calibration
    /// ([`calibrate_discrepancy`](super::calibrate_discrepancy)).
    pub discrepancy_factor_crack: f64,
    /// `kappa` of the spalls.
    pub discrepancy_factor_spall: f64,
    /// How the best fit's residual sets the discrepancy of each band.
    pub discrepancy_pooling: DiscrepancyPooling,
}

/// How the model discrepancy `d_h^2` is estimated (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DiscrepancyPooling {
    /// From each band's own residual: a band the model fits badly weighs
    /// less.
    Band,
    /// From the residual of all bands pooled: every band keeps its weight.
    Global,
}

impl Default for EstimateSettings {
    /// 8 mesh harmonics, 5 grid points per library step, a quadratic gain
    /// in each band for the severity, a constant one for the types,
    /// discrepancy factors of 1 pooled over the bands.
    fn default() -> Self {
        EstimateSettings {
            max_mesh_harmonics: 8,
            interpolation_steps: 5,
            gain_degree: 2,
            detection_gain_degree: 0,
            discrepancy_factor_crack: 1.0,
            discrepancy_factor_spall: 1.0,
            discrepancy_pooling: DiscrepancyPooling::Global,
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
    /// The mean over the bands of the `sigma_h^2` of `fault_type` (the
    /// crack's for healthy).
    pub noise_variance: f64,
    /// `sigma_h^2` of each band: the records' noise and the model
    /// discrepancy (of `fault_type`, the crack's for healthy).
    pub band_noise_variance: Vec<f64>,
}

/// A candidate's template and fit.
pub(super) struct Fit {
    /// Residual at the best angle.
    pub(super) rss: f64,
    /// `|G''|` there.
    pub(super) curvature: f64,
    /// The best angle.
    pub(super) phase: f64,
    /// The fitted orders.
    pub(super) fitted: Vec<Complex64>,
    /// The residual of each band at the best angle.
    pub(super) band_rss: Vec<f64>,
    /// `G_h''` of each band there (the sum is `-curvature` at a maximum).
    pub(super) band_curvature: Vec<f64>,
}

/// `G(phi)` and `G''(phi)` from `R_d`, `d = -D..=D` (index `d + D`).
///
/// `R_{-d} = conj(R_d)` (the weights are symmetric), so
/// `G = Re R_0 + 2 Re sum_{d>0} R_d e^{i d phi}`; the powers `e^{i d phi}`
/// by the recurrence `e^{i d phi} = e^{i (d-1) phi} e^{i phi}` (one `sin`/`cos`
/// per angle; the rounding grows as `d` times the unit roundoff).
fn g_eval(r: &[Complex64], phi: f64) -> (f64, f64) {
    let dd = (r.len() - 1) / 2;
    let step = Complex64::from_polar(1.0, phi);
    let mut e = step;
    let mut g = r[dd].re;
    let mut g2 = 0.0;
    for (d, c) in r[dd + 1..].iter().enumerate() {
        let d = (d + 1) as f64;
        let v = 2.0 * (c * e).re;
        g += v;
        g2 -= d * d * v;
        e *= step;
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

pub(super) fn fit_template(
    x: &[Complex64],
    s: Vec<Complex64>,
    bands: &[(usize, usize)],
    z: usize,
    degree: usize,
) -> Fit {
    let w = (z - 1) / 2;
    let dd = 2 * w;
    let zero = Complex64::new(0.0, 0.0);
    // R_d per band for d = -D..=D (only d >= 0 is filled and read: R_{-d} =
    // conj(R_d)), and their sum.
    let mut r = vec![zero; 2 * dd + 1];
    let mut r_bands = Vec::with_capacity(bands.len());
    let mut ex_bands = Vec::with_capacity(bands.len());
    let mut weights = Vec::with_capacity(bands.len());
    for &(lo, hi) in bands {
        ex_bands.push((lo..=hi).map(|k| x[k].norm_sqr()).sum::<f64>());
        let power: Vec<f64> = (lo..=hi).map(|k| s[k].norm_sqr()).collect();
        if power.iter().sum::<f64>() <= 0.0 {
            weights.push(None);
            r_bands.push(None);
            continue;
        }
        let wts = band_weights(&power, w, degree);
        let p: Vec<Complex64> = (lo..=hi).map(|k| x[k] * s[k].conj()).collect();
        let mut rb = vec![zero; 2 * dd + 1];
        for (a, pa) in p.iter().enumerate() {
            for (b, pb) in p.iter().enumerate().take(a + 1) {
                // d = m_a - m_b >= 0: R_d = sum_{a - b = d} P_a conj(P_b) W(b, a)
                rb[a - b + dd] += pa * pb.conj() * wts[b][a];
            }
        }
        r.iter_mut().zip(&rb).for_each(|(t, v)| *t += v);
        r_bands.push(Some(rb));
        weights.push(Some(wts));
    }
    let ex: f64 = ex_bands.iter().sum();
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
    let (g, _) = g_eval(&r, phi);
    let (phase, g) = if g >= best_g {
        (phi, g)
    } else {
        (best_phi, best_g)
    };
    let (mut band_rss, mut band_curvature) = (Vec::new(), Vec::new());
    for (rb, e) in r_bands.iter().zip(&ex_bands) {
        let (gh, g2h) = rb.as_ref().map_or((0.0, 0.0), |rb| g_eval(rb, phase));
        band_rss.push((e - gh).max(0.0));
        band_curvature.push(g2h);
    }
    // The fitted orders at the best angle: c = Gram^-1 v per band, applied
    // through the weights: X^_k = S_k e^{-i k phi} sum_a W(m_k, a) P_a e^{i k_a phi}.
    let mut fitted = vec![zero; x.len()];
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
        curvature: band_curvature.iter().sum::<f64>().abs(),
        phase: phase.rem_euclid(TAU),
        fitted,
        band_rss,
        band_curvature,
    }
}

/// The bands `(h Z - w, h Z + w)` of the mesh harmonics `h = 1..` whose
/// band ends at or below `k_max`, at most `max_harmonics`.
pub(super) fn mesh_bands(z: usize, k_max: usize, max_harmonics: usize) -> Vec<(usize, usize)> {
    let w = (z - 1) / 2;
    let harmonics = ((k_max.saturating_sub(w)) / z).min(max_harmonics);
    (1..=harmonics).map(|h| (h * z - w, h * z + w)).collect()
}

/// The candidates `(fault, severity, template)`: the healthy signature's
/// template, then for each type of `types` the library's signatures and
/// `steps - 1` linear interpolations between each two neighbours (the
/// first from healthy, severity 0). `leave_out` (an index into
/// `library.signatures`) drops that signature: its two neighbours are then
/// joined by `2 steps - 1` interpolations, so the grid stays even.
pub(super) fn candidates(
    library: &SignatureLibrary,
    template: &dyn Fn(&ForceOrders) -> Vec<Complex64>,
    steps: usize,
    types: &[FaultType],
    leave_out: Option<usize>,
) -> Result<Vec<(FaultType, f64, Vec<Complex64>)>> {
    let healthy = library
        .healthy()
        .ok_or_else(|| Error::invalid("library", "no healthy", "needs one"))?;
    let s_h = template(&healthy.forces);
    let mut cands = vec![(FaultType::Healthy, 0.0, s_h.clone())];
    for &f in types {
        let mut prev = (0.0, s_h.clone());
        let mut span = 1;
        for (idx, sig) in library.signatures.iter().enumerate() {
            if sig.fault != f {
                continue;
            }
            if Some(idx) == leave_out {
                span += 1;
                continue;
            }
            let cur = (sig.severity, template(&sig.forces));
            let n = steps * span;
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
            span = 1;
        }
    }
    Ok(cands)
}

/// Degrees of freedom per band of the best fit's residual: `2 w + 1`
/// orders less the `degree + 1` gain coefficients and the band's share of
/// the one angle `phi`.
pub(super) fn band_dof(z: usize, degree: usize, harmonics: usize) -> f64 {
    let w = (z - 1) / 2;
    ((2 * w + 1) as f64 - (degree + 1) as f64 - 1.0 / harmonics.max(1) as f64).max(1.0)
}

/// The model-discrepancy variances per order of each band,
/// `sigma_h^2 = s^2 + kappa max(0, RSS*_h / nu_h - s^2)` (module
/// documentation), from the best fit's band residuals `best_band_rss`; with
/// [`DiscrepancyPooling::Global`] the residual of all bands pooled,
/// `d^2 = max(0, sum_h RSS*_h / (H nu) - s^2)`, the same in every band.
pub(super) fn band_variances(
    best_band_rss: &[f64],
    s2: f64,
    kappa: f64,
    nu: f64,
    pooling: DiscrepancyPooling,
) -> Vec<f64> {
    let pooled = best_band_rss.iter().sum::<f64>() / (nu * best_band_rss.len().max(1) as f64);
    best_band_rss
        .iter()
        .map(|r| {
            let per_order = match pooling {
                DiscrepancyPooling::Band => r / nu,
                DiscrepancyPooling::Global => pooled,
            };
            (s2 + kappa * (per_order - s2).max(0.0)).max(f64::MIN_POSITIVE)
        })
        .collect()
}

/// The severity's log likelihood of a candidate at the band variances
/// `var`: `-sum_h RSS_h / sigma_h^2`, for a fault the Laplace term of the
/// angle at the weighted curvature `|sum_h G_h'' / sigma_h^2|` (capped at
/// the maximum's value) and `penalty`.
pub(super) fn severity_log_likelihood(
    fault: FaultType,
    fit: &Fit,
    var: &[f64],
    penalty: f64,
) -> f64 {
    let mut ll: f64 = -fit
        .band_rss
        .iter()
        .zip(var)
        .map(|(r, v)| r / v)
        .sum::<f64>();
    if fault != FaultType::Healthy {
        let c = fit
            .band_curvature
            .iter()
            .zip(var)
            .map(|(g, v)| g / v)
            .sum::<f64>()
            .abs();
        if c > 0.0 {
            ll += (0.5 * (TAU / c).ln() - TAU.ln()).min(0.0);
        }
        ll -= penalty;
    }
    ll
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
    let bands = mesh_bands(z, k_max, settings.max_mesh_harmonics);
    let harmonics = bands.len();
    if harmonics == 0 {
        return Err(Error::invalid(
            "sample_rate_hz",
            format!("orders up to {k_max}"),
            format!("the diagnosis needs at least the first mesh harmonic and its sidebands (orders up to {})", z + w),
        ));
    }
    for (name, k) in [
        (
            "discrepancy_factor_crack",
            settings.discrepancy_factor_crack,
        ),
        (
            "discrepancy_factor_spall",
            settings.discrepancy_factor_spall,
        ),
    ] {
        if !(k.is_finite() && k >= 1.0) {
            return Err(Error::invalid(
                name,
                k,
                "must be a finite number of at least 1",
            ));
        }
    }
    let x = &measured.orders;
    if x.iter().any(|c| !(c.re.is_finite() && c.im.is_finite())) {
        return Err(Error::invalid(
            "signal",
            "non-finite orders",
            "every sample must be finite",
        ));
    }
    let accel = |f: &ForceOrders| {
        let mut a = f.acceleration(path, speed_rpm);
        a.resize(x.len().max(a.len()), Complex64::new(0.0, 0.0));
        a
    };
    let cands = candidates(
        library,
        &accel,
        settings.interpolation_steps,
        &[FaultType::Crack, FaultType::Spall],
        None,
    )?;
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
                    band_rss: fit.band_rss.clone(),
                    band_curvature: fit.band_curvature.clone(),
                    ..fit
                });
                ((f, sev, fit), d)
            })
            .unzip()
    };
    // The severity's noise: the records' scatter and the model discrepancy
    // of each band from the best fit's residual there.
    let best = fits
        .iter()
        .min_by(|a, b| a.2.rss.total_cmp(&b.2.rss))
        .map(|f| &f.2)
        .ok_or_else(|| Error::invalid("library", "no candidates", "needs signatures"))?;
    let sigma2_noise = measured.noise_variance.max(f64::MIN_POSITIVE);
    let var_of = |kappa: f64| {
        band_variances(
            &best.band_rss,
            measured.noise_variance,
            kappa,
            band_dof(z, deg, harmonics),
            settings.discrepancy_pooling,
        )
    };
    // Each fault family its own factor; the healthy candidate (no severity)
    // the crack's.
    let (var_crack, var_spall) = (
        var_of(settings.discrepancy_factor_crack),
        var_of(settings.discrepancy_factor_spall),
    );
    let var_for = |f: FaultType| match f {
        FaultType::Spall => &var_spall,
        _ => &var_crack,
    };
    // Akaike's penalty for the gain polynomial's terms beyond the constant,
    // which only a signature with sidebands can use: 1 per real parameter,
    // 2 per complex coefficient.
    let penalty = |degree: usize| 2.0 * (harmonics * degree) as f64;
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
            log_likelihood: severity_log_likelihood(*f, fit, var_for(*f), penalty(deg)),
            log_likelihood_noise: log_l(*f, dfit, sigma2_noise, deg_detect),
            rss: fit.rss,
            phase_rad: fit.phase,
        });
    }
    let max_of =
        |g: &dyn Fn(&CandidateFit) -> f64| out_fits.iter().map(g).fold(f64::NEG_INFINITY, f64::max);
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
        let lmax_f = out_fits
            .iter()
            .filter(|c| c.fault == f)
            .map(|c| c.log_likelihood)
            .fold(f64::NEG_INFINITY, f64::max);
        let pts: Vec<(f64, f64)> = out_fits
            .iter()
            .filter(|c| c.fault == f)
            .map(|c| (c.severity, (c.log_likelihood - lmax_f).exp()))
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
        noise_variance: var_for(fault_type).iter().sum::<f64>() / harmonics as f64,
        band_noise_variance: var_for(fault_type).clone(),
    })
}

/// Median and 5 %, 95 % quantiles of a posterior given at evenly spaced
/// grid points `(severity, weight)` in increasing severity, each the centre
/// of a cell of equal width, the density constant over each cell.
pub(super) fn posterior_quantiles(pts: &[(f64, f64)], unit: &str) -> SeverityEstimate {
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
    fn discrepancy_variances_follow_their_formula() {
        // Band residuals per order 4, 1 and 0.25 (nu = 10) over s^2 = 1.
        let rss = [40.0, 10.0, 2.5];
        let band = band_variances(&rss, 1.0, 3.0, 10.0, DiscrepancyPooling::Band);
        // s^2 + kappa max(0, r/nu - s^2): 1 + 3 * 3, 1 + 0, 1 + 0.
        assert_eq!(band, vec![10.0, 1.0, 1.0]);
        // Pooled: (40 + 10 + 2.5) / 30 = 1.75 per order, 1 + 3 * 0.75.
        let global = band_variances(&rss, 1.0, 3.0, 10.0, DiscrepancyPooling::Global);
        for v in global {
            assert!((v - 3.25).abs() < 1e-12, "{v}");
        }
        // Without noise the variance is kappa times the residual's.
        assert_eq!(
            band_variances(&rss, 0.0, 2.0, 10.0, DiscrepancyPooling::Band),
            vec![8.0, 2.0, 0.5]
        );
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
