//! The paper's unstated or contradictory choices as named alternative
//! readings: each a set of scenario changes with the point of
//! `shared/seed/NOTES.md` it comes from, so that a claim can be recomputed
//! under every reading and a reader can tell a failure of the physics from a
//! failure of one choice (issue 23).
//!
//! The built-in scenario is the default reading. [`readings`] gives the
//! alternatives that the scenario's settings can express, [`UNAVAILABLE`]
//! the ones that need a setting geardyn does not have yet, with what it
//! would be.

use crate::{Scenario, ScenarioError};

/// One alternative reading.
#[derive(Debug, Clone, PartialEq)]
pub struct Reading {
    /// Its name (a key of `claims.json`'s `readings`).
    pub name: String,
    /// The NOTES.md section and point it reads differently.
    pub notes: &'static str,
    /// What it changes, in words.
    pub description: String,
    /// The scenario changes: dotted path and value.
    pub changes: Vec<(String, toml::Value)>,
}

impl Reading {
    /// The scenario under this reading: `scenario` with [`Reading::changes`],
    /// through the scenario's parser and checks.
    pub fn apply(&self, scenario: &Scenario) -> Result<Scenario, ScenarioError> {
        let changes: Vec<(String, Option<toml::Value>)> = self
            .changes
            .iter()
            .map(|(p, v)| (p.clone(), Some(v.clone())))
            .collect();
        scenario
            .with_fields(&changes)
            .map_err(|e| ScenarioError(format!("reading {}: {e}", self.name)))
    }

    /// The dotted paths it names.
    pub fn paths(&self) -> Vec<&str> {
        self.changes.iter().map(|(p, _)| p.as_str()).collect()
    }
}

/// Readings that need a setting geardyn does not have: name, NOTES.md
/// point, and the setting it would take.
pub const UNAVAILABLE: [(&str, &str, &str); 0] = [];

fn float(v: f64) -> toml::Value {
    toml::Value::Float(v)
}

/// The alternative readings that `scenario`'s settings express, in a fixed
/// order. The inertias are computed for the scenario's gears (a solid disc
/// and a thin ring at the pitch radius, against the default hollow cylinder
/// between the bore and the pitch radius).
pub fn readings(scenario: &Scenario) -> anyhow::Result<Vec<Reading>> {
    let pair = scenario.gear_pair()?;
    let m1 = scenario.dynamics.pinion.mass_kg;
    let m2 = scenario.dynamics.gear.mass_kg;
    let (r1, r2) = (pair.pinion.pitch_radius, pair.gear.pitch_radius);
    let inertia = |k: f64| {
        vec![
            (
                "dynamics.pinion.inertia_kg_m2".to_string(),
                float(k * m1 * r1 * r1),
            ),
            (
                "dynamics.gear.inertia_kg_m2".to_string(),
                float(k * m2 * r2 * r2),
            ),
        ]
    };
    let mut no_bearing_damping = Vec::new();
    for g in ["pinion", "gear"] {
        for d in ["y", "z"] {
            no_bearing_damping.push((
                format!("dynamics.{g}.bearing_damping_{d}_n_s_per_m"),
                float(0.0),
            ));
        }
    }
    let other_torque = match scenario.field("load.torque_on")?.as_str() {
        Some("gear") => "pinion",
        _ => "gear",
    };
    let b = scenario.dynamics.half_backlash_um;
    // The other value of a two-valued setting.
    let other = |path: &str, a: &str, b: &str| -> anyhow::Result<toml::Value> {
        let now = scenario.field(path)?;
        Ok(toml::Value::String(
            if now.as_str() == Some(a) { b } else { a }.into(),
        ))
    };
    let damping_k = other("dynamics.mesh_damping_stiffness", "min", "mean")?;
    let damping_acts = other("dynamics.mesh_damping_acts", "in_contact", "always")?;
    let hertz_line = other("stiffness.hertz_contact_line", "axial", "inclined")?;
    let crack_ref = scenario.field("faults.crack_percentage_reference")?;
    // The reference area of each choice for this pair, and the percentage
    // at which the Case 6 shape (the fine sweep's and the evolution's)
    // leaves the tooth under it.
    let pair = scenario.gear_pair()?;
    let geardyn::faults::FaultGrowth::CrackPercentage(case6) =
        geardyn::faults::FaultGrowth::paper_crack()
    else {
        unreachable!("the paper's crack growth is a crack")
    };
    let crack_reading = |name: &str, value: &str, area: &str| -> Option<Reading> {
        // The setting's value as the scenario file names it (serde).
        let reference: geardyn::faults::CrackReference =
            serde_json::from_value(serde_json::Value::String(value.into()))
                .expect("a crack_percentage_reference name");
        let c = case6.clone().with_reference(reference);
        (crack_ref.as_str() != Some(value)).then(|| Reading {
            name: name.into(),
            notes: "Faults: the crack percentages of Table 2 point to a reference area of about 680 mm^2",
            description: format!(
                "the crack percentage referred to {area}: {:.0} mm^2 for this pair (Case 6's shape leaves the tooth at {:.1} %; larger percentages are left out)",
                c.areas(&pair).1 * 1e6,
                c.max_percentage(&pair)
            ),
            changes: vec![(
                "faults.crack_percentage_reference".into(),
                toml::Value::String(value.into()),
            )],
        })
    };
    let mut all = vec![
        Reading {
            name: "torque_on_other_gear".into(),
            notes: "Dynamics: Table 1 lists 3500 N m for both gears; the FE section loads the driven gear",
            description: format!("the torque {} N m on the {other_torque}", scenario.load.torque_nm),
            changes: vec![("load.torque_on".into(), toml::Value::String(other_torque.into()))],
        },
        Reading {
            name: "backlash_40um_full".into(),
            notes: "Dynamics: Table 3 \"Backlash b = 40 um\"; the symbol b is the half backlash in the text",
            description: format!("the backlash value as the full backlash: half backlash {} um", b / 2.0),
            changes: vec![("dynamics.half_backlash_um".into(), float(b / 2.0))],
        },
        Reading {
            name: "te_not_projected".into(),
            notes: "Dynamics: delta(t) = v . q - e(t) cos beta_b-type term",
            description: "the transmission error e(t) in delta as it is, not times cos beta_b".into(),
            changes: vec![("dynamics.te_projection".into(), toml::Value::String("none".into()))],
        },
        Reading {
            name: "inertia_solid_disc".into(),
            notes: "Dynamics: inertias are not given; Table 3 gives masses only",
            description: "each gear a solid disc of its mass at its pitch radius, I = m r^2 / 2".into(),
            changes: inertia(0.5),
        },
        Reading {
            name: "inertia_ring".into(),
            notes: "Dynamics: inertias are not given; Table 3 gives masses only",
            description: "each gear's mass on its pitch circle, I = m r^2 (the upper bound)".into(),
            changes: inertia(1.0),
        },
        Reading {
            name: "no_bearing_damping".into(),
            notes: "Dynamics: the paper's damping is the mesh damping; its bearing damping values may be a different model's",
            description: "the bearings undamped, the mesh damping alone".into(),
            changes: no_bearing_damping,
        },
        Reading {
            name: "no_axial_correction".into(),
            notes: "Mesh stiffness: \"K = k cos^2 beta_b\" is the paper's axial-force correction",
            description: "the slices' stiffness without the cos^2 beta_b factor".into(),
            changes: vec![("stiffness.axial_correction".into(), toml::Value::Boolean(false))],
        },
        Reading {
            name: "coupled_stiffness".into(),
            notes: "Mesh stiffness: the potential-energy model against finite elements",
            description: "geardyn's coupled mesh stiffness model (checked against FE) in place of the paper's".into(),
            changes: vec![("stiffness.model".into(), toml::Value::String("coupled".into()))],
        },
        Reading {
            name: "mesh_damping_on_min_stiffness".into(),
            notes: "Dynamics: the mesh-damping formula c_m = 2 xi sqrt(k m_e) names no stiffness",
            description: format!("c_m = 2 xi sqrt(k_ref m_e) with k_ref the {} stiffness", damping_k.as_str().unwrap_or("")),
            changes: vec![("dynamics.mesh_damping_stiffness".into(), damping_k)],
        },
        Reading {
            name: "mesh_damping_in_contact_only".into(),
            notes: "Dynamics: F = k(t) f(delta) + c_m delta_dot (the text writes k delta)",
            description: format!("the mesh damping acting {} (the vector field then jumps at contact; exponents omit the saltation term)", damping_acts.as_str().unwrap_or("").replace('_', " ")),
            changes: vec![("dynamics.mesh_damping_acts".into(), damping_acts)],
        },
        Reading {
            name: "hertz_without_cos_beta_b".into(),
            notes: "Mesh stiffness: per-slice Hertz stiffness pi E dy / (4 (1 - nu^2) cos beta_b)",
            description: format!("the paper model's Hertz term with the slice's contact line {}", if hertz_line.as_str() == Some("axial") { "dy (no 1 / cos beta_b)" } else { "dy / cos beta_b" }),
            changes: vec![("stiffness.hertz_contact_line".into(), hertz_line)],
        },
        Reading {
            name: "contact_on_75mm".into(),
            notes: "Geometry: the contact ratio 2.53 is computed on the pinion's 75 mm",
            description: "contact over the pinion's face width (the gear's set to it)".into(),
            changes: vec![(
                "pair.gear.face_width_mm".into(),
                float(scenario.pair.pinion.face_width_mm),
            )],
        },
    ];
    all.extend(crack_reading(
        "crack_pct_of_half_section",
        "half_section",
        "the half-section B h_c at the crack start (face width times the half-thickness)",
    ));
    all.extend(crack_reading(
        "crack_pct_of_root_section",
        "root_section",
        "the whole root section 2 B h_c at the crack start",
    ));
    Ok(all)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The leaf values of a scenario by dotted path.
    fn leaves(s: &Scenario) -> std::collections::BTreeMap<String, toml::Value> {
        s.field_paths()
            .into_iter()
            .map(|p| {
                let v = s.field(&p).unwrap();
                (p, v)
            })
            .collect()
    }

    #[test]
    fn each_reading_changes_exactly_the_fields_it_names() {
        let base = Scenario::builtin();
        let before = leaves(&base);
        let rs = readings(&base).unwrap();
        assert!(rs.len() >= 14);
        let mut names = std::collections::BTreeSet::new();
        for r in &rs {
            assert!(names.insert(r.name.as_str()), "{} twice", r.name);
            let s = r.apply(&base).unwrap();
            let after = leaves(&s);
            let mut changed: Vec<&str> = after
                .iter()
                .filter(|(k, v)| before.get(*k) != Some(*v))
                .map(|(k, _)| k.as_str())
                .collect();
            changed.extend(
                before
                    .keys()
                    .filter(|k| !after.contains_key(*k))
                    .map(|k| k.as_str()),
            );
            changed.sort_unstable();
            let mut named = r.paths();
            named.sort_unstable();
            assert_eq!(changed, named, "{}", r.name);
            // And each to the value it states.
            for (p, v) in &r.changes {
                assert_eq!(&after[p], v, "{} {p}", r.name);
            }
        }
        for (n, _, _) in UNAVAILABLE {
            assert!(!names.contains(n), "{n} is both available and not");
        }
    }

    #[test]
    fn the_inertia_readings_bound_the_default_inertia() {
        // The default hollow cylinder m (r^2 + r_bore^2) / 2 lies between the
        // solid disc m r^2 / 2 and the ring m r^2 at the pitch radius.
        let base = Scenario::builtin();
        let pair = base.gear_pair().unwrap();
        let default_model = base
            .dynamics_model(
                &pair,
                &crate::run::mesh_stiffness(&base, &[]).unwrap(),
                3000.0,
            )
            .unwrap();
        let i_default = default_model.params().pinion_inertia;
        let rs = readings(&base).unwrap();
        let get = |n: &str| -> f64 {
            let r = rs.iter().find(|r| r.name == n).unwrap();
            r.changes[0].1.as_float().unwrap()
        };
        let (disc, ring) = (get("inertia_solid_disc"), get("inertia_ring"));
        assert!(
            disc < i_default && i_default < ring,
            "{disc} {i_default} {ring}"
        );
        let r = pair.pinion.pitch_radius;
        assert!((ring - base.dynamics.pinion.mass_kg * r * r).abs() < 1e-12);
    }
}
