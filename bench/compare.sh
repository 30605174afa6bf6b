#!/usr/bin/env bash
# Runs the Rust RK4 step of the full 6-DOF model (the case
# geardyn::dynamics::Rk4Benchmark, examples/rk4_steps.rs) and the pure-Python
# baseline (bench/python/gear6dof.py) on the same case, checks that both end
# at the same dynamic transmission error, and prints the time ratio measured
# in this one run. Usage: bench/compare.sh [RUST_STEPS] [PYTHON_STEPS]
# The example is built with the release profile (BENCH_PROFILE=NAME picks
# another; fat LTO with one codegen unit saved 4 % of the instructions per
# step and no measurable time, so it is not the default). Where `perf` is
# available the long Rust run also reports task-clock (CPU time, less
# sensitive to a loaded machine than wall time) and, where the machine
# exposes them, instructions and cycles.
# For criterion's statistics run
# `cargo bench -p geardyn --bench dynamics_step`.
set -euo pipefail
cd "$(dirname "$0")/.."
rust_steps=${1:-5000000}
py_steps=${2:-100000}
profile=${BENCH_PROFILE:-release}

cargo build -q --profile "$profile" -p geardyn --example rk4_steps --example rk4_lane_steps
bin=target/$profile/examples/rk4_steps
lane_bin=target/$profile/examples/rk4_lane_steps
echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | xargs), $(grep -m1 'cpu MHz' /proc/cpuinfo | cut -d: -f2- | xargs) MHz; load average at the start: $(cut -d' ' -f1 /proc/loadavg) on $(nproc) CPUs"

have_perf=""
command -v perf >/dev/null 2>&1 && have_perf=1

# Same step count on both sides first: the results must agree.
check_rust=$("$bin" "$py_steps")
py_counters=""
if [ -n "$have_perf" ]; then
  py_counters=$(mktemp)
  check_py=$(perf stat -x, -o "$py_counters" -e task-clock python3 bench/python/gear6dof.py "$py_steps")
else
  check_py=$(python3 bench/python/gear6dof.py "$py_steps")
fi
echo "$check_rust"
echo "$check_py"
d_rust=$(sed -E 's/.*final delta ([-0-9.e]+) um.*/\1/' <<<"$check_rust")
d_py=$(sed -E 's/.*final delta ([-0-9.e]+) um.*/\1/' <<<"$check_py")
python3 - "$d_rust" "$d_py" <<'PY'
import sys
a, b = float(sys.argv[1]), float(sys.argv[2])
rel = abs(a - b) / abs(b)
print(f"same model: final delta differs by {rel:.2e} (relative)")
if rel > 1e-8:
    sys.exit("the two implementations disagree")
PY

# Timing: many more Rust steps, so both runs last about as long.
counters=""
if [ -n "$have_perf" ]; then
  counters=$(mktemp)
  long_rust=$(perf stat -x, -o "$counters" -e task-clock,instructions,cycles "$bin" "$rust_steps")
else
  long_rust=$("$bin" "$rust_steps")
fi
echo "$long_rust"
ns_rust=$(sed -E 's/.* ([0-9.]+) ns\/step.*/\1/' <<<"$long_rust")
ns_py=$(sed -E 's/.* ([0-9.]+) ns\/step.*/\1/' <<<"$check_py")
python3 - "$ns_rust" "$ns_py" "$rust_steps" "$py_steps" "$counters" "$py_counters" <<'PY'
import os, sys
r, p = float(sys.argv[1]), float(sys.argv[2])
steps, py_steps = int(sys.argv[3]), int(sys.argv[4])
counters, py_counters = sys.argv[5], sys.argv[6]
print(f"wall: Rust {r:.1f} ns/step, Python {p:.1f} ns/step: Python / Rust = {p / r:.0f}")

def read(path):
    """perf stat -x, output as {event: value or None}."""
    out = {}
    for line in open(path):
        f = line.strip().split(",")
        if len(f) >= 3 and not line.startswith("#"):
            out[f[2]] = float(f[0]) if f[0] and f[0][0].isdigit() else None
    os.unlink(path)
    return out

if counters:
    c = read(counters)
    cp = read(py_counters)
    tr = c["task-clock"] * 1e6 / steps
    tp = cp["task-clock"] * 1e6 / py_steps
    print(f"task-clock: Rust {tr:.1f} ns/step, Python {tp:.1f} ns/step: Python / Rust = {tp / tr:.0f}")
    for event in ("instructions", "cycles"):
        v = c.get(event)
        print(f"Rust {event}: " + (f"{v / steps:.0f} per step" if v else "not counted on this machine"))
print(f"(load average at the end: {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs)")
PY

# The lane step (four trajectories per SIMD instruction) against the scalar
# step in one run, and its ratio to the Python step.
lanes=$("$lane_bin" compare 1000000)
echo "$lanes"
ns_lane=$(sed -E 's/.*lanes \([a-z0-9]+\) ([0-9.]+) ns\/step per trajectory.*/\1/' <<<"$lanes")
python3 -c "import sys; print(f'Python / lane step per trajectory = {float(sys.argv[2]) / float(sys.argv[1]):.0f}')" "$ns_lane" "$ns_py"
