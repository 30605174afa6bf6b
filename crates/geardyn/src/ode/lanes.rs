//! Several trajectories in one instruction stream: a lane vector of four
//! `f64`, the classic RK4 step over states laid out lane by lane, and the
//! choice between the AVX2 and the baseline instruction set at run time.
//!
//! # Layout
//! A batch of [`LANES`] trajectories of an `N`-state system is stored as
//! `[F64x4; N]`: entry `j` holds component `j` of every trajectory, so one
//! arithmetic operation on an [`F64x4`] serves the four trajectories (a
//! `vaddpd`/`vmulpd` on a 256-bit register where the CPU has AVX2, two
//! 128-bit SSE2 instructions otherwise). The operations of [`F64x4`] are
//! element-wise and round each lane as the scalar operation does (no fused
//! multiply-add, no reassociation: Rust never contracts `a * b + c`), so a
//! lane computes the scalar path's numbers to the bit when the same
//! operations are written in the same order.
//!
//! # Run-time choice
//! [`dispatch`] runs a loop ([`LaneKernel`]) with the AVX2/FMA instruction
//! set enabled (x86-64-v3, through [`pulp`]'s `V3::vectorize`, after
//! checking the CPU once) or, on a CPU without it or another architecture,
//! as compiled for the baseline. The loop must be inlined
//! (`#[inline(always)]` on what it calls) for the vector width to reach it. Enabling FMA does not
//! change any result: the code has no `mul_add`, and the compiler may not
//! fuse a separate multiply and add.
//!
//! # The step
//! [`rk4_lanes`] is the tableau of [`super::Rk4`] (Hairer, Norsett and
//! Wanner, *Solving ODEs I*, sec. II.1) with the same operations in the same
//! order on every lane: `k1 = f(t, y)`, `tmp = y + (h/2) k1`,
//! `k2 = f(t + h/2, tmp)`, `tmp = y + (h/2) k2`, `k3 = f(t + h/2, tmp)`,
//! `tmp = y + h k3`, `k4 = f(t + h, tmp)`, `y += (h/6) (k1 + 2 (k2 + k3) + k4)`.
//! Each lane has its own `t` and `h` (trajectories at different speeds
//! have different steps).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Trajectories per lane vector.
pub const LANES: usize = 4;

/// Four `f64` lanes, one per trajectory; every operation is element-wise
/// and rounds as the scalar operation does.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C, align(32))]
pub struct F64x4(pub [f64; LANES]);

impl F64x4 {
    /// Every lane `v`.
    #[inline(always)]
    pub fn splat(v: f64) -> Self {
        F64x4([v; LANES])
    }

    /// Lane `i` of `f`.
    #[inline(always)]
    pub fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        F64x4(std::array::from_fn(f))
    }

    #[inline(always)]
    fn map2(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let (a, b) = (self.0, o.0);
        F64x4([f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2]), f(a[3], b[3])])
    }

    /// `f64::max` per lane.
    #[inline(always)]
    pub fn max(self, o: Self) -> Self {
        self.map2(o, f64::max)
    }

    /// `f64::min` per lane.
    #[inline(always)]
    pub fn min(self, o: Self) -> Self {
        self.map2(o, f64::min)
    }

    /// `|x|` per lane.
    #[inline(always)]
    pub fn abs(self) -> Self {
        let a = self.0;
        F64x4([a[0].abs(), a[1].abs(), a[2].abs(), a[3].abs()])
    }

    /// Per lane: `if self > o { yes } else { no }` (a compare and a blend,
    /// no branch).
    #[inline(always)]
    pub fn gt_select(self, o: Self, yes: Self, no: Self) -> Self {
        let (a, b, y, n) = (self.0, o.0, yes.0, no.0);
        F64x4(std::array::from_fn(
            |i| if a[i] > b[i] { y[i] } else { n[i] },
        ))
    }

    /// Per lane: `if self >= o { yes } else { no }`.
    #[inline(always)]
    pub fn ge_select(self, o: Self, yes: Self, no: Self) -> Self {
        let (a, b, y, n) = (self.0, o.0, yes.0, no.0);
        F64x4(std::array::from_fn(
            |i| if a[i] >= b[i] { y[i] } else { n[i] },
        ))
    }

    /// The bit patterns of the lanes.
    #[inline(always)]
    pub fn to_bits(self) -> [u64; LANES] {
        let a = self.0;
        [
            a[0].to_bits(),
            a[1].to_bits(),
            a[2].to_bits(),
            a[3].to_bits(),
        ]
    }

    /// True when every lane is finite.
    pub fn all_finite(self) -> bool {
        self.0.iter().all(|x| x.is_finite())
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $f(self, o: F64x4) -> F64x4 {
                let (a, b) = (self.0, o.0);
                F64x4([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        let a = self.0;
        F64x4([-a[0], -a[1], -a[2], -a[3]])
    }
}

/// The instruction set [`dispatch`] runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LaneIsa {
    /// x86-64-v3 (AVX2, FMA): one 256-bit instruction per lane operation.
    Avx2,
    /// The compiled baseline (SSE2 on x86-64: two 128-bit instructions).
    Baseline,
}

impl std::fmt::Display for LaneIsa {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LaneIsa::Avx2 => "avx2",
            LaneIsa::Baseline => "baseline",
        })
    }
}

/// The instruction set [`dispatch`] picks on this CPU.
pub fn lane_isa() -> LaneIsa {
    #[cfg(target_arch = "x86_64")]
    if pulp::x86::V3::try_new().is_some() {
        return LaneIsa::Avx2;
    }
    LaneIsa::Baseline
}

/// A loop to run on the lanes' instruction set: [`dispatch`] runs
/// [`LaneKernel::run`] with AVX2 enabled where the CPU has it. Implement
/// `run` (and everything it calls that does the work) `#[inline(always)]`:
/// only code inlined into the dispatched function is compiled for AVX2 (a
/// closure would be compiled once, for the baseline, and called).
pub trait LaneKernel {
    /// What the loop returns.
    type Output;
    /// The loop.
    fn run(self) -> Self::Output;
}

/// Adapter of a kernel to `pulp`'s vectorized call.
#[cfg(target_arch = "x86_64")]
struct Call<K>(K);

#[cfg(target_arch = "x86_64")]
impl<K: LaneKernel> pulp::NullaryFnOnce for Call<K> {
    type Output = K::Output;
    #[inline(always)]
    fn call(self) -> K::Output {
        self.0.run()
    }
}

/// Runs the kernel `k` with the AVX2 instruction set enabled where the CPU
/// has it (checked once per process by `pulp`), else as compiled; `isa`
/// forces the baseline when it is [`LaneIsa::Baseline`] (for comparisons).
#[inline(always)]
pub fn dispatch<K: LaneKernel>(isa: LaneIsa, k: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    if isa == LaneIsa::Avx2 {
        if let Some(simd) = pulp::x86::V3::try_new() {
            return simd.vectorize(Call(k));
        }
    }
    let _ = isa;
    k.run()
}

/// The right-hand side of an `N`-state system in lanes, as [`rk4_lanes`]
/// calls it; implement `eval` `#[inline(always)]` (see [`LaneKernel`]).
pub trait LaneRhs<const N: usize> {
    /// Writes the right-hand side at `node` of the step for the states `y`.
    fn eval(&self, node: LaneNode, y: &[F64x4; N], k: &mut [F64x4; N]);
}

/// Where in the step a stage evaluates the right-hand side (the time is
/// `t`, `t + h/2` or `t + h`): a system evaluates its time-only part once
/// per node and passes it to the stages there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LaneNode {
    /// At `t`.
    Start,
    /// At `t + h/2` (stages 2 and 3).
    Middle,
    /// At `t + h`.
    End,
}

/// One classic RK4 step of [`LANES`] trajectories of an `N`-state system
/// (see the module documentation): `f(node, y, k)` writes the right-hand
/// side at that node of the step. The caller keeps the clocks; the times of
/// the nodes are `t`, `t + h/2` and `t + h` per lane, computed by the
/// caller as the scalar step computes them.
#[inline(always)]
pub fn rk4_lanes<const N: usize, F: LaneRhs<N>>(y: &mut [F64x4; N], h: F64x4, f: &F) {
    let half = F64x4::splat(0.5) * h;
    let mut k1 = [F64x4::default(); N];
    let mut k2 = [F64x4::default(); N];
    let mut k3 = [F64x4::default(); N];
    let mut k4 = [F64x4::default(); N];
    let mut tmp = [F64x4::default(); N];
    f.eval(LaneNode::Start, y, &mut k1);
    axpy(&mut tmp, y, half, &k1);
    f.eval(LaneNode::Middle, &tmp, &mut k2);
    axpy(&mut tmp, y, half, &k2);
    f.eval(LaneNode::Middle, &tmp, &mut k3);
    axpy(&mut tmp, y, h, &k3);
    f.eval(LaneNode::End, &tmp, &mut k4);
    let h6 = h / F64x4::splat(6.0);
    let two = F64x4::splat(2.0);
    for i in 0..N {
        y[i] = y[i] + h6 * (k1[i] + two * (k2[i] + k3[i]) + k4[i]);
    }
}

/// `out = y + a k`.
#[inline(always)]
fn axpy<const N: usize>(out: &mut [F64x4; N], y: &[F64x4; N], a: F64x4, k: &[F64x4; N]) {
    for i in 0..N {
        out[i] = y[i] + a * k[i];
    }
}

/// Lane `l` of a batch of states, as one state.
pub fn lane<const N: usize>(y: &[F64x4; N], l: usize) -> [f64; N] {
    std::array::from_fn(|j| y[j].0[l])
}

/// Writes the state `x` into lane `l` of a batch.
pub fn set_lane(y: &mut [F64x4], l: usize, x: &[f64]) {
    for (j, v) in y.iter_mut().enumerate() {
        v.0[l] = x[j];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ode::{rk4_step, OdeSystem};

    /// y'' = -w^2 y - c y' with a different w per trajectory.
    struct Osc(f64);
    impl OdeSystem for Osc {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[1];
            dy[1] = -(self.0 * self.0) * y[0] - 0.1 * y[1];
        }
    }

    struct OscLanes([f64; LANES]);
    impl LaneRhs<2> for OscLanes {
        #[inline(always)]
        fn eval(&self, _: LaneNode, x: &[F64x4; 2], k: &mut [F64x4; 2]) {
            k[0] = x[1];
            let w2 = F64x4(self.0.map(|w| -(w * w)));
            k[1] = w2 * x[0] - F64x4::splat(0.1) * x[1];
        }
    }
    struct Run<'a>(&'a mut [F64x4; 2], F64x4, [f64; LANES]);
    impl LaneKernel for Run<'_> {
        type Output = ();
        #[inline(always)]
        fn run(self) {
            let f = OscLanes(self.2);
            for _ in 0..1000 {
                rk4_lanes(self.0, self.1, &f);
            }
        }
    }

    #[test]
    fn lanes_step_as_the_scalar_step_to_the_bit_on_both_instruction_sets() {
        let w = [0.5, 1.0, 1.7, 3.1];
        let h = F64x4([0.01, 0.013, 0.007, 0.02]);
        for isa in [lane_isa(), LaneIsa::Baseline] {
            let mut y = [F64x4::splat(1.0), F64x4::splat(0.0)];
            dispatch(isa, Run(&mut y, h, w));
            for (l, &wl) in w.iter().enumerate() {
                let (mut t, mut ys) = (0.0, [1.0, 0.0]);
                for _ in 0..1000 {
                    rk4_step(&Osc(wl), &mut t, &mut ys, h.0[l]);
                }
                assert_eq!(lane(&y, l), ys, "lane {l} on {isa}");
            }
        }
    }
}
