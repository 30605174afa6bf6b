//! Faults in field units: the `--crack` and `--spall` flag values (and the
//! keyword arguments of the Python `Crack` and `Spall`), parsed
//! into the scenario's [`FaultToml`], and the conversion of `FaultToml`
//! (field units: mm, deg) into the library's [`Fault`] (SI).
//!
//! Flag syntax: comma-separated `key=value` pairs with the same keys as a
//! `[[fault]]` table, e.g.
//! `--crack q0_mm=8,qe_mm=0,lc_mm=75,angle_deg=60[,tooth=0,gear=pinion]` and
//! `--spall length_mm=35,width_mm=4,depth_mm=1.2,start_mm=49.76[,tooth=0,gear=pinion]`.
//! Range checks are the library's (`FaultedMesh::new`), whose errors name
//! the key (`fault[i].q0_mm`, ...).

use geardyn::faults::{
    paper_crack_cases, Crack, CrackProfile, CrackReference, Fault, FaultGrowth, FaultedMesh, Spall,
};
use geardyn::geometry::Which;

use crate::scenario::{CrackShape, FaultToml, Scenario, ScenarioError};

const MM: f64 = 1e-3;

fn parse_pairs(kind: &str, text: &str) -> Result<Vec<(String, String)>, ScenarioError> {
    let mut out: Vec<(String, String)> = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let Some((k, v)) = part.split_once('=') else {
            return Err(ScenarioError(format!(
                "--{kind} {text:?}: {part:?} is not key=value (example: --crack q0_mm=8,qe_mm=0,lc_mm=75,angle_deg=60)"
            )));
        };
        let k = k.trim().to_string();
        if out.iter().any(|(x, _)| *x == k) {
            return Err(ScenarioError(format!("--{kind}: key {k} given twice")));
        }
        out.push((k, v.trim().to_string()));
    }
    Ok(out)
}

fn number(kind: &str, key: &str, v: &str) -> Result<f64, ScenarioError> {
    v.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| ScenarioError(format!("--{kind}: {key}={v:?} is not a finite number")))
}

fn list(kind: &str, key: &str, v: &str) -> Result<Vec<f64>, ScenarioError> {
    v.split(';').map(|x| number(kind, key, x.trim())).collect()
}

fn gear(kind: &str, v: &str) -> Result<Which, ScenarioError> {
    match v {
        "pinion" => Ok(Which::Pinion),
        "gear" => Ok(Which::Gear),
        _ => Err(ScenarioError(format!(
            "--{kind}: gear={v:?} must be pinion or gear"
        ))),
    }
}

fn tooth(kind: &str, v: &str) -> Result<u32, ScenarioError> {
    v.parse::<u32>().map_err(|_| {
        ScenarioError(format!(
            "--{kind}: tooth={v:?} must be a tooth index (0, 1, 2, ...)"
        ))
    })
}

/// Parses a `--crack` value. Keys: `q0_mm`, `qe_mm` (default 0), `lc_mm`,
/// `angle_deg` (required), `shape` (`non_through`, `through` or
/// `tabulated`; default: through when `qe_mm > 0`, else non-through),
/// `z_mm` and `q_mm` (tabulated: `;`-separated lists), `tooth` (default 0),
/// `gear` (default pinion).
pub fn parse_crack(text: &str) -> Result<FaultToml, ScenarioError> {
    let kind = "crack";
    let (mut g, mut t) = (Which::Pinion, 0);
    let (mut q0, mut qe, mut lc, mut angle, mut shape) = (None, 0.0, None, None, None);
    let (mut z, mut q) = (None, None);
    for (k, v) in parse_pairs(kind, text)? {
        match k.as_str() {
            "q0_mm" => q0 = Some(number(kind, &k, &v)?),
            "qe_mm" => qe = number(kind, &k, &v)?,
            "lc_mm" => lc = Some(number(kind, &k, &v)?),
            "angle_deg" => angle = Some(number(kind, &k, &v)?),
            "shape" => {
                shape = Some(match v.as_str() {
                    "non_through" => CrackShape::NonThrough,
                    "through" => CrackShape::Through,
                    "tabulated" => CrackShape::Tabulated,
                    _ => {
                        return Err(ScenarioError(format!(
                            "--crack: shape={v:?} must be non_through, through or tabulated"
                        )))
                    }
                })
            }
            "z_mm" => z = Some(list(kind, &k, &v)?),
            "q_mm" => q = Some(list(kind, &k, &v)?),
            "tooth" => t = tooth(kind, &v)?,
            "gear" => g = gear(kind, &v)?,
            _ => {
                return Err(ScenarioError(format!(
                    "--crack: unknown key {k:?} (keys: q0_mm, qe_mm, lc_mm, angle_deg, shape, z_mm, q_mm, tooth, gear)"
                )))
            }
        }
    }
    let angle_deg = angle.ok_or_else(|| ScenarioError("--crack: angle_deg is required".into()))?;
    Ok(FaultToml::Crack {
        gear: g,
        tooth: t,
        q0_mm: q0,
        qe_mm: qe,
        lc_mm: lc,
        angle_deg,
        shape,
        z_mm: z,
        q_mm: q,
    })
}

/// Parses a `--spall` value. Keys: `length_mm`, `width_mm`, `depth_mm`,
/// `start_mm` (all required; `start_mm` is the roll distance of the
/// spall's lower edge from the base-circle tangent point, see
/// `geardyn::faults::Spall`), `tooth` (default 0), `gear` (default pinion).
pub fn parse_spall(text: &str) -> Result<FaultToml, ScenarioError> {
    let kind = "spall";
    let (mut g, mut t) = (Which::Pinion, 0);
    let (mut l, mut w, mut h, mut s) = (None, None, None, None);
    for (k, v) in parse_pairs(kind, text)? {
        match k.as_str() {
            "length_mm" => l = Some(number(kind, &k, &v)?),
            "width_mm" => w = Some(number(kind, &k, &v)?),
            "depth_mm" => h = Some(number(kind, &k, &v)?),
            "start_mm" => s = Some(number(kind, &k, &v)?),
            "tooth" => t = tooth(kind, &v)?,
            "gear" => g = gear(kind, &v)?,
            _ => {
                return Err(ScenarioError(format!(
                    "--spall: unknown key {k:?} (keys: length_mm, width_mm, depth_mm, start_mm, tooth, gear)"
                )))
            }
        }
    }
    let need = |v: Option<f64>, key: &str| {
        v.ok_or_else(|| ScenarioError(format!("--spall: {key} is required")))
    };
    Ok(FaultToml::Spall {
        gear: g,
        tooth: t,
        length_mm: need(l, "length_mm")?,
        width_mm: need(w, "width_mm")?,
        depth_mm: need(h, "depth_mm")?,
        start_mm: need(s, "start_mm")?,
    })
}

/// The library fault of one `[[fault]]` table or flag (`index` names it in
/// errors: `fault[index]`). Unit conversion and the choice of the crack
/// shape happen here; ranges are checked by the library.
pub fn to_fault(f: &FaultToml, index: usize) -> Result<Fault, ScenarioError> {
    match f {
        FaultToml::Crack {
            gear,
            tooth,
            q0_mm,
            qe_mm,
            lc_mm,
            angle_deg,
            shape,
            z_mm,
            q_mm,
        } => {
            let shape = shape.unwrap_or(if *qe_mm > 0.0 {
                CrackShape::Through
            } else {
                CrackShape::NonThrough
            });
            let need = |v: &Option<f64>, key: &str| {
                v.ok_or_else(|| {
                    ScenarioError(format!(
                        "fault[{index}]: {key} is required for a {} crack",
                        shape.name()
                    ))
                })
            };
            let profile = match shape {
                CrackShape::NonThrough => {
                    if *qe_mm != 0.0 {
                        return Err(ScenarioError(format!(
                            "fault[{index}]: a non-through crack ends at lc_mm with zero depth; qe_mm = {qe_mm} must be 0 (or use shape = \"through\")"
                        )));
                    }
                    CrackProfile::NonThrough {
                        q0: need(q0_mm, "q0_mm")? * MM,
                        length: need(lc_mm, "lc_mm")? * MM,
                    }
                }
                CrackShape::Through => CrackProfile::Through {
                    q0: need(q0_mm, "q0_mm")? * MM,
                    qe: qe_mm * MM,
                },
                CrackShape::Tabulated => {
                    let (Some(z), Some(q)) = (z_mm, q_mm) else {
                        return Err(ScenarioError(format!(
                            "fault[{index}]: a tabulated crack needs z_mm and q_mm lists"
                        )));
                    };
                    CrackProfile::Tabulated {
                        z: z.iter().map(|v| v * MM).collect(),
                        q: q.iter().map(|v| v * MM).collect(),
                    }
                }
            };
            Ok(Fault::Crack(Crack {
                gear: *gear,
                tooth: *tooth,
                angle: angle_deg.to_radians(),
                profile,
                reference: CrackReference::default(),
            }))
        }
        FaultToml::Spall {
            gear,
            tooth,
            length_mm,
            width_mm,
            depth_mm,
            start_mm,
        } => Ok(Fault::Spall(Spall {
            gear: *gear,
            tooth: *tooth,
            length: length_mm * MM,
            width: width_mm * MM,
            depth: depth_mm * MM,
            start: start_mm * MM,
        })),
    }
}

/// All faults: the scenario's `[[fault]]` tables, then the flags' (in that
/// order, so `fault[i]` in an error counts the tables first).
pub fn collect(tables: &[FaultToml], flags: &[FaultToml]) -> Result<Vec<Fault>, ScenarioError> {
    tables
        .iter()
        .chain(flags)
        .enumerate()
        .map(|(i, f)| to_fault(f, i))
        .collect()
}

/// `fault` with its crack percentage (a crack's) referred to `reference`.
pub fn with_crack_reference(fault: Fault, reference: CrackReference) -> Fault {
    match fault {
        Fault::Crack(c) => Fault::Crack(c.with_reference(reference)),
        other => other,
    }
}

/// The faults of `scenario`: its `[[fault]]` tables, then `flags`, each
/// crack's percentage referred to the scenario's
/// `faults.crack_percentage_reference`.
pub fn collect_for(scenario: &Scenario, flags: &[FaultToml]) -> Result<Vec<Fault>, ScenarioError> {
    let r = scenario.fault_settings.crack_percentage_reference;
    Ok(collect(&scenario.faults, flags)?
        .into_iter()
        .map(|f| with_crack_reference(f, r))
        .collect())
}

/// The scenario's faults plus those given as `--crack` / `--spall` flags.
pub fn from_scenario_and_flags(
    scenario: &Scenario,
    crack_flags: &[String],
    spall_flags: &[String],
) -> Result<Vec<Fault>, ScenarioError> {
    let mut flags = Vec::new();
    for c in crack_flags {
        flags.push(parse_crack(c)?);
    }
    for s in spall_flags {
        flags.push(parse_spall(s)?);
    }
    collect_for(scenario, &flags)
}

/// Which fault grows in a fault-evolution or severity study.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Growing {
    /// A root crack; severity its crack percentage [%].
    Crack,
    /// A spall; severity its length along the face width [mm].
    Spall,
}

impl Growing {
    /// The severity's name with its unit, as in tables and errors.
    pub fn field(self) -> &'static str {
        match self {
            Growing::Crack => "crack_pct",
            Growing::Spall => "spall_length_mm",
        }
    }

    /// Axis label.
    pub fn axis(self) -> &'static str {
        match self {
            Growing::Crack => "crack percentage [%]",
            Growing::Spall => "spall length [mm]",
        }
    }

    /// Name of the fault in errors (`crack.q_mm`, `spall.length_mm`).
    pub fn name(self) -> &'static str {
        match self {
            Growing::Crack => "crack",
            Growing::Spall => "spall",
        }
    }

    /// Severity in field units to the library's (percent stays, mm -> m).
    fn to_si(self, v: f64) -> f64 {
        match self {
            Growing::Crack => v,
            Growing::Spall => v * MM,
        }
    }
}

/// A fault that grows with one severity number, on the scenario's pair:
/// the faulty `K(theta)` at any severity.
///
/// The growing fault's shape is the scenario's first fault of that kind
/// (`[[fault]]` tables, then flags), whose size the severity replaces;
/// without one, the default: for a crack the shape of Table 2's Case 6
/// scaled to the percentage ([`FaultGrowth::paper_crack`]), with the exact
/// Table 2 geometries used at their own percentages; for a spall the
/// paper's spall (`w_s = 4 mm`, `h_s = 1.2 mm`, at the pitch point) of the
/// given length. Every other fault of the scenario stays as it is.
pub struct SeverityModel {
    /// The fault kind.
    pub kind: Growing,
    /// The pair.
    pub pair: geardyn::geometry::GearPair,
    model: geardyn::stiffness::MeshModel,
    growth: FaultGrowth,
    others: Vec<Fault>,
    /// Exact geometries at named severities (Table 2's cases), field units.
    named: Vec<(f64, String, Fault)>,
    /// Words for reports: where the shape comes from.
    pub description: String,
    /// The scenario, kept when its `stiffness.model` is `coupled` (the
    /// faulty K then comes from the coupled load-sharing model).
    coupled: Option<Scenario>,
}

impl SeverityModel {
    /// The bound of the severity in field units (crack percentage [%],
    /// spall length [mm]): [`FaultGrowth::max_severity`]. A crack is valid
    /// below it, a spall up to it.
    pub fn max_severity(&self) -> f64 {
        let m = self.growth.max_severity(&self.pair);
        match self.kind {
            Growing::Crack => m,
            Growing::Spall => m * 1e3,
        }
    }

    /// The growing fault of `kind` for `scenario` with `faults` (its own
    /// and the flags').
    pub fn new(
        scenario: &Scenario,
        mut faults: Vec<Fault>,
        kind: Growing,
    ) -> anyhow::Result<SeverityModel> {
        let pair = scenario.gear_pair()?;
        let model = geardyn::stiffness::MeshModel::new(&pair, &scenario.stiffness.params())?;
        let pos = faults.iter().position(|f| {
            matches!(
                (f, kind),
                (Fault::Crack(_), Growing::Crack) | (Fault::Spall(_), Growing::Spall)
            )
        });
        let mut named = Vec::new();
        let (growth, description) = match (pos.map(|i| faults.remove(i)), kind) {
            (Some(Fault::Crack(c)), _) => (
                FaultGrowth::CrackPercentage(c),
                "the scenario's crack, its depths scaled to the crack percentage".to_string(),
            ),
            (Some(Fault::Spall(s)), _) => (
                FaultGrowth::SpallLength(s),
                "the scenario's spall with its length set to the severity".to_string(),
            ),
            (None, Growing::Crack) => {
                let r = scenario.fault_settings.crack_percentage_reference;
                for (label, c) in paper_crack_cases(0).into_iter().skip(1) {
                    let c = c.with_reference(r);
                    named.push((c.percentage(&pair), format!("Table 2 {label}"), Fault::Crack(c)));
                }
                let FaultGrowth::CrackPercentage(case6) = FaultGrowth::paper_crack() else {
                    unreachable!("the paper's crack growth is a crack")
                };
                (
                    FaultGrowth::CrackPercentage(case6.with_reference(r)),
                    "pinion tooth 0, crack angle 60 deg: Table 2's exact case geometries at their own percentages, elsewhere Case 6's through shape (q0 : qe = 12 : 6) scaled to the percentage".to_string(),
                )
            }
            (None, Growing::Spall) => (
                FaultGrowth::paper_spall(&pair),
                "pinion tooth 0, the paper's spall (width 4 mm, depth 1.2 mm, lower edge at the operating pitch point) of the given length".to_string(),
            ),
        };
        let coupled = (scenario.stiffness.model == geardyn::stiffness::StiffnessModel::Coupled)
            .then(|| scenario.clone());
        Ok(SeverityModel {
            kind,
            pair,
            model,
            growth,
            others: faults,
            named,
            description,
            coupled,
        })
    }

    /// The severities [field units] where an exact named geometry is used,
    /// with its name.
    pub fn named_severities(&self) -> Vec<(f64, String)> {
        self.named.iter().map(|(v, l, _)| (*v, l.clone())).collect()
    }

    /// Checks that `severity` [field units] gives a valid fault.
    pub fn check(&self, severity: f64) -> geardyn::Result<()> {
        self.growth
            .fault(&self.pair, self.kind.to_si(severity), self.kind.name())
            .map(|_| ())
    }

    /// `K(theta)` over one revolution at `severity` [field units], by the
    /// scenario's stiffness model.
    pub fn stiffness(&self, severity: f64) -> geardyn::Result<geardyn::stiffness::MeshStiffness> {
        let faults = match self
            .named
            .iter()
            .find(|(v, _, _)| (v - severity).abs() <= 1e-9 * v.abs().max(1.0))
        {
            Some((_, _, f)) => [self.others.as_slice(), std::slice::from_ref(f)].concat(),
            None => self.growth.faults(
                &self.pair,
                &self.others,
                self.kind.to_si(severity),
                self.kind.name(),
            )?,
        };
        match &self.coupled {
            Some(scenario) => crate::run::coupled_stiffness(scenario, &faults)
                .map(|r| r.secant)
                .map_err(|e| geardyn::Error::invalid(self.kind.name(), severity, format!("{e:#}"))),
            None => Ok(FaultedMesh::new(&self.pair, &self.model, &faults)?
                .compute()?
                .curve),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A crack of p % has the cracked area p % of the reference the
    /// scenario names: with `B h_c` from the tooth profile here, the
    /// growing crack's area over `B h_c` is `p / sin(nu)`, `p` and `2 p`
    /// for the centre line, the half-section and the root section; and
    /// Table 2's named cases keep their geometry, their percentages
    /// scaling by the same ratios.
    #[test]
    fn the_crack_reference_sets_what_a_percentage_means() {
        let pct = 20.0;
        let mut case4 = Vec::new();
        for (name, factor) in [
            ("centre_line", 1.0 / 60f64.to_radians().sin()),
            ("half_section", 1.0),
            ("root_section", 2.0),
        ] {
            let s = Scenario::builtin()
                .with_fields(&[(
                    "faults.crack_percentage_reference".to_string(),
                    Some(toml::Value::String(name.into())),
                )])
                .unwrap();
            let m = SeverityModel::new(&s, Vec::new(), Growing::Crack).unwrap();
            let Fault::Crack(c) = m.growth.fault(&m.pair, pct, "crack_pct").unwrap() else {
                panic!("a crack")
            };
            let b = m.pair.pinion.face_width;
            let profile = geardyn::profile::ToothProfile::new(&m.pair, Which::Pinion);
            let h_c = profile.half_thickness(profile.y_root());
            let ratio = c.profile.cracked_area(b) / (b * h_c);
            assert!(
                (ratio - pct / 100.0 * factor).abs() < 1e-9,
                "{name}: {ratio}"
            );
            let named = m.named_severities();
            case4.push((named[2].0, factor));
        }
        // The same case-4 geometry: percentage times reference is its area.
        let area = case4[0].0 * case4[0].1;
        for (p, f) in &case4 {
            assert!((p * f - area).abs() < 1e-9 * area, "{case4:?}");
        }
    }

    #[test]
    fn crack_flags_parse_to_the_table_form_and_convert_to_si() {
        let f = parse_crack("q0_mm=8,qe_mm=0,lc_mm=75,angle_deg=60,tooth=3").unwrap();
        let Fault::Crack(c) = to_fault(&f, 0).unwrap() else {
            panic!("a crack")
        };
        assert_eq!(c.tooth, 3);
        assert_eq!(c.gear, Which::Pinion);
        assert!((c.angle - std::f64::consts::PI / 3.0).abs() < 1e-15);
        assert_eq!(
            c.profile,
            CrackProfile::NonThrough {
                q0: 8.0 * MM,
                length: 75.0 * MM
            }
        );
        let f = parse_crack("q0_mm=12,qe_mm=6,lc_mm=75,angle_deg=60,gear=gear").unwrap();
        let Fault::Crack(c) = to_fault(&f, 0).unwrap() else {
            panic!("a crack")
        };
        assert_eq!(c.gear, Which::Gear);
        assert_eq!(
            c.profile,
            CrackProfile::Through {
                q0: 12.0 * MM,
                qe: 6.0 * MM
            }
        );
        let f = parse_crack("shape=tabulated,z_mm=0;10;20,q_mm=3;2;0,angle_deg=45").unwrap();
        assert!(matches!(
            to_fault(&f, 0).unwrap(),
            Fault::Crack(Crack {
                profile: CrackProfile::Tabulated { .. },
                ..
            })
        ));
    }

    #[test]
    fn spall_flags_parse_and_convert() {
        let f = parse_spall("length_mm=35,width_mm=4,depth_mm=1.2,start_mm=49.76").unwrap();
        let Fault::Spall(s) = to_fault(&f, 0).unwrap() else {
            panic!("a spall")
        };
        assert!((s.length - 0.035).abs() < 1e-15 && (s.start - 0.04976).abs() < 1e-15);
    }

    #[test]
    fn bad_flags_say_what_is_wrong() {
        let e = parse_crack("q0_mm=8,lc_mm=75").unwrap_err();
        assert!(e.0.contains("angle_deg is required"), "{}", e.0);
        let e = parse_crack("q0_mm=8,angle_deg=60,depth=3").unwrap_err();
        assert!(e.0.contains("unknown key"), "{}", e.0);
        let e = parse_spall("length_mm=35,width_mm=x,depth_mm=1,start_mm=50").unwrap_err();
        assert!(e.0.contains("width_mm"), "{}", e.0);
        let e = parse_spall("length_mm=35").unwrap_err();
        assert!(e.0.contains("required"), "{}", e.0);
        let f = parse_crack("q0_mm=8,angle_deg=60").unwrap();
        let e = to_fault(&f, 2).unwrap_err();
        assert!(e.0.contains("fault[2]") && e.0.contains("lc_mm"), "{}", e.0);
    }
}
