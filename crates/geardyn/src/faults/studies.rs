//! The seed paper's fault studies as families of stiffness curves.

use rayon::prelude::*;
use serde::Serialize;

use super::assembly::{Fault, FaultedMesh, StiffnessReduction};
use super::crack::{Crack, CrackProfile, CrackReference};
use super::spall::Spall;
use crate::error::Result;
use crate::geometry::{GearPair, Which};
use crate::stiffness::{MeshModel, MeshStiffness};

/// One curve of a study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyCase {
    /// Name of the case ("case 4", "length 35 mm").
    pub label: String,
    /// Value of the varied parameter, in the study's unit.
    pub value: f64,
    /// The faults of the case.
    pub faults: Vec<Fault>,
    /// Crack percentage ([`Crack::percentage`]) for crack cases [%].
    pub crack_percentage: Option<f64>,
    /// K with the faults over one pinion revolution.
    pub stiffness: MeshStiffness,
    /// P(theta) against the healthy K.
    pub reduction: StiffnessReduction,
}

/// A family of curves: one parameter varied, the others fixed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FaultStudy {
    /// Short name ("crack_cases", "spall_length").
    pub name: String,
    /// The varied parameter, in words.
    pub parameter: String,
    /// Unit of `StudyCase::value`.
    pub unit: String,
    /// The healthy K at the same angles.
    pub healthy: MeshStiffness,
    /// The cases.
    pub cases: Vec<StudyCase>,
}

/// The crack angle of the paper's dynamics section (60 deg; Table 2 does
/// not give one, NOTES.md).
pub const PAPER_CRACK_ANGLE_DEG: f64 = 60.0;

/// The six crack cases of the seed paper's Table 2 (Case 1 healthy) on
/// pinion tooth `tooth`, at the crack angle [`PAPER_CRACK_ANGLE_DEG`]:
/// Cases 2 to 4 non-through (`q0`, `L_c`), Cases 5 and 6 through
/// (`q0`, `qe`, the parabola of [`CrackProfile::Through`]).
pub fn paper_crack_cases(tooth: u32) -> Vec<(String, Crack)> {
    let mm = 1e-3;
    let nu = PAPER_CRACK_ANGLE_DEG.to_radians();
    let non = |q0: f64, lc: f64| CrackProfile::NonThrough {
        q0: q0 * mm,
        length: lc * mm,
    };
    let thr = |q0: f64, qe: f64| CrackProfile::Through {
        q0: q0 * mm,
        qe: qe * mm,
    };
    [
        ("case 1", non(0.0, 0.0)),
        ("case 2", non(4.0, 45.0)),
        ("case 3", non(6.0, 60.0)),
        ("case 4", non(8.0, 75.0)),
        ("case 5", thr(10.0, 3.0)),
        ("case 6", thr(12.0, 6.0)),
    ]
    .into_iter()
    .map(|(l, profile)| {
        (
            l.to_string(),
            Crack {
                gear: Which::Pinion,
                tooth,
                angle: nu,
                profile,
                reference: CrackReference::CentreLine,
            },
        )
    })
    .collect()
}

/// Runs `cases` (label, parameter value, faults) against the healthy model, in parallel.
fn run_cases(
    pair: &GearPair,
    model: &MeshModel,
    name: &str,
    parameter: &str,
    unit: &str,
    cases: Vec<(String, f64, Vec<Fault>)>,
) -> Result<FaultStudy> {
    let healthy = model.compute()?.curve;
    let out: Result<Vec<StudyCase>> = cases
        .into_par_iter()
        .map(|(label, value, faults)| {
            let stiffness = FaultedMesh::new(pair, model, &faults)?.compute()?.curve;
            let reduction = StiffnessReduction::new(&healthy, &stiffness)?;
            let crack_percentage = faults.iter().find_map(|f| match f {
                Fault::Crack(c) => Some(c.percentage(pair)),
                _ => None,
            });
            Ok(StudyCase {
                label,
                value,
                faults,
                crack_percentage,
                stiffness,
                reduction,
            })
        })
        .collect();
    Ok(FaultStudy {
        name: name.into(),
        parameter: parameter.into(),
        unit: unit.into(),
        healthy,
        cases: out?,
    })
}

/// The six crack cases of Table 2 ([`paper_crack_cases`] on pinion tooth 0);
/// the case value is the crack percentage [%] referred to `reference`.
pub fn crack_cases_study(
    pair: &GearPair,
    model: &MeshModel,
    reference: CrackReference,
) -> Result<FaultStudy> {
    let cases = paper_crack_cases(0)
        .into_iter()
        .map(|(l, c)| {
            let c = c.with_reference(reference);
            (l, c.percentage(pair), vec![Fault::Crack(c)])
        })
        .collect();
    run_cases(
        pair,
        model,
        "crack_cases",
        "crack case (Table 2)",
        "%",
        cases,
    )
}

/// The fine sweep of crack percentage: for each `percentages[i]` [%], the
/// Case 6 crack (through, `q0 : qe = 12 : 6`, 60 deg, pinion tooth 0) with
/// both depths scaled so that [`Crack::percentage`], referred to
/// `reference`, equals it (the percentage is linear in the depth scale).
///
/// # Errors
/// [`Error::InvalidInput`](crate::Error::InvalidInput) for a negative percentage, or one whose crack tip
/// would leave the tooth.
pub fn crack_percentage_sweep(
    pair: &GearPair,
    model: &MeshModel,
    percentages: &[f64],
    reference: CrackReference,
) -> Result<FaultStudy> {
    let (_, case6) = paper_crack_cases(0).remove(5);
    let case6 = case6.with_reference(reference);
    let mut cases = Vec::with_capacity(percentages.len());
    for (i, &p) in percentages.iter().enumerate() {
        let c = case6.with_percentage(pair, p, &format!("crack_percentage[{i}]"))?;
        cases.push((format!("{p:.1} %"), p, vec![Fault::Crack(c)]));
    }
    run_cases(
        pair,
        model,
        "crack_percentage",
        "crack percentage (Case 6 shape scaled)",
        "%",
        cases,
    )
}

/// A fault that grows with one severity number, for fault-evolution and
/// severity studies: the same shape at every severity.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultGrowth {
    /// A crack of this shape; the severity is its crack percentage [%]
    /// ([`Crack::with_percentage`] scales its depths).
    CrackPercentage(Crack),
    /// This spall; the severity is its length l_s along the face width \[m\].
    SpallLength(Spall),
}

impl FaultGrowth {
    /// The crack of the fine percentage sweep: the shape of Table 2's
    /// Case 6 (through, `q0 : qe = 12 : 6`, 60 deg) on pinion tooth 0. The
    /// paper's dynamics crack (`q0 = 8 mm`, `L_c = 75 mm`, about 32 %) cannot
    /// reach the paper's 78 % without its tip leaving the tooth, so a
    /// deeper shape is needed for 0..78 %.
    pub fn paper_crack() -> FaultGrowth {
        let (_, case6) = paper_crack_cases(0).remove(5);
        FaultGrowth::CrackPercentage(case6)
    }

    /// The paper's spall ([`paper_spall`]) growing in length.
    pub fn paper_spall(pair: &GearPair) -> FaultGrowth {
        FaultGrowth::SpallLength(paper_spall(pair))
    }

    /// The bound of this growth's severity (percentage [%] or length
    /// \[m\]): a crack's [`Crack::max_percentage`] (valid below it: the
    /// tip leaves the tooth there), a spall's common face width (valid up
    /// to it).
    pub fn max_severity(&self, pair: &GearPair) -> f64 {
        match self {
            FaultGrowth::CrackPercentage(c) => c.max_percentage(pair),
            FaultGrowth::SpallLength(_) => pair.common_face_width,
        }
    }

    /// The fault at `severity` (percentage [%] or length \[m\]); `field`
    /// names the severity in errors.
    ///
    /// # Errors
    /// [`Error::InvalidInput`](crate::Error::InvalidInput) for a severity the fault cannot take (a
    /// negative value, a crack tip outside the tooth, a spall longer than
    /// the common face width).
    pub fn fault(&self, pair: &GearPair, severity: f64, field: &str) -> Result<Fault> {
        match self {
            FaultGrowth::CrackPercentage(c) => {
                Ok(Fault::Crack(c.with_percentage(pair, severity, field)?))
            }
            FaultGrowth::SpallLength(s) => {
                let s = Spall {
                    length: severity,
                    ..s.clone()
                };
                s.validate(pair, field)?;
                Ok(Fault::Spall(s))
            }
        }
    }

    /// `others` followed by this fault at `severity`.
    ///
    /// # Errors
    /// As [`FaultGrowth::fault`].
    pub fn faults(
        &self,
        pair: &GearPair,
        others: &[Fault],
        severity: f64,
        field: &str,
    ) -> Result<Vec<Fault>> {
        let mut faults = others.to_vec();
        faults.push(self.fault(pair, severity, field)?);
        Ok(faults)
    }

    /// K over one revolution with `others` and this fault at `severity`.
    ///
    /// # Errors
    /// As [`FaultGrowth::fault`] and [`FaultedMesh::new`].
    pub fn stiffness(
        &self,
        pair: &GearPair,
        model: &MeshModel,
        others: &[Fault],
        severity: f64,
        field: &str,
    ) -> Result<MeshStiffness> {
        let faults = self.faults(pair, others, severity, field)?;
        Ok(FaultedMesh::new(pair, model, &faults)?.compute()?.curve)
    }
}

/// Which spall parameter a study varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpallParameter {
    /// Length l_s along the face width.
    Length,
    /// Width w_s along the profile.
    Width,
    /// Depth h_s.
    Depth,
    /// Start position rho_s (roll distance).
    Start,
}

impl SpallParameter {
    /// Name as used in file and study names.
    pub fn name(self) -> &'static str {
        match self {
            SpallParameter::Length => "length",
            SpallParameter::Width => "width",
            SpallParameter::Depth => "depth",
            SpallParameter::Start => "start",
        }
    }

    /// The four.
    pub const ALL: [SpallParameter; 4] = [
        SpallParameter::Length,
        SpallParameter::Width,
        SpallParameter::Depth,
        SpallParameter::Start,
    ];
}

/// The seed paper's spall (dynamics section: `l_s = 35 mm`, `w_s = 4 mm`,
/// `h_s = 1.2 mm`) on pinion tooth 0, starting at the pinion's roll distance
/// of the operating pitch point, `r_b1 tan(alpha_wt)`: the paper's
/// `x_start = 97.3 mm` is not a point of the flank (see [`Spall`]), and the
/// pitch point is the middle of the flank where pitting starts.
pub fn paper_spall(pair: &GearPair) -> Spall {
    Spall {
        gear: Which::Pinion,
        tooth: 0,
        length: 35e-3,
        width: 4e-3,
        depth: 1.2e-3,
        start: pair.pinion.base_radius * pair.working_pressure_angle.tan(),
    }
}

/// The default values \[m\] of each spall study: length 0 to 70 mm (the
/// common width), width 1 to 8 mm, depth 0.3 to 2.4 mm, start from near
/// the start of the active profile to 8 mm below the tip (in roll distance,
/// so that the 4 mm wide base spall still fits).
pub fn spall_study_values(pair: &GearPair, parameter: SpallParameter) -> Vec<f64> {
    let mm = 1e-3;
    match parameter {
        SpallParameter::Length => [10.0, 20.0, 35.0, 50.0, 70.0]
            .iter()
            .map(|v| v * mm)
            .collect(),
        SpallParameter::Width => [1.0, 2.0, 4.0, 6.0, 8.0].iter().map(|v| v * mm).collect(),
        SpallParameter::Depth => [0.3, 0.6, 1.2, 1.8, 2.4].iter().map(|v| v * mm).collect(),
        SpallParameter::Start => {
            let (lo, hi) = Spall::active_flank(pair, Which::Pinion);
            let (a, b) = (lo + 1.0 * mm, hi - 8.0 * mm);
            (0..5).map(|i| a + (b - a) * i as f64 / 4.0).collect()
        }
    }
}

/// One spall parameter study: `base` with `parameter` set to each of
/// `values` \[m\]; case values are in mm.
pub fn spall_study(
    pair: &GearPair,
    model: &MeshModel,
    base: &Spall,
    parameter: SpallParameter,
    values: &[f64],
) -> Result<FaultStudy> {
    let cases = values
        .iter()
        .map(|&v| {
            let mut s = base.clone();
            match parameter {
                SpallParameter::Length => s.length = v,
                SpallParameter::Width => s.width = v,
                SpallParameter::Depth => s.depth = v,
                SpallParameter::Start => s.start = v,
            }
            (
                format!("{} {:.2} mm", parameter.name(), v * 1e3),
                v * 1e3,
                vec![Fault::Spall(s)],
            )
        })
        .collect();
    run_cases(
        pair,
        model,
        &format!("spall_{}", parameter.name()),
        &format!("spall {}", parameter.name()),
        "mm",
        cases,
    )
}

/// The four spall studies of the seed paper around [`paper_spall`], with
/// [`spall_study_values`].
pub fn spall_studies(pair: &GearPair, model: &MeshModel) -> Result<Vec<FaultStudy>> {
    let base = paper_spall(pair);
    SpallParameter::ALL
        .iter()
        .map(|&p| spall_study(pair, model, &base, p, &spall_study_values(pair, p)))
        .collect()
}
