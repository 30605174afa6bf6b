"""Speed bifurcation diagram of the built-in pair, up and down by
continuation (the jump and its hysteresis), with a progress bar. Writes
bifurcation_diagram.png.

    python examples/python/bifurcation_diagram.py [OUT_DIR] [STEP_RPM]
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib.pyplot as plt

import geardyn

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
step = float(sys.argv[2]) if len(sys.argv) > 2 else 20.0
out.mkdir(parents=True, exist_ok=True)
speeds = geardyn.speed_grid(1000, 10000, step)
b = geardyn.bifurcation(geardyn.Scenario.builtin(), speeds, mode="continuation", progress=True)

fig, (a, l) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
for leg, color in ((b["up"], "tab:blue"), (b["down"], "tab:red")):
    a.plot(
        leg.parameter[leg.section_case.astype(int)],
        leg.section_delta_um,
        ".",
        ms=1,
        color=color,
        label=f"sweep {leg.leg}",
    )
    l.plot(leg.parameter, leg.lambda_per_period, color=color, lw=0.8, label=f"sweep {leg.leg}")
a.set_ylabel("delta at the section [um]")
a.set_title("Bifurcation diagram (Poincare section once per mesh period)")
a.legend(markerscale=8)
l.axhline(0, color="k", lw=0.5)
l.set_xlabel("pinion speed [rpm]")
l.set_ylabel("lambda_1 T [-]")
l.set_title("Largest Lyapunov exponent per mesh period")
fig.tight_layout()
fig.savefig(out / "bifurcation_diagram.png", dpi=120)
df = b.to_pandas()
print(df.groupby(["leg", "label"]).size())
