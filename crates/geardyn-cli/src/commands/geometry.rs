//! `geardyn geometry`: the derived geometry of the scenario's gear pair, as a
//! readable table or as JSON.

use anyhow::Result;
use geardyn::geometry::GearPair;

pub use geardyn_scenario::run::geometry_json as to_json;

/// The geometry as a readable table.
pub fn to_table(pair: &GearPair) -> String {
    let mut s = String::new();
    let (p, g) = (&pair.pinion, &pair.gear);
    let mm = |v: f64| format!("{:>10.4}", v * 1e3);
    let row = |s: &mut String, name: &str, a: String, b: String| {
        s.push_str(&format!("  {name:<38} {a:>12} {b:>12}\n"));
    };
    s.push_str("Gear pair (ISO 21771), transverse section unless noted\n");
    s.push_str(&format!("  {:<38} {:>12} {:>12}\n", "", "pinion", "gear"));
    row(&mut s, "teeth z", p.teeth.to_string(), g.teeth.to_string());
    row(
        &mut s,
        "face width b [mm]",
        mm(p.face_width),
        mm(g.face_width),
    );
    row(
        &mut s,
        "profile shift x",
        format!("{:.4}", p.profile_shift),
        format!("{:.4}", g.profile_shift),
    );
    row(
        &mut s,
        "pitch radius r [mm]",
        mm(p.pitch_radius),
        mm(g.pitch_radius),
    );
    row(
        &mut s,
        "base radius r_b [mm]",
        mm(p.base_radius),
        mm(g.base_radius),
    );
    row(
        &mut s,
        "tip radius r_a [mm]",
        mm(p.tip_radius),
        mm(g.tip_radius),
    );
    row(
        &mut s,
        "root radius r_f [mm]",
        mm(p.root_radius),
        mm(g.root_radius),
    );
    row(
        &mut s,
        "form radius r_F (start of involute) [mm]",
        mm(p.form_radius),
        mm(g.form_radius),
    );
    row(
        &mut s,
        "start of active profile r_SAP [mm]",
        mm(p.sap_radius),
        mm(g.sap_radius),
    );
    row(
        &mut s,
        "end of active profile r_EAP [mm]",
        mm(p.eap_radius),
        mm(g.eap_radius),
    );
    row(
        &mut s,
        "bore radius [mm]",
        mm(p.bore_radius),
        mm(g.bore_radius),
    );
    row(
        &mut s,
        "tooth thickness on r, s_t [mm]",
        mm(p.pitch_thickness),
        mm(g.pitch_thickness),
    );
    row(
        &mut s,
        "tooth thickness on r_a, s_at [mm]",
        mm(p.tip_thickness),
        mm(g.tip_thickness),
    );
    row(
        &mut s,
        "root half angle theta_f [deg]",
        format!("{:.4}", p.root_half_angle.to_degrees()),
        format!("{:.4}", g.root_half_angle.to_degrees()),
    );
    s.push('\n');
    let one =
        |s: &mut String, name: &str, v: String| s.push_str(&format!("  {name:<38} {v:>12}\n"));
    one(
        &mut s,
        "transverse module m_t [mm]",
        mm(pair.transverse_module),
    );
    one(
        &mut s,
        "transverse pressure angle alpha_t [deg]",
        format!("{:.4}", pair.transverse_pressure_angle.to_degrees()),
    );
    one(
        &mut s,
        "working pressure angle alpha_wt [deg]",
        format!("{:.4}", pair.working_pressure_angle.to_degrees()),
    );
    one(
        &mut s,
        "base helix angle beta_b [deg]",
        format!("{:.4}", pair.base_helix_angle.to_degrees()),
    );
    one(
        &mut s,
        "transverse base pitch p_bt [mm]",
        mm(pair.transverse_base_pitch),
    );
    one(
        &mut s,
        "normal base pitch p_bn [mm]",
        mm(pair.normal_base_pitch),
    );
    one(&mut s, "centre distance a_w [mm]", mm(pair.center_distance));
    one(
        &mut s,
        "path of contact g_alpha [mm]",
        mm(pair.path_of_contact),
    );
    one(
        &mut s,
        "cutter tip radius, normal [mm]",
        mm(pair.rack_tip_radius_normal),
    );
    one(
        &mut s,
        "  largest possible (full round) [mm]",
        mm(pair.rack_tip_radius_max),
    );
    let c = &pair.contact_ratios;
    one(
        &mut s,
        "transverse contact ratio eps_alpha",
        format!("{:.4}", c.transverse),
    );
    one(
        &mut s,
        "overlap ratio eps_beta (common width)",
        format!("{:.4}", c.overlap),
    );
    one(
        &mut s,
        "total contact ratio eps_gamma",
        format!("{:.4}", c.total),
    );
    one(
        &mut s,
        "  eps_gamma on the pinion's width",
        format!("{:.4}", c.total_pinion_width),
    );
    for w in &pair.warnings {
        s.push_str(&format!("warning: {w}\n"));
    }
    s
}

/// Prints the geometry of `pair`.
pub fn run(pair: &GearPair, json: bool) -> Result<()> {
    if json {
        println!("{}", serde_json::to_string_pretty(&to_json(pair))?);
    } else {
        print!("{}", to_table(pair));
    }
    Ok(())
}
