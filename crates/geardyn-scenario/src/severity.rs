//! Severity studies: every condition indicator against a fault's size at
//! one speed (the library's [`severity_study`]), with the growing crack or
//! spall of [`SeverityModel`] (the scenario's own shape if it has one, else
//! the paper's) or the synthetic stand-in, the severities swept, and the
//! exact Table 2 crack geometries studied apart. `geardyn indicators` and the
//! Python `geardyn.severity_study` both run [`run`].

use anyhow::Result;
use geardyn::geometry::GearPair;
use geardyn::indicators::MeasurementNoise;
use geardyn::severity::{
    severity_study, synthetic_tooth_fault, SeverityStudy, SeverityStudyConfig,
};
use geardyn::stiffness::MeshStiffness;

use crate::faults::{from_scenario_and_flags, Growing, SeverityModel};
use crate::run::mesh_stiffness;
use crate::scenario::{Scenario, ScenarioError};

/// Which fault grows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FaultKind {
    /// Root crack on one pinion tooth; severity the crack percentage [%].
    Crack,
    /// Spall on one pinion tooth; severity the spall length [mm].
    Spall,
    /// The synthetic stand-in; severity the fraction of stiffness lost in
    /// one tooth's contact window [-].
    Synthetic,
}

impl FaultKind {
    /// Name used in file contents.
    pub fn name(self) -> &'static str {
        self.growing().map_or("synthetic", Growing::name)
    }

    /// The growing fault of the faults module, `None` for the synthetic one.
    pub fn growing(self) -> Option<Growing> {
        match self {
            FaultKind::Crack => Some(Growing::Crack),
            FaultKind::Spall => Some(Growing::Spall),
            FaultKind::Synthetic => None,
        }
    }

    /// Column name of the severity, with its unit.
    pub fn severity_column(self) -> &'static str {
        self.growing()
            .map_or("synthetic_stiffness_loss_fraction", Growing::field)
    }

    /// Axis label of the severity.
    pub fn severity_axis(self) -> &'static str {
        self.growing().map_or(
            "SYNTHETIC fault: stiffness loss in one tooth's window [-]",
            Growing::axis,
        )
    }

    /// The severities swept, with `named` (exact geometries at their own
    /// severities, e.g. Table 2's crack cases) merged in:
    ///
    /// - crack: 0..78 % in steps of 6 %, and the named cases;
    /// - spall: length 0..70 mm in steps of 5 mm;
    /// - synthetic: 0..0.5 in steps of 0.05.
    pub fn severities(self, named: &[f64]) -> Vec<f64> {
        let sweep = |n: usize, step: f64| (0..=n).map(move |i| i as f64 * step);
        let mut s: Vec<f64> = match self {
            FaultKind::Crack => sweep(13, 6.0).chain(named.iter().copied()).collect(),
            FaultKind::Spall => sweep(14, 5.0).chain(named.iter().copied()).collect(),
            FaultKind::Synthetic => sweep(10, 0.05)
                .map(|v| (v * 100.0).round() / 100.0)
                .collect(),
        };
        s.sort_by(f64::total_cmp);
        s.dedup();
        s
    }
}

/// Type of a fault model: severity -> faulty stiffness.
pub type FaultModel<'a> = Box<dyn Fn(f64) -> geardyn::Result<MeshStiffness> + Sync + 'a>;

/// The fault model of `kind` for `scenario` (whose healthy stiffness is
/// `healthy`), the severities of the sweep (one fault shape throughout),
/// a description of the fault, and the severities of exact named
/// geometries the model also knows (Table 2's crack cases), studied apart
/// because their shapes differ from the sweep's.
pub fn fault_model<'a>(
    kind: FaultKind,
    scenario: &Scenario,
    pair: &GearPair,
    healthy: &'a MeshStiffness,
) -> Result<(FaultModel<'a>, Vec<f64>, String, Vec<f64>)> {
    let Some(growing) = kind.growing() else {
        // One tooth is in contact for eps_gamma mesh periods.
        let window = pair.contact_ratios.total;
        return Ok((
            Box::new(move |s| synthetic_tooth_fault(healthy, s, window)),
            kind.severities(&[]),
            label(kind),
            Vec::new(),
        ));
    };
    let sev = SeverityModel::new(scenario, scenario_faults(scenario)?, growing)?;
    let named: Vec<f64> = sev.named_severities().iter().map(|(v, _)| *v).collect();
    // A crack percentage its shape cannot take under the scenario's
    // reference area (the tip would leave the tooth: the root section's
    // 2 B h_c puts 78 % past it) is left out of the sweep.
    let cap = match growing {
        Growing::Crack => sev.max_severity(),
        Growing::Spall => f64::INFINITY,
    };
    let severities: Vec<f64> = kind
        .severities(&[])
        .into_iter()
        .filter(|v| *v < cap)
        .collect();
    for &v in &severities {
        sev.check(v)?;
    }
    let description = format!("{} fault: {}", kind.name(), sev.description);
    Ok((
        Box::new(move |s| sev.stiffness(s)),
        severities,
        description,
        named,
    ))
}

fn scenario_faults(scenario: &Scenario) -> Result<Vec<geardyn::faults::Fault>> {
    Ok(from_scenario_and_flags(scenario, &[], &[])?)
}

/// The label of a fault kind in outputs.
pub fn label(kind: FaultKind) -> String {
    match kind {
        FaultKind::Synthetic => "SYNTHETIC stand-in fault (not a crack or spall model)".to_string(),
        k => format!("{} fault", k.name()),
    }
}

impl FaultKind {
    /// `crack`, `spall` or `synthetic`.
    pub fn parse(name: &str) -> Result<FaultKind, ScenarioError> {
        match name {
            "crack" => Ok(FaultKind::Crack),
            "spall" => Ok(FaultKind::Spall),
            "synthetic" => Ok(FaultKind::Synthetic),
            _ => Err(ScenarioError(format!(
                "invalid fault kind {name:?}: must be \"crack\", \"spall\" or \"synthetic\""
            ))),
        }
    }
}

/// A severity study's results.
#[derive(Debug, Clone)]
pub struct SeverityRun {
    /// The study over the sweep's severities.
    pub study: SeverityStudy,
    /// What the fault is, in words.
    pub description: String,
    /// Table 2's exact crack geometries beside healthy (when the crack is
    /// the paper's default and the default severities are swept).
    pub named: Option<SeverityStudy>,
}

/// The severity study of `kind` at `speed_rpm` on `scenario`, with
/// measurement noise of `snr_db` (seeded by `seed`) when given, over
/// `severities` (field units) or the kind's default sweep.
pub fn run(
    scenario: &Scenario,
    kind: FaultKind,
    speed_rpm: f64,
    snr_db: Option<f64>,
    seed: u64,
    severities: Option<&[f64]>,
) -> Result<SeverityRun> {
    if !(speed_rpm.is_finite() && speed_rpm > 0.0) {
        return Err(ScenarioError(format!(
            "invalid speed {speed_rpm} rpm: must be a positive number of rpm"
        ))
        .into());
    }
    let pair = scenario.gear_pair()?;
    let teeth = pair.pinion.teeth as usize;
    scenario.indicators.validate(teeth).map_err(|e| {
        ScenarioError(format!(
            "scenario [indicators] for the pinion's {teeth} teeth: {e}"
        ))
    })?;
    crate::limits::check_speeds(scenario, &pair, &[speed_rpm])?;
    let healthy = mesh_stiffness(scenario, &[])?;
    let (fault, default_severities, description, named) =
        fault_model(kind, scenario, &pair, &healthy)?;
    let severities_given = severities.is_some();
    let severities: Vec<f64> = match severities {
        Some(s) => s.to_vec(),
        None => default_severities,
    };
    let mut config = SeverityStudyConfig::new(speed_rpm);
    config.metrics = scenario.indicators;
    config.fit = scenario.fit_kind();
    config.simulation = scenario.solver.simulation_params();
    config.noise = match snr_db {
        None => None,
        Some(snr) => Some(MeasurementNoise::new(snr, seed)?),
    };
    let dynamics = scenario.dynamics_params(&pair);
    let study = severity_study(&dynamics, &healthy, &fault, &severities, &config)?;
    let named = if named.is_empty() || severities_given {
        None
    } else {
        let mut cases = vec![0.0];
        cases.extend(named);
        Some(severity_study(
            &dynamics, &healthy, &fault, &cases, &config,
        )?)
    };
    Ok(SeverityRun {
        study,
        description,
        named,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::BUILTIN_TOML;
    use geardyn::indicators::{GearMetricOptions, ShaftOrders};

    #[test]
    fn severities_merge_the_named_cases_into_the_sweep_in_order() {
        let s = FaultKind::Crack.severities(&[9.7, 80.7, 12.0]);
        assert_eq!(s.len(), 14 + 2, "12 % is already a sweep point");
        assert!(s.windows(2).all(|w| w[1] > w[0]));
        assert_eq!((s[0], *s.last().unwrap()), (0.0, 80.7));
        let sp = FaultKind::Spall.severities(&[]);
        assert_eq!((sp[0], *sp.last().unwrap(), sp.len()), (0.0, 70.0, 15));
    }

    #[test]
    fn indicator_settings_are_read_and_checked_against_the_pinion() {
        let with = |keys: &str| {
            let text = BUILTIN_TOML
                .replace("shaft_orders = 2\n", "")
                .replace("regular_sidebands = 1\n", "")
                .replace("[indicators]\n", &format!("[indicators]\n{keys}\n"));
            Scenario::parse(&text, "t")
        };
        let s = with("shaft_orders = \"below_mesh\"").unwrap();
        assert_eq!(s.indicators.shaft_orders, ShaftOrders::BelowMesh);
        assert_eq!(s.indicators.regular_sidebands, 1, "omitted: the default");
        let s = with("shaft_orders = 0\nregular_sidebands = 2").unwrap();
        assert_eq!(s.indicators.shaft_orders, ShaftOrders::KEEP);
        assert_eq!(Scenario::parse(&s.to_toml(), "again").unwrap(), s);
        assert_eq!(
            Scenario::builtin().indicators,
            GearMetricOptions::default(),
            "the built-in file writes the defaults out"
        );
        for bad in [
            "shaft_orders = -1",
            "shaft_orders = 1.5",
            "shaft_orders = \"all\"",
            "other = 1",
        ] {
            assert!(with(bad).is_err(), "{bad}");
        }
        // 28 orders do not fit below the 29-tooth pinion's mesh family: the
        // study refuses before running anything.
        let s = with("shaft_orders = 28").unwrap();
        let e = run(&s, FaultKind::Synthetic, 3000.0, None, 1, None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("[indicators]") && e.contains("shaft_orders") && e.contains("27"),
            "{e}"
        );
    }

    #[test]
    fn kinds_parse_by_name() {
        for k in [FaultKind::Crack, FaultKind::Spall, FaultKind::Synthetic] {
            assert_eq!(FaultKind::parse(k.name()).unwrap(), k);
        }
        let e = FaultKind::parse("dent").unwrap_err().0;
        assert!(e.contains("dent") && e.contains("spall"), "{e}");
    }
}
