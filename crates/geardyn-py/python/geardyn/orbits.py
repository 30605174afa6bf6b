"""Periodic orbits (shooting, pseudo-arclength continuation, Floquet
stability, bifurcation points) and basins of attraction: the computations of
``geardyn continuation`` and ``geardyn basins``, with the same numbers."""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Dict, List, Literal, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

from . import _native
from .results import _pandas

if TYPE_CHECKING:  # pragma: no cover
    import pandas

    from .faults import Fault
    from .scenario import Scenario

__all__ = ["ContinuationResult", "BasinMap", "continuation", "basins"]

Table = Dict[str, npt.NDArray[Any]]


@dataclass(frozen=True)
class ContinuationResult:
    """A bifurcation diagram of periodic orbits.

    ``branches``: one entry per branch point, the columns of
    ``branches.csv`` (``branch``, ``multiplicity``, ``parent`` (-1 for the
    primary branch), ``point``, ``parameter``, ``delta_min_um``,
    ``delta_max_um``, ``delta_rms_um``, ``stable`` (bool),
    ``unstable_multipliers``, ``max_abs_multiplier``, ``residual``,
    ``corrector_iterations``, ``mu1_re`` ... ``mu10_im``: the Floquet
    multipliers, largest modulus first). ``points``: the located bifurcation
    points, the columns of ``bifurcation_points.csv`` (``kind`` is
    ``fold``, ``period_doubling`` or ``neimark_sacker``; ``uncertainty``
    bounds the parameter's location error). ``summary``: each branch's
    multiplicity, parent, point count and why it stopped.
    """

    parameter_label: str
    branches: Table
    points: Table
    summary: Dict[str, Any]

    def bifurcations(
        self, kind: Literal["fold", "period_doubling", "neimark_sacker"]
    ) -> npt.NDArray[np.float64]:
        """The parameters of the located points of ``kind``, in branch order."""
        k = np.asarray(self.points["kind"])
        p: npt.NDArray[np.float64] = np.asarray(self.points["parameter"], dtype=np.float64)
        out: npt.NDArray[np.float64] = p[k == kind]
        return out

    def multipliers(self) -> npt.NDArray[np.complex128]:
        """The Floquet multipliers of every branch point, ``points x 10``
        (NaN past a smaller system's last)."""
        cols = [self.branches[f"mu{i}_re"] + 1j * self.branches[f"mu{i}_im"] for i in range(1, 11)]
        return np.column_stack(cols)

    def to_pandas(self, table: Literal["branches", "points"] = "branches") -> "pandas.DataFrame":
        """``branches.csv`` (``table="branches"``) or
        ``bifurcation_points.csv`` (``"points"``) as a DataFrame."""
        pd = _pandas()
        if table == "branches":
            return pd.DataFrame(dict(self.branches))
        if table == "points":
            cols = dict(self.points)
            kind = cols.pop("kind")
            df = pd.DataFrame(cols)
            df.insert(1, "kind", kind)
            return df
        raise ValueError(f"table = {table!r}: must be 'branches' or 'points'")


@dataclass(frozen=True)
class BasinMap:
    """Basins of attraction at one speed.

    ``labels[j, i]`` is the attractor the start at (``delta_um[i]``,
    ``rate_m_s[j]``) settles on (-1: none found within ``max_periods``),
    ``periods[j, i]`` the forcing periods it took. ``cells``: the columns of
    ``basins.csv`` (one row per start, row-major); ``attractors``: the
    columns of ``attractors.csv`` (``attractor``, ``period_mesh_periods``,
    ``starts``, ``fraction``, ``max_abs_multiplier``, ``delta_min_um``,
    ``delta_max_um``); ``attractor_points[k]``: attractor k's section
    points, ``n x 2`` (delta [um], rate [m/s]).
    """

    speed_rpm: float
    grid: int
    delta_um: npt.NDArray[np.float64]
    rate_m_s: npt.NDArray[np.float64]
    labels: npt.NDArray[np.int32]
    periods: npt.NDArray[np.uint32]
    cells: Table
    attractors: Table
    attractor_points: List[npt.NDArray[np.float64]]

    def to_pandas(self, table: Literal["cells", "attractors"] = "cells") -> "pandas.DataFrame":
        """``basins.csv`` (``table="cells"``) or the attractor list
        (``"attractors"``) as a DataFrame."""
        pd = _pandas()
        if table == "cells":
            return pd.DataFrame(dict(self.cells))
        if table == "attractors":
            return pd.DataFrame(dict(self.attractors))
        raise ValueError(f"table = {table!r}: must be 'cells' or 'attractors'")


def continuation(
    scenario: "Optional[Scenario]" = None,
    from_rpm: float = 1000.0,
    to_rpm: float = 10000.0,
    field: Optional[str] = None,
    *,
    speed_rpm: Optional[float] = None,
    faults: "Sequence[Fault]" = (),
    switch_depth: int = 1,
    steps_per_mesh: Optional[int] = None,
) -> ContinuationResult:
    """Periodic orbits of the pair followed from ``from_rpm`` to ``to_rpm``
    by shooting and pseudo-arclength continuation, with Floquet multipliers
    at every point, folds, period doublings and Neimark-Sacker points
    located, and branch switching at period doublings (``switch_depth``
    levels). With ``field`` (a numeric scenario field's dotted path) the
    range is that field's at ``speed_rpm`` (default the scenario's
    ``solver.speed_rpm``) and ``from_rpm``/``to_rpm`` are its values. The
    orbit period is the mesh period, one pinion revolution with a fault.

    The GIL is released while it runs (seconds); Ctrl-C raises
    ``KeyboardInterrupt`` when it returns. Same numbers as ``geardyn
    continuation`` (its branches.csv and bifurcation_points.csv).
    """
    from . import _scenario
    from .faults import _fault_tables

    s = _scenario(scenario)
    d = _native.continuation(
        s._native,
        float(from_rpm),
        float(to_rpm),
        None if field is None else str(field),
        None if speed_rpm is None else float(speed_rpm),
        _fault_tables(faults),
        int(switch_depth),
        None if steps_per_mesh is None else int(steps_per_mesh),
    )
    points = dict(d["points"])
    points["kind"] = np.asarray(list(points["kind"]))
    return ContinuationResult(
        parameter_label=str(d["parameter_label"]),
        branches=dict(d["branches"]),
        points=points,
        summary=json.loads(d["summary"]),
    )


def basins(
    scenario: "Optional[Scenario]" = None,
    speed_rpm: float = 4500.0,
    grid: int = 200,
    *,
    delta_um: Optional[Tuple[float, float]] = None,
    rate_m_s: Optional[Tuple[float, float]] = None,
    max_periods: int = 2000,
    steps_per_mesh: Optional[int] = None,
    faults: "Sequence[Fault]" = (),
    threads: Optional[int] = None,
    progress: Any = None,
) -> BasinMap:
    """Basins of attraction at ``speed_rpm``: a ``grid x grid`` map of
    initial states over delta (``delta_um``, default ``-b`` to
    ``2 delta_static + b``) and its rate (``rate_m_s``, default
    ``+-b omega_mesh``), the other states at the static equilibrium, each
    labelled by the stable periodic orbit it settles on.

    Runs on every core (``threads`` to choose; the map does not depend on
    it) with the GIL released; ``progress`` as :func:`geardyn.bifurcation`;
    Ctrl-C stops it (``KeyboardInterrupt``). Same numbers as ``geardyn
    basins`` (basins.csv, attractors.csv).
    """
    from . import _progress_callback, _scenario
    from .faults import _fault_tables

    s = _scenario(scenario)
    d = _native.basins(
        s._native,
        float(speed_rpm),
        int(grid),
        None if delta_um is None else (float(delta_um[0]), float(delta_um[1])),
        None if rate_m_s is None else (float(rate_m_s[0]), float(rate_m_s[1])),
        int(max_periods),
        None if steps_per_mesh is None else int(steps_per_mesh),
        _fault_tables(faults),
        threads,
        _progress_callback(progress, "basins"),
    )
    return BasinMap(
        speed_rpm=float(d["speed_rpm"]),
        grid=int(d["grid"]),
        delta_um=d["delta_um"],
        rate_m_s=d["rate_m_s"],
        labels=d["labels"],
        periods=d["periods"],
        cells=dict(d["cells"]),
        attractors=dict(d["attractors"]),
        attractor_points=list(d["attractor_points"]),
    )
