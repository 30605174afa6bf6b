"""geardyn.continuation and geardyn.basins against the CLI's CSV files on
the same scenario: every number bit-identical (the CLI writes the shortest
text that reads back to the same f64)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import geardyn
from conftest import CliRunner, read_csv


def floats(cells: list) -> np.ndarray:  # type: ignore[type-arg]
    return np.array([float(c) for c in cells], dtype=np.float64)


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:  # type: ignore[type-arg]
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and bool(np.all(a.view(np.uint64) == b.view(np.uint64)))


def test_continuation_equals_cli_csv(cli: CliRunner, tmp_path: Path) -> None:
    cli(
        "continuation",
        "--from",
        "3800",
        "--to",
        "5400",
        "--sweep-step",
        "0",
        "--out",
        str(tmp_path),
    )
    r = geardyn.continuation(None, 3800, 5400)
    c = read_csv(tmp_path / "branches.csv")
    assert list(r.branches) == list(c)
    for name, col in c.items():
        if name == "stable":
            assert r.branches[name].tolist() == [v == "true" for v in col]
        else:
            assert same_bits(r.branches[name], floats(col)), name
    p = read_csv(tmp_path / "bifurcation_points.csv")
    assert r.points["kind"].tolist() == p["kind"]
    for name, col in p.items():
        if name != "kind":
            assert same_bits(r.points[name], floats(col)), name
    # The jump's two folds, between the range's ends.
    folds = r.bifurcations("fold")
    assert len(folds) == 2 and all(3800 < f < 5400 for f in folds)
    assert r.multipliers().shape == (len(r.branches["point"]), 10)
    df = r.to_pandas("points")
    assert list(df.columns)[:2] == ["branch", "kind"]


def test_basins_equal_cli_csv(cli: CliRunner, tmp_path: Path) -> None:
    cli("basins", "--speed", "4500", "--grid", "12", "--out", str(tmp_path))
    m = geardyn.basins(None, 4500, 12, threads=1)
    c = read_csv(tmp_path / "basins.csv")
    for name, col in c.items():
        assert same_bits(m.cells[name], floats(col)), name
    # The map's arrays are the cells' columns.
    assert m.labels.shape == (12, 12)
    assert m.labels.ravel().tolist() == m.cells["attractor"].tolist()
    assert m.periods.ravel().tolist() == m.cells["periods"].tolist()
    assert same_bits(m.delta_um, m.cells["delta_um"][:12])
    a = read_csv(tmp_path / "attractors.csv")
    for name, col in a.items():
        if name.startswith("section_"):
            continue
        assert same_bits(m.attractors[name], floats(col)), name
    for k, pts in enumerate(m.attractor_points):
        assert same_bits(pts[:, 0], floats(a["section_delta_um"][k].split(";")))
        assert same_bits(pts[:, 1], floats(a["section_rate_m_s"][k].split(";")))
    assert len(m.attractor_points) == 2
    assert int(m.attractors["starts"].sum()) == 144 - int((m.labels < 0).sum())


def test_bad_input_is_an_input_error() -> None:
    with pytest.raises(geardyn.InputError, match="grid"):
        geardyn.basins(None, 4500, 1)
    with pytest.raises(geardyn.InputError, match="delta_um"):
        geardyn.basins(None, 4500, 4, delta_um=(10.0, -10.0))
    with pytest.raises(geardyn.InputError, match="switch_depth"):
        geardyn.continuation(None, 3800, 5400, switch_depth=9)
