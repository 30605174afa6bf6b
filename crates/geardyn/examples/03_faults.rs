//! The seed paper's fault studies on the mesh stiffness: crack percentages
//! of Table 2, the largest stiffness reduction of each crack case, and the
//! spall parameter studies' largest reduction and affected range.
//!
//! `cargo run -p geardyn --release --example 03_faults`

use std::time::Instant;

use geardyn::faults::{
    crack_cases_study, paper_spall, spall_studies, Crack, CrackReference, Spall,
};
use geardyn::geometry::{GearPair, Which};
use geardyn::profile::ToothProfile;
use geardyn::stiffness::{MeshModel, StiffnessParams};

fn main() -> geardyn::Result<()> {
    let pair = GearPair::seed_paper();
    let params = StiffnessParams::default();
    let model = MeshModel::new(&pair, &params)?;
    let profile = ToothProfile::new(&pair, Which::Pinion);
    let (h_c, y0) = Crack::start(&profile);
    println!(
        "pinion: crack start h_c = {:.3} mm at y_0 = {:.3} mm; y_form = {:.3} mm, h(y_form) = {:.3} mm",
        h_c * 1e3,
        y0 * 1e3,
        profile.y_form() * 1e3,
        profile.half_thickness(profile.y_form()) * 1e3
    );
    let (lo, hi) = Spall::active_flank(&pair, Which::Pinion);
    println!(
        "pinion active flank roll distance {:.3}..{:.3} mm; spall start (pitch point) {:.3} mm",
        lo * 1e3,
        hi * 1e3,
        paper_spall(&pair).start * 1e3
    );
    let t = Instant::now();
    let study = crack_cases_study(&pair, &model, CrackReference::CentreLine)?;
    println!("crack cases: {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
    for c in &study.cases {
        let (area, reference) = match &c.faults[0] {
            geardyn::faults::Fault::Crack(k) => k.areas(&pair),
            _ => (0.0, 1.0),
        };
        println!(
            "{}: cracked area {:.1} mm^2 / reference {:.1} mm^2 = {:.1} %; max P {:.3} % at {:.4} rad",
            c.label,
            area * 1e6,
            reference * 1e6,
            c.crack_percentage.unwrap_or(0.0),
            c.reduction.max_percent,
            c.reduction.max_angle
        );
    }
    for s in spall_studies(&pair, &model)? {
        for c in &s.cases {
            let aff = c.reduction.affected(0.01);
            println!(
                "{}: max P {:.3} % at {:.4} rad; affected (P > 0.01 %) {:?}",
                c.label, c.reduction.max_percent, c.reduction.max_angle, aff
            );
        }
    }
    Ok(())
}
