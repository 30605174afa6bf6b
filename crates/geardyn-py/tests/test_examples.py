"""The examples under examples/python run and draw their figures, and the
notebook executes from top to bottom."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT

EXAMPLES = ROOT / "examples" / "python"
SCRIPTS = {
    "stiffness_with_crack.py": [],
    "one_simulation.py": [],
    "bifurcation_diagram.py": ["250"],  # a coarse speed step keeps the test short
    "indicators_of_a_signal.py": [],
}


@pytest.mark.parametrize("script", sorted(SCRIPTS))
def test_example_draws_its_figure(script: str, tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run(
        [sys.executable, str(EXAMPLES / script), str(tmp_path), *SCRIPTS[script]],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )
    assert r.returncode == 0, r.stderr
    png = tmp_path / script.replace(".py", ".png")
    assert png.is_file() and png.stat().st_size > 10_000


def test_every_example_is_tested() -> None:
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == sorted(SCRIPTS)


def test_notebook_executes() -> None:
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.read(EXAMPLES / "quickstart.ipynb", as_version=4)
    os.environ.setdefault("MPLBACKEND", "Agg")
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3").execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    text = "".join(str(o.get("text", "")) for o in outputs)
    assert "rejected:" in text and "dynamics.pinion.mass_kg" in text
