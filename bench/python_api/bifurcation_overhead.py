"""Overhead of the Python package against the CLI, measured side by side in
one run on one machine.

1. The 901-speed healthy bifurcation (1000..10000 rpm by 10, exponents on):
   ``geardyn bifurcation`` (the CLI, end to end, writing its CSV, JSON and
   plots) against ``geardyn.bifurcation`` from Python (end to end, arrays
   returned), alternated, ``--repeats`` times each. Target: Python within 5 %
   of the CLI.
2. Arrays: the time to return a long simulation's ``samples x 12`` table
   from Rust against the time numpy takes to copy that array once (a
   per-element Python conversion would take about 50 ns an element, 100x a
   copy).

    python bench/python_api/bifurcation_overhead.py [--repeats 3] [--cli target/release/geardyn]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import geardyn

ROOT = Path(__file__).resolve().parents[2]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--cli", default=str(ROOT / "target" / "release" / "geardyn"))
    args = ap.parse_args()

    speeds = geardyn.speed_grid(1000, 10000, 10)
    cli_t, py_t = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeats):
            t0 = time.perf_counter()
            subprocess.run(
                [
                    args.cli,
                    "bifurcation",
                    "--from",
                    "1000",
                    "--to",
                    "10000",
                    "--step",
                    "10",
                    "--out",
                    os.path.join(tmp, f"b{i}"),
                ],
                check=True,
                capture_output=True,
            )
            cli_t.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            b = geardyn.bifurcation(speeds=speeds)
            py_t.append(time.perf_counter() - t0)
            assert len(b.legs[0]) == 901
    c, p = statistics.median(cli_t), statistics.median(py_t)
    cmin, pmin = min(cli_t), min(py_t)
    print(f"901-speed bifurcation, {os.cpu_count()} cores, {args.repeats} runs each, alternated")
    print(f"  CLI    median {c:.3f} s  (runs {', '.join(f'{t:.3f}' for t in cli_t)})")
    print(f"  Python median {p:.3f} s  (runs {', '.join(f'{t:.3f}' for t in py_t)})")
    print(
        f"  Python / CLI = {p / c:.3f} by medians, {pmin / cmin:.3f} by fastest runs (target <= 1.05)"
    )

    s = geardyn.Scenario.builtin().replace(**{"solver.record_revolutions": 200})
    t0 = time.perf_counter()
    r = geardyn.simulate(s, speed_rpm=5000)
    total = time.perf_counter() - t0
    n = r.table.size
    t0 = time.perf_counter()
    for _ in range(10):
        np.array(r.table, copy=True)
    copy = (time.perf_counter() - t0) / 10
    print(
        f"simulation with {r.table.shape[0]} samples x 12: {total:.3f} s in all; numpy copy of the table {copy * 1e3:.2f} ms ({copy / n * 1e9:.2f} ns an element)"
    )
    print(
        f"  table dtype {r.table.dtype}, C-contiguous {r.table.flags['C_CONTIGUOUS']}, owned by one buffer: {r.table.base is not None or r.table.flags['OWNDATA']}"
    )


if __name__ == "__main__":
    main()
