"""Mesh stiffness of the built-in pair, healthy and with a root crack on
pinion tooth 0, by the coupled model (the one that agrees with FE) and the
seed paper's model. Writes stiffness_with_crack.png.

    python examples/python/stiffness_with_crack.py [OUT_DIR]
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Literal

import matplotlib.pyplot as plt
import numpy as np

import geardyn

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)
s = geardyn.Scenario.builtin()
crack = geardyn.Crack(q0_mm=8.0, lc_mm=75.0, angle_deg=60.0)

fig, ax = plt.subplots(figsize=(8, 4.5))
models: tuple[tuple[Literal["paper", "coupled"], str], ...] = (("coupled", "-"), ("paper", "--"))
for model, style in models:
    k = geardyn.stiffness(s, faults=[crack], model=model)
    deg = np.degrees(k.angle_rad)
    ax.plot(deg, k.healthy_n_per_m / 1e9, style, color="0.6", label=f"{model}: healthy")
    ax.plot(deg, k.stiffness_n_per_m / 1e9, style, label=f"{model}: crack q0 = 8 mm")
    print(
        f"{model}: mean K healthy {np.mean(k.healthy_n_per_m):.4e} N/m, cracked {k.mean_n_per_m:.4e} N/m"
    )
ax.set_xlim(0, 40)
ax.set_xlabel("pinion angle [deg]")
ax.set_ylabel("mesh stiffness [10^9 N/m]")
ax.set_title("Mesh stiffness with a root crack on pinion tooth 0")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out / "stiffness_with_crack.png", dpi=120)
