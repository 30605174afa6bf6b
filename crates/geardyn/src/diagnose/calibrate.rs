//! Calibration of the model discrepancy's factor `kappa` on the library's
//! own signatures.
//!
//! The estimate's severity posterior takes each band's noise as
//! `sigma_h^2 = s^2 + kappa d_h^2`, `d_h^2 = max(0, RSS*_h / nu_h - s^2)` the
//! best fit's residual per degree of freedom beyond the records' noise
//! ([`estimate`](super::estimate)'s documentation). With `kappa = 1` the
//! residual the unknown housing leaves is treated as independent noise of
//! its own power; but it is one smooth, structured error (the path's gain
//! across a band that the gain polynomial does not follow), and such an
//! error moves the severity estimate far more than independent noise of the
//! same power would. `kappa` is the factor that makes the posterior wide
//! enough for it, found by simulation on the library's own settings:
//!
//! 1. housings unlike the assumed one: [`perturbed_housings`] draws
//!    `count` housings around the scenario's path (each mode's frequency
//!    times `e^{U ln 1.6}`, its damping ratio times `e^{U ln 2}`, each gain
//!    times `e^{U ln 3}`, `U` uniform in `[-1, 1]`, seeded): the uncertainty
//!    of a housing that was not measured (a factor of 1.6 on its modes'
//!    frequencies, 2 on their damping, 3 on the gains seen from each seat);
//! 2. recordings without noise of each library signature but the largest
//!    of its type (pinion tooth 0, the library's speed) through each
//!    housing;
//! 3. the severity posterior of each against the library without that
//!    signature (leave one out: its neighbours are joined by `2 steps - 1`
//!    interpolations, so the truth is never a candidate, as in a
//!    measurement), and the smallest `kappa_i` whose 90 % interval holds the
//!    truth (bisection in `ln kappa`, the interval widening with `kappa`);
//! 4. `kappa` of each fault family the `coverage` quantile of its trials'
//!    `kappa_i`: the interval holds the truth in that share of them (the
//!    families' signatures meet the housing differently: a crack's
//!    sidebands are fewer and stronger near the mesh harmonic, a spall's
//!    spread wider, so one factor would be too wide for one and too narrow
//!    for the other).
//!
//! Without noise `s^2 = 0` and the posterior depends on the residual's
//! shape, not its scale, so one `kappa` serves every noise level: where the
//! noise dominates, `d_h^2` falls to zero and the noise alone sets the width.
//! Assumptions: the discrepancy of a real housing is of the kind the
//! perturbed housings make (a modal housing whose modes are off by those
//! factors), and its effect on the severity is the same at the library's
//! grid points as between them. The held-out evaluation (another housing,
//! noise, speed drift, other teeth and sizes) tests both.

use rayon::prelude::*;
use realfft::num_complex::Complex64;
use serde::{Deserialize, Serialize};

use super::estimate::{
    band_dof, band_variances, candidates, fit_template, mesh_bands, posterior_quantiles,
    severity_log_likelihood, EstimateSettings,
};
use super::library::{FaultType, SignatureLibrary};
use crate::error::{Error, Result};
use crate::sensor::{ForceOrders, HousingPath};

/// One calibration recording.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CalibrationTrial {
    /// The signature's fault type.
    pub fault: FaultType,
    /// Its severity (field units).
    pub severity: f64,
    /// Index of the perturbed housing.
    pub housing: usize,
    /// Posterior median at `kappa = 1`.
    pub estimate_at_one: f64,
    /// Smallest `kappa` whose 90 % interval holds the truth.
    pub required_factor: f64,
}

/// The calibration's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DiscrepancyCalibration {
    /// `kappa` of the cracks.
    pub factor_crack: f64,
    /// `kappa` of the spalls.
    pub factor_spall: f64,
    /// The share of the crack trials whose `required_factor` is at most
    /// `factor_crack`.
    pub coverage_crack: f64,
    /// The same for the spalls.
    pub coverage_spall: f64,
    /// Perturbed housings used.
    pub housings: usize,
    /// Every trial.
    pub trials: Vec<CalibrationTrial>,
}

/// The largest `kappa` the bisection tries.
pub const MAX_DISCREPANCY_FACTOR: f64 = 1e6;

/// SplitMix64 (Steele, Lea and Flood, OOPSLA 2014): a small seeded
/// generator, the same numbers on every platform.
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    // Uniform in [-1, 1).
    (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// `count` housings around `path` (module documentation, step 1), from
/// `seed`.
pub fn perturbed_housings(path: &HousingPath, count: usize, seed: u64) -> Vec<HousingPath> {
    let mut st = seed;
    (0..count)
        .map(|_| HousingPath {
            modes: path
                .modes
                .iter()
                .map(|m| {
                    let mut m = *m;
                    m.frequency_hz *= (splitmix(&mut st) * 1.6f64.ln()).exp();
                    m.damping_ratio =
                        (m.damping_ratio * (splitmix(&mut st) * 2f64.ln()).exp()).clamp(0.002, 0.5);
                    for g in &mut m.gains_per_kg {
                        *g *= (splitmix(&mut st) * 3f64.ln()).exp();
                    }
                    m
                })
                .collect(),
        })
        .collect()
}

/// Calibrates `kappa` for `library` and the assumed `path` on `housings`
/// (module documentation), the library's orders below its top, at
/// `settings` (its discrepancy factors are not used).
///
/// Errors: an invalid library or path, no housing, a coverage outside
/// (0, 1), a library without a whole mesh-harmonic band.
pub fn calibrate_discrepancy(
    library: &SignatureLibrary,
    path: &HousingPath,
    housings: &[HousingPath],
    settings: &EstimateSettings,
    coverage: f64,
) -> Result<DiscrepancyCalibration> {
    library.validate()?;
    path.validate()?;
    if housings.is_empty() {
        return Err(Error::invalid(
            "housings",
            0,
            "the calibration needs at least one",
        ));
    }
    if !(coverage > 0.0 && coverage < 1.0) {
        return Err(Error::invalid(
            "coverage",
            coverage,
            "must lie between 0 and 1",
        ));
    }
    let z = library.teeth;
    let speed = library.speed_rpm;
    let k_max = library.signatures[0].forces.max_order().saturating_sub(1);
    let bands = mesh_bands(z, k_max, settings.max_mesh_harmonics);
    if bands.is_empty() {
        return Err(Error::invalid(
            "library",
            format!("orders up to {k_max}"),
            "the calibration needs at least the first mesh harmonic's band",
        ));
    }
    let deg = settings.gain_degree;
    let nu = band_dof(z, deg, bands.len());
    let template = |f: &ForceOrders| f.acceleration(path, speed);
    // Every signature but the largest of each type, through every housing.
    let mut jobs = Vec::new();
    for f in [FaultType::Crack, FaultType::Spall] {
        let idx: Vec<usize> = (0..library.signatures.len())
            .filter(|&i| library.signatures[i].fault == f)
            .collect();
        for &i in &idx[..idx.len() - 1] {
            for h in 0..housings.len() {
                jobs.push((f, i, h));
            }
        }
    }
    let trials = jobs
        .par_iter()
        .map(|&(f, i, h)| -> Result<CalibrationTrial> {
            let sig = &library.signatures[i];
            let x: Vec<Complex64> = sig.forces.acceleration(&housings[h], speed);
            let cands = candidates(
                library,
                &template,
                settings.interpolation_steps,
                &[f],
                Some(i),
            )?;
            let fits: Vec<(f64, super::estimate::Fit)> = cands
                .into_iter()
                .filter(|c| c.0 == f)
                .map(|(_, sev, s)| (sev, fit_template(&x, s, &bands, z, deg)))
                .collect();
            let best = fits
                .iter()
                .min_by(|a, b| a.1.rss.total_cmp(&b.1.rss))
                .map(|b| b.1.band_rss.clone())
                .unwrap_or_default();
            let interval = |kappa: f64| {
                let var = band_variances(&best, 0.0, kappa, nu, settings.discrepancy_pooling);
                let ll: Vec<f64> = fits
                    .iter()
                    .map(|(_, fit)| severity_log_likelihood(f, fit, &var, 0.0))
                    .collect();
                let m = ll.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let pts: Vec<(f64, f64)> = fits
                    .iter()
                    .zip(&ll)
                    .map(|((s, _), l)| (*s, (l - m).exp()))
                    .collect();
                posterior_quantiles(&pts, f.unit())
            };
            let holds = |kappa: f64| {
                let q = interval(kappa);
                q.low <= sig.severity && sig.severity <= q.high
            };
            let required = if holds(1.0) {
                1.0
            } else if !holds(MAX_DISCREPANCY_FACTOR) {
                MAX_DISCREPANCY_FACTOR
            } else {
                let (mut lo, mut hi) = (0.0f64, MAX_DISCREPANCY_FACTOR.ln());
                for _ in 0..40 {
                    let mid = 0.5 * (lo + hi);
                    if holds(mid.exp()) {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                hi.exp()
            };
            Ok(CalibrationTrial {
                fault: f,
                severity: sig.severity,
                housing: h,
                estimate_at_one: interval(1.0).estimate,
                required_factor: required,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let factor_of = |f: FaultType| -> (f64, f64) {
        let mut req: Vec<f64> = trials
            .iter()
            .filter(|t| t.fault == f)
            .map(|t| t.required_factor)
            .collect();
        req.sort_by(f64::total_cmp);
        let k = ((coverage * req.len() as f64).ceil() as usize).clamp(1, req.len());
        let factor = req[k - 1];
        let achieved = req.iter().filter(|r| **r <= factor).count() as f64 / req.len() as f64;
        (factor, achieved)
    };
    let (factor_crack, coverage_crack) = factor_of(FaultType::Crack);
    let (factor_spall, coverage_spall) = factor_of(FaultType::Spall);
    Ok(DiscrepancyCalibration {
        factor_crack,
        factor_spall,
        coverage_crack,
        coverage_spall,
        housings: housings.len(),
        trials,
    })
}
