//! The fixed case of the RK4 step benchmark (issue 5, "Benchmark").

use super::lanes::{GearLanes, LaneExcitation};
use super::model::{GearDynamics, MeshExcitation, STATES};
use super::params::DynamicsParams;
use super::simulate::{rpm_to_rad_s, DEFAULT_POINTS_PER_MESH_PERIOD};
use crate::error::Result;
use crate::geometry::GearPair;
use crate::ode::lanes::{lane, set_lane, F64x4, LaneIsa, LANES};
use crate::ode::{rk4_step_forced, ForcedSystem};
use crate::stiffness::{MeshStiffness, StiffnessFitKind};

/// Pinion speed of the benchmark case \[rpm\].
pub const BENCHMARK_RPM: f64 = 5000.0;

/// The RK4 benchmark case of the full 6-DOF model, one definition for the
/// criterion bench (`benches/dynamics_step.rs`), the timing example
/// (`examples/rk4_steps.rs`), `geardyn bench` and the allocation test; the
/// pure-Python baseline `bench/python/gear6dof.py` implements the same case.
///
/// The case: the seed pair ([`GearPair::seed_paper`]) with the seed
/// paper's Table 3 parameters ([`DynamicsParams::seed_paper`]) at
/// [`BENCHMARK_RPM`], backlash on, a piecewise-constant double/triple-contact
/// mesh stiffness (1.25e9 N/m for the first 45 % of each mesh period, 8.5e8
/// N/m for the rest, 64 samples per mesh period, z1 = 29 periods per
/// revolution, linear interpolation), the fixed RK4 step of
/// [`DEFAULT_POINTS_PER_MESH_PERIOD`] points per mesh period, started from
/// the static equilibrium ([`GearDynamics::static_state`]) at `tau = 0`.
/// Time advances by `tau += h` after every step, as in the Python baseline,
/// so both end at the same state after the same number of steps. The step
/// is [`rk4_step_forced`], as in [`crate::dynamics::simulate`].
#[derive(Debug, Clone)]
pub struct Rk4Benchmark {
    model: GearDynamics,
    step: f64,
    tau: f64,
    state: [f64; STATES],
    excitation: MeshExcitation,
}

impl Rk4Benchmark {
    /// The double/triple-contact stiffness of the case over one revolution.
    ///
    /// # Errors
    /// None in practice (the values are fixed and valid); the
    /// [`MeshStiffness::new`] check is passed on.
    pub fn stiffness() -> Result<MeshStiffness> {
        let (z1, per_mesh) = (29u32, 64usize);
        let values = (0..per_mesh * z1 as usize)
            .map(|i| {
                if ((i % per_mesh) as f64) < 0.45 * per_mesh as f64 {
                    1.25e9
                } else {
                    8.5e8
                }
            })
            .collect();
        MeshStiffness::new(values, Vec::new(), z1)
    }

    /// The case at its start (static equilibrium, `tau = 0`).
    ///
    /// # Errors
    /// None in practice; errors of [`GearDynamics::new`] are passed on.
    pub fn new() -> Result<Self> {
        let params = DynamicsParams::seed_paper(&GearPair::seed_paper());
        let model = GearDynamics::new(
            params,
            &Self::stiffness()?,
            StiffnessFitKind::Linear,
            rpm_to_rad_s(BENCHMARK_RPM),
        )?;
        let step = model.mesh_period_tau() / DEFAULT_POINTS_PER_MESH_PERIOD as f64;
        let state = model.static_state();
        let excitation = model.forcing(0.0);
        Ok(Rk4Benchmark {
            model,
            step,
            tau: 0.0,
            state,
            excitation,
        })
    }

    /// One RK4 step ([`rk4_step_forced`]): the timed unit of the benchmark.
    #[inline]
    pub fn advance(&mut self) {
        rk4_step_forced(
            &self.model,
            &mut self.tau,
            &mut self.state,
            self.step,
            &mut self.excitation,
        );
    }

    /// The model.
    pub fn model(&self) -> &GearDynamics {
        &self.model
    }

    /// RK4 step in dimensionless time.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Current dimensionless time.
    pub fn tau(&self) -> f64 {
        self.tau
    }

    /// Current dimensionless state.
    pub fn state(&self) -> &[f64; STATES] {
        &self.state
    }

    /// `steps` RK4 steps.
    pub fn run(&mut self, steps: usize) {
        for _ in 0..steps {
            self.advance();
        }
    }

    /// Dynamic transmission error of the current state \[um\], the figure
    /// compared with the Python baseline.
    pub fn delta_um(&self) -> f64 {
        self.model.delta(self.tau, &self.state) * 1e6
    }
}

/// Pinion speeds of the four lanes of [`Rk4LaneBenchmark`] \[rpm\]: the
/// benchmark speed and three more (a speed sweep's neighbours).
pub const LANE_BENCHMARK_RPM: [f64; LANES] = [BENCHMARK_RPM, 5500.0, 6000.0, 6500.0];

/// The RK4 benchmark case of [`Rk4Benchmark`] at the four speeds of
/// [`LANE_BENCHMARK_RPM`], advanced together by the lane step
/// ([`GearLanes::step_full_forced`], the lane form of [`rk4_step_forced`]):
/// lane 0 is [`Rk4Benchmark`] itself, to the bit, so the time of one lane
/// step over four is the time per trajectory to set beside
/// [`Rk4Benchmark::advance`].
#[derive(Debug, Clone)]
pub struct Rk4LaneBenchmark {
    models: Vec<GearDynamics>,
    isa: LaneIsa,
    step: F64x4,
    tau: F64x4,
    state: [F64x4; STATES],
    excitation: LaneExcitation,
}

impl Rk4LaneBenchmark {
    /// The four lanes at their start (static equilibria, `tau = 0`), on the
    /// instruction set `isa` ([`crate::ode::lanes::lane_isa`] for the best
    /// this CPU has).
    ///
    /// # Errors
    /// None in practice; errors of [`GearDynamics::new`] are passed on.
    pub fn new(isa: LaneIsa) -> Result<Self> {
        let params = DynamicsParams::seed_paper(&GearPair::seed_paper());
        let k = Rk4Benchmark::stiffness()?;
        let models = LANE_BENCHMARK_RPM
            .iter()
            .map(|&rpm| GearDynamics::new(params, &k, StiffnessFitKind::Linear, rpm_to_rad_s(rpm)))
            .collect::<Result<Vec<_>>>()?;
        let step =
            F64x4::from_fn(|l| models[l].mesh_period_tau() / DEFAULT_POINTS_PER_MESH_PERIOD as f64);
        let mut state = [F64x4::default(); STATES];
        for (l, m) in models.iter().enumerate() {
            set_lane(&mut state, l, &m.static_state());
        }
        let tau = F64x4::splat(0.0);
        let excitation = {
            let refs: Vec<&GearDynamics> = models.iter().collect();
            GearLanes::new(&refs)
                .expect("a linear table: covered by the lanes")
                .excitation(tau)
        };
        Ok(Rk4LaneBenchmark {
            models,
            isa,
            step,
            tau,
            state,
            excitation,
        })
    }

    /// `steps` lane steps (each advances all four trajectories by one RK4
    /// step), in one run on the chosen instruction set.
    pub fn run(&mut self, steps: usize) {
        let refs: Vec<&GearDynamics> = self.models.iter().collect();
        let lanes = GearLanes::new(&refs).expect("a linear table: covered by the lanes");
        lanes.advance_full_forced(
            self.isa,
            &mut self.tau,
            &mut self.state,
            self.step,
            &mut self.excitation,
            steps as u64,
        );
    }

    /// The state of lane `l`.
    pub fn state(&self, l: usize) -> [f64; STATES] {
        lane(&self.state, l)
    }

    /// Dynamic transmission error of lane `l` \[um\].
    pub fn delta_um(&self, l: usize) -> f64 {
        self.models[l].delta(self.tau.0[l], &self.state(l)) * 1e6
    }
}
