"""Condition indicators of a signal a user brings: here a synthetic
accelerometer-like recording (mesh harmonics, noise, and a once-per-revolution
impulse train from a damaged pinion tooth), sampled at 20 kHz with the shaft
at 1500 rpm. Writes indicators_of_a_signal.png.

    python examples/python/indicators_of_a_signal.py [OUT_DIR]
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import geardyn

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)
fs, rpm, teeth = 20_000.0, 1500.0, 29
t = np.arange(int(4.0 * fs)) / fs
shaft = 2 * np.pi * rpm / 60 * t
rng = np.random.default_rng(7)
healthy = (
    np.sin(teeth * shaft)
    + 0.4 * np.sin(2 * teeth * shaft + 0.3)
    + 0.2 * rng.standard_normal(t.size)
)
impulse = np.exp(-(((np.mod(shaft, 2 * np.pi) - 1.0) / 0.03) ** 2))

rows = []
for amp in (0.0, 0.25, 0.5, 1.0):
    r = geardyn.indicators(healthy + amp * impulse, teeth=teeth, sample_rate_hz=fs, speed_rpm=rpm)
    rows.append((amp, r))
    print(
        f"impulse {amp:4.2f}: kurtosis {r.paper['kurtosis']:.3f}, FM4 {r.tsa_metrics['fm4']:.3f}, NA4 {r.na4:.3f}"
    )

fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
for amp, r in rows:
    a.plot(
        np.degrees(np.linspace(0, 2 * np.pi, len(r.tsa), endpoint=False)),
        r.tsa,
        lw=0.7,
        label=f"impulse {amp}",
    )
a.set_xlabel("pinion angle [deg]")
a.set_ylabel("TSA [signal units]")
a.set_title("Time-synchronous average")
a.legend(fontsize=8)
amps = [amp for amp, _ in rows]
for name in ("fm4", "m6a"):
    b.plot(amps, [r.tsa_metrics[name] for _, r in rows], "o-", label=name.upper())
b.plot(amps, [r.na4 for _, r in rows], "s-", label="NA4")
b.set_xlabel("impulse amplitude [signal units]")
b.set_ylabel("indicator [-]")
b.set_title("Indicators against the fault")
b.legend()
fig.tight_layout()
fig.savefig(out / "indicators_of_a_signal.png", dpi=120)
