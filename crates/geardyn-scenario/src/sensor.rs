//! The `[sensor]` scenario table: the housing between the bearing seats
//! and the accelerometer, in the field's units.
//!
//! ```toml
//! [[sensor.modes]]
//! frequency_hz = 1800.0
//! damping_ratio = 0.04
//! gain_pinion_y_per_kg = 0.05
//! gain_pinion_z_per_kg = 0.0167
//! gain_gear_y_per_kg = 0.025
//! gain_gear_z_per_kg = 0.0167
//! ```
//!
//! Omitted, the library's default housing
//! ([`geardyn::sensor::HousingPath::default`]: modes at 1.8, 4.3 and
//! 8.2 kHz).

use geardyn::sensor::{HousingMode, HousingPath};
use serde::{Deserialize, Serialize};

use crate::Scenario;

/// One `[[sensor.modes]]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModeToml {
    /// Natural frequency [Hz].
    pub frequency_hz: f64,
    /// Modal damping ratio [-].
    pub damping_ratio: f64,
    /// Gain from the pinion bearing's y force [1/kg].
    #[serde(default)]
    pub gain_pinion_y_per_kg: f64,
    /// Gain from the pinion bearing's z force [1/kg].
    #[serde(default)]
    pub gain_pinion_z_per_kg: f64,
    /// Gain from the gear bearing's y force [1/kg].
    #[serde(default)]
    pub gain_gear_y_per_kg: f64,
    /// Gain from the gear bearing's z force [1/kg].
    #[serde(default)]
    pub gain_gear_z_per_kg: f64,
}

/// `[sensor]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorToml {
    /// The housing modes.
    pub modes: Vec<ModeToml>,
}

impl SensorToml {
    /// The library's path.
    pub fn path(&self) -> HousingPath {
        HousingPath {
            modes: self
                .modes
                .iter()
                .map(|m| HousingMode {
                    frequency_hz: m.frequency_hz,
                    damping_ratio: m.damping_ratio,
                    gains_per_kg: [
                        m.gain_pinion_y_per_kg,
                        m.gain_pinion_z_per_kg,
                        m.gain_gear_y_per_kg,
                        m.gain_gear_z_per_kg,
                    ],
                })
                .collect(),
        }
    }

    /// The table of a library path.
    pub fn from_path(path: &HousingPath) -> SensorToml {
        SensorToml {
            modes: path
                .modes
                .iter()
                .map(|m| ModeToml {
                    frequency_hz: m.frequency_hz,
                    damping_ratio: m.damping_ratio,
                    gain_pinion_y_per_kg: m.gains_per_kg[0],
                    gain_pinion_z_per_kg: m.gains_per_kg[1],
                    gain_gear_y_per_kg: m.gains_per_kg[2],
                    gain_gear_z_per_kg: m.gains_per_kg[3],
                })
                .collect(),
        }
    }
}

/// The scenario's housing path: its `[sensor]` table, or the default.
pub fn housing_path(scenario: &Scenario) -> HousingPath {
    scenario
        .sensor
        .as_ref()
        .map_or_else(HousingPath::default, SensorToml::path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::BUILTIN_TOML;

    #[test]
    fn the_sensor_table_parses_round_trips_and_is_checked() {
        let text = format!(
            "{BUILTIN_TOML}\n[[sensor.modes]]\nfrequency_hz = 2500.0\ndamping_ratio = 0.05\ngain_pinion_y_per_kg = 0.1\n"
        );
        let s = Scenario::parse(&text, "t").unwrap();
        let p = housing_path(&s);
        assert_eq!(p.modes.len(), 1);
        assert_eq!(p.modes[0].gains_per_kg, [0.1, 0.0, 0.0, 0.0]);
        assert_eq!(Scenario::parse(&s.to_toml(), "again").unwrap(), s);
        assert_eq!(housing_path(&Scenario::builtin()), HousingPath::default());
        let bad = text.replace("damping_ratio = 0.05", "damping_ratio = 1.5");
        let e = Scenario::parse(&bad, "t").unwrap_err().0;
        assert!(
            e.contains("sensor.modes[0].damping_ratio") && e.contains("1.5"),
            "{e}"
        );
    }
}
