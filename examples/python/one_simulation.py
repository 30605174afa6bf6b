"""One simulation of the built-in pair at 5000 rpm: the dynamic transmission
error over four mesh periods and its phase portrait. Writes
one_simulation.png.

    python examples/python/one_simulation.py [OUT_DIR]
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib.pyplot as plt

import geardyn

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)
r = geardyn.simulate(geardyn.Scenario.builtin(), speed_rpm=5000)
s = r.summary
print(
    f"DTE rms {s['dte_rms_um']:.3f} um, mesh force {s['mesh_force_min_n']:.0f}..{s['mesh_force_max_n']:.0f} N, {s['impact_state']}"
)

n = 4 * s["samples_per_mesh_period"]
t_ms = (r.time_s[:n] - r.time_s[0]) * 1e3
fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
a.plot(t_ms, r.dte_um[:n])
a.set_xlabel("time [ms]")
a.set_ylabel("DTE [um]")
a.set_title("Four mesh periods")
b.plot(r.dte_um, r.column("dte_rate_m_per_s"), lw=0.5)
b.set_xlabel("DTE [um]")
b.set_ylabel("DTE rate [m/s]")
b.set_title("Phase portrait")
fig.suptitle(
    f"Built-in pair at {s['pinion_speed_rpm']:.0f} rpm (mesh frequency {s['mesh_frequency_hz']:.0f} Hz)"
)
fig.tight_layout()
fig.savefig(out / "one_simulation.png", dpi=120)
