//! One point of a sweep: the scenario with the point's fields, its mesh
//! stiffness (with the growing fault at the point's size), the model at the
//! point's speed, and one case of a study ([`geardyn::studies::run_case`]):
//! the same numbers as `geardyn bifurcation` at that speed.

use std::collections::HashMap;

use geardyn::analysis::SweepMode;
use geardyn::dynamics::GearDynamics;
use geardyn::faults::Fault;
use geardyn::geometry::GearPair;
use geardyn::ode::lanes::LANES;
use geardyn::stiffness::MeshStiffness;
use geardyn::studies::{detail_run, run_cases_batched, SectionClock, StudyParams};

use super::grid::{AxisKind, Grid};
use crate::faults::{Growing, SeverityModel};
use crate::run::{case_extremes, impact_name, mesh_stiffness, Clock, StudySettings};
use crate::{Scenario, ScenarioError};

/// How a point ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// The run finished.
    Ok,
    /// The run diverged (its case records why).
    Failed,
    /// The point's inputs are not a valid scenario (infeasible geometry,
    /// a value out of range): nothing was run.
    Invalid,
}

impl Status {
    /// The name in the store.
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
            Status::Invalid => "invalid",
        }
    }
}

/// The result of one point, in field units.
#[derive(Debug, Clone, PartialEq)]
pub struct PointResult {
    /// Index in the grid.
    pub index: u64,
    /// The axes' values.
    pub values: Vec<f64>,
    /// How it ended.
    pub status: Status,
    /// Why it failed or was invalid.
    pub message: Option<String>,
    /// Motion label (`period-1`, `chaotic`, ...).
    pub label: Option<String>,
    /// Largest Lyapunov exponent per section period, lambda_1 T.
    pub exponent_per_period: Option<f64>,
    /// Mesh force extremes [N] and DTE extremes [um]: min, max, min, max.
    pub extremes: Option<[f64; 4]>,
    /// `none`, `single_sided` or `double_sided`.
    pub impact_state: Option<&'static str>,
    /// RK4 steps per mesh period used.
    pub steps_per_mesh_period: Option<u32>,
    /// Section points (delta [um], its rate [mm/s]) when the grid keeps them.
    pub section: Vec<[f64; 2]>,
    /// The indicators of [`INDICATOR_COLUMNS`] when the grid asks for them
    /// (each `None` where the signal gives no finite value).
    pub indicators: Option<Vec<Option<f64>>>,
    /// The decimated DTE signal: times from the record's start [s] and
    /// delta [um], when the grid keeps it.
    pub signal: Vec<[f64; 2]>,
}

/// What each point keeps beyond its case summary.
/// A point ready to run, or its result (see [`PointRunner::run_all`]).
enum Prepared {
    /// Not run: invalid inputs.
    Done(PointResult),
    /// Run with its record kept (signal, indicators).
    Detail(PointResult, GearDynamics, std::sync::Arc<Base>),
    /// Run for its summary only; `bool`: the pair is faulty.
    Plain(PointResult, GearDynamics, bool),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Keep {
    /// The section points.
    pub section: bool,
    /// The condition indicators of the DTE.
    pub indicators: bool,
    /// The DTE decimated to at most this many samples (0: none).
    pub signal_samples: usize,
}

/// Most samples of a point's kept signal.
pub const MAX_SIGNAL_SAMPLES: usize = 100_000;

/// The study settings of a grid's runs and what each point keeps: the one
/// parser of the `[study]` table.
pub fn settings(grid: &Grid) -> Result<(StudySettings, Keep), ScenarioError> {
    let s = &grid.file.study;
    let clock = match s.clock.as_deref() {
        None | Some("auto") => None,
        Some("mesh") => Some(Clock::Mesh),
        Some("revolution") => Some(Clock::Revolution),
        Some(c) => {
            return Err(ScenarioError(format!(
                "study.clock = {c:?}: must be \"auto\", \"mesh\" or \"revolution\""
            )))
        }
    };
    let signal_samples = s.signal_samples.unwrap_or(0);
    if signal_samples > MAX_SIGNAL_SAMPLES {
        return Err(ScenarioError(format!(
            "study.signal_samples = {signal_samples}: must be 0 to {MAX_SIGNAL_SAMPLES}"
        )));
    }
    Ok((
        StudySettings {
            clock,
            steps_per_mesh: s.steps_per_mesh,
            transient_mesh_periods: s.transient_mesh_periods,
            points: s.points,
            no_exponent: !s.exponent.unwrap_or(true),
        },
        Keep {
            section: s.section.unwrap_or(false),
            indicators: s.indicators.unwrap_or(false),
            signal_samples,
        },
    ))
}

/// The indicator columns of a point, in order: the paper's five of the DTE,
/// the gear metrics of its TSA, and NA4, NB4, NA4*, NB4* after the last
/// revolution (NA4* and NB4* against their running averages).
pub const INDICATOR_COLUMNS: [&str; 17] = [
    "kurtosis",
    "rms_um",
    "shape_factor",
    "crest_factor",
    "impulse_factor",
    "tsa_fm0",
    "tsa_fm4",
    "tsa_m6a",
    "tsa_m8a",
    "tsa_energy_ratio",
    "tsa_sideband_level_factor",
    "tsa_sideband_index",
    "tsa_energy_operator",
    "tsa_na4",
    "tsa_nb4",
    "tsa_na4_star",
    "tsa_nb4_star",
];

/// What a point's model is built from, shared by the points that differ
/// only in speed.
struct Base {
    scenario: Scenario,
    pair: GearPair,
    k: MeshStiffness,
    faulty: bool,
}

/// Runs points, keeping the mesh stiffness of the last non-speed values so
/// that the points of a chunk that differ only in speed share it.
pub struct PointRunner<'a> {
    scenario: &'a Scenario,
    faults: Vec<Fault>,
    grid: &'a Grid,
    settings: StudySettings,
    keep: Keep,
    cache: HashMap<Vec<u64>, std::result::Result<std::sync::Arc<Base>, String>>,
}

impl<'a> PointRunner<'a> {
    /// A runner for `grid` over `scenario` with its own faults `faults`.
    pub fn new(
        scenario: &'a Scenario,
        faults: Vec<Fault>,
        grid: &'a Grid,
    ) -> Result<PointRunner<'a>, ScenarioError> {
        let (settings, keep) = settings(grid)?;
        Ok(PointRunner {
            scenario,
            faults,
            grid,
            settings,
            keep,
            cache: HashMap::new(),
        })
    }

    fn base(&mut self, values: &[f64]) -> std::result::Result<std::sync::Arc<Base>, String> {
        let key: Vec<u64> = self
            .grid
            .axes
            .iter()
            .zip(values)
            .filter(|(a, _)| a.kind != AxisKind::Speed)
            .map(|(_, v)| v.to_bits())
            .collect();
        if let Some(b) = self.cache.get(&key) {
            return b.clone();
        }
        let b = self.make_base(values).map(std::sync::Arc::new);
        // One entry: a chunk's points come in grid order.
        self.cache.clear();
        self.cache.insert(key, b.clone());
        b
    }

    fn make_base(&self, values: &[f64]) -> std::result::Result<Base, String> {
        let mut fields = Vec::new();
        let mut growing = None;
        for (a, &v) in self.grid.axes.iter().zip(values) {
            match &a.kind {
                AxisKind::Field(path) => {
                    // An integer field (teeth) takes whole values only.
                    let value = match self.scenario.field(path) {
                        Ok(toml::Value::Integer(_)) if v.fract() == 0.0 && v.abs() < 9e15 => {
                            toml::Value::Integer(v as i64)
                        }
                        Ok(toml::Value::Integer(_)) => {
                            return Err(format!(
                                "invalid {path} = {v}: the field takes whole numbers"
                            ))
                        }
                        _ => toml::Value::Float(v),
                    };
                    fields.push((path.clone(), Some(value)));
                }
                AxisKind::Crack => growing = Some((Growing::Crack, v)),
                AxisKind::Spall => growing = Some((Growing::Spall, v)),
                AxisKind::Speed => {}
            }
        }
        let scenario = if fields.is_empty() {
            self.scenario.clone()
        } else {
            self.scenario
                .with_fields(&fields)
                .map_err(|e| e.to_string())?
        };
        let (pair, k) = match growing {
            Some((kind, v)) => {
                let sev = SeverityModel::new(&scenario, self.faults.clone(), kind)
                    .map_err(|e| format!("{e:#}"))?;
                sev.check(v).map_err(|e| e.to_string())?;
                let k = sev.stiffness(v).map_err(|e| e.to_string())?;
                (sev.pair.clone(), k)
            }
            None => {
                let pair = scenario.gear_pair().map_err(|e| format!("{e:#}"))?;
                let k = mesh_stiffness(&scenario, &self.faults).map_err(|e| format!("{e:#}"))?;
                (pair, k)
            }
        };
        Ok(Base {
            scenario,
            pair,
            k,
            faulty: growing.is_some() || !self.faults.is_empty(),
        })
    }

    fn model(
        &mut self,
        values: &[f64],
    ) -> std::result::Result<(GearDynamics, bool, std::sync::Arc<Base>), String> {
        let base = self.base(values)?;
        let rpm = self
            .grid
            .axes
            .iter()
            .zip(values)
            .find(|(a, _)| a.kind == AxisKind::Speed)
            .map_or(base.scenario.solver.speed_rpm, |(_, v)| *v);
        crate::limits::check_speeds(&base.scenario, &base.pair, &[rpm])
            .map_err(|e| e.to_string())?;
        let m = base
            .scenario
            .dynamics_model(&base.pair, &base.k, rpm)
            .map_err(|e| format!("{e:#}"))?;
        Ok((m, base.faulty, base))
    }

    fn params(&self, faulty: bool) -> StudyParams {
        let clock = if faulty {
            SectionClock::Revolution
        } else {
            SectionClock::MeshPeriod
        };
        self.settings
            .params_with_clock(SweepMode::Independent, clock)
    }

    /// The indicators of a point's DTE (as `geardyn.indicators` computes
    /// them: the record resampled per revolution at its own step count, the
    /// gear metrics with the scenario's `[indicators]` options). A signal
    /// the indicators refuse (shorter than a revolution) gives nulls.
    fn indicators(
        &self,
        base: &Base,
        model: &GearDynamics,
        d: &geardyn::studies::DetailRun,
        steps_per_mesh: usize,
    ) -> Vec<Option<f64>> {
        let none = vec![None; INDICATOR_COLUMNS.len()];
        let teeth = model.params().pinion_teeth as usize;
        if d.time_s.len() < 2 {
            return none;
        }
        let dt = d.time_s[1] - d.time_s[0];
        let delta_um: Vec<f64> = d.delta_m.iter().map(|x| x * 1e6).collect();
        let position = geardyn::indicators::ShaftPosition::Uniform {
            sample_rate_hz: 1.0 / dt,
            revolution_period_s: 1.0 / d.rotation_frequency_hz,
        };
        let Ok(ind) = crate::run::signal_indicators(
            &delta_um,
            position,
            teeth,
            teeth * steps_per_mesh,
            // The point's own scenario: an axis may set [indicators].
            &base.scenario.indicators,
            crate::run::StarReference::default(),
        ) else {
            return none;
        };
        let (p, m) = (&ind.paper, &ind.tsa_metrics);
        let last = |v: &[f64]| v.last().copied();
        [
            Some(p.kurtosis),
            Some(p.rms),
            Some(p.shape_factor),
            Some(p.crest_factor),
            Some(p.impulse_factor),
            Some(m.fm0),
            Some(m.fm4),
            Some(m.m6a),
            Some(m.m8a),
            Some(m.energy_ratio),
            Some(m.sideband_level_factor),
            Some(m.sideband_index),
            Some(m.energy_operator),
            last(&ind.na4),
            last(&ind.nb4),
            last(&ind.na4_star),
            last(&ind.nb4_star),
        ]
        .into_iter()
        .map(|v| v.filter(|x| x.is_finite()))
        .collect()
    }

    /// Runs point `index` with `values`. A point that cannot be built is
    /// [`Status::Invalid`] with the reason; one that diverges is
    /// [`Status::Failed`].
    pub fn run(&mut self, index: u64, values: Vec<f64>) -> PointResult {
        self.run_all([(index, values)]).remove(0)
    }

    /// Runs the points `(index, values)` in order ([`PointRunner::run`]
    /// each). Consecutive points that need no stored signal and share their
    /// study settings run four at a time in SIMD lanes
    /// (`geardyn::studies::run_cases_batched`), which gives each the
    /// numbers it gets alone, to the bit.
    pub fn run_all(
        &mut self,
        points: impl IntoIterator<Item = (u64, Vec<f64>)>,
    ) -> Vec<PointResult> {
        let mut out = Vec::new();
        // Plain points waiting for a batch: result so far, model, faulty.
        let mut batch: Vec<(PointResult, GearDynamics, bool)> = Vec::new();
        let flush = |batch: &mut Vec<(PointResult, GearDynamics, bool)>,
                     out: &mut Vec<PointResult>,
                     runner: &Self| {
            let Some(faulty) = batch.first().map(|b| b.2) else {
                return;
            };
            let params = runner.params(faulty);
            let (rows, models): (Vec<PointResult>, Vec<GearDynamics>) =
                batch.drain(..).map(|(r, m, _)| (r, m)).unzip();
            let rpms: Vec<f64> = models.iter().map(|m| m.pinion_speed_rpm()).collect();
            let cases = run_cases_batched(&models, &rpms, &params);
            for ((r, model), c) in rows.into_iter().zip(&models).zip(cases) {
                out.push(runner.finish(r, model, None, c.map(|c| (c, None))));
            }
        };
        for (index, values) in points {
            match self.prepare(index, values) {
                Prepared::Done(r) => {
                    flush(&mut batch, &mut out, self);
                    out.push(r);
                }
                Prepared::Detail(r, model, base) => {
                    flush(&mut batch, &mut out, self);
                    let params = self.params(base.faulty);
                    let run = detail_run(&model, None, &params).map(|d| (d.case.clone(), Some(d)));
                    out.push(self.finish(r, &model, Some(base.as_ref()), run));
                }
                Prepared::Plain(r, model, faulty) => {
                    if batch.first().is_some_and(|b| b.2 != faulty) || batch.len() == LANES {
                        flush(&mut batch, &mut out, self);
                    }
                    batch.push((r, model, faulty));
                }
            }
        }
        flush(&mut batch, &mut out, self);
        out
    }

    /// A point's model and what it needs run, or its result when it cannot
    /// be run.
    fn prepare(&mut self, index: u64, values: Vec<f64>) -> Prepared {
        let mut r = PointResult {
            index,
            values,
            status: Status::Invalid,
            message: None,
            label: None,
            exponent_per_period: None,
            extremes: None,
            impact_state: None,
            steps_per_mesh_period: None,
            section: Vec::new(),
            indicators: None,
            signal: Vec::new(),
        };
        let (model, faulty, base) = match self.model(&r.values) {
            Ok(m) => m,
            Err(e) => {
                r.message = Some(e);
                return Prepared::Done(r);
            }
        };
        let params = self.params(faulty);
        if let Err(e) = params.check_case(&model) {
            r.message = Some(e.to_string());
            return Prepared::Done(r);
        }
        if self.keep.indicators || self.keep.signal_samples > 0 {
            Prepared::Detail(r, model, base)
        } else {
            Prepared::Plain(r, model, faulty)
        }
    }

    /// The point's result from its run (with the detail run when the grid
    /// keeps its signal: then `base` is the point's).
    fn finish(
        &self,
        mut r: PointResult,
        model: &GearDynamics,
        base: Option<&Base>,
        run: geardyn::Result<(
            geardyn::studies::CaseResult,
            Option<geardyn::studies::DetailRun>,
        )>,
    ) -> PointResult {
        let (c, detail) = match run {
            Ok(x) => x,
            Err(e) => {
                r.status = Status::Failed;
                r.message = Some(e.to_string());
                return r;
            }
        };
        r.steps_per_mesh_period = Some(c.steps_per_mesh_period as u32);
        r.label = Some(c.label().to_string());
        match &c.failure {
            Some(why) => {
                r.status = Status::Failed;
                r.message = Some(why.clone());
            }
            None => {
                r.status = Status::Ok;
                r.exponent_per_period = c
                    .exponent
                    .as_ref()
                    .map(|e| e.per_period)
                    .filter(|x| x.is_finite());
                r.extremes = case_extremes(&c);
                r.impact_state = c.impact_state.map(|s| impact_name(Some(s)));
                if self.keep.section {
                    r.section = c.section.iter().map(|p| [p[0] * 1e6, p[1] * 1e3]).collect();
                }
                if let (Some(d), Some(base)) = (&detail, base) {
                    let n = self.keep.signal_samples;
                    if n > 0 && !d.time_s.is_empty() {
                        let stride = d.time_s.len().div_ceil(n);
                        r.signal = (0..d.time_s.len())
                            .step_by(stride)
                            .map(|i| [d.time_s[i], d.delta_m[i] * 1e6])
                            .collect();
                    }
                    if self.keep.indicators {
                        r.indicators =
                            Some(self.indicators(base, model, d, c.steps_per_mesh_period));
                    }
                }
            }
        }
        r
    }
}
