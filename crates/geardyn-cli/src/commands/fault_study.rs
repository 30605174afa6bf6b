//! `geardyn fault-study crack|spall --out DIR`: the seed paper's fault
//! studies on the mesh stiffness, as curves (CSV), plots (PNG, SVG) and
//! `summary.json`.
//!
//! - `crack`: the six cases of Table 2 (`crack_cases_*`) and the fine sweep
//!   of crack percentage 0..78 % in steps of 2 % (`crack_percentage_*`,
//!   the Case 6 shape scaled).
//! - `spall`: the four spall parameter studies around the paper's spall
//!   (`spall_length_*`, `spall_width_*`, `spall_depth_*`, `spall_start_*`).
//!
//! Per study: `<name>_stiffness.csv` (K of the healthy pair and of every
//! case [N/m] at each pinion angle), `<name>_reduction.csv` (P [%]),
//! plots `<name>_stiffness` and `<name>_reduction` over the affected
//! angles. `summary.json` lists per case `crack_percentage` (cracks),
//! `max_reduction_pct`, `max_reduction_angle_rad` (pinion angle in
//! `[0, 2 pi)`; pinion tooth 0's front face enters contact at 0), the
//! affected range, and the definitions used. The gear pair and the
//! stiffness settings come from the scenario; its `[[fault]]` tables are
//! not used (the studies define their faults).

use std::f64::consts::{PI, TAU};
use std::path::Path;

use anyhow::Result;
use geardyn::faults::{
    crack_cases_study, crack_percentage_sweep, paper_spall, spall_studies, Crack, Fault,
    FaultGrowth, FaultStudy, Spall,
};
use geardyn::geometry::{GearPair, Which};
use geardyn::profile::ToothProfile;
use geardyn::stiffness::MeshModel;
use serde_json::{json, Value};

use crate::output::{num, write_atomic, Csv};
use crate::plot::{Figure, Series};
use crate::scenario::Scenario;

/// Which family of studies to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StudyKind {
    /// Table 2's crack cases and the crack percentage sweep.
    Crack,
    /// The four spall parameter studies.
    Spall,
}

/// P below this [%] counts as unaffected in the summary's affected range
/// (well above the rounding of K, well below any fault effect shown).
const AFFECTED_THRESHOLD_PCT: f64 = 1e-6;

/// Runs the studies of `kind` on the scenario's pair and writes to `out`.
pub fn run(scenario: &Scenario, kind: StudyKind, out: &Path) -> Result<()> {
    let pair = scenario.gear_pair()?;
    let params = scenario.stiffness.params();
    let model = MeshModel::new(&pair, &params)?;
    let studies = match kind {
        StudyKind::Crack => {
            // 0 to 78 % in steps of 2 (Table 2's range), below the
            // percentage at which the Case 6 shape leaves the tooth under
            // the scenario's reference area (the root section reaches it
            // near 74 %).
            let FaultGrowth::CrackPercentage(case6) = FaultGrowth::paper_crack() else {
                unreachable!("the paper's crack growth is a crack")
            };
            let limit = case6
                .with_reference(scenario.fault_settings.crack_percentage_reference)
                .max_percentage(&pair);
            let percentages: Vec<f64> = (0..=39)
                .map(|i| 2.0 * i as f64)
                .filter(|p| *p < limit)
                .collect();
            vec![
                crack_cases_study(
                    &pair,
                    &model,
                    scenario.fault_settings.crack_percentage_reference,
                )?,
                crack_percentage_sweep(
                    &pair,
                    &model,
                    &percentages,
                    scenario.fault_settings.crack_percentage_reference,
                )?,
            ]
        }
        StudyKind::Spall => spall_studies(&pair, &model)?,
    };
    let mut summary_studies = Vec::new();
    for s in &studies {
        write_study(s, out)?;
        summary_studies.push(study_json(&pair, s));
    }
    let summary = json!({
        "study": match kind { StudyKind::Crack => "crack", StudyKind::Spall => "spall" },
        "stiffness_params": params,
        "definitions": definitions(&pair, kind),
        "studies": summary_studies,
    });
    write_atomic(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    for s in &studies {
        let worst = s
            .cases
            .iter()
            .max_by(|a, b| a.reduction.max_percent.total_cmp(&b.reduction.max_percent));
        if let Some(c) = worst {
            eprintln!(
                "{}: {} cases; largest reduction {:.3} % ({}) at {:.4} rad",
                s.name,
                s.cases.len(),
                c.reduction.max_percent,
                c.label,
                c.reduction.max_angle
            );
        }
    }
    eprintln!("wrote {}", out.display());
    Ok(())
}

fn definitions(pair: &GearPair, kind: StudyKind) -> Value {
    match kind {
        StudyKind::Crack => {
            let p = ToothProfile::new(pair, Which::Pinion);
            let (h_c, y0) = Crack::start(&p);
            json!({
                "crack_start": "root point of the loaded flank (fillet meets root circle)",
                "crack_start_half_thickness_mm": h_c * 1e3,
                "crack_start_height_mm": y0 * 1e3,
                "crack_percentage": "100 * int q(z) dz / (B h_c / sin(nu)), B the cracked gear's face width",
                "through_crack_profile": "q(z) = q0 + (qe - q0) (z / B)^2",
                "crack_percentage_sweep": "Case 6 (q0 : qe = 12 : 6 mm, 60 deg) with both depths scaled",
            })
        }
        StudyKind::Spall => {
            let (lo, hi) = Spall::active_flank(pair, Which::Pinion);
            let base = paper_spall(pair);
            json!({
                "start_mm": "roll distance of the spall's lower edge from the base-circle tangent point",
                "width_mm": "arc length along the involute",
                "length_mm": "along the face width, centred on its centre line",
                "depth_mm": "perpendicular to the tooth centre line",
                "pinion_active_flank_start_mm": lo * 1e3,
                "pinion_active_flank_end_mm": hi * 1e3,
                "base_spall": {
                    "length_mm": base.length * 1e3,
                    "width_mm": base.width * 1e3,
                    "depth_mm": base.depth * 1e3,
                    "start_mm": base.start * 1e3,
                    "start_note": "the pinion's roll distance of the operating pitch point; the paper's x_start = 97.3 mm is not on the flank",
                },
            })
        }
    }
}

fn fault_json(f: &Fault) -> Value {
    serde_json::to_value(f).unwrap_or(Value::Null)
}

fn study_json(pair: &GearPair, s: &FaultStudy) -> Value {
    let cases: Vec<Value> = s
        .cases
        .iter()
        .map(|c| {
            let affected = c.reduction.affected(AFFECTED_THRESHOLD_PCT);
            let mut v = json!({
                "label": c.label,
                "value": c.value,
                "max_reduction_pct": c.reduction.max_percent,
                "max_reduction_angle_rad": c.reduction.max_angle,
                "affected_angle_span_rad": affected.map(|a| a.2),
                "faults_si": c.faults.iter().map(fault_json).collect::<Vec<_>>(),
            });
            if let Some(p) = c.crack_percentage {
                v["crack_percentage"] = json!(p);
                if let Some(Fault::Crack(k)) = c.faults.first() {
                    let (area, reference) = k.areas(pair);
                    v["cracked_area_mm2"] = json!(area * 1e6);
                    v["reference_area_mm2"] = json!(reference * 1e6);
                }
            }
            v
        })
        .collect();
    json!({
        "name": s.name,
        "parameter": s.parameter,
        "unit": s.unit,
        "cases": cases,
    })
}

/// Angle `theta` [rad] wrapped to `[-pi, pi)`, so that tooth 0's contact
/// window (which starts before 0: its back face engages first) is one piece.
fn wrapped(theta: f64) -> f64 {
    if theta >= PI {
        theta - TAU
    } else {
        theta
    }
}

fn write_study(s: &FaultStudy, out: &Path) -> Result<()> {
    let n = s.healthy.len();
    let mut head = vec![
        "pinion_angle_rad".to_string(),
        "healthy_n_per_m".to_string(),
    ];
    let col = |c: &geardyn::faults::StudyCase| c.label.replace([' ', '.'], "_").replace('%', "pct");
    head.extend(s.cases.iter().map(|c| format!("{}_n_per_m", col(c))));
    let refs: Vec<&str> = head.iter().map(String::as_str).collect();
    let mut k_csv = Csv::new(&refs);
    let mut head_p = vec!["pinion_angle_rad".to_string()];
    head_p.extend(s.cases.iter().map(|c| format!("{}_reduction_pct", col(c))));
    let refs_p: Vec<&str> = head_p.iter().map(String::as_str).collect();
    let mut p_csv = Csv::new(&refs_p);
    for i in 0..n {
        let mut row = vec![num(s.healthy.angle(i)), num(s.healthy.values[i])];
        row.extend(s.cases.iter().map(|c| num(c.stiffness.values[i])));
        k_csv.row(&row);
        let mut row_p = vec![num(s.healthy.angle(i))];
        row_p.extend(s.cases.iter().map(|c| num(c.reduction.percent[i])));
        p_csv.row(&row_p);
    }
    k_csv.write(&out.join(format!("{}_stiffness.csv", s.name)))?;
    p_csv.write(&out.join(format!("{}_reduction.csv", s.name)))?;

    // Plot range: the affected angles of all cases (wrapped), padded.
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for c in &s.cases {
        for (i, &p) in c.reduction.percent.iter().enumerate() {
            if p.abs() > AFFECTED_THRESHOLD_PCT {
                let x = wrapped(s.healthy.angle(i));
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
    }
    let mesh = TAU / s.healthy.pinion_teeth as f64;
    if !lo.is_finite() || lo >= hi {
        (lo, hi) = (-mesh, 2.0 * mesh);
    }
    let (lo, hi) = (lo - 0.25 * mesh, hi + 0.25 * mesh);
    let curve = |v: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
        let mut pts: Vec<(f64, f64)> = (0..n)
            .map(|i| (wrapped(s.healthy.angle(i)), v(i)))
            .filter(|(x, _)| *x >= lo && *x <= hi)
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        pts
    };
    let mut fk = Figure::new(format!("Mesh stiffness: {}", s.parameter))
        .x_label("pinion angle [rad]")
        .y_label("mesh stiffness K [10^9 N/m]")
        .x_range(lo, hi)
        .series(Series::line(
            "healthy",
            curve(&|i| s.healthy.values[i] * 1e-9),
        ));
    let mut fp = Figure::new(format!("Stiffness reduction P: {}", s.parameter))
        .x_label("pinion angle [rad]")
        .y_label("P = (k0 - kc) / k0 [%]")
        .x_range(lo, hi);
    // Many cases (the percentage sweep): plot every fourth and the last.
    let step = if s.cases.len() > 10 { 4 } else { 1 };
    for (j, c) in s.cases.iter().enumerate() {
        if j % step != 0 && j + 1 != s.cases.len() {
            continue;
        }
        fk.push(Series::line(
            c.label.clone(),
            curve(&|i| c.stiffness.values[i] * 1e-9),
        ));
        fp.push(Series::line(
            c.label.clone(),
            curve(&|i| c.reduction.percent[i]),
        ));
    }
    fk.save(out.join(format!("{}_stiffness", s.name)))?;
    fp.save(out.join(format!("{}_reduction", s.name)))?;
    if s.name == "crack_percentage" {
        let pts: Vec<(f64, f64)> = s
            .cases
            .iter()
            .map(|c| {
                (
                    c.crack_percentage.unwrap_or(c.value),
                    c.reduction.max_percent,
                )
            })
            .collect();
        Figure::new("Largest stiffness reduction against crack percentage")
            .x_label("crack percentage [%]")
            .y_label("max P [%]")
            .series(Series::line("max P over the revolution", pts))
            .save(out.join("crack_percentage_max_reduction"))?;
    }
    Ok(())
}

/// `geardyn stiffness` with faults: the scenario's `[[fault]]` tables and
/// the `--crack` / `--spall` flag values. Without any fault this is
/// [`crate::commands::stiffness::run`]. With faults it writes
/// `stiffness.csv` (the shared table, with the healthy K and the
/// reduction P), `summary.json`
/// (the faults, crack percentages, mean K of both, largest P and where)
/// and the plot `stiffness_faults` (K of both over the affected angles).
pub fn run_stiffness(
    scenario: &Scenario,
    crack_flags: &[String],
    spall_flags: &[String],
    out: &Path,
) -> Result<()> {
    let faults = crate::faults::from_scenario_and_flags(scenario, crack_flags, spall_flags)?;
    if scenario.stiffness.model == geardyn::stiffness::StiffnessModel::Coupled {
        return crate::commands::stiffness_coupled::run(scenario, &faults, out);
    }
    if faults.is_empty() {
        return crate::commands::stiffness::run(scenario, out);
    }

    let run = geardyn_scenario::run::stiffness(scenario, &faults)?;
    let healthy = run
        .healthy
        .clone()
        .expect("a run with faults has the healthy stiffness");
    let faulty = &run;
    let reduction = geardyn::faults::StiffnessReduction::new(&healthy, &faulty.curve)?;
    crate::commands::stiffness::write_table(&run, out)?;
    // The shared summary: the same keys for both models, with and without
    // faults (the fault list and the largest reduction among them).
    write_atomic(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&run.summary)?.as_bytes(),
    )?;
    let pts = |v: &[f64]| -> Vec<(f64, f64)> {
        (0..v.len())
            .map(|i| (healthy.angle(i), v[i] * 1e-9))
            .collect()
    };
    Figure::new("Mesh stiffness with faults over one pinion revolution")
        .x_label("pinion angle [rad]")
        .y_label("mesh stiffness K [10^9 N/m]")
        .x_range(0.0, TAU)
        .series(Series::line("healthy", pts(&healthy.values)))
        .series(Series::line("with faults", pts(&faulty.curve.values)))
        .save(out.join("stiffness_faults"))?;
    eprintln!(
        "K with {} fault(s): mean {:.4e} N/m (healthy {:.4e}); largest reduction {:.3} % at {:.4} rad; wrote {}",
        faults.len(),
        faulty.curve.mean(),
        healthy.mean(),
        reduction.max_percent,
        reduction.max_angle,
        out.display()
    );
    Ok(())
}
