//! Scenario files: the TOML a user writes, with field units in the key names,
//! converted to the library's SI types at this edge (the CLI's `--config`
//! file and the Python package's `Scenario` are both this type).
//!
//! Unknown keys are errors (a misspelt key must not silently fall back to a
//! default), and so are values of the wrong type; the TOML parser's message
//! carries the line and column.

use std::path::Path;

use anyhow::Result;
use geardyn::dynamics::{
    BearingParams, DampingGap, DampingStiffness, DynamicsParams, GearDynamics, Integrator,
    SimulationParams, TeProjection as LibTe,
};
use geardyn::geometry::{GearPair, GearPairSpec, GearSpec, Hand, Material, RackSpec, Which};
use geardyn::indicators::GearMetricOptions;
use geardyn::ode::AdaptiveParams;
use geardyn::stiffness::{
    CoupledParams, MeshStiffness, SliceRule, StiffnessFitKind, StiffnessModel, StiffnessParams,
    ToothSection,
};
use serde::{Deserialize, Serialize};

/// The built-in scenario: the seed paper's gear pair, as a commented file.
pub const BUILTIN_TOML: &str = include_str!("../scenarios/paper.toml");

/// A scenario file could not be read or is not valid.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct ScenarioError(pub String);

/// A whole scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The gear pair.
    pub pair: PairToml,
    /// Material of both gears.
    pub material: MaterialToml,
    /// The load.
    pub load: LoadToml,
    /// Inputs of the dynamic model (the paper's Table 3).
    pub dynamics: DynamicsToml,
    /// Mesh stiffness settings.
    #[serde(default)]
    pub stiffness: StiffnessToml,
    /// Solver settings.
    #[serde(default)]
    pub solver: SolverToml,
    /// `[indicators]`: settings of the gear metrics of a signal's
    /// time-synchronous average (`shaft_orders`, `regular_sidebands`);
    /// omitted keys take the library's defaults
    /// ([`GearMetricOptions::default`]: shaft orders 1 and 2 left out of the
    /// residual and difference signals, first-order sidebands regular).
    /// Checked against the pinion's tooth count when a study uses them.
    #[serde(default)]
    pub indicators: GearMetricOptions,
    /// `[faults]`: conventions of the fault descriptions.
    #[serde(default, rename = "faults")]
    pub fault_settings: FaultSettingsToml,
    /// `[sensor]`: the housing between the bearings and the accelerometer
    /// (`[[sensor.modes]]`); omitted, the library's default housing
    /// ([`geardyn::sensor::HousingPath::default`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor: Option<crate::sensor::SensorToml>,
    /// Faults, each a `[[fault]]` table.
    #[serde(default, rename = "fault")]
    pub faults: Vec<FaultToml>,
}

/// `[faults]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultSettingsToml {
    /// What a crack percentage is referred to: `centre_line` (the default,
    /// `B h_c / sin(nu)`) or `root_section` (`2 B h_c`);
    /// [`geardyn::faults::CrackReference`].
    #[serde(default)]
    pub crack_percentage_reference: geardyn::faults::CrackReference,
}

/// `[pair]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairToml {
    pub normal_module_mm: f64,
    pub normal_pressure_angle_deg: f64,
    pub helix_angle_deg: f64,
    #[serde(default = "default_hand")]
    pub hand: Hand,
    pub addendum_coef: f64,
    pub clearance_coef: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rack_tip_radius_coef: Option<f64>,
    pub pinion: GearToml,
    pub gear: GearToml,
}

fn default_hand() -> Hand {
    Hand::Right
}

/// `[pair.pinion]` and `[pair.gear]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearToml {
    pub teeth: u32,
    pub face_width_mm: f64,
    #[serde(default)]
    pub profile_shift: f64,
    pub bore_radius_mm: f64,
}

/// `[material]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialToml {
    pub youngs_modulus_gpa: f64,
    pub poisson_ratio: f64,
    pub density_kg_per_m3: f64,
}

/// `[load]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadToml {
    /// Torque on the gear named by `torque_on` [N m].
    pub torque_nm: f64,
    /// Which gear carries `torque_nm`; the other's torque follows from equilibrium.
    pub torque_on: Which,
}

/// How the static transmission error enters the dynamic transmission error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TeProjection {
    /// `e(t) cos(beta_b)`, as the paper writes it.
    CosBetaB,
    /// `e(t)` as it is.
    None,
}

/// `[dynamics]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicsToml {
    pub half_backlash_um: f64,
    pub te_mean_um: f64,
    pub te_amplitude_um: f64,
    pub te_phase_deg: f64,
    pub te_projection: TeProjection,
    pub mesh_damping_ratio: f64,
    /// The stiffness of `c_m = 2 xi sqrt(k_ref m_e)`: `mean` (the default)
    /// or `min`.
    #[serde(default)]
    pub mesh_damping_stiffness: DampingStiffness,
    /// Where the mesh damping acts: `always` (the default, across the
    /// backlash too, as the paper's F) or `in_contact`.
    #[serde(default)]
    pub mesh_damping_acts: DampingGap,
    pub pinion: BodyToml,
    pub gear: BodyToml,
}

/// `[dynamics.pinion]` and `[dynamics.gear]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyToml {
    pub mass_kg: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia_kg_m2: Option<f64>,
    pub bearing_stiffness_y_n_per_m: f64,
    pub bearing_stiffness_z_n_per_m: f64,
    pub bearing_damping_y_n_s_per_m: f64,
    pub bearing_damping_z_n_s_per_m: f64,
}

/// A slice's contact line in the Hertz term (`stiffness.hertz_contact_line`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HertzLine {
    /// `dy / cos(beta_b)`, the seed paper's `k_h`.
    #[default]
    Inclined,
    /// `dy`.
    Axial,
}

/// Which continuous stiffness function the dynamics uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FitToml {
    /// Periodic linear interpolation.
    Linear,
    /// Fourier series.
    Fourier,
}

/// `[stiffness]`. Omitted numerical settings take the converged defaults of
/// [`geardyn::stiffness::StiffnessParams`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StiffnessToml {
    /// `coupled` (tooth pairs coupled through the gear bodies,
    /// load-dependent contact, load sharing under the scenario's torque; the
    /// default, checked against FE) or `paper` (the seed's uncoupled
    /// potential-energy model, which the built-in scenario names to
    /// reproduce the paper's figures).
    #[serde(default)]
    pub model: StiffnessModel,
    #[serde(default = "yes")]
    pub axial_correction: bool,
    /// The `paper` model's Hertz term: a slice's contact line `inclined` (`dy /
    /// cos(beta_b)`, the paper's formula, the default) or `axial` (`dy`).
    #[serde(default)]
    pub hertz_contact_line: HertzLine,
    /// `coupled` only: the section of a helical slice's teeth, `transverse`
    /// (the default) or `normal` (the virtual spur gear of ISO 6336).
    #[serde(default)]
    pub tooth_section: ToothSection,
    /// `coupled` only: out-of-plane bending of the gear bodies under the
    /// axial mesh force of a helical pair (on by default).
    #[serde(default = "yes")]
    pub body_bending: bool,
    /// `coupled` only: the teeth as cantilever plates along the face width,
    /// coupling the slices of a tooth (on by default; a helical pair needs
    /// `tooth_section = "transverse"` with it).
    #[serde(default = "yes")]
    pub tooth_plate: bool,
    #[serde(default = "default_fit")]
    pub fit: FitToml,
    #[serde(default = "default_harmonics")]
    pub fourier_mesh_harmonics: usize,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slices: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slice_rule: Option<SliceRule>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quadrature_points: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table_intervals: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples_per_revolution: Option<usize>,
}

fn yes() -> bool {
    true
}
fn default_fit() -> FitToml {
    FitToml::Linear
}
fn default_harmonics() -> usize {
    10
}

impl Default for StiffnessToml {
    fn default() -> Self {
        StiffnessToml {
            model: StiffnessModel::Coupled,
            axial_correction: true,
            hertz_contact_line: HertzLine::Inclined,
            tooth_section: ToothSection::Transverse,
            body_bending: true,
            tooth_plate: true,
            fit: FitToml::Linear,
            fourier_mesh_harmonics: 10,
            slices: None,
            slice_rule: None,
            quadrature_points: None,
            table_intervals: None,
            samples_per_revolution: None,
        }
    }
}

impl StiffnessToml {
    /// The library's settings (checked when the model is built).
    pub fn params(&self) -> StiffnessParams {
        let d = StiffnessParams::default();
        StiffnessParams {
            slices: self.slices.unwrap_or(d.slices),
            quadrature_points: self.quadrature_points.unwrap_or(d.quadrature_points),
            table_intervals: self.table_intervals.unwrap_or(d.table_intervals),
            samples_per_revolution: self
                .samples_per_revolution
                .unwrap_or(d.samples_per_revolution),
            slice_rule: self.slice_rule.unwrap_or(d.slice_rule),
            axial_correction: self.axial_correction,
            hertz_inclined_line: self.hertz_contact_line == HertzLine::Inclined,
        }
    }
}

impl StiffnessToml {
    /// The coupled model's settings: the library's defaults with the
    /// scenario's `tooth_section`, `body_bending` and `tooth_plate`.
    pub fn coupled_params(&self) -> CoupledParams {
        CoupledParams {
            tooth_section: self.tooth_section,
            body_bending: self.body_bending,
            tooth_plate: self.tooth_plate,
            ..CoupledParams::default()
        }
    }
}

/// Which integrator runs the dynamics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorToml {
    /// Classic fixed-step RK4 (the paper's), step set in points per mesh period.
    Rk4,
    /// Adaptive Dormand-Prince 5(4) with error control (cross-check).
    Dopri5,
}

/// `[solver]`. Omitted values take the library's converged defaults
/// ([`geardyn::dynamics::SimulationParams`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverToml {
    /// Pinion speed of single runs [rpm].
    #[serde(default = "default_speed")]
    pub speed_rpm: f64,
    #[serde(default = "default_integrator")]
    pub integrator: IntegratorToml,
    /// RK4 steps per mesh period (default from the step-size study).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points_per_mesh_period: Option<usize>,
    /// Recorded samples per mesh period.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples_per_mesh_period: Option<usize>,
    /// Pinion revolutions recorded after the transient.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub record_revolutions: Option<usize>,
    /// Most pinion revolutions of transient before recording.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_transient_revolutions: Option<usize>,
}

fn default_speed() -> f64 {
    5000.0
}
fn default_integrator() -> IntegratorToml {
    IntegratorToml::Rk4
}

impl Default for SolverToml {
    fn default() -> Self {
        SolverToml {
            speed_rpm: default_speed(),
            integrator: IntegratorToml::Rk4,
            points_per_mesh_period: None,
            samples_per_mesh_period: None,
            record_revolutions: None,
            max_transient_revolutions: None,
        }
    }
}

impl SolverToml {
    /// The library's run settings.
    pub fn simulation_params(&self) -> SimulationParams {
        let mut p = SimulationParams::default();
        match self.integrator {
            IntegratorToml::Rk4 => {
                if let (
                    Some(n),
                    Integrator::Rk4 {
                        points_per_mesh_period,
                        ..
                    },
                ) = (self.points_per_mesh_period, &mut p.integrator)
                {
                    *points_per_mesh_period = n;
                }
            }
            IntegratorToml::Dopri5 => {
                p.integrator = Integrator::Adaptive(AdaptiveParams::default())
            }
        }
        if let Some(n) = self.samples_per_mesh_period {
            p.samples_per_mesh_period = n;
        }
        if let Some(n) = self.record_revolutions {
            p.record_revolutions = n;
        }
        if let Some(n) = self.max_transient_revolutions {
            p.settling.max_revolutions = n;
        }
        p
    }
}

/// One `[[fault]]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FaultToml {
    /// A root crack (seed paper, crack model; `geardyn::faults::Crack`).
    /// `shape` defaults to through when `qe_mm > 0`, else non-through;
    /// non-through needs `q0_mm` and `lc_mm`, through `q0_mm` and `qe_mm`
    /// (over the cracked gear's face width), tabulated `z_mm` and `q_mm`.
    Crack {
        #[serde(default = "pinion")]
        gear: Which,
        #[serde(default)]
        tooth: u32,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        q0_mm: Option<f64>,
        #[serde(default)]
        qe_mm: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        lc_mm: Option<f64>,
        angle_deg: f64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        shape: Option<CrackShape>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        z_mm: Option<Vec<f64>>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        q_mm: Option<Vec<f64>>,
    },
    /// Rectangular spalling (seed paper, spall model;
    /// `geardyn::faults::Spall`). `start_mm` is the roll distance of the
    /// spall's lower edge from the base-circle tangent point (on the seed
    /// pinion the active flank runs from 35.2 to 63.5 mm); `width_mm` is
    /// measured along the involute, `length_mm` along the face width,
    /// centred on its centre line.
    Spall {
        #[serde(default = "pinion")]
        gear: Which,
        #[serde(default)]
        tooth: u32,
        length_mm: f64,
        width_mm: f64,
        depth_mm: f64,
        start_mm: f64,
    },
}

/// How a crack's depth varies along the face width.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CrackShape {
    /// `q0 (1 - z / L_c)` up to `L_c`, zero beyond.
    NonThrough,
    /// `q0 + (qe - q0) (z / B)^2`.
    Through,
    /// Linear interpolation in `z_mm`, `q_mm`.
    Tabulated,
}

impl CrackShape {
    /// Name as in the file.
    pub fn name(self) -> &'static str {
        match self {
            CrackShape::NonThrough => "non_through",
            CrackShape::Through => "through",
            CrackShape::Tabulated => "tabulated",
        }
    }
}

fn pinion() -> Which {
    Which::Pinion
}

/// The physical ranges of scenario fields `(field, least, largest, why)`,
/// checked when a scenario is read ([`Scenario::parse`]) or changed
/// ([`Scenario::with_field`]). Past them lies no real gear pair, and the
/// dynamics fails on them: a damping far above critical needs ever smaller
/// RK4 steps, a transmission error of metres overflows the dimensionless
/// states (both diverged before these ranges), and a phase of 1e300 deg has
/// no digits left. Two more limits need the pair and are checked with it:
/// the half backlash below half the transverse base pitch
/// ([`Scenario::gear_pair`]) and the static mesh deflection under the
/// load at most [`MAX_STATIC_DEFLECTION_MODULES`] normal modules
/// ([`Scenario::dynamics_model`]).
pub const RANGES: [(&str, f64, f64, &str); 4] = [
    (
        "dynamics.mesh_damping_ratio",
        0.0,
        1.0,
        "at most critical damping; measured gear meshes have 0.02 to 0.2",
    ),
    (
        "dynamics.te_amplitude_um",
        0.0,
        1000.0,
        "at most 1 mm; the transmission errors of real gears are microns to tens of microns",
    ),
    (
        "dynamics.te_mean_um",
        -1000.0,
        1000.0,
        "at most 1 mm either way; the transmission errors of real gears are microns to tens of microns",
    ),
    ("dynamics.te_phase_deg", -360.0, 360.0, "one turn either way"),
];

/// A value for a message: as written for ordinary sizes, in exponent form
/// for huge and tiny ones (1e300, not three hundred digits).
fn show(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e9).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

/// Largest static mesh deflection `F_s / k_m` (the static mesh force over
/// the mean mesh stiffness) in normal modules: a tenth of a module is far
/// past any elastic tooth (the seed pair deflects 11 um under its 3500 N m,
/// 0.0016 modules), and a load or stiffness past it (a torque of 1e300 N m,
/// a Young's modulus of 1e-300 GPa) overflows the dynamics.
pub const MAX_STATIC_DEFLECTION_MODULES: f64 = 0.1;

impl Scenario {
    /// The built-in scenario (the seed paper's pair).
    pub fn builtin() -> Scenario {
        Scenario::parse(BUILTIN_TOML, "built-in scenario").expect("the built-in scenario parses")
    }

    /// Parses scenario text; `origin` names it in error messages.
    pub fn parse(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        let s: Scenario =
            toml::from_str(text).map_err(|e| ScenarioError(format!("{origin}: {e}")))?;
        s.check()
            .map_err(|e| ScenarioError(format!("{origin}: {e}")))?;
        Ok(s)
    }

    /// Reads `path`, or the built-in scenario when `path` is `None`.
    pub fn load(path: Option<&Path>) -> Result<Scenario> {
        match path {
            None => Ok(Scenario::builtin()),
            Some(p) => {
                let text = std::fs::read_to_string(p).map_err(|e| {
                    ScenarioError(format!("cannot read scenario file {}: {e}", p.display()))
                })?;
                Ok(Scenario::parse(&text, &p.display().to_string())?)
            }
        }
    }

    /// The continuous stiffness function the dynamics uses.
    pub fn fit_kind(&self) -> StiffnessFitKind {
        match self.stiffness.fit {
            FitToml::Linear => StiffnessFitKind::Linear,
            FitToml::Fourier => StiffnessFitKind::Fourier {
                mesh_harmonics: self.stiffness.fourier_mesh_harmonics,
            },
        }
    }

    /// The dynamic model's parameters in SI units for `pair`.
    pub fn dynamics_params(&self, pair: &GearPair) -> DynamicsParams {
        let d = &self.dynamics;
        let bearing = |b: &BodyToml| BearingParams {
            stiffness_y: b.bearing_stiffness_y_n_per_m,
            stiffness_z: b.bearing_stiffness_z_n_per_m,
            damping_y: b.bearing_damping_y_n_s_per_m,
            damping_z: b.bearing_damping_z_n_s_per_m,
        };
        let mut p = DynamicsParams::from_pair(
            pair,
            d.pinion.mass_kg,
            d.gear.mass_kg,
            bearing(&d.pinion),
            bearing(&d.gear),
        );
        if let Some(i) = d.pinion.inertia_kg_m2 {
            p.pinion_inertia = i;
        }
        if let Some(i) = d.gear.inertia_kg_m2 {
            p.gear_inertia = i;
        }
        p.half_backlash = d.half_backlash_um / 1e6;
        p.damping_ratio = d.mesh_damping_ratio;
        p.damping_stiffness = d.mesh_damping_stiffness;
        p.damping_gap = d.mesh_damping_acts;
        p.te_mean = d.te_mean_um / 1e6;
        p.te_amplitude = d.te_amplitude_um / 1e6;
        p.te_phase = d.te_phase_deg.to_radians();
        p.te_projection = match d.te_projection {
            TeProjection::CosBetaB => LibTe::CosBaseHelix,
            TeProjection::None => LibTe::None,
        };
        p.load_torque = self.torques(pair).1;
        p
    }

    /// The dynamic model for `pair` with the mesh stiffness `k` at `speed_rpm`.
    pub fn dynamics_model(
        &self,
        pair: &GearPair,
        k: &MeshStiffness,
        speed_rpm: f64,
    ) -> Result<GearDynamics> {
        if !(speed_rpm.is_finite() && speed_rpm > 0.0) {
            return Err(ScenarioError(format!(
                "invalid speed {speed_rpm} rpm: must be a positive number"
            ))
            .into());
        }
        let params = self.dynamics_params(pair);
        let deflection = params.static_mesh_force() / k.mean();
        let limit = MAX_STATIC_DEFLECTION_MODULES * pair.spec.normal_module;
        if !(deflection.is_finite() && deflection <= limit) {
            return Err(ScenarioError(format!(
                "invalid `load.torque_nm` = {}: with the mean mesh stiffness {:.4e} N/m (from the geometry and `material.youngs_modulus_gpa` = {}) the static mesh deflection F_s / k_m is {:.4e} mm; allowed: at most {MAX_STATIC_DEFLECTION_MODULES} normal modules ({:.4} mm), far past any elastic tooth",
                show(self.load.torque_nm),
                k.mean(),
                show(self.material.youngs_modulus_gpa),
                deflection * 1e3,
                limit * 1e3
            ))
            .into());
        }
        Ok(GearDynamics::new(
            params,
            k,
            self.fit_kind(),
            geardyn::dynamics::rpm_to_rad_s(speed_rpm),
        )?)
    }

    /// Range checks that the library does not make (the library checks the
    /// gear geometry itself when it is built).
    fn check(&self) -> Result<(), String> {
        if let Some(sensor) = &self.sensor {
            sensor.path().validate().map_err(|e| e.to_string())?;
        }
        let d = &self.dynamics;
        let positive = [
            ("dynamics.pinion.mass_kg", d.pinion.mass_kg),
            ("dynamics.gear.mass_kg", d.gear.mass_kg),
            (
                "dynamics.half_backlash_um",
                d.half_backlash_um + f64::MIN_POSITIVE,
            ),
            ("solver.speed_rpm", self.solver.speed_rpm),
            ("load.torque_nm", self.load.torque_nm),
        ];
        for (k, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("invalid `{k}` = {v}: must be a positive number"));
            }
        }
        let non_negative = [
            ("dynamics.half_backlash_um", d.half_backlash_um),
            ("dynamics.te_amplitude_um", d.te_amplitude_um),
            ("dynamics.mesh_damping_ratio", d.mesh_damping_ratio),
            (
                "dynamics.pinion.bearing_stiffness_y_n_per_m",
                d.pinion.bearing_stiffness_y_n_per_m,
            ),
            (
                "dynamics.pinion.bearing_stiffness_z_n_per_m",
                d.pinion.bearing_stiffness_z_n_per_m,
            ),
            (
                "dynamics.pinion.bearing_damping_y_n_s_per_m",
                d.pinion.bearing_damping_y_n_s_per_m,
            ),
            (
                "dynamics.pinion.bearing_damping_z_n_s_per_m",
                d.pinion.bearing_damping_z_n_s_per_m,
            ),
            (
                "dynamics.gear.bearing_stiffness_y_n_per_m",
                d.gear.bearing_stiffness_y_n_per_m,
            ),
            (
                "dynamics.gear.bearing_stiffness_z_n_per_m",
                d.gear.bearing_stiffness_z_n_per_m,
            ),
            (
                "dynamics.gear.bearing_damping_y_n_s_per_m",
                d.gear.bearing_damping_y_n_s_per_m,
            ),
            (
                "dynamics.gear.bearing_damping_z_n_s_per_m",
                d.gear.bearing_damping_z_n_s_per_m,
            ),
        ];
        for (k, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("invalid `{k}` = {v}: must be zero or positive"));
            }
        }
        for (k, v) in [
            ("dynamics.te_mean_um", d.te_mean_um),
            ("dynamics.te_phase_deg", d.te_phase_deg),
        ] {
            if !v.is_finite() {
                return Err(format!("invalid `{k}` = {v}: must be a finite number"));
            }
        }
        // Physical ranges (RANGES): values outside them are no gear's, and
        // the dynamics would overflow or diverge on them.
        let value = |k: &str| match k {
            "dynamics.mesh_damping_ratio" => d.mesh_damping_ratio,
            "dynamics.te_amplitude_um" => d.te_amplitude_um,
            "dynamics.te_mean_um" => d.te_mean_um,
            "dynamics.te_phase_deg" => d.te_phase_deg,
            _ => f64::NAN,
        };
        for (k, lo, hi, why) in RANGES {
            let v = value(k);
            if !(lo..=hi).contains(&v) {
                return Err(format!(
                    "invalid `{k}` = {}: must be {lo} to {hi} ({why})",
                    show(v)
                ));
            }
        }
        for (k, v) in [
            ("dynamics.pinion.inertia_kg_m2", d.pinion.inertia_kg_m2),
            ("dynamics.gear.inertia_kg_m2", d.gear.inertia_kg_m2),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return Err(format!("invalid `{k}` = {v}: must be a positive number (or omitted for the hollow-cylinder rule)"));
                }
            }
        }
        if self.stiffness.fourier_mesh_harmonics == 0 {
            return Err(
                "invalid `stiffness.fourier_mesh_harmonics` = 0: must be at least 1".into(),
            );
        }
        Ok(())
    }

    /// The gear pair's design data in SI units (checked by
    /// [`geardyn::geometry::GearPair::new`]).
    pub fn pair_spec(&self) -> GearPairSpec {
        let p = &self.pair;
        let gear = |g: &GearToml| GearSpec {
            teeth: g.teeth,
            face_width: g.face_width_mm * 1e-3,
            profile_shift: g.profile_shift,
            bore_radius: g.bore_radius_mm * 1e-3,
        };
        GearPairSpec {
            normal_module: p.normal_module_mm * 1e-3,
            normal_pressure_angle: p.normal_pressure_angle_deg.to_radians(),
            helix_angle: p.helix_angle_deg.to_radians(),
            hand: p.hand,
            pinion: gear(&p.pinion),
            gear: gear(&p.gear),
            rack: RackSpec {
                addendum_coef: p.addendum_coef,
                clearance_coef: p.clearance_coef,
                tip_radius_coef: p.rack_tip_radius_coef,
            },
            material: Material {
                youngs_modulus: self.material.youngs_modulus_gpa * 1e9,
                poisson_ratio: self.material.poisson_ratio,
                density: self.material.density_kg_per_m3,
            },
        }
    }

    /// The checked gear pair.
    ///
    /// A half backlash of half the transverse base pitch or more is an
    /// input error (the backlash 2b is that pitch less the teeth: a larger
    /// one leaves no tooth, and a half backlash of 1e300 um overflowed the
    /// DTE statistics). A pair whose derived geometry is not finite (sizes so far from a
    /// gear's that the involute functions lose all precision, e.g. a module
    /// of 1e160 mm) is an input error naming the module.
    pub fn gear_pair(&self) -> Result<GearPair> {
        let pair = GearPair::new(self.pair_spec())?;
        let c = &pair.contact_ratios;
        let mut numbers = vec![
            c.transverse,
            c.overlap,
            c.total,
            pair.path_of_contact,
            pair.center_distance,
            pair.working_pressure_angle,
        ];
        for g in [&pair.pinion, &pair.gear] {
            numbers.extend([
                g.pitch_radius,
                g.base_radius,
                g.tip_radius,
                g.root_radius,
                g.form_radius,
                g.sap_radius,
                g.eap_radius,
                g.pitch_thickness,
                g.tip_thickness,
            ]);
        }
        if numbers.iter().any(|v| !v.is_finite()) {
            return Err(ScenarioError(format!(
                "invalid `pair.normal_module_mm` = {} with face widths {} and {} mm: the derived geometry is not finite (a module and face width of a real gear, millimetres to a few hundred, are allowed)",
                self.pair.normal_module_mm, self.pair.pinion.face_width_mm, self.pair.gear.face_width_mm
            ))
            .into());
        }
        // The backlash 2b along the line of action is the transverse base
        // pitch less both teeth's base thicknesses: below the pitch.
        let b = self.dynamics.half_backlash_um * 1e-6;
        if b >= 0.5 * pair.transverse_base_pitch {
            return Err(ScenarioError(format!(
                "invalid `dynamics.half_backlash_um` = {}: the backlash 2b must be less than the transverse base pitch {:.4} mm (the pitch less both teeth's thicknesses along the line of action); allowed: 0 to below {:.4} um for this pair",
                show(self.dynamics.half_backlash_um),
                pair.transverse_base_pitch * 1e3,
                0.5 * pair.transverse_base_pitch * 1e6
            ))
            .into());
        }
        Ok(pair)
    }

    /// Torques on the pinion and the gear [N m], in equilibrium:
    /// `T1 / r_b1 = T2 / r_b2` (the load acts along the line of action).
    pub fn torques(&self, pair: &GearPair) -> (f64, f64) {
        let ratio = pair.gear.base_radius / pair.pinion.base_radius;
        match self.load.torque_on {
            Which::Pinion => (self.load.torque_nm, self.load.torque_nm * ratio),
            Which::Gear => (self.load.torque_nm / ratio, self.load.torque_nm),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_is_the_seed_pair() {
        let s = Scenario::builtin();
        assert_eq!(s.pair_spec(), GearPairSpec::seed_paper());
        assert!(s.faults.is_empty());
    }

    #[test]
    fn builtin_dynamics_is_the_seed_table_3() {
        let s = Scenario::builtin();
        let pair = s.gear_pair().unwrap();
        assert_eq!(s.dynamics_params(&pair), DynamicsParams::seed_paper(&pair));
        let (t1, t2) = s.torques(&pair);
        assert!((t1 / pair.pinion.base_radius - t2 / pair.gear.base_radius).abs() < 1e-9);
        assert_eq!(t2, 3500.0);
        assert_eq!(s.solver.simulation_params(), SimulationParams::default());
        assert_eq!(s.fit_kind(), StiffnessFitKind::Linear);
    }

    #[test]
    fn builtin_round_trips_through_toml() {
        let s = Scenario::builtin();
        let again = Scenario::parse(&toml::to_string_pretty(&s).unwrap(), "round trip").unwrap();
        assert_eq!(s, again);
    }

    #[test]
    fn unknown_key_is_an_error_with_its_line() {
        let text = BUILTIN_TOML.replace("normal_module_mm = 7.0", "module = 7.0");
        let e = Scenario::parse(&text, "t").unwrap_err().to_string();
        assert!(e.contains("module") && e.contains("line"), "{e}");
    }

    #[test]
    fn wrong_type_is_an_error() {
        let text = BUILTIN_TOML.replace("teeth = 29", "teeth = 29.5");
        let e = Scenario::parse(&text, "t").unwrap_err().to_string();
        assert!(e.contains("teeth") || e.contains("integer"), "{e}");
        let text = BUILTIN_TOML.replace("teeth = 29", "teeth = \"29\"");
        assert!(Scenario::parse(&text, "t").is_err());
    }

    /// The built-in scenario reproduces the paper with its own model; a
    /// scenario that leaves `stiffness.model` out (or the whole section)
    /// gets the coupled model, geardyn's default; a wrong name is an error
    /// that names both models.
    #[test]
    fn stiffness_model_defaults_to_coupled() {
        assert_eq!(Scenario::builtin().stiffness.model, StiffnessModel::Paper);
        let text = BUILTIN_TOML.replace("model = \"paper\"", "");
        assert_ne!(text, BUILTIN_TOML);
        let t = Scenario::parse(&text, "t").unwrap();
        assert_eq!(t.stiffness.model, StiffnessModel::Coupled);
        assert_eq!(StiffnessToml::default().model, StiffnessModel::Coupled);
        let text = BUILTIN_TOML.replace("model = \"paper\"", "model = \"fe\"");
        let e = Scenario::parse(&text, "t").unwrap_err().to_string();
        assert!(e.contains("paper") && e.contains("coupled"), "{e}");
    }

    #[test]
    fn tooth_section_is_read_and_checked() {
        let s = Scenario::builtin();
        assert_eq!(s.stiffness.coupled_params(), CoupledParams::default());
        let text = BUILTIN_TOML.replace(
            "tooth_section = \"transverse\"",
            "tooth_section = \"normal\"",
        );
        let t = Scenario::parse(&text, "t").unwrap();
        assert_eq!(
            t.stiffness.coupled_params().tooth_section,
            ToothSection::Normal
        );
        let text = BUILTIN_TOML.replace("body_bending = true", "body_bending = false");
        let t = Scenario::parse(&text, "t").unwrap();
        assert!(!t.stiffness.coupled_params().body_bending);
        let text = BUILTIN_TOML.replace("body_bending = true", "body_bending = 1");
        let e = Scenario::parse(&text, "t").unwrap_err().to_string();
        assert!(e.contains("body_bending") || e.contains("bool"), "{e}");
        let text = BUILTIN_TOML.replace("tooth_plate = true", "tooth_plate = false");
        let t = Scenario::parse(&text, "t").unwrap();
        assert!(!t.stiffness.coupled_params().tooth_plate);
        let text = BUILTIN_TOML.replace("tooth_plate = true", "tooth_plate = \"yes\"");
        let e = Scenario::parse(&text, "t").unwrap_err().to_string();
        assert!(e.contains("tooth_plate") || e.contains("bool"), "{e}");
        let text = BUILTIN_TOML.replace(
            "tooth_section = \"transverse\"",
            "tooth_section = \"oblique\"",
        );
        let e = Scenario::parse(&text, "t").unwrap_err().to_string();
        assert!(
            e.contains("oblique") && e.contains("normal") && e.contains("line"),
            "{e}"
        );
    }

    #[test]
    fn malformed_toml_names_the_line() {
        let text = BUILTIN_TOML.replace("helix_angle_deg = 20.0", "helix_angle_deg = = 20.0");
        let e = Scenario::parse(&text, "t").unwrap_err().to_string();
        assert!(e.contains("line"), "{e}");
    }

    #[test]
    fn faults_parse() {
        let text = format!(
            "{BUILTIN_TOML}\n[[fault]]\nkind = \"crack\"\nq0_mm = 8.0\nlc_mm = 75.0\nangle_deg = 60.0\n\n[[fault]]\nkind = \"spall\"\nlength_mm = 35.0\nwidth_mm = 4.0\ndepth_mm = 1.2\nstart_mm = 49.76\n"
        );
        let s = Scenario::parse(&text, "t").unwrap();
        assert_eq!(s.faults.len(), 2);
        let bad = format!("{BUILTIN_TOML}\n[[fault]]\nkind = \"dent\"\n");
        assert!(Scenario::parse(&bad, "t").is_err());
    }
}
