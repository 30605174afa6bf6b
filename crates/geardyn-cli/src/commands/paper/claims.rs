//! The claims table: every claim of the seed paper (`report/claims.toml`,
//! restated from `shared/seed/CLAIMS.md`) beside what geardyn computed,
//! with a verdict decided by [`VERDICT_RULE`] from the computed values.
//!
//! Each claim is split into checks; each check compares one computed value
//! or label with the paper's. The thresholds are named constants below and
//! printed with every check, so a reader can redo the verdict.

use std::f64::consts::{PI, TAU};

use anyhow::{anyhow, Result};
use geardyn::faults::{FaultStudy, StiffnessReduction, StudyCase};
use geardyn::severity::{spearman, SeverityStudy, Trend};
use geardyn::stiffness::{StiffnessFit, StiffnessFitKind};
use geardyn::studies::{CaseResult, DetailRun, Study};
use serde::{Deserialize, Serialize};

use super::{bifurcation_dir, detail_dir, evolution_dir, indicators_dir, Condition, Results};
use crate::faults::Growing;

/// How the verdict of a claim follows from its checks.
pub const VERDICT_RULE: &str = "Each claim is split into checks, each comparing one computed value with the paper's. A number passes when it is within 10 % of the paper's value (a percentage also within 1 percentage point); a motion label passes when it is the same label (period-n with the same n, quasi-periodic, chaotic); a trend passes when its stated test holds (Spearman rank correlation |rho| >= 0.8 for 'increases/decreases', fractions of sweep speeds >= 0.5 or 0.9 as stated). Verdict: reproduced when every check passes, partly when at least one passes, not reproduced when none passes; not run when the computation was skipped.";

/// Relative tolerance of a number.
const REL_TOL: f64 = 0.10;
/// Absolute tolerance of a percentage [percentage points].
const PP_TOL: f64 = 1.0;
/// Spearman threshold of a trend.
const RHO: f64 = 0.8;
/// Threshold of the affected zone of a stiffness reduction [%].
const AFFECTED_PCT: f64 = 0.1;

/// One claim as data.
#[derive(Debug, Clone, Deserialize)]
pub struct ClaimDef {
    /// ID in CLAIMS.md.
    pub id: String,
    /// Report section.
    pub section: String,
    /// The claim in geardyn's words.
    pub text: String,
    /// The paper's values.
    pub paper: toml::Table,
}

#[derive(Deserialize)]
struct ClaimsFile {
    claim: Vec<ClaimDef>,
}

impl ClaimDef {
    /// A number of the paper.
    pub fn number(&self, key: &str) -> Result<f64> {
        match self.paper.get(key) {
            Some(toml::Value::Float(v)) => Ok(*v),
            Some(toml::Value::Integer(v)) => Ok(*v as f64),
            _ => Err(anyhow!("claims.toml: {} has no number `{key}`", self.id)),
        }
    }

    /// A list of numbers of the paper.
    pub fn numbers(&self, key: &str) -> Result<Vec<f64>> {
        match self.paper.get(key) {
            Some(toml::Value::Array(a)) => a
                .iter()
                .map(|v| match v {
                    toml::Value::Float(f) => Ok(*f),
                    toml::Value::Integer(i) => Ok(*i as f64),
                    _ => Err(anyhow!("claims.toml: {}.{key} holds a non-number", self.id)),
                })
                .collect(),
            _ => Err(anyhow!("claims.toml: {} has no list `{key}`", self.id)),
        }
    }

    /// A string of the paper.
    pub fn string(&self, key: &str) -> Result<String> {
        match self.paper.get(key) {
            Some(toml::Value::String(s)) => Ok(s.clone()),
            _ => Err(anyhow!("claims.toml: {} has no text `{key}`", self.id)),
        }
    }

    /// A list of strings of the paper.
    pub fn strings(&self, key: &str) -> Result<Vec<String>> {
        match self.paper.get(key) {
            Some(toml::Value::Array(a)) => a
                .iter()
                .map(|v| {
                    v.as_str()
                        .map(str::to_string)
                        .ok_or_else(|| anyhow!("claims.toml: {}.{key} holds a non-string", self.id))
                })
                .collect(),
            _ => Err(anyhow!("claims.toml: {} has no list `{key}`", self.id)),
        }
    }
}

/// The claims, from the bundled `report/claims.toml`.
pub fn definitions() -> Result<Vec<ClaimDef>> {
    let f: ClaimsFile = toml::from_str(include_str!("../../../report/claims.toml"))
        .map_err(|e| anyhow!("report/claims.toml: {e}"))?;
    Ok(f.claim)
}

/// The claim `id`.
pub fn find<'a>(defs: &'a [ClaimDef], id: &str) -> Result<&'a ClaimDef> {
    defs.iter()
        .find(|d| d.id == id)
        .ok_or_else(|| anyhow!("claims.toml has no claim {id}"))
}

/// A claim's verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Every check passes.
    Reproduced,
    /// Some checks pass.
    Partly,
    /// No check passes.
    NotReproduced,
    /// Not computed in this run.
    NotRun,
}

impl Verdict {
    /// The words of the table.
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::Partly => "partly",
            Verdict::NotReproduced => "not reproduced",
            Verdict::NotRun => "not run",
        }
    }

    fn of(checks: &[Check]) -> Verdict {
        let pass = checks.iter().filter(|c| c.pass).count();
        if checks.is_empty() {
            Verdict::NotRun
        } else if pass == checks.len() {
            Verdict::Reproduced
        } else if pass > 0 {
            Verdict::Partly
        } else {
            Verdict::NotReproduced
        }
    }
}

/// One comparison.
#[derive(Debug, Clone, Serialize)]
pub struct Check {
    /// What is compared, with the test.
    pub what: String,
    /// The paper's value.
    pub paper: String,
    /// geardyn's value.
    pub geardyn: String,
    /// Whether it passes.
    pub pass: bool,
}

fn check(
    what: impl Into<String>,
    paper: impl Into<String>,
    geardyn: impl Into<String>,
    pass: bool,
) -> Check {
    Check {
        what: what.into(),
        paper: paper.into(),
        geardyn: geardyn.into(),
        pass,
    }
}

/// A claim beside what geardyn computed.
#[derive(Debug, Clone, Serialize)]
pub struct ClaimResult {
    /// ID in CLAIMS.md.
    pub id: String,
    /// Report section.
    pub section: String,
    /// The claim in geardyn's words.
    pub claim: String,
    /// The checks.
    pub checks: Vec<Check>,
    /// The verdict.
    pub verdict: Verdict,
    /// Why geardyn differs, where it does (model choices, NOTES.md).
    pub note: String,
    /// The figure that shows it (relative to the report folder).
    pub figure: Option<String>,
    /// Its verdict under each alternative reading (`paper --readings`):
    /// reading name to verdict; empty without `--readings`.
    pub readings: std::collections::BTreeMap<String, Verdict>,
    /// For a claim that neither the default nor any reading reproduces
    /// (with `--readings`): the reading that passes most of its checks
    /// (the default where none passes more) and its checks that still fail,
    /// with geardyn's values under that reading.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nearest: Option<super::readings::Nearest>,
}

/// Verdict counts: reproduced, partly, not reproduced, not run.
pub fn counts(v: &[ClaimResult]) -> [usize; 4] {
    let mut c = [0; 4];
    for r in v {
        c[match r.verdict {
            Verdict::Reproduced => 0,
            Verdict::Partly => 1,
            Verdict::NotReproduced => 2,
            Verdict::NotRun => 3,
        }] += 1;
    }
    c
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= REL_TOL * b.abs()
}

fn close_pct(a: f64, b: f64) -> bool {
    close(a, b) || (a - b).abs() <= PP_TOL
}

fn f3(v: f64) -> String {
    format!("{v:.3}")
}

fn wrapped(theta: f64) -> f64 {
    let t = theta.rem_euclid(TAU);
    if t >= PI {
        t - TAU
    } else {
        t
    }
}

fn label(c: &CaseResult) -> String {
    c.label().to_string()
}

/// The case of `study` nearest to `rpm`.
fn nearest(study: &Study, rpm: f64) -> Option<&CaseResult> {
    study.cases.iter().min_by(|a, b| {
        (a.speed_rpm - rpm)
            .abs()
            .total_cmp(&(b.speed_rpm - rpm).abs())
    })
}

fn in_range(study: &Study, lo: f64, hi: f64) -> Vec<&CaseResult> {
    study
        .cases
        .iter()
        .filter(|c| c.speed_rpm >= lo - 1e-9 && c.speed_rpm <= hi + 1e-9 && c.failure.is_none())
        .collect()
}

fn fraction(cases: &[&CaseResult], f: impl Fn(&CaseResult) -> bool) -> f64 {
    if cases.is_empty() {
        return 0.0;
    }
    cases.iter().filter(|c| f(c)).count() as f64 / cases.len() as f64
}

fn is_chaotic(c: &CaseResult) -> bool {
    label(c) == "chaotic"
}

fn is_quasi_or_chaotic(c: &CaseResult) -> bool {
    matches!(label(c).as_str(), "quasi-periodic" | "chaotic")
}

fn max_exponent(study: &Study) -> Option<f64> {
    study
        .cases
        .iter()
        .filter_map(|c| c.exponent.map(|e| e.per_second))
        .max_by(f64::total_cmp)
}

fn impact(c: &CaseResult) -> &'static str {
    use geardyn::dynamics::ImpactState;
    match c.impact_state {
        Some(ImpactState::None) => "none",
        Some(ImpactState::SingleSided) => "single_sided",
        Some(ImpactState::DoubleSided) => "double_sided",
        None => "failed",
    }
}

/// Largest spectrum amplitude within 1.5 bins of `f` [m].
fn amplitude_at(d: &DetailRun, f: f64) -> f64 {
    let s = &d.spectrum;
    if s.frequency.len() < 2 {
        return 0.0;
    }
    let df = s.frequency[1] - s.frequency[0];
    s.frequency
        .iter()
        .zip(&s.amplitude)
        .filter(|(x, _)| (**x - f).abs() <= 1.5 * df)
        .map(|(_, a)| *a)
        .fold(0.0, f64::max)
}

/// Mean amplitude of the two sidebands `f_m +- f_s` [m].
fn sidebands(d: &DetailRun) -> f64 {
    let (fm, fs) = (d.mesh_frequency_hz, d.rotation_frequency_hz);
    0.5 * (amplitude_at(d, fm - fs) + amplitude_at(d, fm + fs))
}

fn label_check(what: &str, paper: &str, d: Option<&DetailRun>) -> Check {
    match d {
        Some(d) => {
            let l = d.case.label().to_string();
            check(
                format!("{what}: motion label"),
                paper,
                l.clone(),
                l == paper,
            )
        }
        None => check(format!("{what}: motion label"), paper, "not run", false),
    }
}

/// Median amplitude of the spectrum below `2 f_m`: its floor [m].
fn floor(d: &DetailRun) -> f64 {
    let mut v: Vec<f64> = d
        .spectrum
        .frequency
        .iter()
        .zip(&d.spectrum.amplitude)
        .filter(|(f, _)| **f > 0.0 && **f < 2.0 * d.mesh_frequency_hz)
        .map(|(_, a)| *a)
        .collect();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

/// The sideband check of a faulty detail: the sidebands `f_m +- f_s`
/// stand out of the spectrum's floor and are not negligible beside f_m
/// (a healthy pair has no content at `f_m +- f_s`: its excitation repeats
/// every mesh period).
fn sideband_check(faulty: Option<&DetailRun>) -> Check {
    let what = "sidebands f_m +- f_s: >= 10 x the spectrum's median below 2 f_m and >= 1e-3 x the f_m amplitude";
    match faulty {
        Some(f) => {
            let df = f
                .spectrum
                .frequency
                .get(1)
                .copied()
                .unwrap_or(f64::INFINITY);
            if df > f.rotation_frequency_hz / 3.0 {
                return check(
                    what,
                    "present",
                    format!("record too short to resolve f_s (bin {df:.1} Hz)"),
                    false,
                );
            }
            let (a, fl) = (sidebands(f), floor(f));
            let fm = amplitude_at(f, f.mesh_frequency_hz);
            check(
                what,
                "present",
                format!(
                    "{:.3e} um sidebands, floor {:.3e} um, f_m {:.3e} um",
                    a * 1e6,
                    fl * 1e6,
                    fm * 1e6
                ),
                a >= 10.0 * fl && a >= 1e-3 * fm,
            )
        }
        None => check(what, "present", "not run", false),
    }
}

fn study_of<'a>(r: &'a Results, name: &str) -> Option<&'a FaultStudy> {
    r.spall_studies.iter().find(|s| s.name == name)
}

/// The case of the spall-length study at the scenario's spall length (the
/// longest case if none matches).
fn scenario_spall_case(r: &Results) -> Option<&StudyCase> {
    let s = study_of(r, "spall_length")?;
    s.cases
        .iter()
        .find(|c| (c.value - spall_length_mm(r)).abs() < 1e-6)
        .or(s.cases.last())
}

/// (start, end, span) of the zone where the reduction exceeds
/// [`AFFECTED_PCT`], angles wrapped to [-pi, pi) (tooth 0's window is
/// around 0).
fn zone(red: &StiffnessReduction) -> Option<(f64, f64, f64)> {
    let step = TAU / red.percent.len() as f64;
    let angles: Vec<f64> = red
        .angles
        .iter()
        .zip(&red.percent)
        .filter(|(_, p)| **p > AFFECTED_PCT)
        .map(|(a, _)| wrapped(*a))
        .collect();
    if angles.is_empty() {
        return None;
    }
    let lo = angles.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = angles.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Some((lo, hi, angles.len() as f64 * step))
}

/// The reduction along the zone, in angle order.
fn along_zone(red: &StiffnessReduction) -> Vec<f64> {
    let mut v: Vec<(f64, f64)> = red
        .angles
        .iter()
        .zip(&red.percent)
        .filter(|(_, p)| **p > AFFECTED_PCT)
        .map(|(a, p)| (wrapped(*a), *p))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v.into_iter().map(|x| x.1).collect()
}

fn rho(x: &[f64], y: &[f64]) -> Option<f64> {
    spearman(x, y).ok().flatten()
}

fn rho_text(r: Option<f64>) -> String {
    r.map_or("undefined".into(), |r| format!("rho = {r:.2}"))
}

/// Decides every claim.
/// S3's note: the reference area the paper's percentages imply (each
/// case's cracked area over its percentage, averaged over the cases) beside
/// the three candidate areas of this pair (`CrackReference`), in mm^2.
fn crack_reference_note(r: &Results, paper: &[f64]) -> String {
    use geardyn::faults::{Crack, CrackReference, Fault};
    let cracks: Vec<&Crack> = r
        .crack_cases
        .cases
        .iter()
        .skip(1)
        .filter_map(|c| match c.faults.first() {
            Some(Fault::Crack(k)) => Some(k),
            _ => None,
        })
        .collect();
    let mm2 = 1e6;
    let implied: Vec<f64> = cracks
        .iter()
        .zip(paper)
        .filter(|(_, p)| **p > 0.0)
        .map(|(k, p)| k.areas(&r.pair).0 * mm2 / (p / 100.0))
        .collect();
    let Some(first) = cracks.first() else {
        return "The paper does not say which area its percentage refers to.".into();
    };
    let area = |reference| (*first).clone().with_reference(reference).areas(&r.pair).1 * mm2;
    let mean = implied.iter().sum::<f64>() / implied.len().max(1) as f64;
    let (lo, hi) = implied
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(*x), b.max(*x))
        });
    format!(
        "The paper does not say which area its percentage refers to. Its cracked areas over its percentages imply a reference area of {mean:.0} mm^2 ({lo:.0} to {hi:.0} over cases 2 to {}); this pair's candidates (faults.crack_percentage_reference) are {:.0} mm^2 (centre_line: B h_c / sin(nu)), {:.0} mm^2 (half_section: B h_c) and {:.0} mm^2 (root_section: 2 B h_c); this run uses {}. The readings crack_pct_of_half_section and crack_pct_of_root_section run the report under the other two.",
        implied.len() + 1,
        area(CrackReference::CentreLine),
        area(CrackReference::HalfSection),
        area(CrackReference::RootSection),
        // The scenario file's name of the setting (its serde name).
        serde_json::to_value(first.reference)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default()
    )
}

pub fn evaluate(defs: &[ClaimDef], r: &Results) -> Result<Vec<ClaimResult>> {
    let mut out = Vec::new();
    for d in defs {
        let (checks, note, figure, not_run) = decide(d, r)?;
        let verdict = if not_run {
            Verdict::NotRun
        } else {
            Verdict::of(&checks)
        };
        out.push(ClaimResult {
            id: d.id.clone(),
            section: d.section.clone(),
            claim: d.text.clone(),
            checks,
            verdict,
            note,
            figure,
            readings: std::collections::BTreeMap::new(),
            nearest: None,
        });
    }
    Ok(out)
}

type Decided = (Vec<Check>, String, Option<String>, bool);

fn decide(d: &ClaimDef, r: &Results) -> Result<Decided> {
    let h = r.bifurcation(Condition::Healthy);
    let cr = r.bifurcation(Condition::Crack);
    let sp = r.bifurcation(Condition::Spall);
    let mut c = Vec::new();
    let mut not_run = false;
    let (note, fig): (String, Option<String>) = match d.id.as_str() {
        "G1" => {
            let eps = r.pair.contact_ratios.total;
            let eps_p =
                r.pair.contact_ratios.transverse + r.pair.contact_ratios.overlap_pinion_width;
            let paper = d.number("total_contact_ratio")?;
            c.push(check(
                "total contact ratio (common face width), within 10 %",
                f3(paper),
                format!("{eps:.4} ({eps_p:.4} on the pinion's own face width)"),
                close(eps, paper),
            ));
            let max = r
                .healthy
                .curve
                .pairs_in_contact
                .iter()
                .copied()
                .max()
                .unwrap_or(0);
            let paper_max = d.number("max_pairs_in_contact")? as u8;
            c.push(check(
                "most tooth pairs in contact at once",
                paper_max.to_string(),
                max.to_string(),
                max == paper_max,
            ));
            (
                format!("The paper's {paper} matches the overlap on the pinion's own face width; geardyn meshes the common face width (NOTES.md)."),
                fig_in("stiffness", "stiffness_mesh_periods"),
            )
        }
        "S1" => match &r.fe {
            None => {
                not_run = true;
                (
                    format!("FE check {}", r.fe_skipped.clone().unwrap_or_default()),
                    None,
                )
            }
            Some(fe) => {
                let mean = fe["mean_error_pct"].as_f64().unwrap_or(f64::NAN);
                let max = fe["max_error_pct"].as_f64().unwrap_or(f64::NAN);
                let signed = fe["mean_signed_error_pct"].as_f64().unwrap_or(f64::NAN);
                c.push(check(
                    "mean |error| of PE against FE [%]",
                    f3(d.number("mean_error_pct")?),
                    f3(mean),
                    close_pct(mean, d.number("mean_error_pct")?),
                ));
                c.push(check(
                    "max |error| [%]",
                    f3(d.number("max_error_pct")?),
                    f3(max),
                    close_pct(max, d.number("max_error_pct")?),
                ));
                c.push(check(
                    "analytical below FE (mean signed error < 0)",
                    "yes",
                    format!("mean signed error {signed:.2} %"),
                    signed < 0.0,
                ));
                (
                    "geardyn's 2D plane-strain FE (Gmsh + CalculiX) finds the uncoupled PE model too stiff, most where two pairs share the load: the gear body couples neighbouring teeth and the local contact compliance exceeds the Hertz term (docs/validation/fe2d).".into(),
                    fig_in("fe", "fe_stiffness"),
                )
            }
        },
        "S2" => {
            let lin = r.fits.linear_between.max_relative * 100.0;
            let fou = r
                .fits
                .fourier_at_samples
                .max_relative
                .max(r.fits.fourier_between.max_relative)
                * 100.0;
            let p_fou = d.number("fourier_max_error_pct")?;
            c.push(check(
                "linear interpolation max error between samples < 0.1 % ('about zero')",
                "about 0",
                format!("{lin:.4} %"),
                lin < 0.1,
            ));
            c.push(check(
                format!(
                    "Fourier series ({} mesh harmonics) max error [%]",
                    r.fits.mesh_harmonics
                ),
                f3(p_fou),
                f3(fou),
                close_pct(fou, p_fou),
            ));
            // Where is the Fourier error largest?
            let k = &r.healthy.curve;
            let fit = StiffnessFit::new(
                k,
                StiffnessFitKind::Fourier {
                    mesh_harmonics: r.fits.mesh_harmonics,
                },
            )?;
            let n = k.len();
            let worst = (0..n)
                .max_by(|&a, &b| {
                    let e = |i: usize| ((fit.eval(k.angle(i)) - k.values[i]) / k.values[i]).abs();
                    e(a).total_cmp(&e(b))
                })
                .unwrap_or(0);
            let near_jump = (0..=6).any(|j| {
                let a = (worst + n + j - 3) % n;
                let b = (a + 1) % n;
                k.pairs_in_contact[a] != k.pairs_in_contact[b]
            });
            c.push(check(
                "largest Fourier error within 3 samples of a change in the number of pairs in contact",
                "near the jumps",
                format!("at {:.4} rad, {}", k.angle(worst), if near_jump { "next to a jump" } else { "away from a jump" }),
                near_jump,
            ));
            (
                format!(
                    "Fourier series truncated at {} harmonics of the mesh frequency (scenario setting); its error depends on that choice, which the paper does not state.",
                    r.fits.mesh_harmonics
                ),
                fig_in("stiffness", "stiffness_mesh_periods"),
            )
        }
        "S3" => {
            let paper = d.numbers("case_percentages")?;
            for (case, p) in r.crack_cases.cases.iter().skip(1).zip(&paper) {
                let v = case.crack_percentage.unwrap_or(f64::NAN);
                c.push(check(
                    format!("{} crack percentage [%]", case.label),
                    format!("{p:.0}"),
                    format!("{v:.1}"),
                    close_pct(v, *p),
                ));
            }
            (
                crack_reference_note(r, &paper),
                fig_in("fault_stiffness_crack", "crack_cases_stiffness"),
            )
        }
        "S4" => {
            let means: Vec<f64> = r
                .crack_cases
                .cases
                .iter()
                .map(|c| c.stiffness.mean())
                .collect();
            let falls = means.windows(2).all(|w| w[1] <= w[0]);
            c.push(check(
                "mean K falls from case 1 to case 6",
                "falls",
                means
                    .iter()
                    .map(|m| format!("{:.4e}", m))
                    .collect::<Vec<_>>()
                    .join(", "),
                falls,
            ));
            let c6 = r
                .crack_cases
                .cases
                .last()
                .ok_or_else(|| anyhow!("no crack cases"))?;
            let red = &c6.reduction;
            match zone(red) {
                Some((lo, hi, _)) => {
                    let m = wrapped(red.max_angle);
                    let inside = m > lo + 0.1 * (hi - lo) && m < hi - 0.1 * (hi - lo);
                    c.push(check(
                        "case 6: the largest reduction lies inside its zone (rises, then falls)",
                        "rises then falls",
                        format!("zone {lo:.3}..{hi:.3} rad, max at {m:.3} rad"),
                        inside,
                    ));
                    let pairs = r.healthy.curve.pairs_in_contact[red.max_index];
                    c.push(check(
                        "case 6: pairs in contact where the reduction is largest",
                        "2 (double-pair zone)",
                        pairs.to_string(),
                        pairs == 2,
                    ));
                    c.push(check(
                        "case 6: largest reduction in the second half of the tooth's engagement (toward the pinion tip)",
                        "near the tip",
                        format!("{:.0} % of the way through", 100.0 * (m - lo) / (hi - lo)),
                        m > 0.5 * (lo + hi),
                    ));
                }
                None => c.push(check("case 6 reduction zone", "exists", "none", false)),
            }
            (
                "The zone is where the reduction exceeds 0.1 %.".into(),
                fig_in("fault_stiffness_crack", "crack_cases_reduction"),
            )
        }
        "S5" => {
            let c6 = r
                .crack_cases
                .cases
                .last()
                .ok_or_else(|| anyhow!("no crack cases"))?;
            let (p, a) = (d.number("max_reduction_pct")?, d.number("angle_rad")?);
            c.push(check(
                "case 6 largest reduction [%]",
                f3(p),
                f3(c6.reduction.max_percent),
                close_pct(c6.reduction.max_percent, p),
            ));
            let m = wrapped(c6.reduction.max_angle);
            c.push(check(
                "pinion rotation of the largest reduction [rad]",
                f3(a),
                format!("{m:.3} (0 = tooth 0 of both gears at the pitch point)"),
                close(m, a),
            ));
            (
                "The paper does not define the origin of its pinion rotation; geardyn's 0 puts tooth pair 0 at the pitch point, so the angle is not comparable as a number. The size of the reduction depends on the crack geometry of Table 2 and the crack angle (60 deg assumed, NOTES.md).".into(),
                fig_in("fault_stiffness_crack", "crack_cases_reduction"),
            )
        }
        "S6" => {
            let base = scenario_spall_case(r);
            let window = TAU * (r.pair.contact_ratios.total + 1.0) / r.pair.pinion.teeth as f64;
            match base.and_then(|b| zone(&b.reduction)) {
                Some((_, _, span)) => c.push(check(
                    "affected span shorter than one tooth's contact window plus a pitch",
                    "local",
                    format!("{span:.3} rad of {window:.3} rad"),
                    span < window,
                )),
                None => c.push(check("spall affected zone", "local", "none", false)),
            }
            let range = |s: &FaultStudy| {
                let v: Vec<f64> = s.cases.iter().map(|c| c.reduction.max_percent).collect();
                v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                    - v.iter().copied().fold(f64::INFINITY, f64::min)
            };
            let ranges: Vec<(String, f64)> = r
                .spall_studies
                .iter()
                .map(|s| (s.name.clone(), range(s)))
                .collect();
            let top = ranges
                .iter()
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .map(|x| x.0.clone())
                .unwrap_or_default();
            c.push(check(
                "the parameter whose study spans the widest range of largest reduction",
                "spall_length",
                ranges
                    .iter()
                    .map(|(n, v)| format!("{n} {v:.2} pp"))
                    .collect::<Vec<_>>()
                    .join(", "),
                top == "spall_length",
            ));
            (format!(
                "Study ranges: {}; the ranking depends on these ranges, which the paper does not give.",
                r.spall_studies
                    .iter()
                    .map(|s| {
                        let v: Vec<f64> = s.cases.iter().map(|c| c.value).collect();
                        format!(
                            "{} {:.1}..{:.1} {}",
                            s.parameter,
                            v.iter().copied().fold(f64::INFINITY, f64::min),
                            v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                            s.unit
                        )
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            ), fig_in("fault_stiffness_spall", "spall_length_reduction"))
        }
        "S7" => {
            let base = scenario_spall_case(r);
            match base {
                Some(b) => {
                    let p = along_zone(&b.reduction);
                    let (imax, pmax) =
                        p.iter().enumerate().fold(
                            (0, 0.0),
                            |acc, (i, v)| if *v > acc.1 { (i, *v) } else { acc },
                        );
                    let rises = p[..=imax.min(p.len().saturating_sub(1))]
                        .windows(2)
                        .all(|w| w[1] >= w[0] - 0.02 * pmax);
                    c.push(check(
                        "the reduction rises (no dip > 2 % of its maximum) from entry to its maximum",
                        "rises",
                        format!("maximum {pmax:.2} % after {imax} of {} samples", p.len()),
                        rises,
                    ));
                    let plateau = p[imax..].iter().take_while(|v| **v >= 0.9 * pmax).count();
                    c.push(check(
                        "then stays within 10 % of its maximum over >= 10 % of the zone",
                        "constant",
                        format!("{plateau} of {} samples", p.len()),
                        plateau as f64 >= 0.1 * p.len() as f64,
                    ));
                }
                None => c.push(check("spall reduction", "exists", "none", false)),
            }
            (format!("Checked on the {:.0} mm spall of the length study (the dynamics sections' spall); the shape is shown by the reduction curves.", spall_length_mm(r)), fig_in("fault_stiffness_spall", "spall_length_reduction"))
        }
        "S8" => {
            let spans = |s: &FaultStudy| -> Vec<f64> {
                s.cases
                    .iter()
                    .map(|c| zone(&c.reduction).map_or(0.0, |z| z.2))
                    .collect()
            };
            let values = |s: &FaultStudy| -> Vec<f64> { s.cases.iter().map(|c| c.value).collect() };
            for name in ["spall_width", "spall_depth"] {
                if let Some(s) = study_of(r, name) {
                    let sp = spans(s);
                    let mean = sp.iter().sum::<f64>() / sp.len() as f64;
                    let var = sp.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                        - sp.iter().copied().fold(f64::INFINITY, f64::min);
                    c.push(check(
                        format!("{name}: affected span changes by < 10 % of its mean"),
                        "unchanged",
                        format!("{:.1} %", 100.0 * var / mean),
                        var < 0.1 * mean,
                    ));
                }
            }
            if let Some(s) = study_of(r, "spall_width") {
                let m: Vec<f64> = s
                    .cases
                    .iter()
                    .map(|c| wrapped(c.reduction.max_angle))
                    .collect();
                let rr = rho(&values(s), &m);
                c.push(check("wider spall: the largest reduction moves to later rotation (toward the tip), rho >= 0.8", "toward the tip", rho_text(rr), rr.is_some_and(|v| v >= RHO)));
            }
            if let Some(s) = study_of(r, "spall_start") {
                let rr = rho(&values(s), &spans(s));
                c.push(check(
                    "start nearer the tip: affected span shrinks, rho <= -0.8",
                    "shrinks",
                    rho_text(rr),
                    rr.is_some_and(|v| v <= -RHO),
                ));
            }
            if let Some(s) = study_of(r, "spall_length") {
                let rr = rho(&values(s), &spans(s));
                c.push(check(
                    "longer spall: affected span widens, rho >= 0.8",
                    "widens",
                    rho_text(rr),
                    rr.is_some_and(|v| v >= RHO),
                ));
                let m: Vec<f64> = s.cases.iter().map(|c| c.reduction.max_percent).collect();
                let rm = rho(&values(s), &m);
                c.push(check(
                    "longer spall: largest reduction grows, rho >= 0.8",
                    "lowers K most",
                    rho_text(rm),
                    rm.is_some_and(|v| v >= RHO),
                ));
            }
            ("In geardyn a spall removes contact over its profile range (width) and its axial extent (length); along the rotation, the affected span is set by the helical overlap of the spalled area.".into(), fig_in("fault_stiffness_spall", "spall_width_reduction"))
        }
        "D1" => {
            let (lo, hi) = (d.number("period1_from_rpm")?, d.number("period1_to_rpm")?);
            let cases = in_range(h, lo, hi);
            let f = fraction(&cases, |c| label(c) == "period-1");
            c.push(check(
                format!("fraction of sweep speeds {lo:.0}..{hi:.0} rpm with period 1 >= 0.9"),
                "1",
                format!("{f:.2} of {}", cases.len()),
                f >= 0.9,
            ));
            let jump = d.number("jump_rpm")?;
            let onset = h
                .cases
                .iter()
                .find(|c| impact(c) != "none" && c.failure.is_none())
                .map(|c| c.speed_rpm);
            c.push(check(
                "jump speed (first speed with tooth separation) within 10 %",
                format!("{jump:.0} rpm"),
                onset.map_or("none".into(), |v| format!("{v:.0} rpm")),
                onset.is_some_and(|v| close(v, jump)),
            ));
            ("The jump is where the teeth first separate (impact onset); see the continuation sweep in `geardyn bifurcation --mode continuation` for its hysteresis.".into(), fig_in(&bifurcation_dir(Condition::Healthy), "bifurcation"))
        }
        "D2" => {
            let rpm = d.number("speed_rpm")?;
            c.push(label_check(
                &format!("healthy at {rpm:.0} rpm"),
                &d.string("label")?,
                r.detail(Condition::Healthy, rpm),
            ));
            (
                "The paper contradicts itself here (D1 says period 1 at 3500 rpm, NOTES.md)."
                    .into(),
                detail_fig(Condition::Healthy, rpm),
            )
        }
        "D3" => {
            let speeds = d.numbers("speeds_rpm")?;
            let labels = d.strings("labels")?;
            for (s, l) in speeds.iter().zip(&labels) {
                c.push(label_check(
                    &format!("healthy at {s:.0} rpm"),
                    l,
                    r.detail(Condition::Healthy, *s),
                ));
            }
            ("Labels from the Poincare section once per mesh period (clusters, tolerance of the classifier) and the largest Lyapunov exponent. The paper's inertias, load and damping are not all given (NOTES.md), so its resonances need not fall at the same speeds.".into(), fig_in(&bifurcation_dir(Condition::Healthy), "bifurcation"))
        }
        "D4" => {
            let at = d.number("impact_rpm")?;
            let below = in_range(h, 0.0, at - 1e-6);
            let above = in_range(h, at + 1e-6, 1e9);
            let f0 = fraction(&below, |c| impact(c) == "none");
            c.push(check(
                format!("fraction below {at:.0} rpm without impact >= 0.9"),
                "1",
                format!("{f0:.2}"),
                f0 >= 0.9,
            ));
            let onset = h
                .cases
                .iter()
                .find(|c| impact(c) == "single_sided")
                .map(|c| c.speed_rpm);
            c.push(check(
                "single-sided impacts begin within 10 % of the paper's speed",
                format!("{at:.0} rpm"),
                onset.map_or("never".into(), |v| format!("{v:.0} rpm")),
                onset.is_some_and(|v| close(v, at)),
            ));
            let f2 = fraction(&above, |c| impact(c) == "double_sided");
            c.push(check(
                format!("fraction above {at:.0} rpm with double-sided impact >= 0.9"),
                "1",
                format!("{f2:.2}"),
                f2 >= 0.9,
            ));
            ("Impact state from delta against the half backlash b: single-sided when the teeth separate, double-sided when the back flanks touch. A negative mesh force can come from the damping term alone, which the paper may have counted as impact.".into(), fig_in(&bifurcation_dir(Condition::Healthy), "force_extremes"))
        }
        "C1" | "P1" => {
            let (f, name) = if d.id == "C1" {
                (cr, "crack")
            } else {
                (sp, "spall")
            };
            fn all(s: &Study) -> Vec<&CaseResult> {
                in_range(s, 0.0, 1e9)
            }
            let (fh, ff) = (
                fraction(&all(h), |c| label(c) != "period-1"),
                fraction(&all(f), |c| label(c) != "period-1"),
            );
            c.push(check(
                "fraction of speeds not period-1: faulty > healthy",
                "grows",
                format!("healthy {fh:.2}, {name} {ff:.2}"),
                ff > fh,
            ));
            if d.id == "C1" {
                let (ch, cf) = (fraction(&all(h), is_chaotic), fraction(&all(f), is_chaotic));
                c.push(check(
                    "fraction of chaotic speeds: faulty > healthy",
                    "grows",
                    format!("healthy {ch:.3}, {name} {cf:.3}"),
                    cf > ch,
                ));
            } else {
                let first = |s: &Study| s.cases.iter().find(|c| is_chaotic(c)).map(|c| c.speed_rpm);
                let (a, b) = (first(h), first(f));
                c.push(check(
                    "chaos begins at a lower speed with the spall",
                    "lower",
                    format!(
                        "healthy {}, spall {}",
                        a.map_or("never".into(), |v| format!("{v:.0} rpm")),
                        b.map_or("never".into(), |v| format!("{v:.0} rpm"))
                    ),
                    match (a, b) {
                        (Some(a), Some(b)) => b < a,
                        (None, Some(_)) => true,
                        _ => false,
                    },
                ));
            }
            let (eh, ef) = (max_exponent(h), max_exponent(f));
            c.push(check(
                "largest Lyapunov exponent over the sweep: faulty > healthy",
                "rises",
                format!(
                    "healthy {}, {name} {} 1/s",
                    eh.map_or("-".into(), |v| format!("{v:.2}")),
                    ef.map_or("-".into(), |v| format!("{v:.2}"))
                ),
                matches!((eh, ef), (Some(a), Some(b)) if b > a),
            ));
            ("Faulty sections are taken once per pinion revolution (the period of a one-tooth fault), healthy ones once per mesh period; a period-1 label means the motion repeats with the forcing in both.".into(), fig_in(&bifurcation_dir(if d.id == "C1" { Condition::Crack } else { Condition::Spall }), "bifurcation"))
        }
        "C2" => {
            let split = d.number("split_rpm")?;
            let lab = d.string("below_label")?;
            let below = in_range(cr, 0.0, split - 1e-6);
            let above = in_range(cr, split + 1e-6, 1e9);
            let f1 = fraction(&below, |c| label(c) == lab);
            c.push(check(
                format!("fraction of cracked speeds below {split:.0} rpm labelled {lab} >= 0.5"),
                "most",
                format!("{f1:.2}"),
                f1 >= 0.5,
            ));
            let f2 = fraction(&above, is_quasi_or_chaotic);
            c.push(check(
                format!("fraction above {split:.0} rpm quasi-periodic or chaotic >= 0.5"),
                "most",
                format!("{f2:.2}"),
                f2 >= 0.5,
            ));
            (
                "Cracked sections once per pinion revolution.".into(),
                fig_in(&bifurcation_dir(Condition::Crack), "bifurcation"),
            )
        }
        "C3" => {
            let rpm = d.number("speed_rpm")?;
            let f = r.detail(Condition::Crack, rpm);
            c.push(label_check(
                &format!("cracked at {rpm:.0} rpm"),
                &d.string("label")?,
                f,
            ));
            c.push(sideband_check(f));
            ("".into(), detail_fig(Condition::Crack, rpm))
        }
        "C4" => {
            let rpm = d.number("speed_rpm")?;
            c.push(label_check(
                &format!("cracked at {rpm:.0} rpm"),
                &d.string("label")?,
                r.detail(Condition::Crack, rpm),
            ));
            ("".into(), detail_fig(Condition::Crack, rpm))
        }
        "C5" => {
            let (lo, hi) = (d.number("from_rpm")?, d.number("to_rpm")?);
            let mut cases: Vec<&CaseResult> = in_range(cr, lo, hi);
            if let Some(det) = r.detail(Condition::Crack, 0.5 * (lo + hi)) {
                cases.push(&det.case);
            }
            let chaotic = cases.iter().any(|c| is_chaotic(c));
            c.push(check(
                format!("a chaotic label at {lo:.0}..{hi:.0} rpm"),
                "chaotic",
                cases
                    .iter()
                    .map(|c| format!("{:.0}: {}", c.speed_rpm, label(c)))
                    .collect::<Vec<_>>()
                    .join(", "),
                chaotic,
            ));
            let ex: Vec<f64> = cases
                .iter()
                .filter_map(|c| c.exponent.map(|e| e.per_second))
                .collect();
            c.push(check(
                "the exponent takes both signs in the range",
                "negative to positive",
                ex.iter()
                    .map(|v| format!("{v:.2}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                ex.iter().any(|v| *v < 0.0) && ex.iter().any(|v| *v > 0.0),
            ));
            (
                "".into(),
                fig_in(&bifurcation_dir(Condition::Crack), "exponent"),
            )
        }
        "C6" | "P5" => {
            let (f, low) = if d.id == "C6" {
                (cr, d.number("low_rpm")?)
            } else {
                (sp, d.number("low_rpm")?)
            };
            let pairs: Vec<(&CaseResult, &CaseResult)> = f
                .cases
                .iter()
                .filter_map(|fc| {
                    nearest(h, fc.speed_rpm)
                        .filter(|hc| (hc.speed_rpm - fc.speed_rpm).abs() < 1e-6)
                        .map(|hc| (hc, fc))
                })
                .collect();
            if d.id == "C6" {
                let mut dev: Vec<f64> = pairs
                    .iter()
                    .filter(|(hc, _)| hc.speed_rpm > low)
                    .map(|(hc, fc)| {
                        ((fc.mesh_force_max_n - hc.mesh_force_max_n)
                            .abs()
                            .max((fc.mesh_force_min_n - hc.mesh_force_min_n).abs()))
                            / hc.mesh_force_max_n.abs()
                    })
                    .collect();
                dev.sort_by(f64::total_cmp);
                let med = dev.get(dev.len() / 2).copied().unwrap_or(f64::NAN);
                c.push(check(format!("above {low:.0} rpm: median change of the force extremes < 5 % of the healthy maximum"), "barely changes", format!("{:.2} % over {} speeds", 100.0 * med, dev.len()), med < 0.05));
            } else {
                let same = fraction(&pairs.iter().map(|p| p.1).collect::<Vec<_>>(), |fc| {
                    nearest(h, fc.speed_rpm).is_some_and(|hc| impact(hc) == impact(fc))
                });
                c.push(check(
                    "fraction of speeds with the same impact state >= 0.9",
                    "unchanged",
                    format!("{same:.2} over {} speeds", pairs.len()),
                    same >= 0.9,
                ));
            }
            let low_pairs: Vec<&(&CaseResult, &CaseResult)> =
                pairs.iter().filter(|(hc, _)| hc.speed_rpm < low).collect();
            let rise = if low_pairs.is_empty() {
                f64::NAN
            } else {
                low_pairs
                    .iter()
                    .map(|(hc, fc)| fc.mesh_force_max_n / hc.mesh_force_max_n - 1.0)
                    .sum::<f64>()
                    / low_pairs.len() as f64
            };
            c.push(check(format!("below {low:.0} rpm: the largest force rises with the fault (mean relative change > 0)"), "rises", if rise.is_nan() { "no common speed".into() } else { format!("{:+.3} % over {} speeds", 100.0 * rise, low_pairs.len()) }, rise > 0.0));
            (
                "".into(),
                fig_in(
                    &bifurcation_dir(if d.id == "C6" {
                        Condition::Crack
                    } else {
                        Condition::Spall
                    }),
                    "force_extremes",
                ),
            )
        }
        "C7" => {
            let rpm = d.number("speed_rpm")?;
            let th = d.number("threshold_pct")?;
            match r.evolution(Growing::Crack, rpm) {
                None => not_run = true,
                Some(e) => {
                    let amp = |c: &CaseResult| c.delta_max_m - c.delta_min_m;
                    let a0 = amp(&e.study.cases[0]);
                    let small: Vec<&CaseResult> =
                        e.study.cases.iter().filter(|c| c.parameter < th).collect();
                    let dev = small
                        .iter()
                        .map(|c| (amp(c) / a0 - 1.0).abs())
                        .fold(0.0, f64::max);
                    c.push(check(
                        format!("below {th:.0} %: DTE amplitude within 5 % of healthy"),
                        "nearly unchanged",
                        format!("up to {:.2} %", 100.0 * dev),
                        dev < 0.05,
                    ));
                    let last = e.study.cases.last().expect("non-empty");
                    let at_th = small.last().copied().unwrap_or(&e.study.cases[0]);
                    c.push(check(
                        "the amplitude grows beyond the threshold (> 5 %)",
                        "grows",
                        format!(
                            "{:.3} um at {:.0} %, {:.3} um at {:.0} %",
                            amp(at_th) * 1e6,
                            at_th.parameter,
                            amp(last) * 1e6,
                            last.parameter
                        ),
                        amp(last) > 1.05 * amp(at_th),
                    ));
                    c.push(check(
                        "more section clusters at the largest crack than without",
                        "more periodic motions",
                        format!(
                            "{} -> {}",
                            e.study.cases[0].classification.clusters, last.classification.clusters
                        ),
                        last.classification.clusters > e.study.cases[0].classification.clusters,
                    ));
                    let fs = |d: &DetailRun| amplitude_at(d, d.rotation_frequency_hz);
                    let (first, lastd) = (e.details.first(), e.details.last());
                    if let (Some((_, a)), Some((_, b))) = (first, lastd) {
                        c.push(check(
                            "f_s amplitude grows (largest crack > 2 x healthy)",
                            "grows",
                            format!("{:.3e} -> {:.3e} um", fs(a) * 1e6, fs(b) * 1e6),
                            fs(b) > 2.0 * fs(a),
                        ));
                    }
                }
            }
            (
                "".into(),
                fig_in(&evolution_dir(Growing::Crack, rpm), "bifurcation"),
            )
        }
        "C8" | "P7" => {
            let rpm = d.number("speed_rpm")?;
            let kind = if d.id == "C8" {
                Growing::Crack
            } else {
                Growing::Spall
            };
            match r.evolution(kind, rpm) {
                None => not_run = true,
                Some(e) => {
                    let last = route_checks(&mut c, &e.study, &d.string("first_label")?);
                    c.push(check(
                        "label at the largest fault",
                        d.string("last_label")?,
                        last.clone(),
                        last == d.string("last_label")?,
                    ));
                }
            }
            (
                "Sections once per pinion revolution.".into(),
                fig_in(&evolution_dir(kind, rpm), "bifurcation"),
            )
        }
        "P2" | "P3" => {
            let rpm = d.number("speed_rpm")?;
            c.push(label_check(
                &format!("healthy at {rpm:.0} rpm"),
                &d.string("healthy_label")?,
                r.detail(Condition::Healthy, rpm),
            ));
            c.push(label_check(
                &format!("spalled at {rpm:.0} rpm"),
                &d.string("spall_label")?,
                r.detail(Condition::Spall, rpm),
            ));
            if d.id == "P2" {
                c.push(sideband_check(r.detail(Condition::Spall, rpm)));
            }
            ("".into(), detail_fig(Condition::Spall, rpm))
        }
        "P4" => {
            let rpm = d.number("speed_rpm")?;
            let l = d.string("label")?;
            let (hd, sd) = (
                r.detail(Condition::Healthy, rpm),
                r.detail(Condition::Spall, rpm),
            );
            c.push(label_check(&format!("healthy at {rpm:.0} rpm"), &l, hd));
            c.push(label_check(&format!("spalled at {rpm:.0} rpm"), &l, sd));
            if let (Some(a), Some(b)) = (hd, sd) {
                let third = |d: &DetailRun| amplitude_at(d, d.mesh_frequency_hz / 3.0);
                c.push(check(
                    "f_m/3 amplitude: spalled > healthy",
                    "raised",
                    format!("{:.3e} vs {:.3e} um", third(b) * 1e6, third(a) * 1e6),
                    third(b) > third(a),
                ));
            }
            ("".into(), detail_fig(Condition::Spall, rpm))
        }
        "P6" => {
            let rpm = d.number("speed_rpm")?;
            match r.evolution(Growing::Spall, rpm) {
                None => not_run = true,
                Some(e) => {
                    let last = route_checks(&mut c, &e.study, &d.string("first_label")?);
                    c.push(check(
                        "multi-periodic or quasi-periodic at 70 mm (not period-1 or -2)",
                        "multi-period",
                        last.clone(),
                        last != "period-1" && last != "period-2",
                    ));
                }
            }
            (
                "Sections once per pinion revolution.".into(),
                fig_in(&evolution_dir(Growing::Spall, rpm), "bifurcation"),
            )
        }
        "I1" | "I2" => {
            let m = if d.id == "I1" { "method1" } else { "method2" };
            let keys = [
                "kurtosis",
                "rms",
                "shape_factor",
                "crest_factor",
                "impulse_factor",
            ];
            for (kind, rpm) in indicator_speeds(r) {
                let Some(s) = r.indicator_study(kind, rpm) else {
                    continue;
                };
                for key in keys {
                    let name = if m == "method1" {
                        format!("method1_{key}")
                    } else {
                        format!("method2_{key}_pct")
                    };
                    let Some(score) = s.score(&name) else {
                        continue;
                    };
                    let (want, pass) = if d.id == "I1" {
                        let want = if d.strings("monotonic_increase")?.iter().any(|k| k == key) {
                            Trend::MonotonicIncrease
                        } else if d.strings("non_monotonic")?.iter().any(|k| k == key) {
                            Trend::NonMonotonic
                        } else {
                            Trend::NearlyConstant
                        };
                        (want.label().to_string(), score.trend == want)
                    } else {
                        (
                            "not monotonic".to_string(),
                            !matches!(
                                score.trend,
                                Trend::MonotonicIncrease | Trend::MonotonicDecrease
                            ),
                        )
                    };
                    c.push(check(
                        format!("{} at {rpm:.0} rpm: {name} trend", kind.name()),
                        want,
                        format!("{} ({})", score.trend.label(), rho_text(score.spearman)),
                        pass,
                    ));
                }
            }
            (match r.indicators.first() {
                Some((_, _, _, st)) => format!("Trends by the sensitivity rule of the indicators study (Spearman rho >= {} for monotonic, relative range < {} for nearly constant), on the gear bodies' transverse acceleration; Method 1 uses the difference from the healthy signal aligned on the pinion angle.", st.config.rule.monotonic_spearman, st.config.rule.constant_range),
                None => String::new(),
            }, indicator_speeds(r).first().and_then(|(k, v)| fig_in(&indicators_dir(*k, *v, None), "method1")))
        }
        "I3" => {
            let keys = [
                "kurtosis",
                "rms",
                "shape_factor",
                "crest_factor",
                "impulse_factor",
            ];
            let monotone = |s: &SeverityStudy| {
                keys.iter()
                    .filter(|k| {
                        s.score(&format!("method1_{k}")).is_some_and(|x| {
                            matches!(x.trend, Trend::MonotonicIncrease | Trend::MonotonicDecrease)
                        })
                    })
                    .count()
            };
            for (kind, low) in indicator_speeds(r) {
                let hi_rpm = r
                    .indicators
                    .iter()
                    .filter(|x| x.0 == kind && x.2.is_none())
                    .map(|x| x.1)
                    .fold(f64::NEG_INFINITY, f64::max);
                if let (Some(a), Some(b)) = (
                    r.indicator_study(kind, low),
                    r.indicator_study(kind, hi_rpm),
                ) {
                    let (ma, mb) = (monotone(a), monotone(b));
                    c.push(check(format!("{}: Method 1 indicators with a monotonic trend at {low:.0} rpm >= at {hi_rpm:.0} rpm, and at least one", kind.name()), "low speed better", format!("{ma} vs {mb}"), ma >= mb && ma > 0));
                }
            }
            (
                "".into(),
                r.indicators
                    .iter()
                    .filter(|x| x.0 == Growing::Crack && x.2.is_none())
                    .map(|x| x.1)
                    .max_by(f64::total_cmp)
                    .and_then(|v| fig_in(&indicators_dir(Growing::Crack, v, None), "method1")),
            )
        }
        other => return Err(anyhow!("claims.toml: no rule for claim {other}")),
    };
    Ok((c, note, fig, not_run))
}

/// The figure `figures/{dir}/{stem}.png`.
fn fig_in(dir: &str, stem: &str) -> Option<String> {
    Some(format!("figures/{dir}/{stem}.png"))
}

/// The detail figure of `c` at `rpm`.
fn detail_fig(c: Condition, rpm: f64) -> Option<String> {
    fig_in(
        &format!("{}/{}", bifurcation_dir(c), detail_dir(rpm)),
        "detail",
    )
}

/// Length of the dynamics sections' spall [mm] (the base case of the
/// spall length study).
fn spall_length_mm(r: &Results) -> f64 {
    match &r.spall {
        geardyn::faults::Fault::Spall(s) => s.length * 1e3,
        _ => f64::NAN,
    }
}

/// The first two checks of a route to chaos along a fault evolution: the
/// label without the fault, and a quasi-periodic label on the way; returns
/// the label at the largest fault.
fn route_checks(c: &mut Vec<Check>, study: &Study, first_label: &str) -> String {
    let n = study.cases.len();
    let first = label(&study.cases[0]);
    c.push(check(
        "label without the fault",
        first_label,
        first.clone(),
        first == first_label,
    ));
    let mid: Vec<String> = study.cases[1..n.saturating_sub(1).max(1)]
        .iter()
        .map(label)
        .collect();
    c.push(check(
        "a quasi-periodic label as the fault grows",
        "quasi-periodic",
        mid.join(", "),
        mid.iter().any(|l| l == "quasi-periodic"),
    ));
    label(&study.cases[n - 1])
}

/// The low-speed indicator studies: (kind, speed) of the clean runs, the
/// first (lowest speed) of each kind.
fn indicator_speeds(r: &Results) -> Vec<(Growing, f64)> {
    let mut out = Vec::new();
    for kind in [Growing::Crack, Growing::Spall] {
        if let Some(rpm) = r
            .indicators
            .iter()
            .filter(|x| x.0 == kind && x.2.is_none())
            .map(|x| x.1)
            .min_by(f64::total_cmp)
        {
            out.push((kind, rpm));
        }
    }
    out
}
