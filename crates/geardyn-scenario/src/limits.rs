//! Physical limits: inputs that are valid numbers but outside any real gear.
//!
//! Each check is a warning (the result is computed, and says so) or, where
//! the result would mean nothing, an input error:
//!
//! - **Rim burst (error).** A thin ring spinning at rim speed `v` carries the
//!   hoop stress `sigma = rho v^2` (Timoshenko and Goodier, *Theory of
//!   Elasticity*, rotating disc, the thin-ring limit), independent of its
//!   radius. With `sigma` at most [`RIM_STRENGTH_PA`], the tensile strength of
//!   the strongest case-hardened gear steels (about 2 GPa), no gear survives a
//!   tip speed above `sqrt(RIM_STRENGTH_PA / rho)` (505 m/s for steel): such a
//!   speed is rejected.
//! - **Pitch-line speed (warning).** Above [`PITCH_LINE_SPEED_WARNING_M_S`]
//!   (150 m/s, the upper end of high-speed turbo gear units; the seed paper's
//!   train gearbox runs at up to 113 m/s at 10 000 rpm) the model's
//!   assumptions (no centrifugal growth, no windage or oil churning, the
//!   Hertz and damping models) are outside what they were made for.
//! - **Face width against module (warning).** A face width of less than
//!   [`FACE_WIDTH_MODULE_MIN`] or more than [`FACE_WIDTH_MODULE_MAX`] normal
//!   modules is outside the proportions of real gears (design guides put
//!   `b / m_n` between about 5 and 40; a wider face needs load distribution
//!   that the slice model's uniform load does not have).

use geardyn::geometry::GearPair;

use crate::scenario::{Scenario, ScenarioError};

/// Tensile strength bounding the hoop stress of a gear rim [Pa].
pub const RIM_STRENGTH_PA: f64 = 2.0e9;
/// Pitch-line speed above which a warning is given [m/s].
pub const PITCH_LINE_SPEED_WARNING_M_S: f64 = 150.0;
/// Smallest face width in normal modules without a warning.
pub const FACE_WIDTH_MODULE_MIN: f64 = 2.0;
/// Largest face width in normal modules without a warning.
pub const FACE_WIDTH_MODULE_MAX: f64 = 60.0;

/// The largest tip speed that no gear rim of density `density` [kg/m^3]
/// survives [m/s].
pub fn burst_speed_m_s(density: f64) -> f64 {
    (RIM_STRENGTH_PA / density).sqrt()
}

/// Checks the pinion speeds `speeds_rpm` of a run: an error for a tip speed
/// past the rim burst speed, warnings for a pitch-line speed past
/// [`PITCH_LINE_SPEED_WARNING_M_S`] and for the pair's proportions
/// ([`design_warnings`]).
pub fn check_speeds(
    scenario: &Scenario,
    pair: &GearPair,
    speeds_rpm: &[f64],
) -> Result<Vec<String>, ScenarioError> {
    let mut warnings = design_warnings(scenario, pair);
    let Some(max_rpm) = speeds_rpm
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .reduce(f64::max)
    else {
        return Ok(warnings);
    };
    let w1 = max_rpm * std::f64::consts::TAU / 60.0;
    let w2 = w1 * pair.pinion.teeth as f64 / pair.gear.teeth as f64;
    let tip = (w1 * pair.pinion.tip_radius).max(w2 * pair.gear.tip_radius);
    let burst = burst_speed_m_s(scenario.material.density_kg_per_m3);
    if tip > burst {
        // The speed at which the faster tip reaches the burst speed.
        let limit_rpm = max_rpm * burst / tip;
        return Err(ScenarioError(format!(
            "invalid pinion speed {max_rpm} rpm: the tip speed {tip:.4e} m/s exceeds {burst:.0} m/s, at which the hoop stress rho v^2 of a spinning rim reaches {:.0} GPa and any gear bursts; allowed: below {limit_rpm:.0} rpm for this pair",
            RIM_STRENGTH_PA / 1e9
        )));
    }
    let pitch_line = w1 * pair.pinion.pitch_radius;
    if pitch_line > PITCH_LINE_SPEED_WARNING_M_S {
        warnings.push(format!(
            "pitch-line speed {pitch_line:.0} m/s at {max_rpm} rpm is above {PITCH_LINE_SPEED_WARNING_M_S:.0} m/s, the upper end of high-speed turbo gears: centrifugal, windage and lubrication effects that the model leaves out matter there"
        ));
    }
    Ok(warnings)
}

/// Warnings about the pair's proportions (face width against module).
pub fn design_warnings(scenario: &Scenario, pair: &GearPair) -> Vec<String> {
    let mn = pair.spec.normal_module;
    let mut out = Vec::new();
    for (name, b) in [
        (
            "pair.pinion.face_width_mm",
            scenario.pair.pinion.face_width_mm,
        ),
        ("pair.gear.face_width_mm", scenario.pair.gear.face_width_mm),
    ] {
        let ratio = b * 1e-3 / mn;
        if !(FACE_WIDTH_MODULE_MIN..=FACE_WIDTH_MODULE_MAX).contains(&ratio) {
            out.push(format!(
                "`{name}` = {b} mm is {ratio:.1} normal modules: real gears have {FACE_WIDTH_MODULE_MIN} to {FACE_WIDTH_MODULE_MAX} (the slice model assumes the load spread evenly along the face)"
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn burst_speed_is_the_thin_ring_closed_form() {
        // rho v^2 = sigma for steel (7850 kg/m^3) at 2 GPa: 504.75 m/s.
        let v = burst_speed_m_s(7850.0);
        assert!((7850.0 * v * v - RIM_STRENGTH_PA).abs() < 1e-3);
        assert!((v - 504.754).abs() < 1e-3, "{v}");
    }

    #[test]
    fn the_seed_pairs_speeds_pass_and_absurd_ones_do_not() {
        let s = Scenario::builtin();
        let pair = s.gear_pair().unwrap();
        assert!(check_speeds(&s, &pair, &[1000.0, 10000.0])
            .unwrap()
            .is_empty());
        // 20 000 rpm: 226 m/s at the pitch line, below the burst speed at the tip.
        let w = check_speeds(&s, &pair, &[20000.0]).unwrap();
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].contains("pitch-line speed"), "{}", w[0]);
        let e = check_speeds(&s, &pair, &[1e9]).unwrap_err().0;
        assert!(
            e.contains("1000000000") && e.contains("burst") && e.contains("rpm"),
            "{e}"
        );
        // The limit it names is where the tip reaches the burst speed.
        let limit: f64 = e
            .split("below ")
            .nth(1)
            .and_then(|t| t.split(' ').next())
            .unwrap()
            .parse()
            .unwrap();
        assert!(check_speeds(&s, &pair, &[limit * 0.999]).is_ok());
        assert!(check_speeds(&s, &pair, &[limit * 1.001]).is_err());
    }

    #[test]
    fn face_width_far_from_the_module_warns() {
        let s = Scenario::builtin()
            .with_field("pair.pinion.face_width_mm", 500.0)
            .unwrap();
        let pair = s.gear_pair().unwrap();
        let w = design_warnings(&s, &pair);
        assert!(
            w.iter().any(|m| m.contains("pair.pinion.face_width_mm")),
            "{w:?}"
        );
        let b = Scenario::builtin();
        assert!(design_warnings(&b, &b.gear_pair().unwrap()).is_empty());
    }
}
